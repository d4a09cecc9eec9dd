//! The one error type of the crate.
//!
//! Errors are for bad input and for solver failures that carry numbers. Why a
//! run *stopped* (end time, singularity, contact, lift-off) is not an error:
//! see [`crate::solve::StopReason`].

/// Errors returned by softlub.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter or initial value is outside its allowed range.
    #[error("invalid {field} = {}: allowed range is {allowed}", crate::format::Num(*value))]
    InvalidParameter {
        /// Name of the field, as written in configs (`xi`, `delta0`, ...).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Human-readable allowed range, e.g. `(0, 1)`.
        allowed: &'static str,
    },
    /// Two inputs that cannot be given together, or an input that needs another.
    #[error("inconsistent input: {0}")]
    Inconsistent(String),
    /// A required input was not given.
    #[error("missing input {field}: {what}")]
    Missing {
        /// Name of the field, as written in configs (`r`, `eta`, ...).
        field: &'static str,
        /// What the field is, with its unit.
        what: &'static str,
    },
    /// The integrator could not continue: step size fell below round-off.
    #[error("step size too small at t = {} (h = {})", crate::format::Num(*t), crate::format::Num(*h))]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// Last attempted step.
        h: f64,
    },
    /// The integrator exceeded the allowed number of steps.
    #[error("maximum number of steps ({max_steps}) reached at t = {}", crate::format::Num(*t))]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// A name-valued input (preset, model, method, ...) is not one of the allowed names.
    #[error("unknown {field} {value:?}: expected one of {allowed}")]
    UnknownChoice {
        /// Name of the field, as written in configs.
        field: &'static str,
        /// The name given.
        value: String,
        /// The allowed names, comma separated.
        allowed: String,
    },
    /// Configuration text (TOML) that does not parse or does not fit its
    /// schema: where (line, column, key path) and what.
    #[error("{}", config_message(*line, *column, key, message))]
    Parse {
        /// Line of the problem (1-based; 0 when unknown).
        line: usize,
        /// Column of the problem (1-based; 0 when unknown).
        column: usize,
        /// Dotted key path at the problem (may be empty).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// An iterative solve (Newton on the full model's pressure) did not converge.
    #[error("{what} did not converge after {iterations} iterations (at parameter {})", crate::format::Num(*parameter))]
    NoConvergence {
        /// What was being solved.
        what: &'static str,
        /// Iterations spent.
        iterations: usize,
        /// The continuation parameter reached (kappa for steady forces), or 0.
        parameter: f64,
    },
    /// The integrator gave up (`cause`: [`Error::StepSizeTooSmall`] or
    /// [`Error::TooManySteps`]) after `steps` accepted steps, at state `state`.
    #[error("{cause} (after {steps} steps)")]
    SolverFailed {
        /// Why it gave up.
        cause: Box<Error>,
        /// Time reached.
        t: f64,
        /// Accepted steps taken.
        steps: usize,
        /// Right-hand-side evaluations spent.
        rhs_evals: usize,
        /// The last state reached.
        state: crate::params::State,
    },
    /// A run could not start: its setup (grid size, memory, conditioning)
    /// failed before the first step. Never a physical outcome.
    #[error("cannot run: {0}")]
    Setup(String),
    /// Reading or writing a file failed. `path` is the path the caller gave
    /// (never a temporary file).
    #[error("{action} {path}: {message}")]
    Io {
        /// What was being done (`writing`, `reading`, `creating`, ...).
        action: &'static str,
        /// The file or folder, as the caller named it.
        path: String,
        /// The operating system's error kind (`BrokenPipe`, `StorageFull`, ...).
        kind: std::io::ErrorKind,
        /// The operating system's message.
        message: String,
    },
    /// A file or folder does not hold what it should (a sweep folder of
    /// another sweep, a chunk failing its checksum, a malformed manifest):
    /// the message names the file and says what to do.
    #[error("{0}")]
    Store(String),
    /// Another live process holds the lock on a sweep output folder.
    #[error("{path} is in use by {holder}; wait for it to finish, or use another --out")]
    Busy {
        /// The folder.
        path: String,
        /// Who holds it (`process 1234`, or `another process`).
        holder: String,
    },
    /// The run was cancelled (a cancellation flag was set, e.g. on Ctrl-C);
    /// what was finished is kept.
    #[error("interrupted; what was finished is kept (rerun to resume)")]
    Cancelled,
    /// A Slurm option, plan or submission was refused (an unknown
    /// `--slurm-opt` key, a value outside its syntax, `sbatch` failing): the
    /// message names the option or command and says what is allowed.
    #[error("{0}")]
    Slurm(String),
}

impl Error {
    /// An [`Error::SolverFailed`] wrapping `cause`.
    pub fn solver_failed(
        cause: Error,
        t: f64,
        steps: usize,
        rhs_evals: usize,
        state: crate::params::State,
    ) -> Error {
        Error::SolverFailed {
            cause: Box::new(cause),
            t,
            steps,
            rhs_evals,
            state,
        }
    }

    /// An [`Error::Io`] for `action` on `path`.
    pub fn io(action: &'static str, path: &std::path::Path, e: &std::io::Error) -> Error {
        Error::Io {
            action,
            path: path.display().to_string(),
            kind: e.kind(),
            message: e.to_string(),
        }
    }
}

fn config_message(line: usize, column: usize, key: &str, message: &str) -> String {
    let mut s = String::new();
    match (line, column) {
        (0, _) => {}
        (l, 0) => s.push_str(&format!("line {l}: ")),
        (l, c) => s.push_str(&format!("line {l}, column {c}: ")),
    }
    if !key.is_empty() {
        s.push_str(key);
        s.push_str(": ");
    }
    s.push_str(message);
    s
}

impl Error {
    /// The input field this error is about, when there is one (for front
    /// ends that point at a form field or keyword argument).
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::InvalidParameter { field, .. }
            | Error::Missing { field, .. }
            | Error::UnknownChoice { field, .. } => Some(field),
            Error::Parse { key, .. } if !key.is_empty() => Some(key),
            _ => None,
        }
    }
}

/// Result alias with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite, else an [`Error::InvalidParameter`].
pub(crate) fn finite(field: &'static str, value: f64, allowed: &'static str) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            field,
            value,
            allowed,
        })
    }
}

/// Check `pred(value)` (and finiteness), else an [`Error::InvalidParameter`].
pub(crate) fn check(
    field: &'static str,
    value: f64,
    allowed: &'static str,
    pred: impl Fn(f64) -> bool,
) -> Result<f64> {
    finite(field, value, allowed)?;
    if pred(value) {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            field,
            value,
            allowed,
        })
    }
}

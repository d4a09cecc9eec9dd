//! `softlub.Problem`: a validated run, built from run-config keys.

use crate::convert::to_py;
use crate::errors::{detached, guarded};
use crate::solution::PySolution;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use softlub::{Problem, RunConfig};

/// Keys whose values are counts (`usize` in the library).
const COUNT_KEYS: [&str; 2] = ["samples", "n_grid"];

/// Resolve a table of run-config keys into a problem.
///
/// An unknown key is a `TypeError` (as for any unexpected keyword argument),
/// a value of the wrong type an `InputError`; values out of range are the
/// library's `ParameterError`. A negative count (Python has no unsigned
/// int) is resolved as 0 and reported with the caller's value.
pub fn resolve(py: Python<'_>, mut table: toml::Table, what: &str) -> PyResult<Problem> {
    let mut negative = None;
    for key in COUNT_KEYS {
        if let Some(toml::Value::Integer(n)) = table.get(key) {
            if *n < 0 {
                negative = Some((key, *n as f64));
                table.insert(key.to_string(), toml::Value::Integer(0));
            }
        }
    }
    let config = config_from_table(table, what)?;
    guarded(py, || match (config.resolve(), negative) {
        (Err(softlub::Error::InvalidParameter { field, allowed, .. }), Some((key, value)))
            if field == key =>
        {
            Err(softlub::Error::InvalidParameter {
                field,
                value,
                allowed,
            })
        }
        (Ok(_), Some((field, value))) => Err(softlub::Error::InvalidParameter {
            field,
            value,
            allowed: "[0, inf)",
        }),
        (r, _) => r,
    })
}

/// Deserialize a [`RunConfig`] from a table (see [`resolve`] for the errors).
pub fn config_from_table(table: toml::Table, what: &str) -> PyResult<RunConfig> {
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| {
            let msg = format!("{what}: {}", e.message().replace('\n', " "));
            if msg.contains("unknown field") || msg.contains("invalid type") {
                crate::errors::type_error(msg)
            } else {
                Python::attach(|py| crate::errors::input(py, msg))
            }
        })
}

/// Keyword arguments plus the named `preset` and `model` as one table.
pub fn kwargs_with(
    preset: Option<&str>,
    model: Option<&str>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<toml::Table> {
    let mut t = crate::kwargs_table(params)?;
    if let Some(p) = preset {
        t.insert("preset".into(), toml::Value::String(p.into()));
    }
    if let Some(m) = model {
        t.insert("model".into(), toml::Value::String(m.into()));
    }
    Ok(t)
}

/// A validated run: model, parameters, initial state, solver options and
/// output sampling.
///
/// ``Problem(preset=None, model=None, **keys)``. The keyword names are the
/// run-config TOML keys, all optional (the preset, default ``fig7``, gives
/// the rest). Dimensionless (section II of the paper):
///
/// - ``preset``: one of ``softlub.presets()`` (the paper's Figs. 2-7).
/// - ``model``: ``asymptotic`` (Eq. (tdirect), default), ``rigid`` (Appendix
///   A; the default for ``fig4-rigid``), ``order-reduced``, ``full`` (the
///   thin-film model without expansion in ``kappa``).
/// - ``alpha``: incline angle, radians in [0, pi/2]; or ``alpha_deg``.
/// - ``xi`` (> 0): damping ratio; ``kappa`` (>= 0): wall compliance;
///   ``epsilon`` in (0, 1): lubrication parameter ``delta_0 / r``.
/// - ``delta0`` (> 0, default 1), ``delta_dot0``, ``x_g0``, ``x_dot0``,
///   ``theta0``, ``theta_dot0``: the initial state ``Delta, Delta', X_G,
///   X_G', Theta, Theta'`` at ``T = 0``.
/// - ``t_end`` (> 0), ``rtol`` (default 1e-10), ``atol`` (1e-12),
///   ``contact_floor`` (0), ``samples`` (1001) or ``times`` (a list),
///   ``method`` (``auto``, ``dop853``, ``radau5``).
/// - full model: ``n_grid`` (401), ``half_width`` (40), ``initial_pressure``
///   (``zero`` or ``quasi-static``).
/// - ``physical``: a dict of SI inputs (see ``softlub.units``) replacing the
///   dimensionless parameters and initial velocities.
///
/// Raises ``ParameterError`` (a ``ValueError`` with ``.field``, ``.value``,
/// ``.allowed``) for a value out of range, ``InputError`` for inconsistent
/// keys or unknown names, ``TypeError`` for an unknown keyword.
#[pyclass(module = "softlub", name = "Problem", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyProblem {
    pub inner: Problem,
}

#[pymethods]
impl PyProblem {
    #[new]
    #[pyo3(signature = (preset=None, model=None, **params))]
    fn new(
        py: Python<'_>,
        preset: Option<&str>,
        model: Option<&str>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let t = kwargs_with(preset, model, params)?;
        Ok(PyProblem {
            inner: resolve(py, t, "Problem()")?,
        })
    }

    /// Parse run-config TOML: a path (``str`` or ``os.PathLike``) to a file,
    /// or the TOML text itself (a ``str`` with a newline or an ``=``).
    #[staticmethod]
    fn from_toml(py: Python<'_>, text_or_path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (text, origin) = read_text_or_path(py, text_or_path)?;
        let inner = crate::errors::guarded_in(py, origin.as_deref(), || Problem::from_toml(&text))?;
        Ok(PyProblem { inner })
    }

    /// The problem as run-config TOML text, every key explicit
    /// (``Problem.from_toml(p.to_toml()) == p``).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The problem as a dict of run-config keys, every key explicit
    /// (``Problem(**p.to_dict()) == p``).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner.to_config())
    }

    /// A new problem with some keys changed (the others kept).
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let base = self.inner.to_config();
        let over = config_from_table(crate::kwargs_table(changes)?, "Problem.replace()")?;
        let merged = base.overlay(over);
        Ok(PyProblem {
            inner: guarded(py, || merged.resolve())?,
        })
    }

    /// Integrate: the one dispatch for every model; the GIL is released
    /// while it runs. ``snapshots`` (full model only): times at which to
    /// keep the pressure and gap profiles, see ``Solution.snapshot``.
    #[pyo3(signature = (snapshots=None))]
    fn solve(&self, py: Python<'_>, snapshots: Option<Vec<f64>>) -> PyResult<PySolution> {
        solve(py, &self.inner, snapshots)
    }

    /// The preset it started from, or None.
    #[getter]
    fn preset(&self) -> Option<&'static str> {
        self.inner.preset.map(|p| p.name())
    }

    /// The model: ``asymptotic``, ``rigid``, ``order_reduced`` or ``full``.
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model.name()
    }

    /// Control parameters: ``alpha`` (rad), ``xi``, ``kappa``, ``epsilon``.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.inner.params;
        let d = PyDict::new(py);
        d.set_item("alpha", p.alpha())?;
        d.set_item("xi", p.xi())?;
        d.set_item("kappa", p.kappa())?;
        d.set_item("epsilon", p.epsilon())?;
        Ok(d)
    }

    /// Every closed form of the paper at these parameters (the
    /// ``softlub predict --json`` dict).
    fn predict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::tools::predictions(py, &self.inner)
    }

    fn __repr__(&self) -> String {
        let p = &self.inner.params;
        let s = self.inner.initial.state();
        format!(
            "softlub.Problem(preset={}, model={:?}, alpha={}, xi={}, kappa={}, epsilon={}, \
             delta0={}, delta_dot0={}, x_dot0={}, theta_dot0={}, t_end={})",
            self.inner
                .preset
                .map(|p| format!("{:?}", p.name()))
                .unwrap_or_else(|| "None".into()),
            self.inner.model.name(),
            p.alpha(),
            p.xi(),
            p.kappa(),
            p.epsilon(),
            s.delta,
            s.delta_dot,
            s.x_g_dot,
            s.theta_dot,
            self.inner.opts.t_end
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let ctor = py.get_type::<PyProblem>().getattr("from_toml")?;
        let text = PyString::new(py, &slf.get().inner.to_toml());
        PyTuple::new(py, [ctor, PyTuple::new(py, [text])?.into_any()])
    }
}

/// Solve `problem` without the GIL and wrap the result.
pub fn solve(
    py: Python<'_>,
    problem: &Problem,
    snapshots: Option<Vec<f64>>,
) -> PyResult<PySolution> {
    let mut p = problem.clone();
    if let Some(ts) = snapshots {
        if p.model != softlub::solve::ModelKind::Full && !ts.is_empty() {
            return Err(crate::errors::input(
                py,
                "snapshots need model=\"full\" (the ODE models have no pressure field)",
            ));
        }
        p.full.snapshot_times = ts;
    }
    let (solution, summary) = detached(py, move || {
        let s = p.solve()?;
        let summary = serde_json::to_value(s.summary(&p)).unwrap_or_default();
        Ok((s, summary))
    })?;
    PySolution::new(py, solution, summary)
}

/// The text of a TOML argument and, when it was read from a file, the path.
pub fn read_text_or_path(
    py: Python<'_>,
    arg: &Bound<'_, PyAny>,
) -> PyResult<(String, Option<String>)> {
    let path: Option<std::path::PathBuf> = if let Ok(s) = arg.cast::<PyString>() {
        let s = s.to_cow()?;
        if s.contains('\n') || s.contains('=') || s.trim().is_empty() {
            return Ok((s.into_owned(), None));
        }
        Some(std::path::PathBuf::from(s.as_ref()))
    } else if arg.hasattr("__fspath__")? {
        Some(arg.extract()?)
    } else {
        return Err(crate::errors::type_error(
            "expected TOML text (str) or a path (str or os.PathLike)",
        ));
    };
    let path = path.expect("set above");
    match std::fs::read_to_string(&path) {
        Ok(t) => Ok((t, Some(path.display().to_string()))),
        Err(e) => Err(crate::errors::to_py(
            py,
            &softlub::Error::io("reading", &path, &e),
        )),
    }
}

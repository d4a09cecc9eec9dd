//! What a run returns: sampled trajectory, why it stopped, diagnostics, warnings.
//!
//! Why a run stopped is data ([`StopReason`]), never an error and never NaN.

use crate::format::{Fixed, Num};
use crate::params::{InitialState, Params, State};
use serde::{Deserialize, Serialize};

/// Which model produced a trajectory (and which one a problem integrates).
///
/// Written `asymptotic`, `rigid`, `full`, `order_reduced` in JSON and CSV;
/// read from configs and flags as `order-reduced` or `order_reduced`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The paper's first-order-in-kappa equations, Eq. (tdirect).
    #[default]
    Asymptotic,
    /// The rigid-wall (kappa = 0) equations of Appendix A.
    Rigid,
    /// The full thin-film model (no expansion in kappa), docs/theory.md §10.
    Full,
    /// (tdirect) with order reduction of the acceleration terms (docs/theory.md §9).
    #[serde(alias = "order-reduced")]
    OrderReduced,
}

impl std::str::FromStr for ModelKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "asymptotic" => Ok(ModelKind::Asymptotic),
            "rigid" => Ok(ModelKind::Rigid),
            "full" => Ok(ModelKind::Full),
            "order-reduced" | "order_reduced" => Ok(ModelKind::OrderReduced),
            _ => Err(crate::Error::UnknownChoice {
                field: "model",
                value: s.to_string(),
                allowed: "asymptotic, rigid, order-reduced, full".into(),
            }),
        }
    }
}

impl ModelKind {
    /// Every model, in the order front ends list them.
    pub const ALL: [ModelKind; 4] = [
        ModelKind::Asymptotic,
        ModelKind::Rigid,
        ModelKind::OrderReduced,
        ModelKind::Full,
    ];

    /// Names of the model's own validity diagnostics, in the order of
    /// [`Diagnostics::values`]: what the CSV columns after the state are.
    pub fn diagnostic_names(&self) -> &'static [&'static str] {
        match self {
            ModelKind::Asymptotic | ModelKind::OrderReduced => {
                &["m_z", "one_minus_3a", "deflection_ratio"]
            }
            ModelKind::Rigid => &[],
            ModelKind::Full => &["h_min", "deflection_to_gap", "volume_defect"],
        }
    }

    /// Name in JSON output and sweep tables (`order_reduced` with an
    /// underscore).
    pub fn name(&self) -> &'static str {
        match self {
            ModelKind::Asymptotic => "asymptotic",
            ModelKind::Rigid => "rigid",
            ModelKind::Full => "full",
            ModelKind::OrderReduced => "order_reduced",
        }
    }

    /// Name of the `--model` value and in text for people (`order-reduced`
    /// with a hyphen).
    pub fn flag_name(&self) -> &'static str {
        match self {
            ModelKind::OrderReduced => "order-reduced",
            other => other.name(),
        }
    }
}

/// Which block of the mass matrix became singular (docs/theory.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Block {
    /// `m_z = 1 - (15/8) kappa xi / Delta^(7/2) = 0`, at `Delta_c1`.
    Normal,
    /// `1 - 3a = 0` with `a = kappa eps xi / (12 Delta^(5/2))`.
    Tangential,
}

/// How a singular height was reached (docs/theory.md §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SingularKind {
    /// The force on the block pushes *into* the singular height on arrival:
    /// the acceleration and velocity diverge (Fig. 4, Fig. 5 slow).
    Crash,
    /// The force pushes *away* (or vanishes): the cylinder was slaved to the
    /// quasi-equilibrium sliding branch and reached the singular height gently
    /// when that branch drifted through it (Fig. 5 fast).
    WhileSliding,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum StopReason {
    /// The requested end time was reached.
    EndTime,
    /// A zero of det M was reached (only the asymptotic model has one).
    Singularity {
        /// Which block.
        block: Block,
        /// The singular height `Delta` (from det M).
        height: f64,
        /// Crash or capture while sliding.
        kind: SingularKind,
    },
    /// The gap reached the contact floor (0 unless the user set one).
    Contact {
        /// The floor that was reached.
        floor: f64,
    },
    /// `Delta > 1/epsilon`: the lubrication approximation no longer holds.
    LubricationLost {
        /// The threshold `1/epsilon`.
        threshold: f64,
    },
    /// The velocities diverged in finite time away from every singular
    /// height and from the floor: a run-away of the model's own nonlinear
    /// terms (e.g. the `-21 kappa xi Delta'^2 / (4 Delta^(9/2))` term of the
    /// order-reduced model), far outside its validity.
    BlowUp {
        /// Largest `|velocity|` component at the stop.
        speed: f64,
    },
    /// The wall deflection steepened into a front the grid does not
    /// resolve (full model, two-field wall laws): a node-to-node
    /// oscillation of the deflection larger than
    /// [`crate::full::FRONT_RATIO`] of the local gap. A finer grid resolves
    /// a front that is still smooth; the thin incompressible layer's law
    /// `d = -kappa P_XX` has no smoothing at short lengths, and its
    /// deflection can form a true discontinuity in finite time (a gradient
    /// catastrophe, docs/wall-laws.md), where the layer's thickness is no
    /// longer small against the length on which the deflection varies and
    /// the law stops holding.
    DeflectionFront {
        /// Where, in the moving coordinate `s = X - X_G`.
        position: f64,
    },
}

impl StopReason {
    /// `end_time`, `singularity`, `contact`, `lubrication_lost`, `blow_up`
    /// or `deflection_front`.
    pub fn name(&self) -> &'static str {
        match self {
            StopReason::EndTime => "end_time",
            StopReason::Singularity { .. } => "singularity",
            StopReason::Contact { .. } => "contact",
            StopReason::LubricationLost { .. } => "lubrication_lost",
            StopReason::BlowUp { .. } => "blow_up",
            StopReason::DeflectionFront { .. } => "deflection_front",
        }
    }

    /// The stop in words, as `softlub run` prints it after "stopped at T = ...".
    pub fn describe(&self) -> String {
        match *self {
            StopReason::EndTime => "end time reached".to_string(),
            StopReason::Singularity {
                block,
                height,
                kind,
            } => format!(
                "singularity: {} block of the mass matrix, det M = 0 at Delta = {} ({})",
                match block {
                    Block::Normal => "normal",
                    Block::Tangential => "tangential",
                },
                Fixed(height, 6),
                match kind {
                    SingularKind::Crash => "crash: velocity diverging",
                    SingularKind::WhileSliding => "reached while sliding",
                }
            ),
            StopReason::Contact { floor } => {
                format!("contact: Delta reached the floor {}", Num(floor))
            }
            StopReason::LubricationLost { threshold } => {
                format!("lubrication lost: Delta > 1/epsilon = {}", Num(threshold))
            }
            StopReason::BlowUp { speed } => format!(
                "blow-up: the velocities diverge in finite time (|speed| = {speed:.3e}) away from any singular height"
            ),
            StopReason::DeflectionFront { position } => format!(
                "deflection front: the wall deflection steepened below the grid spacing at s = {} \
                 (a finer grid resolves a smooth front; a discontinuity of the thin-layer law \
                 persists at every grid, docs/wall-laws.md)",
                Fixed(position, 4)
            ),
        }
    }
}

/// The stop: when, why, and the (finite) state there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stop {
    /// Time of the stop.
    pub t: f64,
    /// Why.
    pub reason: StopReason,
    /// State at the stop (always finite). On an arrival while sliding at a
    /// singular height it is extrapolated to the stop time from the last
    /// step (docs/theory.md §3); on a crash into a singular height or the
    /// floor it is the last step's, from up to the predicted time before
    /// the stop.
    pub state: State,
}

/// Validity diagnostics at one sample: each model reports the quantities
/// that mean something for it, and no other model's (docs/theory.md §11).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Diagnostics {
    /// A model without validity diagnostics (the rigid wall).
    #[default]
    None,
    /// The expansion in kappa (asymptotic and order-reduced models).
    Asymptotic {
        /// Effective normal mass `m_z = 1 - (15/8) kappa xi / Delta^(7/2)`.
        m_z: f64,
        /// `1 - 3a`, the determinant of the tangential block.
        one_minus_3a: f64,
        /// Deflection-to-gap ratio `kappa * max_X |P0(X, T)| / Delta`.
        deflection_ratio: f64,
    },
    /// The full thin-film model.
    Full {
        /// Smallest gap `H_min = min_s H(s, T)` (the true gap; `Delta` can
        /// be negative where the wall is indented below its rest level).
        h_min: f64,
        /// Deflection-to-gap ratio `kappa * max_s |P| / H_min`.
        deflection_to_gap: f64,
        /// Relative defect of fluid-volume conservation: the change of
        /// `int (H - s^2) ds` over the domain minus the volume that entered
        /// through its ends, over `1 + |V(0)|` (round-off when all is well).
        volume_defect: f64,
    },
}

impl Diagnostics {
    /// The values in the order of [`ModelKind::diagnostic_names`] (unused
    /// entries are 0).
    pub fn values(&self) -> [f64; 3] {
        match *self {
            Diagnostics::None => [0.0; 3],
            Diagnostics::Asymptotic {
                m_z,
                one_minus_3a,
                deflection_ratio,
            } => [m_z, one_minus_3a, deflection_ratio],
            Diagnostics::Full {
                h_min,
                deflection_to_gap,
                volume_defect,
            } => [h_min, deflection_to_gap, volume_defect],
        }
    }
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// State.
    pub state: State,
    /// Diagnostics at this state.
    pub diag: Diagnostics,
}

/// Solver statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error too large or stage outside the domain).
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
    /// Jacobian evaluations (implicit solvers only).
    pub jac_evals: usize,
}

/// A warning that the run left the theory's validity: when it first
/// happened, and the worst value of the quantity over the run and when.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// Short machine-readable code (`negative_mass`, `large_deflection`, ...).
    pub code: &'static str,
    /// First time the condition held.
    pub t: f64,
    /// Human-readable message with the numbers.
    pub message: String,
    /// Worst value of the quantity over the run (the smallest `m_z` or
    /// `1 - 3a`, the largest deflection ratio).
    pub worst: f64,
    /// Time of the worst value.
    pub worst_t: f64,
}

/// A complete run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// Model used.
    pub model: ModelKind,
    /// Parameters.
    pub params: Params,
    /// Initial state.
    pub initial: InitialState,
    /// Samples at the requested times up to the stop, then the stop itself.
    pub samples: Vec<Sample>,
    /// Why and when it stopped.
    pub stop: Stop,
    /// Validity warnings raised along the way.
    pub warnings: Vec<Warning>,
    /// Solver statistics.
    pub stats: Stats,
}

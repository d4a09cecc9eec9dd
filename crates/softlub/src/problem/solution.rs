//! [`Solution`]: what every model returns, as columns, and its JSON summary.

use super::Problem;
use crate::closed_form::PaperCriticalHeights;
use crate::error::Result;
use crate::format::num;
use crate::full::Snapshot;
use crate::model::SingularHeight;
use crate::params::{InitialState, Params, State};
use crate::solve::{Block, ModelKind, Run, Shape, SingularKind, Stats, Stop, StopReason, Warning};
use crate::units::{Conversion, DIMENSIONLESS_COLUMNS, SI_COLUMNS};
use serde::Serialize;

/// One named column of per-sample values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// Column name as written in CSV headers and JSON.
    pub name: &'static str,
    /// One value per sample.
    pub values: Vec<f64>,
}

/// The result of [`Problem::solve`], the same type for every model.
///
/// Samples are stored as columns (one value per sample time, the last one at
/// the stop). The validity diagnostics are the model's own
/// ([`ModelKind::diagnostic_names`]): `m_z`, `one_minus_3a`,
/// `deflection_ratio` for the asymptotic and order-reduced models, `h_min`,
/// `deflection_to_gap`, `volume_defect` for the full model, none for the rigid wall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// Model that produced it.
    pub model: ModelKind,
    /// Parameters.
    pub params: Params,
    /// Initial state.
    pub initial: InitialState,
    /// Sample times `T`.
    pub t: Vec<f64>,
    /// Gap `Delta(T)`.
    pub delta: Vec<f64>,
    /// Tangential position `X_G(T)`.
    pub x_g: Vec<f64>,
    /// Angle `Theta(T)`.
    pub theta: Vec<f64>,
    /// `Delta'(T)`.
    pub delta_dot: Vec<f64>,
    /// `X_G'(T)`.
    pub x_g_dot: Vec<f64>,
    /// `Theta'(T)`.
    pub theta_dot: Vec<f64>,
    /// The model's validity diagnostics, one column each.
    pub diagnostics: Vec<Column>,
    /// Why and when it stopped, and the state there.
    pub stop: Stop,
    /// Solver statistics.
    pub stats: Stats,
    /// Validity warnings (first crossing, worst value and when).
    pub warnings: Vec<Warning>,
    /// Shape summary (extrema of `Delta`, reversal).
    pub shape: Shape,
    /// Full model only: pressure and gap profiles at the requested times.
    pub snapshots: Vec<Snapshot>,
}

impl Solution {
    /// Columns from a run's samples.
    pub fn new(run: Run, snapshots: Vec<Snapshot>) -> Solution {
        let tr = run.trajectory;
        let n = tr.samples.len();
        let col = |f: &dyn Fn(&State) -> f64| tr.samples.iter().map(|s| f(&s.state)).collect();
        let diagnostics = tr
            .model
            .diagnostic_names()
            .iter()
            .enumerate()
            .map(|(k, &name)| Column {
                name,
                values: tr.samples.iter().map(|s| s.diag.values()[k]).collect(),
            })
            .collect();
        let mut t = Vec::with_capacity(n);
        t.extend(tr.samples.iter().map(|s| s.t));
        Solution {
            model: tr.model,
            params: tr.params,
            initial: tr.initial,
            t,
            delta: col(&|s| s.delta),
            x_g: col(&|s| s.x_g),
            theta: col(&|s| s.theta),
            delta_dot: col(&|s| s.delta_dot),
            x_g_dot: col(&|s| s.x_g_dot),
            theta_dot: col(&|s| s.theta_dot),
            diagnostics,
            stop: tr.stop,
            stats: tr.stats,
            warnings: tr.warnings,
            shape: run.shape,
            snapshots,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no sample (never for a solved problem).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The state at sample `i`.
    pub fn state(&self, i: usize) -> State {
        State {
            delta: self.delta[i],
            x_g: self.x_g[i],
            theta: self.theta[i],
            delta_dot: self.delta_dot[i],
            x_g_dot: self.x_g_dot[i],
            theta_dot: self.theta_dot[i],
        }
    }

    /// A diagnostic column by name.
    pub fn diagnostic(&self, name: &str) -> Option<&[f64]> {
        self.diagnostics
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }

    /// Every column in CSV order: `t`, the six state columns, then the
    /// model's diagnostics.
    pub fn columns(&self) -> Vec<(&'static str, &[f64])> {
        let state: [&[f64]; 7] = [
            &self.t,
            &self.delta,
            &self.x_g,
            &self.theta,
            &self.delta_dot,
            &self.x_g_dot,
            &self.theta_dot,
        ];
        DIMENSIONLESS_COLUMNS
            .into_iter()
            .zip(state)
            .chain(
                self.diagnostics
                    .iter()
                    .map(|c| (c.name, c.values.as_slice())),
            )
            .collect()
    }

    /// The trajectory as CSV text (`softlub run --out`): dimensionless, or in
    /// SI units with a conversion (the diagnostics stay dimensionless).
    /// Non-finite values (never produced by the solvers) are written empty.
    ///
    /// # Errors
    /// None in practice (writing to memory); an I/O error of the CSV writer.
    pub fn trajectory_csv(&self, si: Option<&Conversion>) -> Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let heads = match si {
            Some(_) => SI_COLUMNS,
            None => DIMENSIONLESS_COLUMNS,
        };
        let header: Vec<&str> = heads
            .iter()
            .copied()
            .chain(self.diagnostics.iter().map(|c| c.name))
            .collect();
        w.write_record(&header).map_err(csv_error)?;
        for i in 0..self.len() {
            let st = self.state(i);
            let head: [f64; 7] = match si {
                Some(c) => c.state_to_si(self.t[i], &st).to_array(),
                None => [
                    self.t[i],
                    st.delta,
                    st.x_g,
                    st.theta,
                    st.delta_dot,
                    st.x_g_dot,
                    st.theta_dot,
                ],
            };
            let row = head
                .into_iter()
                .chain(self.diagnostics.iter().map(|c| c.values[i]))
                .map(num);
            w.write_record(row).map_err(csv_error)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| csv_error(e.into_error().into()))?;
        Ok(String::from_utf8(bytes).unwrap_or_default())
    }

    /// The rigid-wall pressure `P0(X)` (Eq. tiltpres), the wall deflection
    /// `-kappa P0` and the gap `H = Delta + (X - X_G)^2 + kappa P0` as CSV
    /// (columns `t, x, s, p0, deflection, gap`), at the samples nearest to
    /// `times` (default: five times spread over the run), on
    /// `s = X - X_G` in `[-6 sqrt(Delta), 6 sqrt(Delta)]` (401 points).
    pub fn pressure_csv(&self, times: Option<&[f64]>) -> Result<String> {
        let t_stop = self.stop.t;
        let wanted: Vec<f64> = match times {
            Some(ts) => ts.to_vec(),
            None => (0..5).map(|i| t_stop * i as f64 / 4.0).collect(),
        };
        let kappa = self.params.kappa();
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(["t", "x", "s", "p0", "deflection", "gap"])
            .map_err(csv_error)?;
        for t in wanted {
            let nearest = (0..self.len())
                .min_by(|&a, &b| (self.t[a] - t).abs().total_cmp(&(self.t[b] - t).abs()));
            let Some(i) = nearest else { continue };
            let st = self.state(i);
            let half = 6.0 * st.delta.sqrt();
            for j in 0..=400 {
                let s = -half + 2.0 * half * j as f64 / 400.0;
                let x = st.x_g + s;
                let p = crate::pressure::p0(&st, x);
                let row = [self.t[i], x, s, p, -kappa * p, st.delta + s * s + kappa * p];
                w.write_record(row.map(num)).map_err(csv_error)?;
            }
        }
        let bytes = w
            .into_inner()
            .map_err(|e| csv_error(e.into_error().into()))?;
        Ok(String::from_utf8(bytes).unwrap_or_default())
    }

    /// The `softlub run --json` document.
    pub fn summary(&self, problem: &Problem) -> Summary {
        let p = &self.params;
        let i = self.initial.state();
        let f = &self.stop.state;
        let pred = problem.predictions();
        let si = problem.conversion.as_ref().map(|c| self.si_summary(c));
        Summary {
            softlub_version: env!("CARGO_PKG_VERSION"),
            model: self.model.name(),
            wall: (problem.full.wall != crate::full::WallLaw::Winkler)
                .then(|| problem.full.wall.name()),
            preset: problem.preset.map(|p| p.name()),
            params: ParamsSummary {
                alpha: p.alpha(),
                alpha_deg: p.alpha().to_degrees(),
                xi: p.xi(),
                kappa: p.kappa(),
                epsilon: p.epsilon(),
            },
            initial: StateSummary::from(&i),
            options: OptionsSummary {
                t_end: problem.opts.t_end,
                rtol: problem.opts.rtol,
                atol: problem.opts.atol,
                contact_floor: problem.opts.contact_floor,
            },
            stop: StopSummary::from(&self.stop),
            final_state: FinalState {
                t: finite(self.stop.t),
                delta: finite(f.delta),
                x_g: finite(f.x_g),
                theta: finite(f.theta),
                delta_dot: finite(f.delta_dot),
                x_g_dot: finite(f.x_g_dot),
                theta_dot: finite(f.theta_dot),
            },
            singular_heights: pred.singular_heights.clone(),
            paper_critical_heights: pred.paper_critical_heights,
            predictions: PredictionsSummary {
                u_c: finite(pred.u_c),
                u_inf: pred.u_inf.and_then(finite),
                delta_inf: pred.delta_inf.and_then(finite),
                delta_eq: pred.delta_eq.and_then(finite),
                decay_time: pred.decay_time.and_then(finite),
            },
            shape: ShapeSummary {
                delta_extrema: self.shape.delta_extrema,
                delta_min: finite(self.shape.delta_min),
                delta_max: finite(self.shape.delta_max),
                reversal_t: self.shape.reversal_t.and_then(finite),
            },
            warnings: self.warnings.iter().map(|w| w.message.clone()).collect(),
            warning_codes: self.warnings.iter().map(|w| w.code).collect(),
            warning_details: self
                .warnings
                .iter()
                .map(|w| WarningSummary {
                    code: w.code,
                    message: w.message.clone(),
                    t: finite(w.t),
                    worst: finite(w.worst),
                    worst_t: finite(w.worst_t),
                })
                .collect(),
            stats: self.stats,
            si,
        }
    }

    fn si_summary(&self, c: &Conversion) -> SiSummary {
        let f = &self.stop.state;
        let fin = c.state_to_si(self.stop.t, f);
        let final_si = SI_COLUMNS
            .iter()
            .zip(fin.to_array())
            .map(|(k, v)| (*k, finite(v)))
            .collect();
        let stop_height_m = match self.stop.reason {
            StopReason::Singularity { height, .. } => finite(
                c.state_to_si(
                    0.0,
                    &State {
                        delta: height,
                        ..*f
                    },
                )
                .delta_m,
            ),
            _ => None,
        };
        SiSummary {
            conversion: c.summary(),
            stop_t_s: finite(c.scales().time_to_si(self.stop.t)),
            final_state: final_si,
            stop_height_m,
        }
    }
}

fn csv_error(e: csv::Error) -> crate::Error {
    crate::Error::Io {
        action: "writing",
        path: "CSV text".into(),
        kind: std::io::ErrorKind::Other,
        message: e.to_string(),
    }
}

/// `Some(x)` for a finite number, `None` (JSON `null`) otherwise.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The `softlub run --json` document ([`Solution::summary`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Version of softlub that produced it.
    pub softlub_version: &'static str,
    /// `asymptotic`, `rigid`, `order_reduced` or `full`.
    pub model: &'static str,
    /// The wall law (`--wall` name) when it is not the paper's Winkler wall.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<&'static str>,
    /// The preset's name, if the run started from one.
    pub preset: Option<&'static str>,
    /// Control parameters.
    pub params: ParamsSummary,
    /// Initial state.
    pub initial: StateSummary,
    /// Solver options.
    pub options: OptionsSummary,
    /// Why and when the run stopped.
    pub stop: StopSummary,
    /// State at the stop.
    #[serde(rename = "final")]
    pub final_state: FinalState,
    /// Zeros of det M (crit).
    pub singular_heights: Vec<SingularHeight>,
    /// Eq. (crit) as printed in the paper.
    pub paper_critical_heights: PaperCriticalHeights,
    /// Closed forms (tresh, ssv, ssh, splan, decay time).
    pub predictions: PredictionsSummary,
    /// Shape of the trajectory.
    pub shape: ShapeSummary,
    /// Warning messages.
    pub warnings: Vec<String>,
    /// Warning codes, in the order of `warnings`.
    pub warning_codes: Vec<&'static str>,
    /// Warnings as data: code, message, first time, worst value and its time.
    pub warning_details: Vec<WarningSummary>,
    /// Solver statistics.
    pub stats: Stats,
    /// SI view (only for problems from a `[physical]` table).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub si: Option<SiSummary>,
}

/// Control parameters in a summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParamsSummary {
    /// Incline angle, radians.
    pub alpha: f64,
    /// Incline angle, degrees.
    pub alpha_deg: f64,
    /// Damping ratio.
    pub xi: f64,
    /// Wall compliance.
    pub kappa: f64,
    /// Lubrication parameter.
    pub epsilon: f64,
}

/// A state in a summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateSummary {
    /// `Delta`.
    pub delta: f64,
    /// `X_G`.
    pub x_g: f64,
    /// `Theta`.
    pub theta: f64,
    /// `Delta'`.
    pub delta_dot: f64,
    /// `X_G'`.
    pub x_g_dot: f64,
    /// `Theta'`.
    pub theta_dot: f64,
}

impl From<&State> for StateSummary {
    fn from(s: &State) -> Self {
        StateSummary {
            delta: s.delta,
            x_g: s.x_g,
            theta: s.theta,
            delta_dot: s.delta_dot,
            x_g_dot: s.x_g_dot,
            theta_dot: s.theta_dot,
        }
    }
}

/// Solver options in a summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OptionsSummary {
    /// End time.
    pub t_end: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Contact floor.
    pub contact_floor: f64,
}

/// The stop in a summary: `reason` and `t`, plus the fields of that reason.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StopSummary {
    /// [`StopReason::name`].
    pub reason: &'static str,
    /// Time of the stop.
    pub t: Option<f64>,
    /// Singularity: which block of the mass matrix.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub block: Option<Block>,
    /// Singularity: the singular height.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Singularity: `crash` or `while_sliding`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<SingularKind>,
    /// Contact: the floor reached.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<f64>,
    /// Lubrication lost: the threshold `1/epsilon`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
    /// Blow-up: the largest speed at the stop.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Deflection front: where, in `s = X - X_G`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
}

impl From<&Stop> for StopSummary {
    fn from(s: &Stop) -> Self {
        let mut out = StopSummary {
            reason: s.reason.name(),
            t: finite(s.t),
            block: None,
            height: None,
            kind: None,
            floor: None,
            threshold: None,
            speed: None,
            position: None,
        };
        match s.reason {
            StopReason::EndTime => {}
            StopReason::Singularity {
                block,
                height,
                kind,
            } => {
                out.block = Some(block);
                out.height = finite(height);
                out.kind = Some(kind);
            }
            StopReason::Contact { floor } => out.floor = finite(floor),
            StopReason::LubricationLost { threshold } => out.threshold = finite(threshold),
            StopReason::BlowUp { speed } => out.speed = finite(speed),
            StopReason::DeflectionFront { position } => out.position = finite(position),
        }
        out
    }
}

/// The state at the stop, with its time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinalState {
    /// Time of the stop.
    pub t: Option<f64>,
    /// `Delta`.
    pub delta: Option<f64>,
    /// `X_G`.
    pub x_g: Option<f64>,
    /// `Theta`.
    pub theta: Option<f64>,
    /// `Delta'`.
    pub delta_dot: Option<f64>,
    /// `X_G'`.
    pub x_g_dot: Option<f64>,
    /// `Theta'`.
    pub theta_dot: Option<f64>,
}

/// Closed forms in a run summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PredictionsSummary {
    /// Eq. (tresh).
    pub u_c: Option<f64>,
    /// Eq. (ssv).
    pub u_inf: Option<f64>,
    /// Eq. (ssh).
    pub delta_inf: Option<f64>,
    /// Eq. (splan) at the initial sliding speed.
    pub delta_eq: Option<f64>,
    /// `Delta_eq^(3/2) / xi` (section IV A).
    pub decay_time: Option<f64>,
}

/// Shape of the trajectory in a summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShapeSummary {
    /// Local extrema of `Delta`.
    pub delta_extrema: usize,
    /// Smallest `Delta`.
    pub delta_min: Option<f64>,
    /// Largest `Delta`.
    pub delta_max: Option<f64>,
    /// First reversal of `X_G'`.
    pub reversal_t: Option<f64>,
}

/// A warning as data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WarningSummary {
    /// Machine-readable code.
    pub code: &'static str,
    /// Message with the numbers.
    pub message: String,
    /// First time the condition held.
    pub t: Option<f64>,
    /// Worst value of the quantity over the run.
    pub worst: Option<f64>,
    /// When the worst value was reached.
    pub worst_t: Option<f64>,
}

/// The SI view of a run summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SiSummary {
    /// The conversion: scales, wall regime, validity checks.
    pub conversion: crate::units::Summary,
    /// Stop time, s.
    pub stop_t_s: Option<f64>,
    /// State at the stop in SI units, by column name.
    #[serde(rename = "final")]
    pub final_state: std::collections::BTreeMap<&'static str, Option<f64>>,
    /// Singular height reached, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_height_m: Option<f64>,
}

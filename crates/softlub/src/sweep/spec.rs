//! A sweep ready to run: the [`Sweep`], its classifier tolerances, its
//! canonical [`Definition`] and the definition's content hash.
//!
//! The hash identifies a sweep in its output folder (`manifest.json`): a
//! resume or a merge checks that the folder holds the same definition. It is
//! the SHA-256 of the compact JSON of [`Definition`] (fields in declaration
//! order, numbers in serde_json's shortest round-trip form), truncated to 64
//! bits and written as 16 hex digits. Unlike a `Debug` string it changes only
//! when the definition does.

use super::classify::{evaluate_record, ClassifyOptions, RECORD_COLUMNS};
use super::table::{header, ResultFields, Row};
use super::{Sample, Sweep, Values};
use crate::full::{InitialPressure, WallLaw};
use crate::solve::{Method, ModelKind};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The resolved base run of a sweep, as recorded in its definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BaseDefinition {
    /// Model name (`asymptotic`, `rigid`, `order_reduced`, `full`).
    pub model: String,
    /// Incline angle (radians).
    pub alpha: f64,
    /// Damping ratio.
    pub xi: f64,
    /// Wall compliance.
    pub kappa: f64,
    /// Lubrication parameter.
    pub epsilon: f64,
    /// Initial `Delta`.
    pub delta0: f64,
    /// Initial `X_G`.
    pub x_g0: f64,
    /// Initial `Theta`.
    pub theta0: f64,
    /// Initial `Delta'`.
    pub delta_dot0: f64,
    /// Initial `X_G'`.
    pub x_dot0: f64,
    /// Initial `Theta'`.
    pub theta_dot0: f64,
    /// End time.
    pub t_end: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Contact floor.
    pub contact_floor: f64,
    /// Time-to-arrival tolerance at singular heights.
    pub arrival_tol: f64,
    /// Relative distance at which a singular height counts as reached.
    pub singular_rtol: f64,
    /// Step limit per trajectory.
    pub max_steps: usize,
    /// Integrator (`Auto`, `Dop853`, `Radau5`).
    pub method: String,
    /// The wall law of a model other than the full one (whose wall is in
    /// [`FullDefinition`]), when it is not Winkler's: absent for Winkler, so
    /// that definitions written before wall laws keep their hash.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<WallLaw>,
}

/// The full model's options, as recorded in a definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FullDefinition {
    /// Grid nodes.
    pub n_grid: usize,
    /// Domain half-width.
    pub half_width: f64,
    /// Initial pressure (`Zero`, `QuasiStatic`).
    pub initial_pressure: String,
    /// The wall law, when it is not Winkler's (absent for Winkler, so that
    /// definitions written before wall laws keep their hash).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<WallLaw>,
    /// The full model's own relative tolerance, when one was given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
}

/// One grid axis of a definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisDefinition {
    /// Axis name.
    pub name: String,
    /// Its values.
    pub values: Values,
}

/// The canonical definition of a sweep: everything that determines its
/// rows, stored in `manifest.json` and hashed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Definition {
    /// Format tag, `softlub-sweep/1`.
    pub format: String,
    /// softlub version that defined it (rows may change between versions).
    pub softlub_version: String,
    /// The resolved base run.
    pub base: BaseDefinition,
    /// The full model's options (full model only).
    pub full: Option<FullDefinition>,
    /// Grid axes in order.
    pub axes: Vec<AxisDefinition>,
    /// The joint sample.
    pub sample: Option<Sample>,
    /// Classifier tolerances.
    pub classify: ClassifyOptions,
    /// Every CSV column: axes, then the result columns.
    pub columns: Vec<String>,
    /// Number of rows.
    pub rows: u64,
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Auto => "Auto",
        Method::Dop853 => "Dop853",
        Method::Radau5 => "Radau5",
    }
}

fn pressure_name(p: InitialPressure) -> &'static str {
    match p {
        InitialPressure::Zero => "Zero",
        InitialPressure::QuasiStatic => "QuasiStatic",
    }
}

impl Definition {
    /// The definition of `sweep` with classifier tolerances `classify`.
    pub fn of(sweep: &Sweep, classify: &ClassifyOptions) -> Definition {
        let b = sweep.base();
        let p = &b.params;
        let i = b.initial.state();
        let o = &b.opts;
        Definition {
            format: "softlub-sweep/1".into(),
            softlub_version: env!("CARGO_PKG_VERSION").into(),
            base: BaseDefinition {
                model: b.model.name().into(),
                alpha: p.alpha(),
                xi: p.xi(),
                kappa: p.kappa(),
                epsilon: p.epsilon(),
                delta0: i.delta,
                x_g0: i.x_g,
                theta0: i.theta,
                delta_dot0: i.delta_dot,
                x_dot0: i.x_g_dot,
                theta_dot0: i.theta_dot,
                t_end: o.t_end,
                rtol: o.rtol,
                atol: o.atol,
                contact_floor: o.contact_floor,
                arrival_tol: o.arrival_tol,
                singular_rtol: o.singular_rtol,
                max_steps: o.max_steps,
                method: method_name(o.method).into(),
                wall: (b.model != ModelKind::Full && b.full.wall != WallLaw::Winkler)
                    .then_some(b.full.wall),
            },
            full: (b.model == ModelKind::Full).then(|| FullDefinition {
                n_grid: b.full.n_grid,
                half_width: b.full.half_width,
                initial_pressure: pressure_name(b.full.initial_pressure).into(),
                wall: (b.full.wall != WallLaw::Winkler).then_some(b.full.wall),
                rtol: b.full.rtol,
            }),
            axes: sweep
                .grid()
                .iter()
                .map(|g| AxisDefinition {
                    name: g.axis.name().into(),
                    values: g.values.clone(),
                })
                .collect(),
            sample: sweep.sample().cloned(),
            classify: *classify,
            columns: sweep
                .columns()
                .iter()
                .map(|a| a.name().to_string())
                .chain(RECORD_COLUMNS.iter().map(|c| c.to_string()))
                .collect(),
            rows: sweep.len(),
        }
    }

    /// The content hash (16 hex digits, see the module docs).
    pub fn hash(&self) -> String {
        let bytes = serde_json::to_vec(self).unwrap_or_default();
        let d = Sha256::digest(&bytes);
        d[..8].iter().map(|b| format!("{b:02x}")).collect()
    }

    /// The hash that softlub 0.1 manifests carry (FNV-1a 64 of the JSON
    /// with keys sorted), so that folders written before the switch to
    /// SHA-256 still resume and merge.
    pub fn legacy_hash(&self) -> String {
        let text = serde_json::to_value(self)
            .map(|v| v.to_string())
            .unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for &b in text.as_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// Whether `hash` (from a manifest) identifies this definition, in the
    /// current or the legacy form.
    pub fn is_hashed_by(&self, hash: &str) -> bool {
        hash == self.hash() || hash == self.legacy_hash()
    }

    /// Number of axis columns.
    pub fn n_axes(&self) -> usize {
        self.columns.len().saturating_sub(RECORD_COLUMNS.len())
    }
}

/// A sweep ready to run (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    /// The sweep.
    pub sweep: Sweep,
    /// Classifier tolerances.
    pub classify: ClassifyOptions,
    /// The canonical definition.
    pub definition: Definition,
    /// Its hash ([`Definition::hash`]).
    pub hash: String,
}

impl SweepSpec {
    /// Wrap a validated sweep.
    pub fn new(sweep: Sweep, classify: ClassifyOptions) -> SweepSpec {
        let definition = Definition::of(&sweep, &classify);
        let hash = definition.hash();
        SweepSpec {
            sweep,
            classify,
            definition,
            hash,
        }
    }

    /// The axis column names.
    pub fn axis_names(&self) -> Vec<&'static str> {
        self.sweep.columns().iter().map(|a| a.name()).collect()
    }

    /// The CSV header line (with its newline).
    pub fn header(&self) -> Vec<u8> {
        header(&self.axis_names())
    }

    /// [`SweepSpec::row`] for the rows `rows` (each `< len()`), in order,
    /// the asymptotic rows integrated together by the batch integrator
    /// ([`super::evaluate_records`]): the same rows.
    pub fn rows(&self, rows: std::ops::Range<u64>) -> Vec<Row> {
        let bases: Vec<(u64, Option<super::Base>)> = rows
            .map(|i| (i, self.sweep.base().with(&self.sweep.point(i)).ok()))
            .collect();
        let valid: Vec<super::Base> = bases.iter().filter_map(|(_, b)| b.clone()).collect();
        let mut done = super::evaluate_records(&valid, &self.classify).into_iter();
        bases
            .into_iter()
            .map(|(i, b)| match b.and_then(|_| done.next()) {
                Some((rec, e)) => Row {
                    axes: self.sweep.point(i).iter().map(|p| p.1).collect(),
                    fields: ResultFields::new(&rec, e.as_ref()),
                },
                // An invalid point (cannot happen: Sweep::new checked every
                // axis' bounds) is reported as row() reports it.
                None => self.row(i),
            })
            .collect()
    }

    /// Integrate and classify row `i < len()` (solver failures become
    /// `solver_failure` rows with the message in `error`).
    pub fn row(&self, i: u64) -> Row {
        let point = self.sweep.point(i);
        let axes = point.iter().map(|p| p.1).collect();
        let fields = match self.sweep.base().with(&point) {
            Ok(b) => {
                let (rec, e) = evaluate_record(&b, &self.classify);
                ResultFields::new(&rec, e.as_ref())
            }
            // Cannot happen: Sweep::new checked every axis' bounds.
            Err(e) => ResultFields::new(&super::Record::from_error(&e), Some(&e)),
        };
        Row { axes, fields }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::SweepConfig;

    /// Two full-model sweeps that differ only in the wall law are different
    /// sweeps (a resume never mixes their rows); a Winkler definition is
    /// written without the new keys, so that its hash is the one it had
    /// before wall laws existed.
    #[test]
    fn the_wall_law_is_part_of_the_definition() {
        let spec = |wall: WallLaw| {
            let mut base = crate::sweep::plan::tests::fig5_base().with_model(ModelKind::Full);
            base.full.wall = wall;
            SweepConfig::<toml::Table>::from_toml("[axes]\nx_dot0 = { linspace = [0.0, 1.0, 3] }\n")
                .unwrap()
                .build(base)
                .unwrap()
        };
        let (w, kv) = (
            spec(WallLaw::Winkler),
            spec(WallLaw::KelvinVoigt { tau: 0.1 }),
        );
        assert_ne!(w.hash, kv.hash);
        let text = serde_json::to_string(&w.definition).unwrap();
        assert!(
            !text.contains("wall") && !text.contains("\"rtol\":null"),
            "{text}"
        );
        let back: Definition =
            serde_json::from_str(&serde_json::to_string(&kv.definition).unwrap()).unwrap();
        assert_eq!(back, kv.definition);
        assert_eq!(back.hash(), kv.hash);
        // the layer's parameters are part of the definition and its hash
        let la = |t: f64| {
            spec(WallLaw::Layer {
                thickness: t,
                poisson: 0.3,
            })
        };
        let (l1, l2) = (la(0.1), la(0.2));
        assert!(l1.hash != w.hash && l1.hash != kv.hash && l1.hash != l2.hash);
        let text = serde_json::to_string(&l1.definition).unwrap();
        assert!(
            text.contains("\"thickness\":0.1") && text.contains("\"poisson\":0.3"),
            "{text}"
        );
        let back: Definition = serde_json::from_str(&text).unwrap();
        assert_eq!(back.hash(), l1.hash);
    }

    /// Rows computed together (the batch integrator) are the rows computed
    /// one by one, byte for byte.
    #[test]
    fn rows_together_are_the_rows_one_by_one() {
        let spec = crate::sweep::store::tests::small_spec(37, "");
        let together: Vec<Vec<u8>> = spec.rows(0..37).iter().map(|r| r.to_csv()).collect();
        let alone: Vec<Vec<u8>> = (0..37).map(|i| spec.row(i).to_csv()).collect();
        assert_eq!(together, alone);
        let part: Vec<Vec<u8>> = spec.rows(5..9).iter().map(|r| r.to_csv()).collect();
        assert_eq!(part, alone[5..9]);
        assert!(spec.rows(3..3).is_empty());
    }
}

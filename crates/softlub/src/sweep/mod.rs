//! Parameter sweeps, outcome classes and the sedimentation–sliding threshold.
//!
//! A [`Sweep`] is a base run ([`Base`]) plus axes: grid axes ([`GridAxis`],
//! with [`Values`] as a list, `linspace`, `logspace` or a seeded random
//! sample), combined as an outer product in the given order with the last
//! axis varying fastest, and optionally a joint [`Sample`] (random or Latin
//! hypercube) over further axes. Row `i` is a pure function of `i`
//! ([`Sweep::point`]): every value, random ones included, is computed on
//! demand from a counter-based generator ([`rng`]), so a sweep of any size
//! needs no storage and gives the same rows on every platform, thread count
//! and cluster split.
//!
//! Each run is classified by [`classify`] into an [`Outcome`]
//! (`singular_crash`, `singular_while_sliding`, `steady_sliding`, `lift_off`,
//! `contact`, `blow_up`, `deflection_front`, `reversal`, `still_running`, `solver_failure`) and summarised
//! as a [`Record`] (one CSV row). [`threshold`] bisects the critical initial
//! speed of the sedimentation–sliding transition and compares it with
//! Eq. (tresh).
//!
//! Running sweeps to files: [`config`] (the TOML sweep file), [`spec`] (a
//! validated sweep with its canonical definition and content hash),
//! [`table`] (the CSV rows, via the `csv` crate), [`store`] (the output
//! folder: lock, manifest, chunks, checks, concatenation, merge of shards),
//! [`exec`] (the parallel executor with progress events and cancellation,
//! and the parallel threshold scan), `parquet` (with the cargo feature).
//!
//! # Example
//! ```
//! use softlub::sweep::{evaluate, Axis, Base, GridAxis, Outcome, Sweep, Values};
//! use softlub::solve::{ModelKind, SolveOptions};
//! let c = softlub::Preset::Fig5Slow.case();
//! let opts = SolveOptions { t_end: 50.0, rtol: 1e-8, ..Default::default() };
//! let base = Base::new(ModelKind::Asymptotic, c.params, c.initial, opts);
//! let axis = GridAxis { axis: Axis::XDot0, values: Values::List(vec![2.1, 2.5]) };
//! let s = Sweep::new(base, vec![axis], None)?;
//! let classes: Vec<Outcome> = (0..s.len())
//!     .map(|i| Ok(evaluate(&s.setup(i)?, &Default::default()).0.outcome))
//!     .collect::<softlub::Result<_>>()?;
//! assert_eq!(classes, [Outcome::SingularCrash, Outcome::SingularWhileSliding]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod axis;
mod classify;
pub mod config;
pub mod exec;
#[cfg(feature = "parquet")]
pub mod parquet;
mod plan;
pub mod rng;
pub mod shard;
pub mod slurm;
pub mod spec;
pub mod store;
pub mod table;
mod threshold;

pub use axis::{Axis, Sample, SampleMethod, Values};
pub use classify::{
    classify, csv_num, evaluate, evaluate_record, evaluate_records, is_steady, ClassifyOptions,
    Outcome, Record, RECORD_COLUMNS,
};
pub use config::SweepConfig;
pub use plan::{Base, GridAxis, Sweep};
pub use spec::{Definition, SweepSpec};
pub use threshold::{threshold, Threshold, ThresholdLine, ThresholdOptions, ThresholdSummary};

//! `softlub.sweep` and `softlub.threshold`: the library's parallel executors,
//! run off the GIL with progress, Ctrl-C and the sweep table as columns.

use crate::convert::{dict_to_table, to_py};
use crate::errors::{guarded, guarded_in};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use softlub::solve::Output;
use softlub::sweep::exec::{self, Event, SweepOptions};
use softlub::sweep::table::{read_table, Row};
use softlub::sweep::{
    Axis, ClassifyOptions, SweepConfig, SweepSpec, ThresholdOptions, RECORD_COLUMNS,
};
use softlub::RunConfig;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// How often a running call looks at Ctrl-C and updates the progress bar.
const POLL: Duration = Duration::from_millis(100);

/// Counters a worker updates and the Python thread reads.
#[derive(Default)]
struct Shared {
    done: AtomicU64,
    total: AtomicU64,
    cancel: AtomicBool,
    finished: AtomicBool,
    notices: Mutex<Vec<String>>,
}

/// Run `work` on a worker thread with the GIL released. Every [`POLL`] the
/// Python thread checks for signals (`PyErr_CheckSignals`: Ctrl-C raises
/// `KeyboardInterrupt`) and calls `progress(done, total)`; an exception from
/// either sets the library's cancellation flag, waits for the workers to
/// stop (at the next row) and is raised. A panic is an `InternalError`.
fn cancellable<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Shared) -> softlub::Result<T> + Send,
) -> PyResult<T> {
    let shared = Shared::default();
    let (result, interrupt) = std::thread::scope(|s| {
        let sh = &shared;
        let h = s.spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| work(sh)));
            sh.finished.store(true, Ordering::Release);
            r
        });
        let mut interrupt: Option<PyErr> = None;
        loop {
            py.detach(|| {
                let t0 = std::time::Instant::now();
                while !sh.finished.load(Ordering::Acquire) && t0.elapsed() < POLL {
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
            if sh.finished.load(Ordering::Acquire) {
                break;
            }
            if interrupt.is_some() {
                continue;
            }
            let step = py.check_signals().and_then(|()| match progress {
                Some(cb) => cb
                    .call1((
                        sh.done.load(Ordering::Relaxed),
                        sh.total.load(Ordering::Relaxed),
                    ))
                    .map(|_| ()),
                None => Ok(()),
            });
            if let Err(e) = step {
                sh.cancel.store(true, Ordering::SeqCst);
                interrupt = Some(e);
            }
        }
        let r = h.join().unwrap_or_else(Err);
        (r, interrupt)
    });
    for n in shared.notices.lock().map(|v| v.clone()).unwrap_or_default() {
        let _ = py
            .import("warnings")
            .and_then(|w| w.call_method1("warn", (format!("softlub: {n}"),)));
    }
    if let Some(e) = interrupt {
        return Err(e);
    }
    match result {
        Ok(Ok(v)) => {
            if let Some(cb) = progress {
                let (d, t) = (
                    shared.done.load(Ordering::Relaxed),
                    shared.total.load(Ordering::Relaxed),
                );
                cb.call1((d, t))?;
            }
            Ok(v)
        }
        Ok(Err(e)) => Err(crate::errors::to_py(py, &e)),
        Err(p) => Err(crate::errors::internal(
            py,
            p.downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .as_deref()
                .unwrap_or("panic"),
        )),
    }
}

/// A count argument (threads, chunk_size) as the library's type; a negative
/// Python int is the library's range error with the caller's value.
fn count(
    field: &'static str,
    v: Option<i64>,
    allowed: &'static str,
) -> softlub::Result<Option<u64>> {
    match v {
        None => Ok(None),
        Some(x) if x >= 1 => Ok(Some(x as u64)),
        Some(x) => Err(softlub::Error::InvalidParameter {
            field,
            value: x as f64,
            allowed,
        }),
    }
}

/// Parse a sweep definition: a dict with `base` and `axes` (and optionally
/// `sample`, `classify`, `solver`), TOML text, or a path to a TOML file.
fn load(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<SweepSpec> {
    let (cfg, origin): (SweepConfig<RunConfig>, Option<String>) =
        if let Ok(d) = config.cast::<PyDict>() {
            let t = dict_to_table(d)?;
            let cfg = toml::Value::Table(t)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    crate::errors::input(
                        py,
                        format!("sweep config: {}", e.message().replace('\n', " ")),
                    )
                })?;
            (cfg, None)
        } else {
            let (text, origin) = crate::problem::read_text_or_path(py, config)?;
            let cfg = guarded_in(py, origin.as_deref(), || SweepConfig::from_toml(&text))?;
            (cfg, origin)
        };
    guarded_in(py, origin.as_deref(), || {
        let base = cfg.base.resolve()?;
        cfg.build(base)
    })
}

/// The rows of a results table as named columns (axis values and every
/// result column, in the CSV's order).
fn columns<'py>(py: Python<'py>, axes: &[String], rows: &[Row]) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let text = |v: Vec<String>| -> PyResult<Bound<'py, PyAny>> {
        let l = PyList::new(py, v)?;
        np.call_method1("array", (l, "object"))
    };
    let float = |f: &dyn Fn(&Row) -> Option<f64>| -> Bound<'py, PyAny> {
        PyArray1::from_vec(py, rows.iter().map(|r| f(r).unwrap_or(f64::NAN)).collect()).into_any()
    };
    let int = |f: &dyn Fn(&Row) -> u64| -> Bound<'py, PyAny> {
        PyArray1::from_vec(py, rows.iter().map(|r| f(r) as i64).collect()).into_any()
    };
    let name = |v: serde_json::Value| v.as_str().unwrap_or_default().to_string();
    let d = PyDict::new(py);
    for (k, a) in axes.iter().enumerate() {
        d.set_item(a, float(&|r| Some(r.axes[k])))?;
    }
    let fields: Vec<(&str, Bound<'py, PyAny>)> = vec![
        (
            "outcome",
            text(
                rows.iter()
                    .map(|r| r.fields.outcome.name().to_string())
                    .collect(),
            )?,
        ),
        (
            "singular_block",
            text(
                rows.iter()
                    .map(|r| {
                        r.fields
                            .singular_block
                            .map(|b| name(serde_json::to_value(b).unwrap_or_default()))
                            .unwrap_or_default()
                    })
                    .collect(),
            )?,
        ),
        (
            "singular_height",
            float(&|r| r.fields.singular_height.map(|n| n.0)),
        ),
        ("t_stop", float(&|r| r.fields.t_stop.map(|n| n.0))),
        ("delta", float(&|r| r.fields.delta.map(|n| n.0))),
        ("x_g", float(&|r| r.fields.x_g.map(|n| n.0))),
        ("theta", float(&|r| r.fields.theta.map(|n| n.0))),
        ("delta_dot", float(&|r| r.fields.delta_dot.map(|n| n.0))),
        ("x_g_dot", float(&|r| r.fields.x_g_dot.map(|n| n.0))),
        ("theta_dot", float(&|r| r.fields.theta_dot.map(|n| n.0))),
        ("delta_extrema", int(&|r| r.fields.delta_extrema)),
        ("reversed", int(&|r| u64::from(r.fields.reversed))),
        ("reversal_t", float(&|r| r.fields.reversal_t.map(|n| n.0))),
        ("warnings", int(&|r| r.fields.warnings)),
        ("steps", int(&|r| r.fields.steps)),
        ("rhs_evals", int(&|r| r.fields.rhs_evals)),
        (
            "error",
            text(
                rows.iter()
                    .map(|r| r.fields.error.clone().unwrap_or_default())
                    .collect(),
            )?,
        ),
    ];
    let names: Vec<&str> = fields.iter().map(|(n, _)| *n).collect();
    if names != RECORD_COLUMNS {
        return Err(crate::errors::internal(
            py,
            "the Python table's columns differ from the library's RECORD_COLUMNS",
        ));
    }
    for (n, v) in fields {
        d.set_item(n, v)?;
    }
    py.import("softlub._table")?.getattr("Table")?.call1((d,))
}

/// A unique scratch folder for a sweep without `out`.
fn scratch_dir() -> PathBuf {
    use std::sync::atomic::AtomicUsize;
    static N: AtomicUsize = AtomicUsize::new(0);
    std::env::temp_dir().join(format!(
        "softlub-sweep-{}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    ))
}

/// The engine of `softlub.sweep` (the Python wrapper adds the progress bar).
#[pyfunction]
#[pyo3(signature = (config, out=None, threads=None, progress=None, force=false, chunk_size=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    config: &Bound<'py, PyAny>,
    out: Option<PathBuf>,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    force: bool,
    chunk_size: Option<i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = load(py, config)?;
    let opts = guarded(py, || {
        Ok(SweepOptions {
            threads: count("threads", threads, "[1, 256]")?.map(|t| t as usize),
            shard: None,
            chunk_size: count("chunk_size", chunk_size, "[1, inf)")?,
            force,
        })
    })?;
    let (dir, scratch) = match out {
        Some(p) => (p, false),
        None => (scratch_dir(), true),
    };
    let spec_ref = &spec;
    let dir_ref = &dir;
    let r = cancellable(py, progress, move |sh| {
        let on_event = |e: Event| match e {
            Event::Progress { done, total } => {
                sh.done.fetch_max(done, Ordering::Relaxed);
                sh.total.store(total, Ordering::Relaxed);
            }
            Event::Notice(m) => {
                if let Ok(mut v) = sh.notices.lock() {
                    v.push(m);
                }
            }
        };
        let report = exec::run(spec_ref, dir_ref, &opts, &on_event, &sh.cancel)?;
        let path = report.results.ok_or_else(|| {
            softlub::Error::Store(format!(
                "{}: the sweep is not complete in this folder",
                dir_ref.display()
            ))
        })?;
        let bytes = std::fs::read(&path).map_err(|e| softlub::Error::io("reading", &path, &e))?;
        read_table(&bytes, &path.display().to_string())
    });
    if scratch {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (axes, rows) = r?;
    columns(py, &axes, &rows)
}

/// The engine of `softlub.threshold`.
#[pyfunction]
#[pyo3(signature = (axis=None, values=None, tol=1e-6, lo=0.0, hi=None, threads=None, progress=None, preset=None, model=None, **params))]
#[allow(clippy::too_many_arguments)]
pub fn threshold<'py>(
    py: Python<'py>,
    axis: Option<&str>,
    values: Option<Vec<f64>>,
    tol: f64,
    lo: f64,
    hi: Option<f64>,
    threads: Option<i64>,
    progress: Option<&Bound<'py, PyAny>>,
    preset: Option<&str>,
    model: Option<&str>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let t = crate::problem::kwargs_with(preset, model, params)?;
    let mut base = crate::problem::resolve(py, t, "threshold()")?;
    base.opts.output = Output::EndsOnly;
    let (axis, values) = guarded(py, || match (axis, values) {
        (None, None) => Ok((Axis::AlphaDeg, vec![base.params.alpha().to_degrees()])),
        (Some(name), Some(v)) => {
            let a = Axis::from_name(name)?;
            if a == Axis::XDot0 {
                return Err(softlub::Error::Inconsistent(
                    "axis x_dot0: the threshold is a value of x_dot0; scan another axis".into(),
                ));
            }
            Ok((a, v))
        }
        (None, Some(_)) => Err(softlub::Error::Inconsistent(
            "values need an axis (axis=\"alpha_deg\", \"xi\", ...)".into(),
        )),
        (Some(_), None) => Err(softlub::Error::Inconsistent(
            "an axis needs values=[v1, v2, ...]".into(),
        )),
    })?;
    let threads = guarded(py, || count("threads", threads, "[1, 256]"))?;
    let o = ThresholdOptions {
        lo,
        hi,
        tol,
        ..Default::default()
    };
    let base_ref = &base;
    let lines = cancellable(py, progress, move |sh| {
        let on_done = |d: usize, n: usize| {
            sh.done.store(d as u64, Ordering::Relaxed);
            sh.total.store(n as u64, Ordering::Relaxed);
        };
        exec::threshold_lines(
            base_ref,
            axis,
            &values,
            &o,
            &ClassifyOptions::default(),
            threads.map(|t| t as usize),
            &on_done,
            &sh.cancel,
        )
    })?;
    let v: Vec<_> = lines.iter().map(|l| l.summary(tol)).collect();
    to_py(py, &v)
}

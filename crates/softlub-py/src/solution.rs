//! `softlub.Solution`: a solved trajectory as NumPy columns, its stop,
//! warnings and the `softlub run --json` summary.

use crate::convert::json_to_py;
use numpy::PyArray1;
use pyo3::exceptions::{PyAttributeError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;
use softlub::Solution;

/// A float64 array that owns `v` (no copy), made read-only because the same
/// array object is handed out on every access.
fn frozen_array<'py>(py: Python<'py>, v: Vec<f64>) -> PyResult<Py<PyArray1<f64>>> {
    let a = PyArray1::from_vec(py, v);
    a.call_method1("setflags", (false,))?;
    Ok(a.unbind())
}

/// Why and when a run stopped (data, never an error).
///
/// ``reason`` is ``end_time``, ``singularity``, ``contact``,
/// ``lubrication_lost``, ``blow_up`` or ``deflection_front``; ``t`` the
/// stop time ``T``. For a
/// singularity (a zero of det M, Eq. (crit)): ``block`` (``normal`` or
/// ``tangential``), ``height`` (the singular gap ``Delta``), ``kind``
/// (``crash`` or ``while_sliding``). ``floor`` (contact), ``threshold``
/// (lubrication lost, ``1/epsilon``), ``speed`` (blow-up) and ``position``
/// (deflection front, ``s = X - X_G``) likewise; every field that does not
/// apply is None.
#[pyclass(module = "softlub", name = "Stop", frozen, get_all)]
pub struct PyStop {
    reason: String,
    t: Option<f64>,
    block: Option<String>,
    height: Option<f64>,
    kind: Option<String>,
    floor: Option<f64>,
    threshold: Option<f64>,
    speed: Option<f64>,
    position: Option<f64>,
}

#[pymethods]
impl PyStop {
    /// The fields as the ``stop`` object of ``softlub run --json`` (only
    /// those that apply).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("reason", &self.reason)?;
        d.set_item("t", self.t)?;
        for (k, v) in [
            ("block", self.block.as_deref()),
            ("kind", self.kind.as_deref()),
        ] {
            if let Some(v) = v {
                d.set_item(k, v)?;
            }
        }
        for (k, v) in [
            ("height", self.height),
            ("floor", self.floor),
            ("threshold", self.threshold),
            ("speed", self.speed),
            ("position", self.position),
        ] {
            if let Some(v) = v {
                d.set_item(k, v)?;
            }
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let mut parts = vec![format!("reason={:?}", self.reason)];
        if let Some(t) = self.t {
            parts.push(format!("t={t}"));
        }
        if let Some(b) = &self.block {
            parts.push(format!("block={b:?}"));
        }
        for (k, v) in [("height", self.height)] {
            if let Some(v) = v {
                parts.push(format!("{k}={v}"));
            }
        }
        if let Some(k) = &self.kind {
            parts.push(format!("kind={k:?}"));
        }
        for (k, v) in [
            ("floor", self.floor),
            ("threshold", self.threshold),
            ("speed", self.speed),
            ("position", self.position),
        ] {
            if let Some(v) = v {
                parts.push(format!("{k}={v}"));
            }
        }
        format!("softlub.Stop({})", parts.join(", "))
    }
}

impl PyStop {
    fn from_summary(v: &Value) -> PyStop {
        let f = |k: &str| v.get(k).and_then(Value::as_f64);
        let s = |k: &str| v.get(k).and_then(Value::as_str).map(str::to_string);
        PyStop {
            reason: s("reason").unwrap_or_default(),
            t: f("t"),
            block: s("block"),
            height: f("height"),
            kind: s("kind"),
            floor: f("floor"),
            threshold: f("threshold"),
            speed: f("speed"),
            position: f("position"),
        }
    }
}

/// A validity warning as data: ``code`` (``negative_mass``,
/// ``large_deflection``, ...), ``message``, the first time ``t`` the
/// condition held, the ``worst`` value over the run and its time ``worst_t``.
#[pyclass(module = "softlub", name = "RunWarning", frozen, get_all)]
pub struct PyWarning {
    code: String,
    message: String,
    t: Option<f64>,
    worst: Option<f64>,
    worst_t: Option<f64>,
}

#[pymethods]
impl PyWarning {
    fn __repr__(&self) -> String {
        format!(
            "softlub.RunWarning(code={:?}, message={:?})",
            self.code, self.message
        )
    }

    fn __str__(&self) -> String {
        self.message.clone()
    }
}

/// Pressure and gap profiles of the full model at one time: ``s = X - X_G``
/// (grid nodes), ``p`` the pressure ``P(s)``, ``h`` the gap ``H(s) = Delta +
/// s^2 + kappa P`` (Eq. (gap)), float64 arrays; ``t`` the time.
/// Unpacks as ``s, p, h = solution.snapshot(t)``.
#[pyclass(module = "softlub", name = "Snapshot", frozen, get_all)]
pub struct PySnapshot {
    t: f64,
    s: Py<PyArray1<f64>>,
    p: Py<PyArray1<f64>>,
    h: Py<PyArray1<f64>>,
}

#[pymethods]
impl PySnapshot {
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let l = PyList::new(
            py,
            [
                self.s.clone_ref(py),
                self.p.clone_ref(py),
                self.h.clone_ref(py),
            ],
        )?;
        l.try_iter().map(|i| i.into_any())
    }

    fn __len__(&self) -> usize {
        3
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "softlub.Snapshot(t={}, {} nodes)",
            self.t,
            self.s.bind(py).len().unwrap_or(0)
        )
    }
}

/// A solved trajectory.
///
/// Columns are NumPy float64 arrays, one value per sample, the last sample
/// at the stop (``sol.t[-1] == sol.stop.t``): ``t`` (time ``T``), ``delta``
/// (gap ``Delta``), ``x_g`` (``X_G``), ``theta`` (``Theta``), ``delta_dot``,
/// ``x_g_dot``, ``theta_dot`` (their time derivatives), then the model's
/// diagnostics: ``m_z`` (effective normal mass, the first row of Eq.
/// (tdirect) divided through), ``one_minus_3a`` (det of the tangential
/// block), ``deflection_ratio`` (``kappa max|P0| / Delta``, P0 of Eq. (tiltpres)) for the
/// asymptotic and order-reduced models; ``h_min``, ``deflection_to_gap``,
/// ``volume_defect`` for the full model; none for the rigid wall. The same array
/// object is returned on every access (read-only, never copied).
#[pyclass(module = "softlub", name = "Solution", frozen)]
pub struct PySolution {
    model: &'static str,
    columns: Vec<(&'static str, Py<PyArray1<f64>>)>,
    summary: Value,
    stop: Py<PyStop>,
    warnings: Vec<Py<PyWarning>>,
    snapshots: Vec<Py<PySnapshot>>,
}

impl PySolution {
    /// Move the solution's columns into NumPy arrays (no copy).
    pub fn new(py: Python<'_>, s: Solution, summary: Value) -> PyResult<PySolution> {
        let Solution {
            model,
            t,
            delta,
            x_g,
            theta,
            delta_dot,
            x_g_dot,
            theta_dot,
            diagnostics,
            warnings,
            snapshots,
            ..
        } = s;
        let mut columns = Vec::with_capacity(7 + diagnostics.len());
        for (name, v) in softlub::units::DIMENSIONLESS_COLUMNS
            .into_iter()
            .zip([t, delta, x_g, theta, delta_dot, x_g_dot, theta_dot])
        {
            columns.push((name, frozen_array(py, v)?));
        }
        for c in diagnostics {
            columns.push((c.name, frozen_array(py, c.values)?));
        }
        let stop = Py::new(py, PyStop::from_summary(&summary["stop"]))?;
        let warnings = warnings
            .into_iter()
            .map(|w| {
                let fin = |x: f64| x.is_finite().then_some(x);
                Py::new(
                    py,
                    PyWarning {
                        code: w.code.to_string(),
                        message: w.message,
                        t: fin(w.t),
                        worst: fin(w.worst),
                        worst_t: fin(w.worst_t),
                    },
                )
            })
            .collect::<PyResult<_>>()?;
        let snapshots = snapshots
            .into_iter()
            .map(|sn| {
                Py::new(
                    py,
                    PySnapshot {
                        t: sn.t,
                        s: frozen_array(py, sn.s)?,
                        p: frozen_array(py, sn.p)?,
                        h: frozen_array(py, sn.h)?,
                    },
                )
            })
            .collect::<PyResult<_>>()?;
        Ok(PySolution {
            model: model.name(),
            columns,
            summary,
            stop,
            warnings,
            snapshots,
        })
    }

    fn column(&self, py: Python<'_>, name: &str) -> Option<Py<PyArray1<f64>>> {
        self.columns
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, a)| a.clone_ref(py))
    }

    fn state_column(&self, py: Python<'_>, i: usize) -> Py<PyArray1<f64>> {
        self.columns[i].1.clone_ref(py)
    }
}

#[pymethods]
impl PySolution {
    /// Sample times ``T`` (units of ``r sqrt(2 epsilon) / c``).
    #[getter]
    fn t(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 0)
    }
    /// Gap ``Delta(T)`` (units of the initial gap ``delta_0``).
    #[getter]
    fn delta(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 1)
    }
    /// Tangential position ``X_G(T)`` (units of ``sqrt(2 r delta_0)``).
    #[getter]
    fn x_g(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 2)
    }
    /// Angle ``Theta(T)`` (units of ``sqrt(2 delta_0 / r)``).
    #[getter]
    fn theta(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 3)
    }
    /// Normal velocity ``Delta'(T)``.
    #[getter]
    fn delta_dot(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 4)
    }
    /// Tangential velocity ``X_G'(T)``.
    #[getter]
    fn x_g_dot(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 5)
    }
    /// Spin ``Theta'(T)``.
    #[getter]
    fn theta_dot(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.state_column(py, 6)
    }

    /// A diagnostic column by attribute (``sol.m_z``, ``sol.h_min``, ...).
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        self.column(py, name).ok_or_else(|| {
            PyAttributeError::new_err(format!(
                "'Solution' of the {} model has no attribute or column {name:?} (columns: {})",
                self.model,
                self.column_names().join(", ")
            ))
        })
    }

    /// A column by name (``sol["delta"]``).
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        self.column(py, name).ok_or_else(|| {
            PyKeyError::new_err(format!(
                "{name:?} (columns: {})",
                self.column_names().join(", ")
            ))
        })
    }

    /// Number of samples.
    fn __len__(&self, py: Python<'_>) -> usize {
        self.columns[0].1.bind(py).len().unwrap_or(0)
    }

    /// The model that produced it: ``asymptotic``, ``rigid``,
    /// ``order_reduced`` or ``full``.
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    /// Column names in the order of ``softlub run --out`` CSV files.
    #[getter]
    fn column_names(&self) -> Vec<&'static str> {
        self.columns.iter().map(|(n, _)| *n).collect()
    }

    /// Names of the model's diagnostic columns.
    #[getter]
    fn diagnostics(&self) -> Vec<&'static str> {
        self.columns[7..].iter().map(|(n, _)| *n).collect()
    }

    /// Why and when it stopped.
    #[getter]
    fn stop(&self, py: Python<'_>) -> Py<PyStop> {
        self.stop.clone_ref(py)
    }

    /// The state at the stop: ``t``, ``delta``, ``x_g``, ``theta``,
    /// ``delta_dot``, ``x_g_dot``, ``theta_dot`` (the ``final`` object of
    /// ``softlub run --json``).
    #[getter]
    #[pyo3(name = "final")]
    fn final_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.summary["final"])
    }

    /// Validity warnings (first crossing, worst value and its time).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.warnings.iter().map(|w| w.clone_ref(py)))
    }

    /// Solver statistics: ``steps``, ``rejected``, ``rhs_evals``, ``jac_evals``.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.summary["stats"])
    }

    /// The same dict as ``softlub run --json`` prints for this run.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.summary)
    }

    /// Every column as a ``softlub.Table`` (a dict of the same arrays).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        for (n, a) in &self.columns {
            d.set_item(*n, a.bind(py))?;
        }
        py.import("softlub._table")?.getattr("Table")?.call1((d,))
    }

    /// The columns as a ``pandas.DataFrame`` (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.table(py)?.call_method0("to_pandas")
    }

    /// The columns as a ``polars.DataFrame`` (needs polars).
    fn to_polars<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.table(py)?.call_method0("to_polars")
    }

    /// Full model: every stored snapshot, in time order.
    #[getter]
    fn snapshots<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        PyList::new(py, self.snapshots.iter().map(|s| s.clone_ref(py)))
    }

    /// Full model: the pressure and gap profiles at time ``t``, one of the
    /// times passed as ``snapshots=[...]`` to ``solve()``/``run()``.
    fn snapshot(&self, py: Python<'_>, t: f64) -> PyResult<Py<PySnapshot>> {
        let tol = 1e-9 * t.abs().max(1.0);
        let best = self
            .snapshots
            .iter()
            .min_by(|a, b| (a.get().t - t).abs().total_cmp(&(b.get().t - t).abs()));
        match best {
            Some(s) if (s.get().t - t).abs() <= tol => Ok(s.clone_ref(py)),
            _ if self.model != "full" => Err(PyValueError::new_err(format!(
                "snapshot({t}): the {} model has no pressure field; solve with model=\"full\" \
                 and snapshots=[{t}, ...]",
                self.model
            ))),
            _ => Err(PyValueError::new_err(format!(
                "snapshot({t}): no snapshot at that time; pass snapshots=[{t}, ...] to \
                 solve() or run() (stored: {:?})",
                self.snapshots.iter().map(|s| s.get().t).collect::<Vec<_>>()
            ))),
        }
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let st = self.stop.get();
        format!(
            "softlub.Solution(model={:?}, {} samples, stop={:?} at t={}, warnings={})",
            self.model,
            self.__len__(py),
            st.reason,
            st.t.map(|t| t.to_string()).unwrap_or_else(|| "None".into()),
            self.warnings.len()
        )
    }
}

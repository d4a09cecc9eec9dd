//! The stand-alone functions: presets, SI conversion, steady forces.

use crate::convert::{from_table, to_py};
use crate::errors::{detached, guarded};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use softlub::full::{GridOptions, SteadyProblem, WallLaw};
use softlub::units::{Conversion, PhysicalInput};
use softlub::{Preset, Problem};

/// The names of the paper's cases, as `softlub run --preset NAME` takes them.
#[pyfunction]
pub fn presets() -> Vec<&'static str> {
    Preset::ALL.iter().map(|p| p.name()).collect()
}

/// SI inputs to the dimensionless groups (the ``softlub units --json`` dict):
/// ``epsilon = delta0 / r``, ``xi``, ``kappa`` (section II), the scales
/// ``c`` (m/s), ``t_scale`` (s), ``p_scale`` (Pa), the wall regime
/// (elastic, drained or undrained poroelastic, section V), the threshold
/// speed of Eq. (tresh) in m/s, steady sliding (Eqs. (ssv), (ssh)) and the
/// validity checks. Keywords (SI units): ``r`` (m), ``rho``, ``rho_fluid``
/// (kg/m^3), ``eta`` (Pa s), ``g`` (m/s^2), ``h_s`` (m), ``mu`` and
/// ``lambda`` or ``young`` and ``poisson`` (Pa), ``delta0`` (m), ``alpha``
/// (rad) or ``alpha_deg``, ``delta_dot0_si``, ``x_dot0_si`` (m/s),
/// ``theta_dot0_si`` (rad/s), and for a poroelastic wall ``phi``, ``beta``
/// (1/Pa), ``permeability`` (m^2), ``poro_regime``.
#[pyfunction]
#[pyo3(signature = (**physical))]
pub fn units<'py>(
    py: Python<'py>,
    physical: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let input: PhysicalInput = from_table(crate::kwargs_table(physical)?, "units()")?;
    let conv = guarded(py, || Conversion::new(&input))?;
    to_py(py, &conv.summary())
}

/// A grid size given as a Python int: negative values are reported with the
/// library's allowed range for the field.
pub fn grid_count(py: Python<'_>, field: &'static str, n: i64) -> PyResult<usize> {
    match usize::try_from(n) {
        Ok(u) => Ok(u),
        Err(_) => {
            let probe = GridOptions {
                n_grid: 0,
                ..GridOptions::default()
            };
            let allowed = match probe.validate() {
                Err(softlub::Error::InvalidParameter { allowed, .. }) => allowed,
                _ => "[0, inf)",
            };
            Err(crate::errors::to_py(
                py,
                &softlub::Error::InvalidParameter {
                    field,
                    value: n as f64,
                    allowed,
                },
            ))
        }
    }
}

/// Steady drags for prescribed motion (gap ``delta``, sliding speed
/// ``x_dot``, spin ``theta_dot``) from the full steady thin-film equation,
/// beside the first-order Eq. (3drag) (the ``softlub forces --json`` dict):
/// ``d_perp`` (normal pressure drag, Eq. (dragp)), ``d_p_par`` (tangential
/// pressure drag, Eq. (dragp)), ``d_sigma_par`` (shear drag, Eq. (drags)),
/// the same under ``asymptotic``, the ``deflection_ratio`` ``kappa max|P| /
/// Delta`` and the ``input``. ``n_grid`` (default 201) and ``half_width``
/// (default 20) set the grid in ``s = X - X_G``. ``wall`` (``winkler``,
/// ``incompressible``, ``kelvin-voigt``, ``poroelastic``, ``layer``) with
/// ``tau``, or ``tau_p``, ``phi``, ``beta_m``, or ``thickness``, ``poisson``
/// chooses the wall law
/// (docs/wall-laws.md); ``torque_free=True`` solves for the spin at which
/// the torque vanishes (key ``theta_dot``) instead of using ``theta_dot``.
#[pyfunction]
#[pyo3(signature = (delta=1.0, x_dot=1.0, theta_dot=0.0, kappa=0.1, epsilon=0.1, n_grid=None, half_width=None, wall=None, tau=None, tau_p=None, phi=None, beta_m=None, thickness=None, poisson=None, torque_free=false))]
#[allow(clippy::too_many_arguments)]
pub fn forces<'py>(
    py: Python<'py>,
    delta: f64,
    x_dot: f64,
    theta_dot: f64,
    kappa: f64,
    epsilon: f64,
    n_grid: Option<i64>,
    half_width: Option<f64>,
    wall: Option<String>,
    tau: Option<f64>,
    tau_p: Option<f64>,
    phi: Option<f64>,
    beta_m: Option<f64>,
    thickness: Option<f64>,
    poisson: Option<f64>,
    torque_free: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let d = GridOptions::default();
    let law = WallLaw::from_keys(wall.as_deref(), tau, tau_p, phi, beta_m, thickness, poisson)
        .map_err(|e| crate::errors::to_py(py, &e))?;
    let q = SteadyProblem {
        delta,
        x_dot,
        theta_dot,
        kappa,
        epsilon,
        n_grid: match n_grid {
            Some(n) => grid_count(py, "n_grid", n)?,
            None => d.n_grid,
        },
        half_width: half_width.unwrap_or(d.half_width),
        wall: law,
        torque_free,
    };
    let r = detached(py, move || q.solve())?;
    to_py(py, &r)
}

/// The closed forms of a problem: the `softlub predict --json` document.
pub fn predictions<'py>(py: Python<'py>, problem: &Problem) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &problem.predict_summary())
}

/// Every closed form of the paper for the parameters (the
/// ``softlub predict --json`` dict): ``delta_eq`` (Eq. (splan) at
/// ``x_dot0``), ``u_c`` (Eq. (tresh)), ``u_inf`` (Eq. (ssv)), ``delta_inf``
/// (Eq. (ssh)), ``delta_c1``, ``delta_c2``, ``delta_c3`` (Eq. (crit) as
/// printed), ``singular_heights`` (the zeros of det M), ``decay_time``
/// (``Delta_eq^(3/2) / xi``), the oscillation periods, the lubrication
/// bound on ``u_inf`` and the ``params``. Keywords as ``softlub.Problem``.
#[pyfunction]
#[pyo3(signature = (preset=None, model=None, **params))]
pub fn predict<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    model: Option<&str>,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let t = crate::problem::kwargs_with(preset, model, params)?;
    let problem = crate::problem::resolve(py, t, "predict()")?;
    predictions(py, &problem)
}

/// Integrate one trajectory: ``Problem(preset, model, **keys).solve(snapshots)``.
///
/// Keywords as ``softlub.Problem`` (the run-config TOML keys: ``alpha`` or
/// ``alpha_deg``, ``xi``, ``kappa``, ``epsilon``, ``delta0``, ``delta_dot0``,
/// ``x_g0``, ``x_dot0``, ``theta0``, ``theta_dot0``, ``t_end``, ``rtol``,
/// ``atol``, ``contact_floor``, ``samples`` or ``times``, ``method``,
/// ``n_grid``, ``half_width``, ``initial_pressure``, ``physical``).
/// ``snapshots`` (full model only): times at which to keep the pressure
/// ``P(s)`` and gap ``H(s)`` profiles.
///
/// Returns a ``softlub.Solution``: the columns ``t`` (time ``T``, units of
/// ``r sqrt(2 epsilon) / c``), ``delta`` (gap ``Delta``, units of
/// ``delta_0``), ``x_g``, ``theta``, ``delta_dot``, ``x_g_dot``,
/// ``theta_dot`` and the model's diagnostics as NumPy float64 arrays;
/// ``.stop`` (why and when it stopped: ``end_time``, ``singularity`` at a
/// zero of det M (Eq. (crit)), ``contact``, ``lubrication_lost``,
/// ``blow_up``, ``deflection_front``); ``.summary()`` (the ``softlub run --json`` document).
/// The GIL is released while it integrates.
#[pyfunction]
#[pyo3(signature = (preset=None, model=None, snapshots=None, **params))]
pub fn run(
    py: Python<'_>,
    preset: Option<&str>,
    model: Option<&str>,
    snapshots: Option<Vec<f64>>,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<crate::solution::PySolution> {
    let t = crate::problem::kwargs_with(preset, model, params)?;
    let problem = crate::problem::resolve(py, t, "run()")?;
    crate::problem::solve(py, &problem, snapshots)
}

/// Test hook: panics inside the guard, which must raise `InternalError`
/// (no input reaches a panic; this checks that one would not abort Python).
#[pyfunction]
#[pyo3(name = "_panic_for_tests")]
pub fn panic_for_tests(py: Python<'_>) -> PyResult<()> {
    detached(py, || -> softlub::Result<()> { panic!("test panic") })
}

/// A plotting error as the library error Python maps to its exceptions.
fn plot_error(e: softlub_plot::Error) -> softlub::Error {
    use softlub_plot::Error as P;
    match e {
        P::Solve(e) => e,
        P::InvalidDpi { value, .. } => softlub::Error::InvalidParameter {
            field: "dpi",
            value,
            allowed: "[36, 1200] dots per inch",
        },
        other => softlub::Error::Setup(other.to_string()),
    }
}

/// Write the paper's Figs. 2-7 into ``out_dir`` as ``softlub figures`` does:
/// each figure as ``figN.png``/``.svg``/``.pdf`` (``formats``), its data
/// ``figN.csv`` (columns figure, panel, series, model, t, value), its caption
/// ``figN.json``, and ``report.md`` (the paper's numbers beside softlub's).
/// ``full`` draws the full thin-film model beside the asymptotic curves;
/// ``dpi`` is the PNG resolution (36 to 1200). Returns the paths written,
/// ``report.md`` last. Releases the GIL while it computes (about a minute).
#[pyfunction]
#[pyo3(signature = (out_dir, *, full=true, formats=vec!["png".to_string(), "svg".to_string()], dpi=softlub_plot::render::DEFAULT_DPI))]
pub fn figures(
    py: Python<'_>,
    out_dir: std::path::PathBuf,
    full: bool,
    formats: Vec<String>,
    dpi: f64,
) -> PyResult<Vec<std::path::PathBuf>> {
    let formats = formats
        .iter()
        .map(|f| {
            softlub_plot::render::Format::from_name(f).ok_or_else(|| {
                softlub::Error::UnknownChoice {
                    field: "formats",
                    value: f.clone(),
                    allowed: "png, svg, pdf".into(),
                }
            })
        })
        .collect::<softlub::Result<Vec<_>>>()
        .map_err(|e| crate::errors::to_py(py, &e))?;
    let opts = softlub_plot::figures::Options {
        full,
        formats,
        dpi,
        command: format!("softlub.figures({:?})", out_dir.display().to_string()),
    };
    detached(py, || {
        softlub_plot::figures::write_all(&out_dir, &opts, |_| {}).map_err(plot_error)
    })
}

//! Tests of the wall laws in the full model: the two-field Jacobian, each
//! law's limits, fluid-volume conservation and the small-compliance forces
//! against their closed forms (`docs/wall-laws.md`).

use std::f64::consts::PI;

use super::steady::steady_forces_on;
use super::thin_film::{Film, Jac, JacWork, K};
use super::torque_free::{torque_free, torque_free_small_compliance};
use super::wall::WallLaw;
use super::*;
use crate::params::{InitialState, Params, State};
use crate::solve::{Output, SolveOptions, StopReason};

fn grid(n: usize, l: f64) -> GridOptions {
    GridOptions {
        n_grid: n,
        half_width: l,
        core_width: 1.0,
    }
}

const LAWS: [WallLaw; 4] = [
    WallLaw::Incompressible,
    WallLaw::KelvinVoigt { tau: 0.5 },
    WallLaw::KelvinVoigt { tau: 0.0 },
    WallLaw::Poroelastic {
        tau_p: 0.7,
        phi: 0.3,
        beta_m: 0.1,
    },
];

/// Largest relative difference between the assembled two-field Jacobian and
/// a dense central-difference Jacobian of the right-hand side.
fn jacobian_error(wall: WallLaw) -> f64 {
    let g = super::grid::Grid::new(&grid(21, 10.0)).unwrap();
    let params = Params::new(0.5, 0.7, 0.3, 0.1).unwrap();
    let film = Film::with_wall(g, &params, wall);
    let n = film.n();
    let m = n + K;
    let mut z = vec![0.0; m];
    for i in 0..n / 2 {
        let s = film.grid.s[i + 1];
        z[2 * i] = 0.8 * s / (1.0 + s * s).powi(2) + 0.1 / (1.0 + s * s);
        z[2 * i + 1] = 0.3 * (0.5 * s + 0.2) / (1.0 + s * s).powi(2);
    }
    z[n..n + 6].copy_from_slice(&[0.8, 0.3, 0.1, -0.4, 1.5, 0.7]);
    let mut jac = film.jac_zeros();
    let mut work = JacWork::new(&film);
    assert!(film.jacobian(&z, &mut jac, &mut work));
    let a = jac.dense();
    let mut pb = Vec::new();
    let (mut f1, mut f2) = (vec![0.0; m], vec![0.0; m]);
    let mut zz = z.clone();
    let mut worst: f64 = 0.0;
    let mut at = (0, 0);
    for k in 0..m {
        let e = 1e-6 * (1.0 + z[k].abs());
        zz[k] = z[k] + e;
        assert!(film.rhs(&zz, &mut f1, &mut pb));
        zz[k] = z[k] - e;
        assert!(film.rhs(&zz, &mut f2, &mut pb));
        zz[k] = z[k];
        for i in 0..m {
            let fd = (f1[i] - f2[i]) / (2.0 * e);
            let e = (fd - a[i][k]).abs() / (1.0 + fd.abs());
            if e > worst {
                worst = e;
                at = (i, k);
            }
        }
    }
    eprintln!(
        "{wall:?}: worst {worst:e} at row {} col {} of n = {n}",
        at.0, at.1
    );
    worst
}

/// The block-structured two-field Jacobian (colored differences, analytic
/// border rows) equals a dense central-difference Jacobian, for every law
/// (so the sparsity pattern and the border rows are right).
#[test]
fn two_field_jacobian_matches_finite_differences() {
    for wall in LAWS {
        let worst = jacobian_error(wall);
        assert!(
            worst < 2e-5,
            "{wall:?}: worst relative Jacobian error {worst}"
        );
    }
    let _ = Jac::zeros_blocks(1, 2);
}

fn run_law(wall: WallLaw, kappa: f64, t_end: f64, n: usize) -> FullRun {
    let p = Params::new(0.0, 1.0, kappa, 0.1).unwrap();
    let s = State {
        delta: 1.0,
        x_g: 0.0,
        theta: 0.0,
        delta_dot: -0.5,
        x_g_dot: 1.0,
        theta_dot: 0.3,
    };
    let opts = SolveOptions {
        t_end,
        output: Output::Uniform(5),
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: n,
        wall,
        rtol: Some(1e-9),
        atol: Some(1e-12),
        ..FullOptions::default()
    };
    run(&p, InitialState::new(s).unwrap(), &opts, &fo).unwrap()
}

fn max_state_diff(a: &FullRun, b: &FullRun) -> f64 {
    a.trajectory
        .samples
        .iter()
        .zip(&b.trajectory.samples)
        .map(|(x, y)| {
            let (u, v) = (x.state.to_array(), y.state.to_array());
            (0..6).map(|i| (u[i] - v[i]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The fluid volume in the domain changes only by the boundary fluxes, for
/// every law (to solver round-off: the scheme is conservative by construction).
/// To T = 1: on the incompressible layer at this compliance the deflection
/// steepens, and N = 101 stops resolving it at T = 1.4 (a `deflection_front`
/// stop; N = 801 resolves it to T = 2).
#[test]
fn fluid_volume_is_conserved_for_every_law() {
    for wall in LAWS.iter().copied().chain([WallLaw::Winkler]) {
        let r = run_law(wall, 0.2, 1.0, 101);
        assert_eq!(r.trajectory.stop.reason.name(), "end_time", "{wall:?}");
        assert!(
            r.mass_defect < 1e-10,
            "{wall:?}: mass defect {}",
            r.mass_defect
        );
    }
}

/// Kelvin–Voigt at tau = 0 is Winkler (through the two-field scheme), and
/// small tau departs from it linearly in tau.
#[test]
fn kelvin_voigt_tends_to_winkler_as_tau_vanishes() {
    let w = run_law(WallLaw::Winkler, 0.2, 2.0, 101);
    let kv0 = run_law(WallLaw::KelvinVoigt { tau: 0.0 }, 0.2, 2.0, 101);
    let d0 = max_state_diff(&w, &kv0);
    assert!(d0 < 1e-7, "tau = 0 vs Winkler: {d0}");
    let d1 = max_state_diff(
        &w,
        &run_law(WallLaw::KelvinVoigt { tau: 1e-2 }, 0.2, 2.0, 101),
    );
    let d2 = max_state_diff(
        &w,
        &run_law(WallLaw::KelvinVoigt { tau: 2e-2 }, 0.2, 2.0, 101),
    );
    let ratio = d2 / d1;
    assert!(d1 > 1e-6 && (ratio - 2.0).abs() < 0.2, "d1 {d1} d2 {d2}");
}

/// The poroelastic law's two ends are the two mappings of kappa of
/// section V: tau_p -> 0 is the drained wall ((1 - phi) kappa), tau_p -> inf
/// the undrained one (beta_m kappa / phi), each a Winkler wall.
#[test]
fn poroelastic_ends_are_the_drained_and_undrained_walls() {
    let (phi, beta_m, kappa) = (0.3, 0.2, 0.2);
    let drained = run_law(WallLaw::Winkler, (1.0 - phi) * kappa, 2.0, 101);
    let undrained = run_law(WallLaw::Winkler, beta_m * kappa / phi, 2.0, 101);
    let po = |tau_p| run_law(WallLaw::Poroelastic { tau_p, phi, beta_m }, kappa, 2.0, 101);
    let e0 = max_state_diff(&drained, &po(0.0));
    assert!(e0 < 1e-7, "tau_p = 0 vs drained: {e0}");
    // large tau_p: relaxation of order T / tau_p
    let e1 = max_state_diff(&undrained, &po(1e4));
    let e2 = max_state_diff(&undrained, &po(2e4));
    assert!(e1 < 1e-3 && (e1 / e2 - 2.0).abs() < 0.2, "e1 {e1} e2 {e2}");
}

/// Small-compliance lift of the incompressible layer at Delta = X_G' = 1:
/// 45 pi kappa / 16 with relative error O(kappa^2) (the lift is even in the
/// sliding speed, so the O(kappa^2) term of the lift vanishes): the errors at
/// kappa, 2 kappa, 3 kappa grow like kappa^2 (successive differences in the
/// ratio 5 : 3) above the discretisation error (N = 801).
#[test]
fn incompressible_small_compliance_lift() {
    let g = grid(801, 40.0);
    let rel = |kappa: f64| {
        let f = steady_forces_on(&WallLaw::Incompressible, 1.0, 1.0, 0.0, kappa, 0.1, &g).unwrap();
        let exact = 45.0 * PI / 16.0 * kappa;
        assert!((f.asymptotic.d_perp - exact).abs() < 1e-12 * exact);
        (f.full.d_perp - exact) / exact
    };
    let k = 1e-3;
    let (e1, e2, e3) = (rel(k), rel(2.0 * k), rel(3.0 * k));
    let ratio = (e3 - e2) / (e2 - e1);
    let gamma = (e2 - e1) / (3.0 * k * k);
    let intercept = e1 - gamma * k * k;
    assert!(e1.abs() < 2e-3, "{e1}");
    assert!(
        (ratio - 5.0 / 3.0).abs() < 0.15,
        "{e1} {e2} {e3}: ratio {ratio}"
    );
    assert!(intercept.abs() < 1e-3, "discretisation error {intercept}");
}

/// Kelvin–Voigt at small kappa and small a = tau X_G': the tangential drags
/// at first order in a and the lift correction at O(a^2) against their
/// closed forms. Differences to tau = 0 cancel the discretisation error of
/// the rigid part and the O(kappa^2) Winkler terms; the remaining relative
/// error is O(a^2), the next term of the expansion.
#[test]
fn kelvin_voigt_small_compliance_drags() {
    let g = grid(801, 40.0);
    let kappa = 1e-3;
    let eps = 0.1;
    let at = |tau: f64| {
        let wall = WallLaw::KelvinVoigt { tau };
        steady_forces_on(&wall, 1.0, 1.0, 0.0, kappa, eps, &g).unwrap()
    };
    let f0 = at(0.0);
    let rel = |tau: f64| {
        let f = at(tau);
        let (a, a0) = (f.asymptotic, f0.asymptotic);
        let r = |x: f64, x0: f64, y: f64, y0: f64| ((x - x0) - (y - y0)) / (y - y0);
        [
            r(f.full.d_perp, f0.full.d_perp, a.d_perp, a0.d_perp),
            r(f.full.d_p_par, f0.full.d_p_par, a.d_p_par, a0.d_p_par),
            r(
                f.full.d_sigma_par,
                f0.full.d_sigma_par,
                a.d_sigma_par,
                a0.d_sigma_par,
            ),
        ]
    };
    let (r1, r2) = (rel(0.025), rel(0.05));
    for c in 1..3 {
        assert!(r1[c].abs() < 0.01 && r2[c].abs() < 0.03, "{r1:?} {r2:?}");
        let ratio = r2[c] / r1[c];
        assert!((2.8..5.5).contains(&ratio), "O(a^2) scaling: {r1:?} {r2:?}");
    }
    assert!(r2[0].abs() < 0.05, "lift {r2:?}");
    assert!(rel(0.1)[0].abs() < 0.15, "lift at a = 0.1");
}

/// Torque-free spin on a Winkler wall at small kappa: the closed form
/// -(21/256) kappa^2 X_G'^3 / Delta^5 (the cube of the speed), relative error
/// O(kappa^2) (the spin is odd in the speed), at two gaps and speeds. The
/// rigid wall's discrete torque-free spin (zero in the continuum, O(N^-2) on
/// the grid: 2e-6 at N = 401) is subtracted.
#[test]
fn winkler_torque_free_spin_small_kappa() {
    let g = grid(801, 40.0);
    for (delta, u) in [(1.0, 1.0), (1.5, 2.0)] {
        let spin = |kappa: f64| {
            let t = torque_free(&WallLaw::Winkler, delta, u, kappa, 0.1, &g).unwrap();
            assert!(t.forces.full.d_sigma_par.abs() < 1e-13, "{t:?}");
            t.theta_dot
        };
        let s0 = spin(0.0);
        let rel = |kappa: f64| {
            let exact = torque_free_small_compliance(&WallLaw::Winkler, delta, u, kappa).unwrap();
            (spin(kappa) - s0 - exact) / exact
        };
        let (e1, e2) = (rel(2e-3), rel(4e-3));
        assert!(
            e1.abs() < 5e-3 && e2.abs() < 2e-2,
            "Delta {delta}: {e1} {e2}"
        );
    }
}

/// Torque-free spin on a Kelvin–Voigt wall at small kappa and tau:
/// -(5/16) kappa tau X_G'^3 / Delta^3 (first order in kappa).
#[test]
fn kelvin_voigt_torque_free_spin() {
    let g = grid(801, 40.0);
    let (kappa, tau) = (1e-3, 0.02);
    let wall = WallLaw::KelvinVoigt { tau };
    let t = torque_free(&wall, 1.0, 1.0, kappa, 0.1, &g).unwrap();
    let w = torque_free(&WallLaw::Winkler, 1.0, 1.0, kappa, 0.1, &g).unwrap();
    let exact = torque_free_small_compliance(&wall, 1.0, 1.0, kappa).unwrap();
    // the Winkler O(kappa^2) part (and the grid's rigid offset) is removed;
    // what is left is the O(a^2) relative correction, a = tau X_G'
    let rel = (t.theta_dot - w.theta_dot - exact) / exact;
    assert!(rel.abs() < 1e-2, "{rel}");
}

/// The bonded layer of thickness `t` and Poisson ratio `nu`.
fn layer(thickness: f64, poisson: f64) -> WallLaw {
    WallLaw::Layer { thickness, poisson }
}

/// `R = kappa_inc / kappa = (lambda + 2 mu) T^2 / (3 mu) = 2 (1 - nu) / (1 - 2 nu) T^2 / 3`
/// (docs/wall-laws.md; `units::wall_law`), and the Poisson ratio giving `R`.
fn poisson_for(r: f64, t: f64) -> f64 {
    // 2 (1 - nu) / (1 - 2 nu) = 3 R / T^2 =: q  =>  nu = (q - 2) / (2 q - 2)
    let q = 3.0 * r / (t * t);
    (q - 2.0) / (2.0 * q - 2.0)
}

/// The layer law's Jacobian (dense exact law rows, colored differences for
/// the volume rows, finite differences in the rigid-body columns) equals a
/// dense central-difference Jacobian.
#[test]
fn layer_jacobian_matches_finite_differences() {
    for wall in [layer(0.5, 0.3), layer(0.05, 0.45)] {
        let worst = jacobian_error(wall);
        assert!(
            worst < 2e-5,
            "{wall:?}: worst relative Jacobian error {worst}"
        );
    }
}

/// Fluid volume conservation in a `layer` run (thin and thick layers), to
/// solver round-off, as for the local laws.
#[test]
fn fluid_volume_is_conserved_for_the_layer() {
    // the thick layer is stiffer at the contact scale: it touches at T = 1.26
    for (wall, t_end) in [(layer(0.3, 0.3), 2.0), (layer(2.0, 0.2), 1.0)] {
        let r = run_law(wall, 0.2, t_end, 101);
        assert_eq!(r.trajectory.stop.reason.name(), "end_time", "{wall:?}");
        assert!(
            r.mass_defect < 1e-10,
            "{wall:?}: mass defect {}",
            r.mass_defect
        );
    }
}

/// A thin compressible layer is the Winkler wall: the steady forces of the
/// layer law tend to the Winkler scheme's as `T -> 0` at `nu = 0.3`, like
/// `T^2` (the kernel's `G - 1 = O((kT)^2)`, `layer::tests`): the differences at
/// `T = 0.04` and `0.02` are in the ratio 4. At `T -> 0` the discrete laws
/// coincide (`B -> 0`), so no discretisation error separates them.
#[test]
fn layer_tends_to_winkler_for_a_thin_compressible_layer() {
    let g = grid(201, 20.0);
    let kappa = 0.05;
    let w = steady_forces_on(&WallLaw::Winkler, 1.0, 1.0, 0.3, kappa, 0.1, &g).unwrap();
    let diff = |t: f64| {
        let f = steady_forces_on(&layer(t, 0.3), 1.0, 1.0, 0.3, kappa, 0.1, &g).unwrap();
        let rel = |a: f64, b: f64| (a - b) / b;
        [
            rel(f.full.d_perp, w.full.d_perp),
            rel(f.full.d_p_par, w.full.d_p_par),
            rel(f.full.d_sigma_par, w.full.d_sigma_par),
        ]
    };
    let (e1, e2) = (diff(0.04), diff(0.02));
    assert!(e1[0].abs() < 1e-2 && e1[0].abs() > 1e-6, "{e1:?}");
    let ratio = e1[0] / e2[0];
    assert!((ratio - 4.0).abs() < 0.3, "O(T^2): {e1:?} {e2:?}");
    let e3 = diff(1e-3);
    for c in e3 {
        assert!(c.abs() < 1e-4, "T = 1e-3: {e3:?}");
    }
}

/// A thin layer as `nu -> 1/2` is the incompressible wall: with
/// `kappa = kappa_inc / R` the layer's lift tends to the incompressible
/// law's at `kappa_inc`. The remainder is `O(1/R)` (the layer's Winkler part,
/// `(3 pi / 8) kappa` against `(45 pi / 16) kappa_inc`, a relative `2 / (15 R)`,
/// docs/wall-laws.md) plus the kernel's `O((kT)^2)` (at `nu = 1/2`,
/// `G = R k^2 (1 - 9 (kT)^2 / 5 + ...)`, from the closed form): the errors at
/// `R = 10, 20, 40` have successive differences in the ratio 2 with the
/// coefficient 2/15, and the remainder extrapolated to `R -> inf` falls like
/// `T^2` (ratio 4 from `T = 0.05` to `0.025`).
#[test]
fn layer_tends_to_incompressible_as_poisson_tends_to_half() {
    let g = grid(201, 20.0);
    let kappa_inc = 0.01;
    let inc = steady_forces_on(&WallLaw::Incompressible, 1.0, 1.0, 0.0, kappa_inc, 0.1, &g)
        .unwrap()
        .full
        .d_perp;
    let err = |r: f64, t: f64| {
        let f = steady_forces_on(
            &layer(t, poisson_for(r, t)),
            1.0,
            1.0,
            0.0,
            kappa_inc / r,
            0.1,
            &g,
        )
        .unwrap();
        (f.full.d_perp - inc) / inc
    };
    let (e1, e2, e3) = (err(10.0, 0.05), err(20.0, 0.05), err(40.0, 0.05));
    let ratio = (e1 - e2) / (e2 - e3);
    assert!((ratio - 2.0).abs() < 0.2, "{e1} {e2} {e3}: ratio {ratio}");
    let c = (e1 - e2) * 20.0;
    assert!((c - 2.0 / 15.0).abs() < 0.02, "1/R coefficient {c}");
    let rest1 = e3 - (e2 - e3);
    let (f2, f3) = (err(20.0, 0.025), err(40.0, 0.025));
    let rest2 = f3 - (f2 - f3);
    assert!(rest2.abs() < 0.015, "remainder at T = 0.025: {rest2}");
    let q = rest1 / rest2;
    assert!((3.3..4.7).contains(&q), "O(T^2) remainder: {rest1} {rest2}");
}

/// Small-compliance lift of the layer law (`T = 0.5`, `nu = 0.3`, a layer
/// neither thin nor thick) against the quadrature of the first-order formula
/// `D_perp / kappa = int (3 s delta0 P0_s / h - 6 W s delta0 / h^3) ds`,
/// `delta0 = K[P0]` (docs/wall-laws.md), computed by Parseval in Fourier
/// space: the lift is even in the speed, so the relative error is `O(kappa^2)`
/// (successive differences at kappa, 2 kappa, 3 kappa in the ratio 5 : 3)
/// above the discretisation error.
#[test]
fn layer_small_compliance_lift() {
    let g = grid(401, 40.0);
    let wall = layer(0.5, 0.3);
    let rel = |kappa: f64| {
        let f = steady_forces_on(&wall, 1.0, 1.0, 0.0, kappa, 0.1, &g).unwrap();
        let first = f.asymptotic.d_perp;
        assert!(first > 0.0, "{first}");
        (f.full.d_perp - first) / first
    };
    let k = 1e-3;
    let (e1, e2, e3) = (rel(k), rel(2.0 * k), rel(3.0 * k));
    let ratio = (e3 - e2) / (e2 - e1);
    assert!(e1.abs() < 5e-3, "{e1}");
    assert!(
        (ratio - 5.0 / 3.0).abs() < 0.15,
        "{e1} {e2} {e3}: ratio {ratio}"
    );
}

/// Fig. 2 on the thin incompressible layer (`kappa_inc = 2 kappa / 15`)
/// and on a finite layer with the same incompressible compliance, default
/// options, to T = 0.3.
fn fig2_front_run(wall: WallLaw, kappa: f64, n: usize) -> FullRun {
    let p = Params::new(std::f64::consts::FRAC_PI_4, 0.1, kappa, 0.1).unwrap();
    let s = State {
        delta: 1.0,
        x_g: 0.0,
        theta: 0.0,
        delta_dot: 0.0,
        x_g_dot: 10.0,
        theta_dot: 0.0,
    };
    let opts = SolveOptions {
        t_end: 0.3,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: n,
        wall,
        ..FullOptions::default()
    };
    run(&p, InitialState::new(s).unwrap(), &opts, &fo).unwrap()
}

/// The thin incompressible layer's deflection forms a front in finite time
/// (docs/wall-laws.md, "The incompressible layer in sliding runs"): the run
/// stops with `DeflectionFront` on the diverging side of the contact, at a
/// time that converges with the grid (measured 0.146, 0.146, 0.157, 0.164
/// at N = 201, 401, 801, 1601; the gradient of the deflection is
/// grid-converged to T = 0.12 and grows like N after T = 0.14), not as a
/// spurious contact. A bonded layer of thickness 0.1 and Poisson ratio
/// 0.4999 with the same incompressible compliance
/// (`kappa = kappa_inc / R`, `R = 2 (1 - nu) T^2 / (3 (1 - 2 nu))`) is
/// regularised on the scale of its thickness and runs to the end.
#[test]
fn incompressible_deflection_front_is_a_typed_stop_and_the_finite_layer_resolves_it() {
    let kappa_inc = 2.0 * 0.1 / 15.0;
    let mut stops = Vec::new();
    for n in [201, 401] {
        let r = fig2_front_run(WallLaw::Incompressible, kappa_inc, n);
        let st = r.trajectory.stop;
        let StopReason::DeflectionFront { position } = st.reason else {
            panic!("N = {n}: {:?}", st.reason);
        };
        assert!((0.13..0.18).contains(&st.t), "N = {n}: T = {}", st.t);
        assert!((-1.1..-0.95).contains(&position), "N = {n}: s = {position}");
        assert!(st.state.to_array().iter().all(|v| v.is_finite()));
        stops.push(st.t);
    }
    assert!((stops[0] - stops[1]).abs() < 0.015, "{stops:?}");

    let (t, nu) = (0.1_f64, 0.4999_f64);
    let ratio = 2.0 * (1.0 - nu) * t * t / (3.0 * (1.0 - 2.0 * nu));
    let layer = WallLaw::Layer {
        thickness: t,
        poisson: nu,
    };
    let r = fig2_front_run(layer, kappa_inc / ratio, 201);
    assert_eq!(r.trajectory.stop.reason, StopReason::EndTime);
}

//! The coupled pressure + rigid-body time integration: [`run`].

use std::path::Path;

use serde::Serialize;

use super::grid::Grid;
use super::rosenbrock::Rodas;
use super::steady::newton_pressure;
use super::thin_film::{Film, JacWork};
use super::{FullOptions, InitialPressure};
use crate::error::{Error, Result};
use crate::model::Rigid;
use crate::params::{InitialState, Params, State};
use crate::solve::{
    Diagnostics, ModelKind, Output, Sample, SolveOptions, Stats, Stop, StopReason, Trajectory,
    Warning,
};

/// Pressure and gap profiles at one time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Snapshot {
    /// Time.
    pub t: f64,
    /// Grid nodes `s = X - X_G`.
    pub s: Vec<f64>,
    /// Pressure `P(s)`.
    pub p: Vec<f64>,
    /// Gap `H(s) = Delta + s^2 + kappa P`.
    pub h: Vec<f64>,
}

/// A breakdown of the time integration: the step size collapsed (the
/// solution is becoming singular), reported with the numbers at that time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Breakdown {
    /// Time reached.
    pub t: f64,
    /// Last attempted step size.
    pub h: f64,
    /// Minimum gap `min_s H` at `t`.
    pub min_gap: f64,
    /// `max_s |P|` at `t`.
    pub max_pressure: f64,
}

/// A full-model run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FullRun {
    /// The trajectory ([`ModelKind::Full`]). Diagnostics: `m_z` and
    /// `one_minus_3a` are the asymptotic model's values at the same state
    /// (for reference, evaluated at `max(Delta, 1e-6)`); `deflection_ratio` is `kappa max|P| / min_s H`
    /// actual pressure. A [`Breakdown`] is reported as
    /// [`StopReason::Contact`] (floor = the minimum gap reached) when the gap
    /// closed, and otherwise as [`StopReason::BlowUp`] (the full model has no
    /// mass matrix, hence no singular height); see `breakdown`.
    pub trajectory: Trajectory,
    /// Snapshots at the requested times (up to the stop).
    pub snapshots: Vec<Snapshot>,
    /// Set if the run ended by a step-size collapse.
    pub breakdown: Option<Breakdown>,
    /// Largest relative violation of the discrete fluid-volume balance,
    /// `|V(T) - V(0) - Q(T)| / (1 + |V(0)|)`, over the accepted steps.
    pub mass_defect: f64,
}

/// Write snapshots as CSV with columns `t,s,p,h`, atomically
/// ([`crate::io::write_atomic`]); numbers as [`crate::format::num`].
///
/// # Errors
/// [`crate::Error::Io`] naming `path`.
pub fn write_snapshots_csv(path: &Path, snapshots: &[Snapshot]) -> crate::Result<()> {
    let mut text = Vec::new();
    write_snapshots_to(&mut text, snapshots);
    crate::io::write_atomic(path, &text)
}

/// The snapshot CSV of [`write_snapshots_csv`], appended to `out`.
pub fn write_snapshots_to(out: &mut Vec<u8>, snapshots: &[Snapshot]) {
    use crate::format::num;
    out.extend_from_slice(b"t,s,p,h\n");
    for sn in snapshots {
        for i in 0..sn.s.len() {
            out.extend_from_slice(
                format!(
                    "{},{},{},{}\n",
                    num(sn.t),
                    num(sn.s[i]),
                    num(sn.p[i]),
                    num(sn.h[i])
                )
                .as_bytes(),
            );
        }
    }
}

struct Ctx<'a> {
    film: &'a Film,
    pbuf: Vec<f64>,
    rhs_evals: usize,
}

impl Ctx<'_> {
    fn rhs(&mut self, z: &[f64], f: &mut [f64]) -> bool {
        self.rhs_evals += 1;
        self.film.rhs(z, f, &mut self.pbuf)
    }
}

fn diagnostics(film: &Film, v0: f64, z: &[f64], pbuf: &mut Vec<f64>) -> Diagnostics {
    let n = film.n();
    let (h_min, dmax) = film.gap_and_deflection(z, pbuf);
    Diagnostics::Full {
        h_min,
        deflection_to_gap: dmax / h_min,
        volume_defect: (film.volume(z) - v0 - z[n + 6]).abs() / (1.0 + v0.abs()),
    }
}

fn snapshot(film: &Film, t: f64, z: &[f64], pbuf: &mut Vec<f64>) -> Snapshot {
    let mut h = Vec::new();
    film.profiles(z, pbuf, &mut h);
    Snapshot {
        t,
        s: film.grid.s.clone(),
        p: pbuf.clone(),
        h,
    }
}

/// `max_s |P|` of the state `z`.
fn max_pressure(film: &Film, z: &[f64]) -> f64 {
    let (mut p, mut h) = (Vec::new(), Vec::new());
    film.profiles(z, &mut p, &mut h);
    max_abs(&p)
}

/// Initial fields of a two-field wall law: the pressure is zero or the rigid
/// quasi-static one, the deflection the law's steady response to it, then
/// the pressures of algebraic law rows are made consistent (index-1 DAE).
fn initial_fields(film: &Film, ip: InitialPressure, z: &mut [f64]) -> Result<()> {
    let n = film.n();
    let nb = n / 2;
    let fail = Error::NoConvergence {
        what: "consistent initial pressure of the wall law",
        iterations: 60,
        parameter: film.kappa,
    };
    let mut p = vec![0.0; nb];
    if ip == InitialPressure::QuasiStatic {
        rigid_pressure(&rigid_film(film), &z[n..n + 6], &mut p)?;
    }
    let mut zf = vec![0.0; n];
    for i in 0..nb {
        zf[2 * i] = p[i];
    }
    // the steady deflection of the law under this pressure (boundary values from fields2)
    film.static_deflections(&mut zf, &z[n..n + 6]);
    use super::wall::LocalLaw;
    // the layer's law rows hold exactly after static_deflections
    if film.wall.local(film.kappa).is_some_and(|l| l.mass() == 0.0) {
        film.newton_fields(&z[n..n + 6], &mut zf, true)
            .ok_or(fail)?;
    }
    z[..n].copy_from_slice(&zf);
    Ok(())
}

/// Absolute tolerance of the field unknowns (the nodal pressures): `rtol`
/// times the largest of them, at least `atol`. The error of a field is judged
/// against the field's size, not node by node: the far-field pressure decays
/// like `s^-3`, and an absolute `atol` there made the step control resolve
/// its (physically instantaneous) relaxation: a fifth of the steps of a
/// Fig. 5 run for a change of 1e-6 in its result, a quarter of Fig. 2's for
/// 5e-4 in `Delta(100)` (docs/full-model.md).
///
/// `p_scale` is a floor of that size: the largest rigid quasi-static
/// pressure of the initial velocities ([`rigid_pressure`]), the pressure an
/// undeformed start builds up towards, or of the terminal velocities at the
/// initial gap ([`weight_bearing_pressure`]), the pressure a start from rest
/// builds up towards. Without it the tolerance of a field that starts at zero
/// grows with the field itself, and the first steps grow only geometrically
/// (about 1.5x per step from the initial 1e-5). With the floor and with `Q`
/// out of the error norm ([`Rodas::step`]) a Fig. 5 run takes 64 steps where
/// it took 98 without either, Fig. 4 15 where it took 27, for changes well
/// inside their time-integration error (docs/full-model.md).
fn field_atol(fields: &[f64], rtol: f64, atol: f64, p_scale: f64) -> f64 {
    atol.max(rtol * max_abs(fields).max(p_scale))
}

/// `max_i |v_i|` (0 for an empty slice).
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The largest rigid quasi-static pressure (on `rigid_film`, a
/// [`rigid_film`]) the weight of the cylinder builds over a run of length
/// `t_end` from the rigid-body state `y`: that of the
/// rigid terminal velocities at the initial gap ([`Rigid::terminal_velocities`],
/// where the rigid drag bears the weight), each capped by the speed free
/// fall reaches in `t_end`. The scale of the field of a start from rest,
/// whose initial velocities give none (0 where the gap is not positive or
/// the pressure cannot be computed).
fn weight_bearing_pressure(rigid_film: &Film, params: &Params, y: &[f64], t_end: f64) -> f64 {
    let delta = y[0];
    if !(delta > 0.0) {
        return 0.0;
    }
    let rigid = Rigid::new(*params);
    let (v, g) = (
        rigid.terminal_velocities(delta),
        rigid.accelerations_at_rest(delta),
    );
    let mut yt = [delta, y[1], y[2], 0.0, 0.0, 0.0];
    for i in 0..3 {
        let cap = g[i].abs() * t_end;
        yt[3 + i] = v[i].max(-cap).min(cap);
    }
    let mut p = vec![0.0; rigid_film.n()];
    match rigid_pressure(rigid_film, &yt, &mut p) {
        Ok(()) => max_abs(&p),
        Err(_) => 0.0,
    }
}

/// `film` on a rigid wall: the one-field film equation at `kappa = 0`, on
/// the same grid.
fn rigid_film(film: &Film) -> Film {
    let mut rigid = film.clone();
    rigid.kappa = 0.0;
    rigid.wall = super::WallLaw::Winkler;
    rigid
}

/// The rigid quasi-static pressure (tiltpres on the grid) of the rigid-body
/// state `y`, at the interior nodes of the grid of `rigid`, a
/// [`rigid_film`].
fn rigid_pressure(rigid: &Film, y: &[f64], p: &mut [f64]) -> Result<()> {
    newton_pressure(rigid, y, p)
        .map(|_| ())
        .ok_or(Error::NoConvergence {
            what: "quasi-static initial pressure",
            iterations: 60,
            parameter: 0.0,
        })
}

/// Integrate the full model from `initial` to `opts.t_end` or an event.
///
/// Events: contact (`min_s H <= max(full.contact_gap, opts.contact_floor)`),
/// lubrication lost (`Delta > 1/epsilon`), end time; a step-size collapse
/// ends the run with a [`Breakdown`]. Output: samples at `opts.output`
/// times (the integrator stops exactly at each), then the stop.
///
/// # Errors
/// [`Error::InvalidParameter`] for invalid options, or (`initial_pressure`)
/// when the initial pressure leaves no positive gap; [`Error::NoConvergence`]
/// if the quasi-static initial pressure cannot be computed;
/// [`Error::TooManySteps`] past `opts.max_steps`.
pub fn run(
    params: &Params,
    initial: InitialState,
    opts: &SolveOptions,
    full: &FullOptions,
) -> Result<FullRun> {
    opts.validate()?;
    full.validate(opts.t_end)?;
    let grid = Grid::new(&full.grid())?;
    let film = Film::with_wall(grid, params, full.wall);
    let n = film.n();
    let m = film.dim();
    let rtol = full
        .rtol
        .unwrap_or(opts.rtol.max(super::DEFAULT_RTOL_FLOOR));
    let atol = full.atol.unwrap_or(opts.atol.max(1e-9));
    let floor = full.contact_gap.max(opts.contact_floor);
    let lub = 1.0 / params.epsilon();

    // initial state
    let s0 = initial.state();
    let mut z = vec![0.0; m];
    z[n..n + 6].copy_from_slice(&s0.to_array());
    let mut p_scale = 0.0;
    if film.fields() == 2 {
        initial_fields(&film, full.initial_pressure, &mut z)?;
    } else {
        // the rigid quasi-static pressure: the quasi-static start, and with
        // the weight-bearing one the floor of the field tolerance (field_atol;
        // none if it cannot be computed, the run then takes smaller steps)
        let rigid_film = rigid_film(&film);
        let mut p = vec![0.0; n];
        let rigid = rigid_pressure(&rigid_film, &z[n..n + 6], &mut p);
        if rigid.is_ok() {
            p_scale = max_abs(&p).max(weight_bearing_pressure(
                &rigid_film,
                params,
                &z[n..n + 6],
                opts.t_end,
            ));
        }
        if params.kappa() == 0.0 || full.initial_pressure == InitialPressure::QuasiStatic {
            rigid?;
            z[..n].copy_from_slice(&p);
        }
    }
    if params.kappa() == 0.0 {
        // consistent algebraic pressure of the DAE (kappa = 0)
        let mut p = z[..n].to_vec();
        newton_pressure(&film, &z[n..n + 6], &mut p).ok_or(Error::NoConvergence {
            what: "quasi-static initial pressure",
            iterations: 60,
            parameter: 0.0,
        })?;
        z[..n].copy_from_slice(&p);
    }

    {
        let mut pb = Vec::with_capacity(n + 2);
        let g0 = film.gap_and_deflection(&z, &mut pb).0;
        if !(g0 > floor) {
            return Err(Error::InvalidParameter {
                field: "initial_pressure",
                value: g0,
                allowed: "an initial minimum gap min H above contact_gap (the quasi-static \
                          pressure deflects the wall into the cylinder here: use Zero)",
            });
        }
    }

    // output and snapshot times
    let t_end = opts.t_end;
    let sample_times: Vec<f64> = match &opts.output {
        Output::Uniform(k) => (0..*k)
            .map(|i| t_end * i as f64 / (*k - 1) as f64)
            .collect(),
        Output::Times(ts) => ts.clone(),
        Output::EndsOnly => vec![0.0],
    };
    // Samples by cubic Hermite interpolation between steps (z' = M^-1 F is known
    // at both ends; at kappa = 0 the algebraic pressures, which have no z', are
    // interpolated linearly: they enter a sample only through the diagnostics,
    // whose deflection ratio is then 0). The integrator stops exactly only at
    // snapshot times and t_end.
    let tol_t = 1e-12 * t_end.max(1.0);
    let queue: Vec<f64> = sample_times.iter().cloned().filter(|&t| t > 0.0).collect();
    let mut si = 0;
    let mut targets: Vec<f64> = full
        .snapshot_times
        .iter()
        .cloned()
        .filter(|&t| t > 0.0)
        .collect();
    targets.push(t_end);
    targets.sort_by(|a, b| a.partial_cmp(b).unwrap());
    targets.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * t_end.max(1.0));

    let mut ctx = Ctx {
        film: &film,
        pbuf: Vec::with_capacity(n + 2),
        rhs_evals: 0,
    };
    let mut pbuf = Vec::with_capacity(n + 2);
    let mass = film.mass();
    let mut rod = Rodas::new_blocks(n / film.fields(), film.fields());
    let mut jac = film.jac_zeros();
    let mut jw = JacWork::new(&film);
    let mut f0 = vec![0.0; m];
    let mut f1 = vec![0.0; m];
    let mut f0_ready = false;
    let mut z_new = vec![0.0; m];
    let mut z_int = vec![0.0; m];
    let mut stats = Stats::default();
    let mut samples = Vec::new();
    let mut snapshots = Vec::new();
    let mut warnings: Vec<Warning> = Vec::new();
    let v0 = film.volume(&z);
    let mut mass_defect: f64 = 0.0;

    let record_sample = |t: f64, z: &[f64], samples: &mut Vec<Sample>, pbuf: &mut Vec<f64>| {
        let diag = diagnostics(&film, v0, z, pbuf);
        samples.push(Sample {
            t,
            state: State::from_array(&z[n..n + 6]),
            diag,
        });
    };
    let is_snapshot = |t: f64| full.snapshot_times.iter().any(|&s| (s - t).abs() <= tol_t);
    // cubic Hermite between (ta, za, fa) and (tb, zb, fb), derivatives F / M
    let hermite = |ta: f64,
                   za: &[f64],
                   fa: &[f64],
                   tb: f64,
                   zb: &[f64],
                   fb: &[f64],
                   t: f64,
                   out: &mut [f64]| {
        let hh = tb - ta;
        let th = (t - ta) / hh;
        let (t2, t3) = (th * th, th * th * th);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + th,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        for i in 0..out.len() {
            out[i] = if mass[i] > 0.0 {
                h00 * za[i] + h10 * hh * fa[i] / mass[i] + h01 * zb[i] + h11 * hh * fb[i] / mass[i]
            } else {
                (1.0 - th) * za[i] + th * zb[i]
            };
        }
    };

    // validity warnings, checked after every accepted step: the first
    // crossing opens a warning, later steps update its worst value
    let warn = |t: f64, z: &[f64], warnings: &mut Vec<Warning>, pbuf: &mut Vec<f64>| {
        let Diagnostics::Full {
            h_min,
            deflection_to_gap,
            ..
        } = diagnostics(&film, v0, z, pbuf)
        else {
            return;
        };
        // the contact zone has width about sqrt(min H): want >= 5 grid spacings across it
        let width = h_min.max(0.0).sqrt();
        let dmin = film.grid.min_spacing();
        let sd = z[n].max(0.0).sqrt();
        let checks: [(&'static str, f64, bool, bool); 3] = [
            (
                "large_deflection",
                deflection_to_gap,
                deflection_to_gap > 0.1,
                true,
            ),
            ("under_resolved", width, width < 5.0 * dmin, false),
            ("domain_small", sd, sd > film.grid.half_width() / 8.0, true),
        ];
        for (code, v, bad, larger_is_worse) in checks {
            if let Some(w) = warnings.iter_mut().find(|w| w.code == code) {
                if (larger_is_worse && v > w.worst) || (!larger_is_worse && v < w.worst) {
                    w.worst = v;
                    w.worst_t = t;
                }
                continue;
            }
            if !bad {
                continue;
            }
            let message = match code {
                "large_deflection" => format!(
                    "wall deflection kappa max|P| / min H = {} > 0.1 at T = {t:.4}: \
                     the first-order asymptotic model is not reliable here",
                    if format!("{v:.3}") == "0.100" {
                        crate::format::num(v)
                    } else {
                        format!("{v:.3}")
                    }
                ),
                "under_resolved" => format!(
                    "contact width sqrt(min H) = {v:.3e} is below 5 grid spacings \
                     ({:.3e}) at T = {t:.4}: increase n_grid or decrease core_width",
                    5.0 * dmin
                ),
                _ => format!(
                    "contact width sqrt(Delta) = {v:.3} exceeds L/8 = {:.3} at T = {t:.4}: \
                     widen half_width",
                    film.grid.half_width() / 8.0
                ),
            };
            warnings.push(Warning {
                code,
                t,
                message,
                worst: v,
                worst_t: t,
            });
        }
    };

    let mut t = 0.0;
    if sample_times.first() == Some(&0.0) {
        record_sample(0.0, &z, &mut samples, &mut pbuf);
    }
    if is_snapshot(0.0) {
        snapshots.push(snapshot(&film, 0.0, &z, &mut pbuf));
    }
    warn(0.0, &z, &mut warnings, &mut pbuf);
    let mut ti = 0;
    let mut h = 1e-5 * t_end.min(1.0);
    let mut need_jac = true;
    let mut breakdown = None;
    let mut stop_reason = StopReason::EndTime;
    let mut consecutive_rejects = 0usize;
    let gmin = |z: &[f64], pbuf: &mut Vec<f64>| -> f64 { film.gap_and_deflection(z, pbuf).0 };

    while ti < targets.len() {
        crate::solve::cancel::check()?;
        if need_jac {
            // F(z) comes with the Jacobian unless the dense output already has it
            let ok = if f0_ready {
                film.jacobian(&z, &mut jac, &mut jw)
            } else {
                ctx.rhs_evals += 1;
                film.jacobian_and_rhs(&z, &mut jac, &mut jw, &mut f0, &mut ctx.pbuf)
            };
            if !ok {
                // cannot evaluate at an accepted state: should not happen
                let mg = gmin(&z, &mut pbuf);
                let pmax = max_pressure(&film, &z);
                breakdown = Some(Breakdown {
                    t,
                    h,
                    min_gap: mg,
                    max_pressure: pmax,
                });
                break;
            }
            stats.jac_evals += 1;
            need_jac = false;
            f0_ready = false;
        }
        // two-field laws: the deflection is much smaller than the pressure
        // (d ~ kappa P), so one field-relative tolerance would not resolve it
        let atol_field = if film.fields() == 1 {
            field_atol(&z[..n], rtol, atol, p_scale)
        } else {
            atol
        };
        let target = targets[ti];
        let hit = t + h >= target * (1.0 - 1e-14) - 1e-300;
        let hs = if hit { target - t } else { h };
        let res = {
            let mut rhs = |zz: &[f64], ff: &mut [f64]| ctx.rhs(zz, ff);
            rod.step(
                &mut rhs, &z, &f0, &jac, &mass, hs, rtol, atol, atol_field, &mut z_new,
            )
        };
        let err = res.unwrap_or(f64::INFINITY);
        if err > 1.0 {
            stats.rejected += 1;
            consecutive_rejects += 1;
            let fac = if err.is_finite() {
                (0.9 * err.powf(-0.25)).clamp(0.1, 0.5)
            } else {
                0.25
            };
            h = hs * fac;
            if h < 1e-14 * t.max(1.0) || consecutive_rejects > 60 {
                let mg = gmin(&z, &mut pbuf);
                let pmax = max_pressure(&film, &z);
                breakdown = Some(Breakdown {
                    t,
                    h,
                    min_gap: mg,
                    max_pressure: pmax,
                });
                break;
            }
            continue;
        }
        // accepted candidate: check events
        let g_new = gmin(&z_new, &mut pbuf) - floor;
        let l_new = lub - z_new[n];
        if g_new <= 0.0 || l_new < 0.0 {
            // locate the event by regula falsi on the step length from t
            let contact = g_new <= 0.0;
            let ev = |zz: &[f64], pb: &mut Vec<f64>| -> f64 {
                if contact {
                    gmin(zz, pb) - floor
                } else {
                    lub - zz[n]
                }
            };
            let (mut a, mut ga) = (0.0, ev(&z, &mut pbuf));
            let (mut b, mut gb) = (hs, ev(&z_new, &mut pbuf));
            let mut zb = z_new.clone();
            let mut ztry = vec![0.0; m];
            for _ in 0..40 {
                if gb.abs() <= 1e-10 * (1.0 + floor) || (b - a) <= 1e-13 * (1.0 + t) {
                    break;
                }
                let c =
                    (a + (b - a) * ga / (ga - gb)).clamp(a + 0.01 * (b - a), b - 0.01 * (b - a));
                let mut rhs = |zz: &[f64], ff: &mut [f64]| ctx.rhs(zz, ff);
                if rod
                    .step(
                        &mut rhs, &z, &f0, &jac, &mass, c, rtol, atol, atol_field, &mut ztry,
                    )
                    .is_none()
                {
                    b = c;
                    continue;
                }
                let gc = ev(&ztry, &mut pbuf);
                if (gc > 0.0 && contact) || (gc >= 0.0 && !contact) {
                    a = c;
                    ga = gc;
                } else {
                    b = c;
                    gb = gc;
                    zb.copy_from_slice(&ztry);
                }
            }
            stats.steps += 1;
            let t_stop = t + b;
            if si < queue.len() && queue[si] < t_stop - tol_t && ctx.rhs(&zb, &mut f1) {
                while si < queue.len() && queue[si] < t_stop - tol_t {
                    hermite(t, &z, &f0, t_stop, &zb, &f1, queue[si], &mut z_int);
                    record_sample(queue[si], &z_int, &mut samples, &mut pbuf);
                    si += 1;
                }
            }
            t = t_stop;
            z.copy_from_slice(&zb);
            warn(t, &z, &mut warnings, &mut pbuf);
            stop_reason = if contact {
                StopReason::Contact { floor }
            } else {
                StopReason::LubricationLost { threshold: lub }
            };
            break;
        }
        stats.steps += 1;
        if stats.steps > opts.max_steps {
            return Err(Error::solver_failed(
                Error::TooManySteps {
                    t,
                    max_steps: opts.max_steps,
                },
                t,
                stats.steps - 1,
                stats.rhs_evals,
                crate::params::State::from_array(&z[n..n + 6]),
            ));
        }
        consecutive_rejects = 0;
        let t_new = if hit { target } else { t + hs };
        let mut have_f1 = false;
        while si < queue.len() && queue[si] <= t_new + tol_t {
            let ts = queue[si];
            if (ts - t_new).abs() <= tol_t {
                record_sample(ts, &z_new, &mut samples, &mut pbuf);
            } else {
                if !have_f1 {
                    if !ctx.rhs(&z_new, &mut f1) {
                        break; // next step's evaluation will report the problem
                    }
                    have_f1 = true;
                }
                hermite(t, &z, &f0, t_new, &z_new, &f1, ts, &mut z_int);
                record_sample(ts, &z_int, &mut samples, &mut pbuf);
            }
            si += 1;
        }
        if have_f1 {
            std::mem::swap(&mut f0, &mut f1);
            f0_ready = true;
        }
        t = t_new;
        z.copy_from_slice(&z_new);
        need_jac = true;
        let defect = (film.volume(&z) - v0 - z[n + 6]).abs() / (1.0 + v0.abs());
        mass_defect = mass_defect.max(defect);
        let fac = (0.9 * err.max(1e-10).powf(-0.25)).clamp(0.2, 6.0);
        h = if hit { h.max(hs) } else { hs * fac };
        warn(t, &z, &mut warnings, &mut pbuf);
        if hit {
            if is_snapshot(t) {
                snapshots.push(snapshot(&film, t, &z, &mut pbuf));
            }
            ti += 1;
        }
        if film.fields() == 2 {
            if let Some(position) = film.deflection_front(&z, &mut pbuf) {
                stop_reason = StopReason::DeflectionFront { position };
                break;
            }
        }
    }

    let state = State::from_array(&z[n..n + 6]);
    let stop_reason = match breakdown {
        Some(b) => {
            if b.min_gap < 10.0 * floor {
                StopReason::Contact { floor: b.min_gap }
            } else if stats.steps == 0 {
                // Not a single step: the run never started. That is a
                // failure of the setup (grid, memory, conditioning), not a
                // physical blow-up at T = 0.
                return Err(Error::Setup(format!(
                    "the full model could not take a first step on a grid of n_grid = {n} \
                     nodes (step size fell to {} at T = {}); try a coarser grid or another \
                     half_width",
                    crate::format::Num(b.h),
                    crate::format::Num(b.t)
                )));
            } else {
                StopReason::BlowUp {
                    speed: state
                        .delta_dot
                        .abs()
                        .max(state.x_g_dot.abs())
                        .max(state.theta_dot.abs()),
                }
            }
        }
        None => stop_reason,
    };
    if samples.last().map(|s| s.t) != Some(t) {
        let diag = diagnostics(&film, v0, &z, &mut pbuf);
        samples.push(Sample { t, state, diag });
    }
    stats.rhs_evals = ctx.rhs_evals;
    for w in &mut warnings {
        w.message += &format!(
            " (worst {} at T = {:.4})",
            crate::format::num(w.worst),
            w.worst_t
        );
    }
    Ok(FullRun {
        trajectory: Trajectory {
            model: ModelKind::Full,
            params: *params,
            initial,
            samples,
            stop: Stop {
                t,
                reason: stop_reason,
                state,
            },
            warnings,
            stats,
        },
        snapshots,
        breakdown,
        mass_defect,
    })
}

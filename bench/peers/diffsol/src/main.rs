//! diffsol (Tsit5, explicit Runge–Kutta 4(5)) on the asymptotic model,
//! Eq. (tdirect), for the peer comparison. Same job lines on stdin and JSON
//! lines on stdout as `cvode_driver.c`; same equations as `problem.py`.
use diffsol::{NalgebraMat, OdeBuilder, OdeSolverMethod, OdeSolverStopReason, Vector};
use std::io::BufRead;
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

type M = NalgebraMat<f64>;
static NFE: AtomicUsize = AtomicUsize::new(0);
const SINGULAR_RTOL_NORMAL: f64 = 1e-7;
const SINGULAR_RTOL_TANGENTIAL: f64 = 1e-4;
const MAX_STEPS: usize = 1_000_000;

#[derive(Clone, Copy)]
struct Model {
    xi: f64,
    kappa: f64,
    cosa: f64,
    c_mz: f64,
    c_lift: f64,
    c_a: f64,
    c_x0: f64,
    c_x1: f64,
    c_t0: f64,
    c_t1: f64,
    g_x: f64,
    dc1: f64,
    dct: f64,
    inv_eps: f64,
}

impl Model {
    fn rhs(&self, y: &[f64], f: &mut [f64]) {
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let sd = d.sqrt();
        let d15 = d * sd;
        let d25 = d15 * d;
        let d35 = d25 * d;
        let d45 = d35 * d;
        let m_z = 1.0 - self.c_mz / d35;
        let w = td - xd;
        let f_z =
            -self.xi * dd / d15 - self.c_lift * (21.0 * dd * dd / d45 - w * w / d35) - self.cosa;
        let a = self.c_a / d25;
        let f_x = -self.c_x0 * xd / sd - self.c_x1 * (4.75 * dd * xd - dd * td) / d35 + self.g_x;
        let f_t = -self.c_t0 * td / sd - self.c_t1 * (4.75 * dd * td - dd * xd) / d35;
        let det = 1.0 - 3.0 * a;
        f[0] = dd;
        f[1] = xd;
        f[2] = td;
        f[3] = f_z / m_z;
        f[4] = ((1.0 - 2.0 * a) * f_x - a * f_t) / det;
        f[5] = ((1.0 - a) * f_t - 2.0 * a * f_x) / det;
    }
    fn roots(&self, y: &[f64], g: &mut [f64]) {
        let d = y[0];
        let mut i = 0;
        if self.kappa > 0.0 {
            g[0] = (d - self.dc1).abs() - SINGULAR_RTOL_NORMAL * self.dc1;
            g[1] = d - self.dc1;
            g[2] = (d - self.dct).abs() - SINGULAR_RTOL_TANGENTIAL * self.dct;
            g[3] = d - self.dct;
            i = 4;
        }
        g[i] = d;
        g[i + 1] = d - self.inv_eps;
    }
}

fn main() {
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("stdin");
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() != 16 {
            eprintln!("bad job line: {line}");
            std::process::exit(2);
        }
        let v: Vec<f64> = w[2..].iter().map(|s| s.parse().expect("number")).collect();
        let (name, method) = (w[0], w[1]);
        let (alpha, xi, kappa, eps) = (v[0], v[1], v[2], v[3]);
        let y0: [f64; 6] = v[4..10].try_into().unwrap();
        let (t_end, rtol, atol, min_time) = (v[10], v[11], v[12], v[13]);
        let m = Model {
            xi,
            kappa,
            cosa: alpha.cos(),
            c_mz: 15.0 / 8.0 * kappa * xi,
            c_lift: kappa * xi / 4.0,
            c_a: kappa * eps * xi / 12.0,
            c_x0: 2.0 * eps * xi / 3.0,
            c_x1: kappa * eps * xi / 6.0,
            c_t0: 4.0 * eps * xi / 3.0,
            c_t1: kappa * eps * xi / 3.0,
            g_x: (eps / 2.0).sqrt() * alpha.sin(),
            dc1: (15.0 * kappa * xi / 8.0).powf(2.0 / 7.0),
            dct: (kappa * eps * xi / 4.0).powf(0.4),
            inv_eps: 1.0 / eps,
        };
        let names: &[&str] = if kappa > 0.0 {
            &[
                "singularity",
                "singularity",
                "singularity_tangential",
                "singularity_tangential",
                "contact",
                "lubrication_lost",
            ]
        } else {
            &["contact", "lubrication_lost"]
        };
        let mut problem = OdeBuilder::<M>::new()
            .rtol(rtol)
            .atol([atol; 6])
            .rhs(move |x: &[f64], _p: &[f64], _t: f64, y: &mut [f64]| {
                NFE.fetch_add(1, Relaxed);
                m.rhs(x, y)
            })
            .init(
                move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&y0),
                6,
            )
            .root(
                move |x: &[f64], _p: &[f64], _t: f64, g: &mut [f64]| m.roots(x, g),
                names.len(),
            )
            .build()
            .expect("problem");
        // diffsol's default cap is 5000 steps; use the same cap as for CVODE.
        problem.ode_options.max_number_timesteps = MAX_STEPS;
        let start = Instant::now();
        let mut reps = 0u32;
        let (result, nfe, nsteps) = loop {
            NFE.store(0, Relaxed);
            let mut s = problem.tsit45().expect("solver");
            s.set_stop_time(t_end).expect("stop time");
            let mut steps = 0usize;
            let res: Result<(String, f64, Vec<f64>), String> = loop {
                steps += 1;
                if steps > MAX_STEPS {
                    break Err(format!(
                        "more than {MAX_STEPS} steps at t = {}",
                        s.state().t
                    ));
                }
                match s.step() {
                    Ok(OdeSolverStopReason::InternalTimestep) => {
                        if !s.state().y.clone_as_vec().iter().all(|v| v.is_finite()) {
                            break Err(format!("non-finite state at t = {}", s.state().t));
                        }
                    }
                    Ok(OdeSolverStopReason::RootFound(t, idx)) => {
                        let y = s.interpolate(t).expect("interpolate");
                        break Ok((names[idx].to_string(), t, y.clone_as_vec()));
                    }
                    Ok(OdeSolverStopReason::TstopReached) => {
                        break Ok(("end_time".into(), s.state().t, s.state().y.clone_as_vec()))
                    }
                    Err(e) => break Err(format!("{e} at t = {}", s.state().t)),
                }
            };
            reps += 1;
            if res.is_err() || start.elapsed().as_secs_f64() >= min_time {
                break (res, NFE.load(Relaxed), steps);
            }
        };
        let time_s = start.elapsed().as_secs_f64() / f64::from(reps);
        let head = format!(
            "{{\"tool\":\"diffsol\",\"method\":\"{method}\",\"problem\":\"{name}\",\"rtol\":{rtol:e},\"atol\":{atol:e}"
        );
        let tail = format!(
            ",\"steps\":{nsteps},\"rhs_evals\":{nfe},\"time_s\":{time_s:e},\"repeats\":{reps}}}"
        );
        match result {
            Ok((stop, t, y)) if y.iter().all(|v| v.is_finite()) => {
                let ys: Vec<String> = y.iter().map(|v| format!("{v:e}")).collect();
                println!(
                    "{head},\"ok\":true,\"stop\":\"{stop}\",\"t\":{t:e},\"y\":[{}]{tail}",
                    ys.join(",")
                );
            }
            Ok((stop, t, _)) => println!(
                "{head},\"ok\":false,\"error\":\"non-finite state at {stop}, t = {t}\"{tail}"
            ),
            Err(e) => println!("{head},\"ok\":false,\"error\":{:?}{tail}", e),
        }
    }
}

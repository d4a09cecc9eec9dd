//! The text report of a [`Conversion`] (`softlub units`).

use std::fmt::Write;

use super::{Conversion, Status};
use crate::format::Sig;

impl Conversion {
    /// The human-readable report of `softlub units` (and of Python's
    /// `softlub.units(...)` printed): the dimensionless parameters, the
    /// compliance of each wall law, the scales back to SI, the threshold and
    /// steady sliding in both units, the validity checks and the warnings.
    /// Numbers have five significant digits ([`Sig`]).
    pub fn table(&self) -> String {
        let conv = self;
        let p = conv.params();
        let s = conv.scales();
        let w = conv.wall();
        let i = conv.initial().state();
        let mut o = String::new();
        let _ = writeln!(o, "dimensionless parameters (section II)");
        let _ = writeln!(o, "  epsilon   {:>12}   delta0 / r", Sig(p.epsilon()));
        let _ = writeln!(o, "  xi        {:>12}   damping ratio", Sig(p.xi()));
        let _ = writeln!(
            o,
            "  kappa     {:>12}   compliance (elastic {}, factor {})",
            Sig(p.kappa()),
            Sig(w.kappa_elastic),
            Sig(w.kappa_factor)
        );
        let _ = writeln!(
            o,
            "  alpha     {:>12}   rad ({} deg)",
            Sig(p.alpha()),
            Sig(p.alpha().to_degrees())
        );
        let _ = writeln!(o, "scales");
        let _ = writeln!(
            o,
            "  c         {:>12}   m/s  sqrt(2 g r rho*/rho)",
            Sig(s.c)
        );
        let _ = writeln!(
            o,
            "  t_scale   {:>12}   s    r sqrt(2 eps) / c",
            Sig(s.t_scale)
        );
        let _ = writeln!(
            o,
            "  p_scale   {:>12}   Pa   eta c sqrt(2) / (r eps^1.5)",
            Sig(s.p_scale)
        );
        let _ = writeln!(
            o,
            "  lengths   gap {} m, tangential {} m, angle {} rad",
            Sig(s.gap),
            Sig(s.tangential),
            Sig(s.angle)
        );
        let _ = writeln!(
            o,
            "  speeds    gap {} m/s, tangential {} m/s, angular {} rad/s",
            Sig(s.gap_velocity),
            Sig(s.tangential_velocity),
            Sig(s.angular_velocity)
        );
        let _ = writeln!(
            o,
            "initial state   Delta = 1, Delta' = {}, X_G' = {}, Theta' = {}",
            Sig(i.delta_dot),
            Sig(i.x_g_dot),
            Sig(i.theta_dot)
        );
        let _ = writeln!(o, "wall regime     {}: {}", w.regime.name(), w.reason);
        if let Some(th) = conv.threshold() {
            let _ = writeln!(
                o,
                "threshold       U_c = {} -> u_c = {} m/s (tresh); Delta_c1 = {} ({} m){}",
                Sig(th.u_c),
                Sig(th.u_c_si),
                Sig(th.delta_c1),
                Sig(th.delta_c1_si),
                if th.applies {
                    ""
                } else {
                    ", > 1: the threshold argument does not apply"
                }
            );
        }
        if let Some(th) = conv.threshold() {
            let v = conv.physical().x_dot0;
            if v != 0.0 && th.u_c_si > 0.0 {
                let f = v.abs() / th.u_c_si;
                let _ = writeln!(
                    o,
                    "                initial speed {} m/s = {} u_c: {} the threshold",
                    Sig(v),
                    Sig(f),
                    if f > 1.0 { "above" } else { "below" }
                );
            }
        }
        if let Some(ss) = conv.steady_sliding() {
            let _ = writeln!(
                o,
                "steady sliding  U_inf = {} -> {} m/s (ssv); Delta_inf = {} -> {} m (ssh)",
                Sig(ss.u_inf),
                Sig(ss.u_inf_si),
                Sig(ss.delta_inf),
                Sig(ss.delta_inf_si)
            );
        }
        if let Some(wl) = conv.wall_laws() {
            let _ = writeln!(o, "wall laws (docs/wall-laws.md)");
            let _ = writeln!(
                o,
                "  thickness {:>12}   T = h_s / sqrt(2 r delta0); Poisson ratio {}",
                Sig(wl.thickness),
                Sig(wl.poisson)
            );
            let _ = writeln!(
                o,
                "  R         {:>12}   compressibility (lambda + 2 mu) T^2 / (3 mu)",
                Sig(wl.compressibility)
            );
            let _ = writeln!(
                o,
                "  kappa     {:>12}   winkler, kelvin-voigt",
                Sig(wl.kappa_winkler)
            );
            let _ = writeln!(
                o,
                "  kappa     {:>12}   incompressible",
                Sig(wl.kappa_incompressible)
            );
            if let Some(tau) = wl.tau {
                let _ = writeln!(
                    o,
                    "  tau       {:>12}   kelvin-voigt relaxation time",
                    Sig(tau)
                );
            }
            let _ = writeln!(o, "  applies   {:>12}   {}", wl.recommended, wl.reason);
        }
        let _ = writeln!(o, "validity checks (pass when value <= threshold)");
        for c in conv.checks() {
            let status = match c.status {
                Status::Pass => "pass",
                Status::Warn => "WARN",
            };
            let _ = writeln!(
                o,
                "  {:<26} {:>11} <= {:<6} {status}  {}",
                c.name,
                Sig(c.value),
                Sig(c.threshold),
                c.description
            );
        }
        if conv.warnings().is_empty() {
            let _ = writeln!(o, "warnings: none");
        } else {
            let _ = writeln!(o, "warnings:");
            for wmsg in conv.warnings() {
                let _ = writeln!(o, "  - {wmsg}");
            }
        }
        o
    }
}

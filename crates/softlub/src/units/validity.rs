//! Named validity checks of the asymptotic theory, each with its value and
//! threshold. They warn; they never refuse.
//!
//! A check passes when `value <= threshold`. Every "`<< 1`" of the paper is
//! given the threshold [`SMALL`] = 0.1.
//!
//! ## Reference
//! Salez & Mahadevan (2015): epsilon << 1 and kappa << 1 (section II),
//! thin layer `h_s << sqrt(r delta)` (footnote to Eq. (locel)), fluid vs
//! particle inertia (end of section III), lubrication kept in steady sliding
//! (end of section IV B), no flow inside a poroelastic wall `k h_s << delta^3`
//! and `1/beta >> mu` (section V), `Delta_c1 < 1` for the threshold (tresh).

use crate::closed_form;
use crate::params::Params;
use serde::Serialize;

/// Threshold used for every "`<< 1`".
pub const SMALL: f64 = 0.1;

/// Outcome of one check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// `value <= threshold`.
    Pass,
    /// `value > threshold`: the theory is stretched; results are indicative.
    Warn,
}

/// One named check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Stable identifier (`epsilon`, `thin_layer`, ...).
    pub name: &'static str,
    /// What is compared, as a formula.
    pub description: &'static str,
    /// The computed, dimensionless value.
    pub value: f64,
    /// The threshold; the check passes when `value <= threshold`.
    pub threshold: f64,
    /// Pass or warn.
    pub status: Status,
}

impl Check {
    /// Build a check; the status follows from `value <= threshold` (with a
    /// relative slack of 1e-9 so that e.g. `epsilon = 0.1` computed as
    /// `1e-3 / 1e-2` passes `<= 0.1`).
    pub fn new(name: &'static str, description: &'static str, value: f64, threshold: f64) -> Self {
        let status = if value <= threshold * (1.0 + 1e-9) {
            Status::Pass
        } else {
            Status::Warn
        };
        Self {
            name,
            description,
            value,
            threshold,
            status,
        }
    }

    /// The warning line for a failed check, `None` if it passed.
    pub fn warning(&self) -> Option<String> {
        match self.status {
            Status::Pass => None,
            Status::Warn => Some(format!(
                "{}: {} (value {:.3e} > threshold {})",
                self.name, self.description, self.value, self.threshold
            )),
        }
    }
}

/// Inputs of the validity checks (all dimensionless, already computed).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CheckInputs {
    /// The dimensionless parameters (kappa after the poroelastic factor).
    pub params: Params,
    /// `h_s / sqrt(r delta_0)`.
    pub thin_layer: f64,
    /// `Re eps`, `Re = rho_fluid sqrt(r delta_0) c / eta`.
    pub re_eps: f64,
    /// `rho_fluid / rho`.
    pub density_ratio: f64,
    /// Poisson ratio of the wall, if elastic.
    pub poisson: Option<f64>,
    /// `(k h_s / delta_0^3, sqrt(k) / h_s, beta mu, tau/tau_p)` for a poroelastic wall.
    pub poro: Option<(f64, f64, f64, f64)>,
}

/// Steady sliding (ssv), (ssh): `(U_inf, Delta_inf)`, when it exists.
pub(crate) fn steady_sliding(p: &Params) -> Option<(f64, f64)> {
    Some((closed_form::u_inf(p)?, closed_form::delta_inf(p)?))
}

/// The largest critical height (crit), `Delta_c1 = (15 kappa xi / 8)^(2/7)`.
pub(crate) fn delta_c1(p: &Params) -> f64 {
    closed_form::paper_critical_heights(p).delta_c1
}

pub(crate) fn checks(i: &CheckInputs) -> Vec<Check> {
    let p = &i.params;
    let mut v = vec![
        Check::new(
            "epsilon",
            "lubrication gap epsilon = delta0 / r << 1",
            p.epsilon(),
            SMALL,
        ),
        Check::new(
            "kappa",
            "small wall deflection, kappa << 1",
            p.kappa(),
            SMALL,
        ),
        Check::new(
            "thin_layer",
            "thin local wall h_s / sqrt(r delta0) << 1 (locel)",
            i.thin_layer,
            SMALL,
        ),
        Check::new(
            "fluid_inertia",
            "fluid inertia Re eps << 1, Re = rho_fluid sqrt(r delta0) c / eta",
            i.re_eps,
            SMALL,
        ),
        Check::new(
            "particle_vs_fluid_inertia",
            "fluid inertia over particle inertia (rho_fluid / rho) eps^(3/2) << 1",
            i.density_ratio * p.epsilon().powf(1.5),
            SMALL,
        ),
    ];
    if p.kappa() > 0.0 {
        v.push(Check::new(
            "effective_mass",
            "positive normal effective mass at start, Delta_c1 = (15 kappa xi / 8)^(2/7) < 1 \
             (crit); also assumed by the threshold (tresh)",
            delta_c1(p),
            1.0,
        ));
    }
    if let Some((u_inf, d_inf)) = steady_sliding(p) {
        v.push(Check::new(
            "steady_sliding_mass",
            "steady sliding height above the critical one, Delta_c1 / Delta_inf < 1 (below \
             Delta_c1 the normal effective mass is negative and (tdirect) cannot settle there)",
            delta_c1(p) / d_inf,
            1.0,
        ));
        let bound = closed_form::u_inf_lubrication_bound(p).unwrap_or(f64::INFINITY);
        v.push(Check::new(
            "lubrication_loss",
            "steady sliding keeps the lubrication gap, U_inf / sqrt(cos alpha / (kappa xi \
             eps^(7/2))) < 1 (section IV B)",
            u_inf / bound,
            1.0,
        ));
    }
    if let Some(nu) = i.poisson {
        v.push(Check::new(
            "compressible_wall",
            "compressible wall, Poisson ratio nu <= 0.45 (locel needs finite 2 mu + lambda)",
            nu,
            super::physical::NEARLY_INCOMPRESSIBLE_POISSON,
        ));
    }
    if let Some((no_flow, pore, beta_mu, ratio)) = i.poro {
        v.push(Check::new(
            "no_flow_in_wall",
            "no flow inside the wall, k h_s / delta0^3 << 1 (section V)",
            no_flow,
            SMALL,
        ));
        v.push(Check::new(
            "pore_size",
            "pores small beside the wall, sqrt(k) / h_s << 1 (section V)",
            pore,
            SMALL,
        ));
        v.push(Check::new(
            "matrix_bulk_modulus",
            "stiff matrix, beta mu << 1 (1/beta >> mu, section V)",
            beta_mu,
            SMALL,
        ));
        v.push(Check::new(
            "poro_time_separation",
            "one poroelastic limit holds, min(tau/tau_p, tau_p/tau) <= 1/10 (section V)",
            ratio.min(1.0 / ratio),
            1.0 / super::poroelastic::AMBIGUITY_FACTOR,
        ));
    }
    v
}

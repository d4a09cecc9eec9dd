//! Every closed-form result of the paper, and the true singular heights.
//!
//! All functions take validated [`Params`]; none returns NaN: where a formula
//! does not apply (e.g. a horizontal wall has no terminal sliding state) the
//! result is `None`.
//!
//! The functions are the paper's (the Winkler wall); each `*_on` form takes
//! the wall's coefficients ([`Coefficients::on_wall`]) and gives the same
//! result for the thin incompressible layer (docs/wall-laws.md), whose
//! O(kappa) terms are one power of `Delta` steeper (`q = 9/2` for `7/2`).

use crate::format::Num;
use crate::geometry::{Coefficients, CYLINDER};
use crate::model::SingularHeight;
use crate::params::Params;
use crate::solve::Block;
use serde::Serialize;

/// Sliding height for sliding speed `u`, Eq. (splan):
/// `Delta_eq = 2^(-4/7) (kappa xi u^2 / cos(alpha))^(2/7)`.
///
/// `None` for a vertical wall (cos alpha = 0) or a rigid wall (kappa = 0).
pub fn delta_eq(p: &Params, u: f64) -> Option<f64> {
    delta_eq_on(&CYLINDER, p, u)
}

/// [`delta_eq`] on the wall `g`: `(N kappa xi u^2 / cos(alpha))^(1/q)`.
pub fn delta_eq_on(g: &Coefficients, p: &Params, u: f64) -> Option<f64> {
    let c = p.alpha().cos();
    if c <= 1e-15 || p.kappa() == 0.0 || !u.is_finite() {
        return None;
    }
    // The soft lift N kappa xi u^2 / Delta^q balances the weight cos(alpha).
    Some((g.normal_lift * p.kappa() * p.xi() * u * u / c).powf(1.0 / g.q()))
}

/// Threshold sliding speed of the sedimentation–sliding transition, Eq. (tresh):
/// `U_c = sqrt(15/2) sqrt(cos(alpha))`.
pub fn u_c(p: &Params) -> f64 {
    u_c_at_angle(p.alpha())
}

/// Eq. (tresh) as a function of the incline angle alone (radians): U_c does
/// not depend on xi, kappa or eps. Zero for `alpha >= pi/2` (no normal
/// weight, no sedimentation to escape).
pub fn u_c_at_angle(alpha: f64) -> f64 {
    u_c_on(&CYLINDER, alpha)
}

/// [`u_c_at_angle`] on the wall `g`: `sqrt(Mz cos(alpha) / N)`
/// (`sqrt(7 cos(alpha) / 5)` on the incompressible layer).
pub fn u_c_on(g: &Coefficients, alpha: f64) -> f64 {
    // Delta_eq(U_c) = Delta_c1: N U_c^2 / cos(alpha) = Mz.
    (g.normal_mass / g.normal_lift).sqrt() * alpha.cos().max(0.0).sqrt()
}

/// Effective normal mass of Eq. (tdirect),
/// `m_z(Delta) = 1 - (15/8) kappa xi / Delta^(7/2)`: the normal block of the
/// mass matrix, zero at [`delta_c1`].
pub fn m_z(p: &Params, delta: f64) -> f64 {
    crate::model::asymptotic_m_z(p, delta)
}

/// The paper's first critical height, Eq. (crit): `Delta_c1 = (15 kappa xi / 8)^(2/7)`,
/// the zero of [`m_z`]. Zero for a rigid wall.
pub fn delta_c1(p: &Params) -> f64 {
    delta_c1_on(&CYLINDER, p)
}

/// [`delta_c1`] on the wall `g`: `(Mz kappa xi)^(1/q)`.
pub fn delta_c1_on(g: &Coefficients, p: &Params) -> f64 {
    (g.normal_mass * p.kappa() * p.xi()).powf(1.0 / g.q())
}

/// The normal equation of (tdirect) linearised about a sliding height `Delta`
/// at fixed sliding speed: `m_z delta'' + (xi / Delta^(3/2)) delta' + (7 cos(alpha) / (2 Delta)) delta = 0`
/// (stiffness from the balance of the lift ∝ Delta^(-7/2) with gravity).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NormalMode {
    /// Mass `m_z(Delta)` (negative below [`delta_c1`]).
    pub mass: f64,
    /// Damping `xi / Delta^(3/2)`.
    pub damping: f64,
    /// Stiffness `7 cos(alpha) / (2 Delta)`.
    pub stiffness: f64,
}

/// The linearised normal mode at height `delta` (see [`NormalMode`]).
pub fn normal_mode(p: &Params, delta: f64) -> NormalMode {
    normal_mode_on(&CYLINDER, p, delta)
}

/// [`normal_mode`] on the wall `g`: mass `1 - Mz kappa xi / Delta^q`,
/// stiffness `q cos(alpha) / Delta` (the lift falls like `Delta^(-q)`).
pub fn normal_mode_on(g: &Coefficients, p: &Params, delta: f64) -> NormalMode {
    let mass = if g == &CYLINDER {
        m_z(p, delta)
    } else {
        1.0 - g.normal_mass * p.kappa() * p.xi() / delta.powf(g.q())
    };
    NormalMode {
        mass,
        damping: p.xi() / delta.powf(1.5),
        stiffness: g.q() * p.alpha().cos() / delta,
    }
}

impl NormalMode {
    /// Real roots `(lambda_-, lambda_+)` of `m lambda^2 + b lambda + k = 0`,
    /// ascending; `None` when they are complex (an oscillation) or `m = 0`.
    /// With `m < 0 < k` one root is positive: a saddle.
    pub fn real_roots(&self) -> Option<(f64, f64)> {
        let (m, b, k) = (self.mass, self.damping, self.stiffness);
        let disc = b * b - 4.0 * m * k;
        if disc < 0.0 || m == 0.0 {
            return None;
        }
        let r1 = (-b - disc.sqrt()) / (2.0 * m);
        let r2 = (-b + disc.sqrt()) / (2.0 * m);
        Some((r1.min(r2), r1.max(r2)))
    }

    /// Decay time of the oscillation amplitude, `2 m / b` (the envelope of an
    /// underdamped mode decays as `exp(-b T / (2 m))`).
    pub fn amplitude_decay_time(&self) -> f64 {
        2.0 * self.mass / self.damping
    }

    /// Period `2 pi / sqrt(k/m - (b/2m)^2)` of the damped oscillation;
    /// `None` when the mode is overdamped or the mass is not positive.
    pub fn period(&self) -> Option<f64> {
        if self.mass <= 0.0 {
            return None;
        }
        let gamma = self.damping / (2.0 * self.mass);
        let wsq = self.stiffness / self.mass - gamma * gamma;
        (wsq > 0.0).then(|| 2.0 * std::f64::consts::PI / wsq.sqrt())
    }
}

/// Terminal sliding speed, Eq. (ssv):
/// `U_inf = 3^(7/5) / 2^(5/2) kappa^(1/5) sin^(7/5)(alpha) / (xi^(6/5) eps^(7/10) cos^(1/5)(alpha))`.
///
/// `None` when there is no steady sliding state (alpha = 0, alpha = pi/2, or kappa = 0).
pub fn u_inf(p: &Params) -> Option<f64> {
    steady_sliding_on(&CYLINDER, p).map(|(u, _)| u)
}

/// Terminal sliding height, Eq. (ssh):
/// `Delta_inf = 3^(4/5)/4 kappa^(2/5) sin^(4/5)(alpha) / (xi^(2/5) eps^(2/5) cos^(2/5)(alpha))`.
pub fn delta_inf(p: &Params) -> Option<f64> {
    steady_sliding_on(&CYLINDER, p).map(|(_, d)| d)
}

/// The steady sliding state `(U_inf, Delta_inf)` of Eq. (tdirect) without
/// spin: the drag `T eps xi U / sqrt(Delta)` balances the drive
/// `sqrt(eps/2) sin(alpha)`, so `U = A sqrt(Delta)`, and the soft lift
/// `N kappa xi U^2 / Delta^(7/2)` balances the weight `cos(alpha)`, so
/// `Delta^(q-1) = N kappa xi A^2 / cos(alpha)` (coefficients of the wall
/// `g`: for the paper's cylinder Eqs. (ssv) and (ssh), for the incompressible
/// layer `Delta_inf^(7/2) = 135 kappa sin^2(alpha) / (64 eps xi cos(alpha))`).
pub fn steady_sliding_on(g: &Coefficients, p: &Params) -> Option<(f64, f64)> {
    let (s, c) = p.alpha().sin_cos();
    if s <= 0.0 || c <= 1e-15 || p.kappa() == 0.0 {
        return None;
    }
    let (k, xi, eps) = (p.kappa(), p.xi(), p.epsilon());
    let a = (eps / 2.0).sqrt() * s / (g.sliding_drag * eps * xi);
    let d = (g.normal_lift * k * xi * a * a / c).powf(1.0 / (g.q() - 1.0));
    Some((a * d.sqrt(), d))
}

/// Upper bound on `U_inf` for the lubrication approximation to hold
/// (section IV B): `sqrt(cos(alpha) / (kappa xi eps^(7/2)))`.
pub fn u_inf_lubrication_bound(p: &Params) -> Option<f64> {
    if p.kappa() == 0.0 {
        return None;
    }
    Some((p.alpha().cos() / (p.kappa() * p.xi() * p.epsilon().powf(3.5))).sqrt())
}

/// The zeros of det M = m_z (1 - 3a) (docs/theory.md §3), highest first:
/// normal block `Delta_c1 = (15 kappa xi / 8)^(2/7)`, tangential block
/// `Delta_t = (kappa eps xi / 4)^(2/5)`. Empty for kappa = 0.
pub fn singular_heights(p: &Params) -> Vec<SingularHeight> {
    singular_heights_on(&CYLINDER, p)
}

/// [`singular_heights`] on the wall `g`: `(Mz kappa xi)^(1/q)` and
/// `(3 Ma kappa eps xi)^(1/(q-1))`.
pub fn singular_heights_on(g: &Coefficients, p: &Params) -> Vec<SingularHeight> {
    if p.kappa() == 0.0 {
        return Vec::new();
    }
    let mut v = vec![
        SingularHeight {
            block: Block::Normal,
            height: delta_c1_on(g, p),
        },
        SingularHeight {
            block: Block::Tangential,
            // 1 - 3a = 0.
            height: (3.0 * g.tangential_mass * p.kappa() * p.epsilon() * p.xi())
                .powf(1.0 / (g.q() - 1.0)),
        },
    ];
    v.sort_by(|a, b| b.height.total_cmp(&a.height));
    v
}

/// The paper's critical heights, Eq. (crit). `Delta_c1` is a zero of det M;
/// `Delta_c2` and `Delta_c3` are the zeros of the tangential block's diagonal
/// entries (a = 1 and 2a = 1), not of its determinant (docs/theory.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PaperCriticalHeights {
    /// `(15 kappa xi / 8)^(2/7)`.
    pub delta_c1: f64,
    /// `(eps kappa xi / 12)^(2/5)`.
    pub delta_c2: f64,
    /// `(eps kappa xi / 6)^(2/5)`.
    pub delta_c3: f64,
}

/// Eq. (crit) as printed.
pub fn paper_critical_heights(p: &Params) -> PaperCriticalHeights {
    paper_critical_heights_on(&CYLINDER, p)
}

/// The heights of Eq. (crit) on the wall `g`: the zero of `m_z` and the
/// zeros of the tangential block's diagonal entries, `(Ma kappa eps xi)^(1/(q-1))`
/// and `(2 Ma kappa eps xi)^(1/(q-1))`.
pub fn paper_critical_heights_on(g: &Coefficients, p: &Params) -> PaperCriticalHeights {
    let (k, xi, e) = (p.kappa(), p.xi(), p.epsilon());
    let x = 1.0 / (g.q() - 1.0);
    PaperCriticalHeights {
        delta_c1: delta_c1_on(g, p),
        delta_c2: (g.tangential_mass * e * k * xi).powf(x),
        delta_c3: (2.0 * g.tangential_mass * e * k * xi).powf(x),
    }
}

/// Decay time of the oscillations about the sliding height (section IV A):
/// `Delta_eq^(3/2) / xi`.
pub fn decay_time(p: &Params, delta_eq: f64) -> f64 {
    delta_eq.powf(1.5) / p.xi()
}

/// Period of the oscillations about the sliding height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OscillationPeriod {
    /// The scaling estimate of section II, frequency `sqrt(cos(alpha)/Delta_eq)`
    /// in the paper's time unit: `2 pi sqrt(Delta_eq / cos(alpha))`.
    pub scaling: f64,
    /// Linearisation of the normal equation of (tdirect) about `Delta_eq` at
    /// fixed sliding speed: stiffness `7 cos(alpha) / (2 Delta_eq)`, mass
    /// `m_z(Delta_eq)`, damping `xi / Delta_eq^(3/2)`. `None` when that mode is
    /// overdamped or the effective mass is not positive.
    pub linear: Option<f64>,
}

/// Oscillation period estimates at sliding height `delta_eq`.
pub fn oscillation_period(p: &Params, delta_eq: f64) -> OscillationPeriod {
    oscillation_period_on(&CYLINDER, p, delta_eq)
}

/// [`oscillation_period`] on the wall `g` (its normal mode, [`normal_mode_on`]).
pub fn oscillation_period_on(g: &Coefficients, p: &Params, delta_eq: f64) -> OscillationPeriod {
    let c = p.alpha().cos();
    let scaling = 2.0 * std::f64::consts::PI * (delta_eq / c).sqrt();
    OscillationPeriod {
        scaling,
        linear: normal_mode_on(g, p, delta_eq).period(),
    }
}

/// All closed forms for one parameter set and sliding speed, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Predictions {
    /// Eq. (splan) at the given sliding speed.
    pub delta_eq: Option<f64>,
    /// The sliding speed used for `delta_eq`.
    pub sliding_speed: f64,
    /// Eq. (tresh).
    pub u_c: f64,
    /// Eq. (ssv).
    pub u_inf: Option<f64>,
    /// Eq. (ssh).
    pub delta_inf: Option<f64>,
    /// `Delta_eq^(3/2)/xi` (section IV A).
    pub decay_time: Option<f64>,
    /// Oscillation period estimates at `delta_eq`.
    pub oscillation_period: Option<OscillationPeriod>,
    /// Zeros of det M.
    pub singular_heights: Vec<SingularHeight>,
    /// Eq. (crit) as printed.
    pub paper_critical_heights: PaperCriticalHeights,
    /// Section IV B bound on `U_inf` for lubrication to hold.
    pub u_inf_lubrication_bound: Option<f64>,
    /// The wall's coefficients the forms were evaluated with.
    #[serde(skip)]
    pub wall: &'static Coefficients,
}

impl Predictions {
    /// Evaluate every closed form; `sliding_speed` is used for Eq. (splan).
    pub fn new(p: &Params, sliding_speed: f64) -> Self {
        Self::on(&CYLINDER, p, sliding_speed)
    }

    /// Every closed form on the wall `g` ([`Coefficients::on_wall`]).
    pub fn on(g: &'static Coefficients, p: &Params, sliding_speed: f64) -> Self {
        let de = delta_eq_on(g, p, sliding_speed);
        let steady = steady_sliding_on(g, p);
        Self {
            delta_eq: de,
            sliding_speed,
            u_c: u_c_on(g, p.alpha()),
            u_inf: steady.map(|(u, _)| u),
            delta_inf: steady.map(|(_, d)| d),
            decay_time: de.map(|d| decay_time(p, d)),
            oscillation_period: de.map(|d| oscillation_period_on(g, p, d)),
            singular_heights: singular_heights_on(g, p),
            paper_critical_heights: paper_critical_heights_on(g, p),
            u_inf_lubrication_bound: u_inf_lubrication_bound(p),
            wall: g,
        }
    }

    /// Every prediction as a row: its `predict --json` key, its value
    /// (`None` where the formula does not apply) and what it is, with the
    /// paper's equation label. The order is the one `softlub predict` prints.
    pub fn entries(&self) -> Vec<Entry> {
        let height = |b: Block| {
            self.singular_heights
                .iter()
                .find(|s| s.block == b)
                .map(|s| s.height)
        };
        let pc = &self.paper_critical_heights;
        let u = self.sliding_speed;
        let row = |key, value, what: String| Entry { key, value, what };
        let mut rows = vec![
            row(
                "sliding_speed",
                Some(u),
                "X_G'(0), the speed used for Delta_eq".into(),
            ),
            row(
                "delta_eq",
                self.delta_eq,
                format!("sliding height at X_G' = {}, Eq. (splan)", Num(u)),
            ),
            row(
                "u_c",
                Some(self.u_c),
                "threshold speed of the sedimentation-sliding transition, Eq. (tresh)".into(),
            ),
            row(
                "u_inf",
                self.u_inf,
                "terminal sliding speed, Eq. (ssv)".into(),
            ),
            row(
                "delta_inf",
                self.delta_inf,
                "terminal sliding height, Eq. (ssh)".into(),
            ),
            row(
                "decay_time",
                self.decay_time,
                "oscillation decay time Delta_eq^(3/2)/xi (section IV A)".into(),
            ),
            row(
                "oscillation_period_scaling",
                self.oscillation_period.map(|o| o.scaling),
                "period 2 pi sqrt(Delta_eq/cos alpha) (section II)".into(),
            ),
            row(
                "oscillation_period_linear",
                self.oscillation_period.and_then(|o| o.linear),
                "period of the linearised normal mode at Delta_eq".into(),
            ),
            row(
                "singular_height_normal",
                height(Block::Normal),
                "zero of m_z (det M = 0), Delta_c1".into(),
            ),
            row(
                "singular_height_tangential",
                height(Block::Tangential),
                "zero of 1 - 3a (det M = 0), (kappa eps xi/4)^(2/5)".into(),
            ),
            row("delta_c1", Some(pc.delta_c1), "paper's Eq. (crit)".into()),
            row(
                "delta_c2",
                Some(pc.delta_c2),
                "paper's Eq. (crit): zero of 1 - a only".into(),
            ),
            row(
                "delta_c3",
                Some(pc.delta_c3),
                "paper's Eq. (crit): zero of 1 - 2a only".into(),
            ),
            row(
                "u_inf_lubrication_bound",
                self.u_inf_lubrication_bound,
                "largest U_inf for which lubrication holds (section IV B)".into(),
            ),
        ];
        if self.wall != &CYLINDER {
            // the same balances on another wall: not the paper's printed forms
            for r in &mut rows {
                if r.what.contains("Eq. (") || r.key == "singular_height_tangential" {
                    r.what = format!(
                        "{} (on this wall)",
                        r.what.replace(", (kappa eps xi/4)^(2/5)", "")
                    );
                }
            }
        }
        rows
    }
}

/// One row of [`Predictions::entries`].
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The key of `predict --json`.
    pub key: &'static str,
    /// The value, or `None` where the formula does not apply.
    pub value: Option<f64>,
    /// What it is, with the paper's equation label.
    pub what: String,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Preset;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Fig. 2: Delta_eq ≈ 0.74 (text after Eq. splan) and decay time ≈ 6.4.
    #[test]
    fn fig2_sliding_height_and_decay_time() {
        let c = Preset::Fig2.case();
        let de = delta_eq(&c.params, 10.0).unwrap();
        // Printed to 2 digits: 0.74 within half a unit of the last digit.
        assert!((de - 0.74).abs() < 0.005, "{de}");
        // Independent evaluation: 2^(-4/7) * (0.1*0.1*100/cos(pi/4))^(2/7).
        let hand = 2f64.powf(-4.0 / 7.0) * (1.0 / std::f64::consts::FRAC_1_SQRT_2).powf(2.0 / 7.0);
        assert!(rel(de, hand) < 1e-14);
        let tau = decay_time(&c.params, de);
        assert!((tau - 6.4).abs() < 0.05, "{tau}");
    }

    /// Fig. 5 and Fig. 7 captions: U_c ≈ 2.30, U_inf ≈ 1.72, Delta_inf ≈ 0.524.
    #[test]
    fn fig7_terminal_state_and_threshold() {
        let p = Preset::Fig7.case().params;
        assert!((u_c(&p) - 2.30).abs() < 0.005, "{}", u_c(&p));
        assert!((u_inf(&p).unwrap() - 1.72).abs() < 0.005);
        assert!((delta_inf(&p).unwrap() - 0.524).abs() < 0.0005);
    }

    /// (Delta_inf, U_inf) satisfy both balances they were derived from:
    /// Eq. (splan) at U_inf, and tangential damping = gravity.
    #[test]
    fn terminal_state_is_consistent_with_its_derivation() {
        let p = Params::new(0.6, 0.7, 0.03, 0.05).unwrap();
        let (u, d) = (u_inf(&p).unwrap(), delta_inf(&p).unwrap());
        assert!(rel(delta_eq(&p, u).unwrap(), d) < 1e-12);
        let lhs = 2.0 * p.epsilon() * p.xi() / 3.0 * u / d.sqrt();
        assert!(rel(lhs, (p.epsilon() / 2.0).sqrt() * p.alpha().sin()) < 1e-12);
    }

    /// Evaluated from the geometric coefficients of [`CYLINDER`], the closed
    /// forms equal the paper's printed Eqs. (splan), (tresh), (ssv), (ssh) and
    /// (crit) to rounding, over a spread of parameters.
    #[test]
    fn coefficient_forms_equal_the_papers_printed_equations() {
        for (alpha, xi, kappa, eps, u) in [
            (0.3, 1.0, 0.1, 0.1, 1.0),
            (std::f64::consts::FRAC_PI_4, 0.2, 0.05, 0.02, 2.5),
            (1.3, 3.0, 0.7, 0.4, 0.3),
            (0.05, 0.01, 1e-4, 0.9, 7.0),
        ] {
            let p = Params::new(alpha, xi, kappa, eps).unwrap();
            let (s, c) = alpha.sin_cos();
            let splan = 2f64.powf(-4.0 / 7.0) * (kappa * xi * u * u / c).powf(2.0 / 7.0);
            assert!(rel(delta_eq(&p, u).unwrap(), splan) < 1e-14);
            assert!(rel(u_c(&p), (7.5 * c).sqrt()) < 1e-15);
            let ssv = 3f64.powf(1.4) / 2f64.powf(2.5) * kappa.powf(0.2) * s.powf(1.4)
                / (xi.powf(1.2) * eps.powf(0.7) * c.powf(0.2));
            assert!(rel(u_inf(&p).unwrap(), ssv) < 1e-14);
            let ssh = 3f64.powf(0.8) / 4.0 * kappa.powf(0.4) * s.powf(0.8)
                / (xi.powf(0.4) * eps.powf(0.4) * c.powf(0.4));
            assert!(rel(delta_inf(&p).unwrap(), ssh) < 1e-14);
            let pc = paper_critical_heights(&p);
            assert!(rel(pc.delta_c1, (15.0 * kappa * xi / 8.0).powf(2.0 / 7.0)) < 1e-15);
            assert!(rel(pc.delta_c2, (eps * kappa * xi / 12.0).powf(0.4)) < 1e-15);
            assert!(rel(pc.delta_c3, (eps * kappa * xi / 6.0).powf(0.4)) < 1e-15);
        }
    }

    /// The singular heights are zeros of m_z and 1 - 3a; the paper's c2, c3 are not.
    #[test]
    fn singular_heights_are_zeros_of_det_m() {
        let p = Preset::Fig3.case().params;
        let h = singular_heights(&p);
        let m = crate::model::Asymptotic::new(p);
        for s in &h {
            let v = match s.block {
                Block::Normal => m.m_z(s.height),
                Block::Tangential => 1.0 - 3.0 * m.a(s.height),
            };
            assert!(v.abs() < 1e-12, "{s:?} {v}");
        }
        let pc = paper_critical_heights(&p);
        assert!((pc.delta_c1 - h[0].height).abs() < 1e-15);
        // Fig. 3: Delta_c1 = 1.875^(2/7) ≈ 1.197 > 1 (docs/theory.md §6).
        assert!((pc.delta_c1 - 1.875f64.powf(2.0 / 7.0)).abs() < 1e-14);
        assert!(pc.delta_c1 > 1.19 && pc.delta_c1 < 1.2);
        for d in [pc.delta_c2, pc.delta_c3] {
            assert!((1.0 - 3.0 * m.a(d)).abs() > 0.5);
        }
    }

    /// U_c is where Delta_eq(U_c) = Delta_c1 at any xi, kappa (the paper's derivation).
    #[test]
    fn threshold_balances_sliding_and_singular_heights() {
        let p = Params::new(0.9, 0.4, 0.2, 0.1).unwrap();
        let dc1 = paper_critical_heights(&p).delta_c1;
        assert!(rel(delta_eq(&p, u_c(&p)).unwrap(), dc1) < 1e-12);
    }

    /// Fig. 7: at Delta_inf the effective mass is negative and the linearised
    /// normal mode is a saddle: one positive, one negative root, each a root
    /// of the characteristic polynomial. The estimate xi/(|m_z| Delta^(3/2))
    /// neglects the stiffness and is a lower bound of the positive root.
    #[test]
    fn fig7_steady_state_is_a_saddle() {
        let p = Preset::Fig7.case().params;
        let d = delta_inf(&p).unwrap();
        let nm = normal_mode(&p, d);
        assert!(nm.mass < 0.0);
        let (lm, lp) = nm.real_roots().unwrap();
        assert!(lm < 0.0 && lp > 0.0);
        for l in [lm, lp] {
            let r = nm.mass * l * l + nm.damping * l + nm.stiffness;
            assert!(r.abs() < 1e-12 * (nm.damping * l).abs(), "{r}");
        }
        let est = nm.damping / nm.mass.abs();
        assert!(lp > est && lp < 1.5 * est, "{lp} vs {est}");
    }

    /// A lightly damped mode (Fig. 2 at Delta_eq): complex roots, a period
    /// and an envelope time that agree with the closed form of a damped
    /// oscillator, m = 1 - 15 kappa xi / (8 Delta^3.5) evaluated by hand.
    #[test]
    fn fig2_mode_is_an_underdamped_oscillator() {
        let p = Preset::Fig2.case().params;
        let d = delta_eq(&p, 10.0).unwrap();
        let nm = normal_mode(&p, d);
        let m = 1.0 - 15.0 * 0.1 * 0.1 / (8.0 * d.powf(3.5));
        assert!(rel(nm.mass, m) < 1e-14);
        assert!(nm.real_roots().is_none());
        let w = (nm.stiffness / m - (nm.damping / (2.0 * m)).powi(2)).sqrt();
        assert!(rel(nm.period().unwrap(), 2.0 * std::f64::consts::PI / w) < 1e-14);
        assert!(rel(nm.amplitude_decay_time(), 2.0 * m * d.powf(1.5) / 0.1) < 1e-14);
        assert_eq!(oscillation_period(&p, d).linear, nm.period());
    }

    /// Eq. (tresh) through the angle alone equals the Params form; m_z vanishes at Delta_c1.
    #[test]
    fn threshold_and_mass_single_definitions() {
        let p = Params::new(0.3, 2.0, 0.05, 0.1).unwrap();
        assert_eq!(u_c(&p), u_c_at_angle(0.3));
        assert!((u_c_at_angle(std::f64::consts::FRAC_PI_3) - (7.5f64 * 0.5).sqrt()).abs() < 1e-15);
        assert_eq!(u_c_at_angle(2.0), 0.0);
        assert!(m_z(&p, delta_c1(&p)).abs() < 1e-14);
    }

    #[test]
    fn no_terminal_state_on_horizontal_or_rigid_walls() {
        let p = Preset::Fig3.case().params;
        assert!(u_inf(&p).is_none() && delta_inf(&p).is_none());
        let r = Preset::Fig4Rigid.case().params;
        assert!(delta_eq(&r, 1.0).is_none() && singular_heights(&r).is_empty());
    }
}

//! The scales of section II, and conversion of states between dimensionless
//! and SI form.
//!
//! ## Reference
//! Salez & Mahadevan (2015), section II: `z = Z r eps`, `delta = Delta r eps`,
//! `x = X r sqrt(2 eps)`, `theta = Theta sqrt(2 eps)`, `t = T r sqrt(2 eps) / c`,
//! `u = U c`, `p = P eta c sqrt(2) / (r eps^(3/2))`, `c = sqrt(2 g r rho* / rho)`.
//! The velocity scales follow by dividing each length scale by the time scale:
//! `d delta/dt = c sqrt(eps/2) Delta'`, `d x_G/dt = c X_G'`,
//! `d theta/dt = (c / r) Theta'` (the surface speed `r d theta/dt` scales
//! with `c`, like `d x_G/dt`, as the combination `X_G' + Theta'` of (eqgen3)
//! requires).

use crate::params::State;
use serde::Serialize;

/// Column names of an SI trajectory, in the order of [`SiState::to_array`].
pub const SI_COLUMNS: [&str; 7] = [
    "t_s",
    "delta_m",
    "x_g_m",
    "theta_rad",
    "delta_dot_m_per_s",
    "x_g_dot_m_per_s",
    "theta_dot_rad_per_s",
];

/// Column names of a dimensionless trajectory, in the order of
/// `[T, State::to_array()]`, for the same table written without units.
pub const DIMENSIONLESS_COLUMNS: [&str; 7] = [
    "t",
    "delta",
    "x_g",
    "theta",
    "delta_dot",
    "x_g_dot",
    "theta_dot",
];

/// Conversion scales between dimensionless and SI quantities (section II).
///
/// Each field is the SI value of one dimensionless unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scales {
    /// Free-fall velocity `c = sqrt(2 g r rho* / rho)`, m/s. Also the scale of
    /// fluid and tangential velocities (`u = U c`, `d x_G/dt = c X_G'`).
    pub c: f64,
    /// Time scale `r sqrt(2 eps) / c`, s.
    pub t_scale: f64,
    /// Pressure scale `eta c sqrt(2) / (r eps^(3/2))`, Pa.
    pub p_scale: f64,
    /// Gap (normal) length scale `r eps = delta_0`, m.
    pub gap: f64,
    /// Tangential length scale `r sqrt(2 eps)`, m.
    pub tangential: f64,
    /// Angle scale `sqrt(2 eps)`, rad.
    pub angle: f64,
    /// Normal velocity scale `c sqrt(eps / 2)` (= gap / t_scale), m/s.
    pub gap_velocity: f64,
    /// Tangential velocity scale `c` (= tangential / t_scale), m/s.
    pub tangential_velocity: f64,
    /// Angular velocity scale `c / r` (= angle / t_scale), rad/s.
    pub angular_velocity: f64,
    /// Force per unit length scale of the drags (3drag): `d = 2 c eta D / eps`,
    /// N/m (section III, "in real variables").
    pub force_per_length: f64,
}

impl Scales {
    /// Scales from the radius `r` (m), `epsilon`, `c` (m/s) and viscosity `eta` (Pa s).
    pub fn new(r: f64, epsilon: f64, c: f64, eta: f64) -> Self {
        let s2e = (2.0 * epsilon).sqrt();
        let t_scale = r * s2e / c;
        Self {
            c,
            t_scale,
            p_scale: eta * c * std::f64::consts::SQRT_2 / (r * epsilon.powf(1.5)),
            gap: r * epsilon,
            tangential: r * s2e,
            angle: s2e,
            gap_velocity: c * (epsilon / 2.0).sqrt(),
            tangential_velocity: c,
            angular_velocity: c / r,
            force_per_length: 2.0 * c * eta / epsilon,
        }
    }

    /// Dimensionless time `T` to seconds.
    pub fn time_to_si(&self, t: f64) -> f64 {
        t * self.t_scale
    }

    /// Seconds to dimensionless time `T` (e.g. for an end time given in s).
    pub fn time_from_si(&self, t_s: f64) -> f64 {
        t_s / self.t_scale
    }

    /// A dimensionless state at time `T` in SI units.
    pub fn state_to_si(&self, t: f64, s: &State) -> SiState {
        SiState {
            t_s: self.time_to_si(t),
            delta_m: s.delta * self.gap,
            x_g_m: s.x_g * self.tangential,
            theta_rad: s.theta * self.angle,
            delta_dot_m_per_s: s.delta_dot * self.gap_velocity,
            x_g_dot_m_per_s: s.x_g_dot * self.tangential_velocity,
            theta_dot_rad_per_s: s.theta_dot * self.angular_velocity,
        }
    }

    /// Inverse of [`Scales::state_to_si`]: `(T, State)`.
    pub fn state_from_si(&self, si: &SiState) -> (f64, State) {
        (
            self.time_from_si(si.t_s),
            State {
                delta: si.delta_m / self.gap,
                x_g: si.x_g_m / self.tangential,
                theta: si.theta_rad / self.angle,
                delta_dot: si.delta_dot_m_per_s / self.gap_velocity,
                x_g_dot: si.x_g_dot_m_per_s / self.tangential_velocity,
                theta_dot: si.theta_dot_rad_per_s / self.angular_velocity,
            },
        )
    }
}

/// A state of the cylinder in SI units; field names are the column names
/// [`SI_COLUMNS`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct SiState {
    /// Time, s.
    pub t_s: f64,
    /// Gap `delta` between cylinder and undeformed wall, m.
    pub delta_m: f64,
    /// Tangential position of the axis `x_G`, m.
    pub x_g_m: f64,
    /// Rotation angle `theta`, rad.
    pub theta_rad: f64,
    /// `d delta / dt`, m/s.
    pub delta_dot_m_per_s: f64,
    /// `d x_G / dt`, m/s.
    pub x_g_dot_m_per_s: f64,
    /// `d theta / dt`, rad/s.
    pub theta_dot_rad_per_s: f64,
}

impl SiState {
    /// Values in the order of [`SI_COLUMNS`].
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.t_s,
            self.delta_m,
            self.x_g_m,
            self.theta_rad,
            self.delta_dot_m_per_s,
            self.x_g_dot_m_per_s,
            self.theta_dot_rad_per_s,
        ]
    }
}

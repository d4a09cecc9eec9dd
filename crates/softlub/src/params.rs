//! Dimensionless control parameters, initial conditions and the paper's presets.
//!
//! ## Reference
//! Salez & Mahadevan (2015), section II: `alpha` is the incline angle, `xi` the
//! ratio of free-fall time to lubrication damping time, `kappa` the scaled wall
//! compliance, `epsilon = delta_0 / r` the lubrication parameter.

use crate::error::{check, finite, Result};
use serde::{Deserialize, Serialize};

/// Validated dimensionless control parameters (alpha, xi, kappa, epsilon).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    alpha: f64,
    xi: f64,
    kappa: f64,
    epsilon: f64,
}

impl Params {
    /// Build and validate.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field when `alpha` is outside
    /// `[0, pi/2]`, `xi <= 0`, `kappa < 0`, `epsilon` outside `(0, 1)`, or any
    /// value is NaN or infinite.
    ///
    /// # Example
    /// ```
    /// let p = softlub::Params::new(std::f64::consts::FRAC_PI_4, 0.1, 0.1, 0.1)?;
    /// assert_eq!(p.xi(), 0.1);
    /// assert!(softlub::Params::new(0.0, -1.0, 0.1, 0.1).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(alpha: f64, xi: f64, kappa: f64, epsilon: f64) -> Result<Self> {
        let alpha = check("alpha", alpha, "[0, pi/2] radians", |a| {
            (0.0..=std::f64::consts::FRAC_PI_2).contains(&a)
        })?;
        let xi = check("xi", xi, "(0, inf)", |x| x > 0.0)?;
        let kappa = check("kappa", kappa, "[0, inf)", |k| k >= 0.0)?;
        let epsilon = check("epsilon", epsilon, "(0, 1)", |e| e > 0.0 && e < 1.0)?;
        Ok(Self {
            alpha,
            xi,
            kappa,
            epsilon,
        })
    }

    /// Incline angle in radians, in `[0, pi/2]`.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }
    /// Damping ratio `xi > 0`.
    pub fn xi(&self) -> f64 {
        self.xi
    }
    /// Dimensionless wall compliance `kappa >= 0` (0 is the rigid wall).
    pub fn kappa(&self) -> f64 {
        self.kappa
    }
    /// Lubrication parameter `epsilon = delta_0 / r`, in `(0, 1)`.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// Same parameters with another `kappa` (validated).
    ///
    /// # Errors
    /// As [`Params::new`].
    pub fn with_kappa(&self, kappa: f64) -> Result<Self> {
        Self::new(self.alpha, self.xi, kappa, self.epsilon)
    }
}

/// The state of the cylinder: position and velocity of its three degrees of
/// freedom (gap `Delta`, tangential position `X_G`, angle `Theta`).
///
/// The array layout used by the integrators is
/// `[delta, x_g, theta, delta_dot, x_g_dot, theta_dot]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct State {
    /// Gap `Delta` (gap over delta_0).
    pub delta: f64,
    /// Tangential position `X_G`.
    pub x_g: f64,
    /// Angle `Theta`.
    pub theta: f64,
    /// `dDelta/dT`.
    pub delta_dot: f64,
    /// `dX_G/dT`.
    pub x_g_dot: f64,
    /// `dTheta/dT`.
    pub theta_dot: f64,
}

impl State {
    /// The integrator layout `[delta, x_g, theta, delta_dot, x_g_dot, theta_dot]`.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.delta,
            self.x_g,
            self.theta,
            self.delta_dot,
            self.x_g_dot,
            self.theta_dot,
        ]
    }
    /// Inverse of [`State::to_array`].
    pub fn from_array(y: &[f64]) -> Self {
        Self {
            delta: y[0],
            x_g: y[1],
            theta: y[2],
            delta_dot: y[3],
            x_g_dot: y[4],
            theta_dot: y[5],
        }
    }
}

/// Validated initial state. Defaults: `Delta(0) = 1` (by construction of the
/// scaling), everything else 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialState(State);

impl Default for InitialState {
    fn default() -> Self {
        Self(State {
            delta: 1.0,
            ..State::default()
        })
    }
}

impl InitialState {
    /// Build and validate an initial state.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for `delta0 <= 0` or any non-finite value.
    pub fn new(state: State) -> Result<Self> {
        check("delta0", state.delta, "(0, inf)", |d| d > 0.0)?;
        finite("x_g0", state.x_g, "finite")?;
        finite("theta0", state.theta, "finite")?;
        finite("delta_dot0", state.delta_dot, "finite")?;
        finite("x_dot0", state.x_g_dot, "finite")?;
        finite("theta_dot0", state.theta_dot, "finite")?;
        Ok(Self(state))
    }
    /// The state at T = 0.
    pub fn state(&self) -> State {
        self.0
    }
}

/// One of the paper's figure cases, with exactly its caption's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Fig. 2: oscillations about the sliding height.
    Fig2,
    /// Fig. 3: "Magnus-like" lift-off with spin.
    Fig3,
    /// Fig. 3 without spin (`Theta_dot(0) = 0`): the cylinder sinks.
    Fig3Nospin,
    /// Fig. 4: enhanced sedimentation on the soft wall (kappa = 0.1).
    Fig4,
    /// Fig. 4 dashed line: rigid wall (kappa = 0).
    Fig4Rigid,
    /// Fig. 5, `X_G_dot(0) = 2.1` (below U_c).
    Fig5Slow,
    /// Fig. 5, `X_G_dot(0) = 2.5` (above U_c).
    Fig5Fast,
    /// Fig. 6: spin-induced reversal.
    Fig6,
    /// Fig. 7: convergence to steady sliding.
    Fig7,
}

/// A preset's parameters, initial state and suggested end time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Control parameters.
    pub params: Params,
    /// Initial state.
    pub initial: InitialState,
    /// End time used for the paper's figure.
    pub t_end: f64,
}

impl Preset {
    /// Every preset, in figure order.
    pub const ALL: [Preset; 9] = [
        Preset::Fig2,
        Preset::Fig3,
        Preset::Fig3Nospin,
        Preset::Fig4,
        Preset::Fig4Rigid,
        Preset::Fig5Slow,
        Preset::Fig5Fast,
        Preset::Fig6,
        Preset::Fig7,
    ];

    /// The name used on the command line (`fig5-slow`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Preset::Fig2 => "fig2",
            Preset::Fig3 => "fig3",
            Preset::Fig3Nospin => "fig3-nospin",
            Preset::Fig4 => "fig4",
            Preset::Fig4Rigid => "fig4-rigid",
            Preset::Fig5Slow => "fig5-slow",
            Preset::Fig5Fast => "fig5-fast",
            Preset::Fig6 => "fig6",
            Preset::Fig7 => "fig7",
        }
    }

    /// A one-line title: the figure and what it shows (for menus).
    pub fn title(&self) -> &'static str {
        match self {
            Preset::Fig2 => "Fig. 2, oscillations about the sliding height",
            Preset::Fig3 => "Fig. 3, \"Magnus-like\" lift-off with spin",
            Preset::Fig3Nospin => "Fig. 3 without spin",
            Preset::Fig4 => "Fig. 4, enhanced sedimentation on the soft wall",
            Preset::Fig4Rigid => "Fig. 4, rigid wall (kappa = 0)",
            Preset::Fig5Slow => "Fig. 5, X_G'(0) = 2.1, below U_c",
            Preset::Fig5Fast => "Fig. 5, X_G'(0) = 2.5, above U_c",
            Preset::Fig6 => "Fig. 6, spin-induced reversal",
            Preset::Fig7 => "Fig. 7, convergence to steady sliding",
        }
    }

    /// Parse a command-line name.
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The caption's parameters and initial conditions.
    pub fn case(&self) -> Case {
        use std::f64::consts::FRAC_PI_4;
        // (alpha, xi, kappa, epsilon, x_dot0, theta_dot0, t_end)
        let (alpha, xi, kappa, eps, xd, td, t_end) = match self {
            Preset::Fig2 => (FRAC_PI_4, 0.1, 0.1, 0.1, 10.0, 0.0, 100.0),
            Preset::Fig3 => (0.0, 10.0, 0.1, 0.1, 10.0, 10.0, 10.0),
            Preset::Fig3Nospin => (0.0, 10.0, 0.1, 0.1, 10.0, 0.0, 10.0),
            Preset::Fig4 => (0.0, 1.0, 0.1, 0.1, 0.0, 0.0, 2.0),
            Preset::Fig4Rigid => (0.0, 1.0, 0.0, 0.1, 0.0, 0.0, 2.0),
            Preset::Fig5Slow => (FRAC_PI_4, 1.0, 0.1, 0.1, 2.1, 0.0, 50.0),
            Preset::Fig5Fast => (FRAC_PI_4, 1.0, 0.1, 0.1, 2.5, 0.0, 50.0),
            Preset::Fig6 => (0.0, 10.0, 0.1, 0.1, 1.0, 10.0, 10.0),
            Preset::Fig7 => (FRAC_PI_4, 1.0, 0.1, 0.1, 2.5, 0.0, 200.0),
        };
        let params = Params::new(alpha, xi, kappa, eps).expect("preset parameters are valid");
        let initial = InitialState::new(State {
            delta: 1.0,
            x_g_dot: xd,
            theta_dot: td,
            ..State::default()
        })
        .expect("preset initial state is valid");
        Case {
            params,
            initial,
            t_end,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_fields_are_named() {
        let cases: [(Result<Params>, &str); 7] = [
            (Params::new(-0.1, 1.0, 0.1, 0.1), "alpha"),
            (Params::new(2.0, 1.0, 0.1, 0.1), "alpha"),
            (Params::new(0.0, 0.0, 0.1, 0.1), "xi"),
            (Params::new(0.0, 1.0, -0.1, 0.1), "kappa"),
            (Params::new(0.0, 1.0, 0.1, 1.0), "epsilon"),
            (Params::new(0.0, 1.0, 0.1, 0.0), "epsilon"),
            (Params::new(f64::NAN, 1.0, 0.1, 0.1), "alpha"),
        ];
        for (r, field) in cases {
            let msg = r.unwrap_err().to_string();
            assert!(msg.starts_with(&format!("invalid {field} = ")), "{msg}");
        }
        let e = InitialState::new(State {
            delta: 0.0,
            ..State::default()
        })
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid delta0 = 0: allowed range is (0, inf)"
        );
        let e = Params::new(0.0, f64::INFINITY, 0.1, 0.1).unwrap_err();
        assert_eq!(e.to_string(), "invalid xi = inf: allowed range is (0, inf)");
    }

    #[test]
    fn preset_names_round_trip() {
        for p in Preset::ALL {
            assert_eq!(Preset::from_name(p.name()), Some(p));
        }
    }
}

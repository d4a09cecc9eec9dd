//! Which wall law a coating needs, from its material constants and
//! thickness (`docs/wall-laws.md`, "Choosing a law").
//!
//! A bonded layer of thickness `h_s` is thin when `T = h_s / l` is small,
//! `l = sqrt(2 r delta_0)` the contact length. A thin layer responds with
//! `d_k = kappa (1 + R k^2 + ...) P_k` (the small-`t` expansion of the exact
//! layer kernel, [`crate::full::wall::layer`]), where
//! `R = (lambda + 2 mu) T^2 / (3 mu) = kappa_inc / kappa` compares the
//! incompressible response with the compressible (Winkler) one: Chandler &
//! Vella's compressibility parameter (Proc. R. Soc. A 476, 20200551, 2020),
//! which combines the Poisson ratio with the slenderness of the layer. The
//! Winkler law applies for `R << 1`, the incompressible law for `R >> 1`.

use serde::Serialize;

use super::physical::Elasticity;
use crate::full::WallLaw;

/// Below this `T` the layer counts as thin.
pub const THIN_LAYER: f64 = 0.3;
/// Below this `R` the Winkler (compressible) law applies, above its inverse
/// the incompressible one.
pub const COMPRESSIBLE_R: f64 = 0.1;

/// The wall laws' dimensionless numbers for one coating.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallLaws {
    /// Layer thickness in contact lengths, `T = h_s / sqrt(2 r delta_0)`.
    pub thickness: f64,
    /// Poisson ratio of the coating.
    pub poisson: f64,
    /// Compressibility parameter `R = (lambda + 2 mu) T^2 / (3 mu)`.
    pub compressibility: f64,
    /// Winkler compliance `kappa` (Eq. (gap); elastic, before any
    /// poroelastic factor).
    pub kappa_winkler: f64,
    /// Incompressible compliance `kappa_inc = R kappa`.
    pub kappa_incompressible: f64,
    /// Relaxation time in the paper's time unit, if a relaxation time was given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau: Option<f64>,
    /// The law that applies (`--wall` name; `layer` when neither local law
    /// does: a thick layer or `R` of order one).
    pub recommended: &'static str,
    /// Why.
    pub reason: String,
}

impl WallLaws {
    /// The numbers for a coating (`kappa_w` its Winkler compliance,
    /// `t_scale` the time unit in s, `relaxation` its relaxation time in s).
    pub fn new(
        el: &Elasticity,
        h_s: f64,
        r: f64,
        delta0: f64,
        kappa_w: f64,
        t_scale: f64,
        relaxation: Option<f64>,
    ) -> Self {
        let l = (2.0 * r * delta0).sqrt();
        let t = h_s / l;
        let rr = (el.lambda + 2.0 * el.mu) * t * t / (3.0 * el.mu);
        let tau = relaxation.map(|s| s / t_scale);
        let local = if tau.is_some() {
            "kelvin-voigt"
        } else {
            "winkler"
        };
        let (recommended, reason) = if t >= THIN_LAYER {
            (
                "layer",
                format!("the layer is not thin (T = h_s / l = {t:.3} >= {THIN_LAYER}): no local law applies"),
            )
        } else if rr < COMPRESSIBLE_R {
            (
                local,
                format!("thin and compressible (R = {rr:.3e} < {COMPRESSIBLE_R})"),
            )
        } else if rr > 1.0 / COMPRESSIBLE_R {
            (
                "incompressible",
                format!(
                    "thin and nearly incompressible (R = {rr:.3e} > {})",
                    1.0 / COMPRESSIBLE_R
                ),
            )
        } else {
            (
                "layer",
                format!("R = {rr:.3} is of order one: between the compressible and incompressible limits"),
            )
        };
        Self {
            thickness: t,
            poisson: el.poisson(),
            compressibility: rr,
            kappa_winkler: kappa_w,
            kappa_incompressible: rr * kappa_w,
            tau,
            recommended,
            reason,
        }
    }

    /// The dimensionless compliance of `law` for this coating.
    pub fn kappa(&self, law: &WallLaw) -> f64 {
        match law {
            WallLaw::Incompressible => self.kappa_incompressible,
            _ => self.kappa_winkler,
        }
    }

    /// A warning when `law` is used outside its validity for this coating
    /// (never for the bonded layer, whose kernel is exact).
    pub fn warning(&self, law: &WallLaw) -> Option<String> {
        let thick = self.thickness >= THIN_LAYER;
        let bad = match law {
            WallLaw::Incompressible => thick || self.compressibility <= 1.0 / COMPRESSIBLE_R,
            // the exact kernel: valid at any thickness and Poisson ratio
            WallLaw::Layer { .. } => false,
            _ => thick || self.compressibility >= COMPRESSIBLE_R,
        };
        bad.then(|| {
            format!(
                "wall = {} is outside its validity for this coating (T = {:.3}, R = {:.3e}): \
                 {} applies, {}",
                law.name(),
                self.thickness,
                self.compressibility,
                self.recommended,
                self.reason
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R is the ratio of the two compliances, and equals the small-t
    /// coefficient of the exact layer kernel (in units of T^2 kappa) as
    /// nu -> 1/2; each regime picks its law.
    #[test]
    fn compressibility_parameter_and_choice() {
        let el = Elasticity::from_young_poisson(1e6, 0.49).unwrap();
        let (r, delta0): (f64, f64) = (1e-2, 1e-5);
        let l = (2.0 * r * delta0).sqrt();
        let w = WallLaws::new(&el, 0.05 * l, r, delta0, 1e-3, 1.0, None);
        let expect = (el.lambda + 2.0 * el.mu) / (3.0 * el.mu) * 0.05f64.powi(2);
        assert!((w.compressibility - expect).abs() < 1e-12 * expect);
        assert!((w.kappa_incompressible / w.kappa_winkler - expect).abs() < 1e-12);
        // the exact kernel: G(t) = 1 + R' t^2 + ..., R' -> (lambda + 2 mu) / (3 mu) as nu -> 1/2
        let el2 = Elasticity::from_young_poisson(1e6, 0.4999).unwrap();
        let t = 1e-4;
        let g = crate::full::wall::layer::layer_kernel(t, 0.4999);
        let coeff = (g - 1.0) / (t * t);
        let lim = (el2.lambda + 2.0 * el2.mu) / (3.0 * el2.mu);
        assert!((coeff / lim - 1.0).abs() < 2e-3, "{coeff} vs {lim}");
        assert_eq!(w.recommended, "winkler");
        let soft = Elasticity::from_young_poisson(1e6, 0.4999).unwrap();
        let w2 = WallLaws::new(&soft, 0.1 * l, r, delta0, 1e-3, 1.0, Some(2.0));
        assert_eq!(w2.recommended, "incompressible");
        assert_eq!(w2.tau, Some(2.0));
        assert!(w2.warning(&WallLaw::Winkler).is_some());
        assert!(w2.warning(&WallLaw::Incompressible).is_none());
        let thick = WallLaws::new(&el, 2.0 * l, r, delta0, 1e-3, 1.0, None);
        assert_eq!(thick.recommended, "layer");
        let w3 = WallLaws::new(&el, 0.05 * l, r, delta0, 1e-3, 1.0, Some(1.0));
        assert_eq!(w3.recommended, "kelvin-voigt");
    }
}

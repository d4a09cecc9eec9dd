//! The body's geometric coefficients: every number in the lubrication forces
//! of Eq. (3drag) and in the mass matrix of Eq. (tdirect) that comes from the
//! shape of the gap (docs/theory.md §2).
//!
//! For the paper's cylinder the gap is `H = Delta + (X - X_G)^2` and the
//! pressure and its first-order correction are integrals of powers of `H`
//! over the line; their values are the fractions of [`CYLINDER`]. The models
//! ([`crate::model`]) and the closed forms ([`crate::closed_form`]) read them
//! from here, so another body (the sphere of the paper's conclusion) is a new
//! [`Coefficients`] value, not an edit of the equations.

/// The coefficients of Eqs. (3drag) and (tdirect), in the paper's scaling,
/// with `q = 7/2 + p` and `p` the wall's extra power ([`Coefficients::wall_power`]):
///
/// ```text
/// f_z     = -D'/D^(3/2) xi - N kappa xi [S D'^2/D^(q+1) - (Th' - X')^2/D^q] - cos(alpha)
/// f_x     = -T eps xi X'/sqrt(D) - Tc kappa eps xi [C D' X' - D' Th']/D^q + sqrt(eps/2) sin(alpha)
/// f_theta = -R eps xi Th'/sqrt(D) - Rc kappa eps xi [C D' Th' - D' X']/D^q
/// m_z     = 1 - Mz kappa xi / D^q,     a = Ma kappa eps xi / D^(q-1)
/// ```
///
/// For the paper's (Winkler) wall `p = 0`: the powers `7/2`, `9/2` and `5/2`
/// of Eq. (tdirect).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// `T`: Couette drag of sliding (cylinder `2/3`).
    pub sliding_drag: f64,
    /// `R`: drag of spinning (cylinder `4/3`).
    pub spin_drag: f64,
    /// `N`: prefactor of the O(kappa) normal force, the soft lift (cylinder `1/4`).
    pub normal_lift: f64,
    /// `S`: the squeeze term inside the normal bracket (cylinder `21`).
    pub squeeze: f64,
    /// `Mz`: the normal added mass, from the `D''` term of the normal force
    /// (cylinder `15/8`).
    pub normal_mass: f64,
    /// `Tc`: prefactor of the O(kappa) tangential force (cylinder `1/6`).
    pub sliding_coupling: f64,
    /// `Rc`: prefactor of the O(kappa) torque (cylinder `1/3`).
    pub spin_coupling: f64,
    /// `C`: the cross term of the tangential brackets (cylinder `19/4`).
    pub cross: f64,
    /// `Ma`: the tangential added mass `a` (cylinder `1/12`).
    pub tangential_mass: f64,
    /// `p`: the extra power of `1/Delta` that the wall law puts on every
    /// O(kappa) term: 0 for the paper's compressible (Winkler) wall, 1 for the
    /// thin incompressible layer, whose deflection `-kappa P_XX` is smaller
    /// than `kappa P` by the contact width squared, `Delta`.
    pub wall_power: f64,
}

impl Coefficients {
    /// The exponent `q = 7/2 + p` of the normal added mass `m_z` and of the
    /// soft lift.
    pub fn q(&self) -> f64 {
        3.5 + self.wall_power
    }

    /// The coefficients of this body on a wall law with a local O(kappa)
    /// theory: the Winkler wall (the paper's) and the thin incompressible
    /// layer. `None` for the other laws (their small-compliance theory has
    /// time derivatives of the deflection: no expansion of this form).
    pub fn on_wall(law: &crate::full::WallLaw) -> Option<&'static Coefficients> {
        match law {
            crate::full::WallLaw::Winkler => Some(&CYLINDER),
            crate::full::WallLaw::Incompressible => Some(&CYLINDER_INCOMPRESSIBLE),
            _ => None,
        }
    }
}

/// The paper's cylinder, Eqs. (3drag) and (tdirect).
pub const CYLINDER: Coefficients = Coefficients {
    sliding_drag: 2.0 / 3.0,
    spin_drag: 4.0 / 3.0,
    normal_lift: 0.25,
    squeeze: 21.0,
    normal_mass: 15.0 / 8.0,
    sliding_coupling: 1.0 / 6.0,
    spin_coupling: 1.0 / 3.0,
    cross: 19.0 / 4.0,
    tangential_mass: 1.0 / 12.0,
    wall_power: 0.0,
};

/// The cylinder on a thin bonded incompressible layer, `d = -kappa P_XX`
/// (docs/wall-laws.md, "Asymptotic equations of motion on an incompressible
/// layer"): the same rigid drags, every O(kappa) term one power of `Delta`
/// steeper (`q = 9/2`), and
///
/// ```text
/// m_z = 1 - (21/8) kappa xi / D^(9/2),    b = kappa eps xi / (4 D^(7/2))
/// f_z = ... - (15/8) kappa xi [(9/4) D'^2/D^(11/2) - W^2/D^(9/2)] ...
/// f_x = ... - (3/4) kappa eps xi [(13/6) D' X' - D' Th']/D^(9/2) ...
/// f_theta = ... - (3/2) kappa eps xi [(13/6) D' Th' - D' X']/D^(9/2)
/// ```
pub const CYLINDER_INCOMPRESSIBLE: Coefficients = Coefficients {
    sliding_drag: 2.0 / 3.0,
    spin_drag: 4.0 / 3.0,
    normal_lift: 15.0 / 8.0,
    squeeze: 9.0 / 4.0,
    normal_mass: 21.0 / 8.0,
    sliding_coupling: 3.0 / 4.0,
    spin_coupling: 3.0 / 2.0,
    cross: 13.0 / 6.0,
    tangential_mass: 1.0 / 4.0,
    wall_power: 1.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients are tied together by the structure of (tdirect): the
    /// normal added mass is the `D''` part of the normal bracket
    /// (`Mz = (15/2) N`), and the tangential mass matrix rows `(1 - a, a)`
    /// and `(2a, 1 - 2a)` come from the `D''`-free parts of the tangential
    /// brackets (`Ma = Tc / 2`, `2 Ma = Rc / 2`). A change of one without
    /// the other is caught here.
    #[test]
    fn cylinder_coefficients_are_consistent_with_tdirect() {
        let c = CYLINDER;
        assert_eq!(c.normal_mass, 7.5 * c.normal_lift);
        assert_eq!(c.tangential_mass, 0.5 * c.sliding_coupling);
        assert_eq!(2.0 * c.tangential_mass, 0.5 * c.spin_coupling);
        // The paper's Eq. (crit): Delta_c1 = (15 kappa xi / 8)^(2/7) is the
        // zero of m_z.
        assert_eq!(c.normal_mass, 1.875);
    }

    /// The incompressible layer's coefficients against the drags derived in
    /// docs/wall-laws.md ("Asymptotic equations of motion on an
    /// incompressible layer"), mapped to (tdirect) as the rigid terms fix
    /// it: `Delta'' = (2 xi / (3 pi)) D_perp - cos(alpha)`,
    /// `X_G'' = c (D_p_par + D_sigma_par) + sqrt(eps/2) sin(alpha)`,
    /// `Theta'' = 2 c D_sigma_par`, `c = sqrt(2 eps) xi / (3 pi)`.
    #[test]
    fn incompressible_coefficients_are_the_derived_drags() {
        use std::f64::consts::PI;
        let c = CYLINDER_INCOMPRESSIBLE;
        let n = 2.0 / (3.0 * PI);
        // D_perp^(1) = (63 pi/16) D''/D^(9/2) - (405 pi/64) D'^2/D^(11/2) + (45 pi/16) W^2/D^(9/2)
        assert!((c.normal_mass - n * 63.0 * PI / 16.0).abs() < 1e-14);
        assert!((c.normal_lift * c.squeeze - n * 405.0 * PI / 64.0).abs() < 1e-14);
        assert!((c.normal_lift - n * 45.0 * PI / 16.0).abs() < 1e-14);
        // (D_p_par + D_sigma_par)^(1) / sqrt(eps/2) = pi [(9/4) D' Th' - (39/8) D' X']/D^(9/2)
        //   + (3 pi/4)(X'' - Th'')/D^(7/2); times c sqrt(eps/2) = eps xi / (3 pi)
        assert!((c.sliding_coupling * c.cross - 39.0 / 24.0).abs() < 1e-14);
        assert!((c.sliding_coupling - 9.0 / 12.0).abs() < 1e-14);
        assert!((c.tangential_mass - 3.0 / 12.0).abs() < 1e-14);
        // D_sigma_par^(1)/sqrt(eps/2) = (3 pi/4)(Th'' - X'')/D^(7/2) + (9 pi/4) D' X'/D^(9/2)
        //   - (39 pi/8) D' Th'/D^(9/2); times 2 c sqrt(eps/2) = 2 eps xi / (3 pi)
        assert!((c.spin_coupling * c.cross - 2.0 * 39.0 / 24.0).abs() < 1e-14);
        assert!((c.spin_coupling - 2.0 * 9.0 / 12.0).abs() < 1e-14);
        assert!((2.0 * c.tangential_mass - 2.0 * 3.0 / 12.0).abs() < 1e-14);
        assert_eq!(
            (c.sliding_drag, c.spin_drag),
            (CYLINDER.sliding_drag, CYLINDER.spin_drag)
        );
        assert_eq!(c.q(), 4.5);
    }
}

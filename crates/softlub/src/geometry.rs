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

/// The coefficients of Eqs. (3drag) and (tdirect), in the paper's scaling:
///
/// ```text
/// f_z     = -D'/D^(3/2) xi - N kappa xi [S D'^2/D^(9/2) - (Th' - X')^2/D^(7/2)] - cos(alpha)
/// f_x     = -T eps xi X'/sqrt(D) - Tc kappa eps xi [C D' X' - D' Th']/D^(7/2) + sqrt(eps/2) sin(alpha)
/// f_theta = -R eps xi Th'/sqrt(D) - Rc kappa eps xi [C D' Th' - D' X']/D^(7/2)
/// m_z     = 1 - Mz kappa xi / D^(7/2),     a = Ma kappa eps xi / D^(5/2)
/// ```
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
}

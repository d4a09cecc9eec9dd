"""The asymptotic soft-lubrication model, Eq. (tdirect) of Salez & Mahadevan
(J. Fluid Mech. 779, 2015), written the way a physicist would for SciPy.

Eq. (tdirect) has the accelerations on both sides.  Moving them to the left
gives M(Delta) [Delta'', X_G'', Theta''] = f with (docs/theory.md section 2)

    m_z = 1 - (15/8) kappa xi / Delta^(7/2)
    a   = kappa eps xi / (12 Delta^(5/2))
    M   = [[m_z, 0, 0], [0, 1 - a, a], [0, 2a, 1 - 2a]]
    f_z  = -xi Delta'/Delta^(3/2)
           - (kappa xi/4) [21 Delta'^2/Delta^(9/2) - (Theta' - X_G')^2/Delta^(7/2)]
           - cos(alpha)
    f_x  = -(2 eps xi/3) X_G'/sqrt(Delta)
           - (kappa eps xi/6) (19/4 Delta' X_G' - Delta' Theta')/Delta^(7/2)
           + sqrt(eps/2) sin(alpha)
    f_th = -(4 eps xi/3) Theta'/sqrt(Delta)
           - (kappa eps xi/3) (19/4 Delta' Theta' - Delta' X_G')/Delta^(7/2)

(the -(15/2) Delta''/Delta^(7/2) term of the first line and the
(Theta''-X_G'')/(2 Delta^(5/2)) terms of the other two are the ones moved
left; det M = m_z (1 - 3a)).  The same equations are coded in cvode_driver.c
and in softlub; this file is the reference for both peers.

Terminal events (the singular ones within a relative SINGULAR_RTOL_*):
Delta = Delta_c1 = (15 kappa xi/8)^(2/7) (m_z = 0),
Delta = (kappa eps xi/4)^(2/5) (1 - 3a = 0), Delta = 0 (contact),
Delta = 1/eps (lubrication lost).  kappa = 0 is the rigid model.
"""

import math

# A singular height counts as reached within this relative distance (normal
# block m_z = 0, tangential block 1 - 3a = 0).  The arrival time at the height
# itself is then extrapolated (arrival_time below).  Tighter windows make the
# explicit methods fail: on a crash into Delta_c1 the velocity grows like
# (Delta - Delta_c1)^(-4/5) (the -21 Delta'^2 term), into the tangential one
# even faster, so the time left to the singularity drops below one ulp of t.
SINGULAR_RTOL_NORMAL = 1e-7
SINGULAR_RTOL_TANGENTIAL = 1e-4

# Mirrors crates/softlub/src/params.rs `Preset::case()`:
# name -> (alpha, xi, kappa, eps, x_dot0, theta_dot0, t_end); Delta(0) = 1.
PRESETS = {
    "fig2": (math.pi / 4, 0.1, 0.1, 0.1, 10.0, 0.0, 100.0),
    "fig3": (0.0, 10.0, 0.1, 0.1, 10.0, 10.0, 10.0),
    "fig3-nospin": (0.0, 10.0, 0.1, 0.1, 10.0, 0.0, 10.0),
    "fig4": (0.0, 1.0, 0.1, 0.1, 0.0, 0.0, 2.0),
    "fig4-rigid": (0.0, 1.0, 0.0, 0.1, 0.0, 0.0, 2.0),
    "fig5-slow": (math.pi / 4, 1.0, 0.1, 0.1, 2.1, 0.0, 50.0),
    "fig5-fast": (math.pi / 4, 1.0, 0.1, 0.1, 2.5, 0.0, 50.0),
    "fig6": (0.0, 10.0, 0.1, 0.1, 1.0, 10.0, 10.0),
    "fig7": (math.pi / 4, 1.0, 0.1, 0.1, 2.5, 0.0, 200.0),
}


class Problem:
    """One benchmark problem: a preset with the asymptotic or the rigid model."""

    def __init__(self, preset, model):
        alpha, xi, kappa, eps, xd, td, t_end = PRESETS[preset]
        if model == "rigid":
            kappa = 0.0
        elif model != "asymptotic":
            raise ValueError(f"model must be asymptotic or rigid, got {model!r}")
        self.preset, self.model = preset, model
        self.name = preset if model == "asymptotic" else preset + ":rigid"
        self.alpha, self.xi, self.kappa, self.eps = alpha, xi, kappa, eps
        self.y0 = [1.0, 0.0, 0.0, 0.0, xd, td]
        self.t_end = t_end
        # Singular heights from det M (docs/theory.md section 3).
        self.delta_c1 = (15 * kappa * xi / 8) ** (2 / 7) if kappa > 0 else None
        self.delta_ct = (kappa * eps * xi / 4) ** (2 / 5) if kappa > 0 else None

    def rhs(self):
        """f(t, y) for solve_ivp: scalar math (fastest in CPython; math.sqrt
        raises ValueError 'math domain error' on a stage with Delta < 0)."""
        xi, k, eps = self.xi, self.kappa, self.eps
        cosa, sina = math.cos(self.alpha), math.sin(self.alpha)
        c_mz = 15 / 8 * k * xi
        c_lift = k * xi / 4
        c_a = k * eps * xi / 12
        c_x0, c_x1 = 2 * eps * xi / 3, k * eps * xi / 6
        c_t0, c_t1 = 4 * eps * xi / 3, k * eps * xi / 3
        g_x = math.sqrt(eps / 2) * sina
        sqrt = math.sqrt

        def f(t, y):
            d, _, _, dd, xd, td = y
            sd = sqrt(d)
            d15 = d * sd
            d25 = d15 * d
            d35 = d25 * d
            d45 = d35 * d
            m_z = 1.0 - c_mz / d35
            w = td - xd
            f_z = -xi * dd / d15 - c_lift * (21.0 * dd * dd / d45 - w * w / d35) - cosa
            a = c_a / d25
            f_x = -c_x0 * xd / sd - c_x1 * (4.75 * dd * xd - dd * td) / d35 + g_x
            f_t = -c_t0 * td / sd - c_t1 * (4.75 * dd * td - dd * xd) / d35
            det = 1.0 - 3.0 * a
            return [dd, xd, td, f_z / m_z,
                    ((1.0 - 2.0 * a) * f_x - a * f_t) / det,
                    ((1.0 - a) * f_t - 2.0 * a * f_x) / det]

        return f

    def events(self):
        """Terminal events, as (name, g) with g(t, y) crossing zero."""
        evs = []
        if self.delta_c1 is not None:
            # Reached when |Delta - Delta_c| / Delta_c < SINGULAR_RTOL_*: the
            # acceleration diverges there, so no solver can step onto Delta_c.
            s1 = SINGULAR_RTOL_NORMAL * self.delta_c1
            st = SINGULAR_RTOL_TANGENTIAL * self.delta_ct
            # The plain crossing Delta = Delta_c too: an implicit method can
            # jump over the whole window in one step.
            c1, ct = self.delta_c1, self.delta_ct
            evs.append(("singularity", lambda t, y: abs(y[0] - c1) - s1))
            evs.append(("singularity", lambda t, y: y[0] - c1))
            evs.append(("singularity_tangential", lambda t, y: abs(y[0] - ct) - st))
            evs.append(("singularity_tangential", lambda t, y: y[0] - ct))
        evs.append(("contact", lambda t, y: y[0]))
        inv = 1.0 / self.eps
        evs.append(("lubrication_lost", lambda t, y: y[0] - inv))
        for _, g in evs:
            g.terminal = True
        return evs


    def arrival_time(self, stop, t, y):
        """Arrival time at the singular height from a stop inside its window:
        t plus the time to cover the remaining gap at the current velocity and
        acceleration (the same prediction softlub's driver makes)."""
        c = self.delta_c1 if stop == "singularity" else self.delta_ct
        side = 1.0 if y[0] > c else -1.0
        dist = side * (y[0] - c)
        v = -side * y[3]
        a = -side * self.rhs()(t, y)[3]
        if dist <= 0:
            dt = 0.0  # stopped on the crossing itself
        elif a > 0:
            dt = 2 * dist / max(v + math.sqrt(v * v + 2 * a * dist), 1e-300)
        elif v > 0:
            dt = dist / v
        else:
            dt = 0.0
        return t + dt


def problems():
    """The benchmark problems: every preset with the asymptotic model (fig4-rigid
    is the kappa = 0 case of Fig. 4), and the rigid model on two more presets.

    fig5-fast:rigid is stiff (the gap falls to ~3e-3, damping rate
    xi/Delta^(3/2) ~ 6e3), a case for implicit methods.  fig2:rigid is left out:
    its gap falls to ~8e-6 (damping rate ~4e6 over T = 100), which explicit
    methods (SciPy DOP853, softlub) cannot integrate in reasonable time.
    """
    out = [Problem(p, "asymptotic") for p in PRESETS]
    out += [Problem(p, "rigid") for p in ("fig5-fast", "fig6")]
    return out

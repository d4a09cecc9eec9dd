"""Independent cross-check: Eq. (tdirect) of Salez & Mahadevan (2015),
written out here from the paper and integrated with SciPy's DOP853 at tight
tolerance, agrees with softlub to 1e-7 at every sample up to the stop.

    Delta'' = -xi Delta'/Delta^(3/2)
              - (kappa xi / 4) [21 Delta'^2/Delta^(9/2) - (Theta' - X')^2/Delta^(7/2)
                                - (15/2) Delta''/Delta^(7/2)] - cos(alpha)
    X''     = -(2 eps xi / 3) X'/sqrt(Delta)
              - (kappa eps xi / 6) [(19/4) Delta' X'/Delta^(7/2) - Delta' Theta'/Delta^(7/2)
                                    + (1/2)(Theta'' - X'')/Delta^(5/2)] + sqrt(eps/2) sin(alpha)
    Theta'' = -(4 eps xi / 3) Theta'/sqrt(Delta)
              - (kappa eps xi / 3) [(19/4) Delta' Theta'/Delta^(7/2) - Delta' X'/Delta^(7/2)
                                    + (1/2)(X'' - Theta'')/Delta^(5/2)]

The accelerations appear on both sides; they are solved for at each
evaluation as a 3x3 linear system (numpy.linalg.solve), independently of
softlub's closed-form mass-matrix inverse.
"""

import math

import numpy as np
import pytest

import softlub

scipy_integrate = pytest.importorskip("scipy.integrate")


def tdirect(alpha, xi, kappa, eps):
    def rhs(_t, y):
        d, _x, _th, dd, xd, thd = y
        w = thd - xd
        # M @ [Delta'', X'', Theta''] = f, from moving every acceleration term
        # of Eq. (tdirect) to the left-hand side.
        m = np.array(
            [
                [1.0 - 15.0 * kappa * xi / (8.0 * d**3.5), 0.0, 0.0],
                [0.0, 1.0 - kappa * eps * xi / (12.0 * d**2.5), kappa * eps * xi / (12.0 * d**2.5)],
                [0.0, kappa * eps * xi / (6.0 * d**2.5), 1.0 - kappa * eps * xi / (6.0 * d**2.5)],
            ]
        )
        f = np.array(
            [
                -xi * dd / d**1.5
                - kappa * xi / 4.0 * (21.0 * dd**2 / d**4.5 - w**2 / d**3.5)
                - math.cos(alpha),
                -2.0 * eps * xi / 3.0 * xd / math.sqrt(d)
                - kappa * eps * xi / 6.0 * (19.0 / 4.0 * dd * xd / d**3.5 - dd * thd / d**3.5)
                + math.sqrt(eps / 2.0) * math.sin(alpha),
                -4.0 * eps * xi / 3.0 * thd / math.sqrt(d)
                - kappa * eps * xi / 3.0 * (19.0 / 4.0 * dd * thd / d**3.5 - dd * xd / d**3.5),
            ]
        )
        acc = np.linalg.solve(m, f)
        return [dd, xd, thd, acc[0], acc[1], acc[2]]

    return rhs


def compare(sol, tol=1e-7):
    """Integrate the same problem with SciPy and compare every sample
    strictly before the stop (the stop itself is a singular point)."""
    p = sol.summary()["params"]
    i = sol.summary()["initial"]
    y0 = [i["delta"], i["x_g"], i["theta"], i["delta_dot"], i["x_g_dot"], i["theta_dot"]]
    t_stop = sol.stop.t
    keep = sol.t < t_stop
    t = sol.t[keep]
    assert len(t) > 100, "too few samples before the stop to compare"
    ref = scipy_integrate.solve_ivp(
        tdirect(p["alpha"], p["xi"], p["kappa"], p["epsilon"]),
        (0.0, float(t[-1])),
        y0,
        method="DOP853",
        t_eval=t,
        rtol=1e-13,
        atol=1e-14,
    )
    assert ref.success, ref.message
    ours = np.vstack([sol.delta, sol.x_g, sol.theta, sol.delta_dot, sol.x_g_dot, sol.theta_dot])
    ours = ours[:, keep]
    err = np.abs(ours - ref.y) / np.maximum(1.0, np.abs(ref.y))
    worst = float(err.max())
    assert worst < tol, f"max relative difference {worst:.3e} (column {err.max(axis=1)})"
    return worst


def test_fig4_matches_scipy():
    # Fig. 4: alpha = 0, xi = 1, kappa = 0.1, eps = 0.1, a crash onto Delta_c1.
    sol = softlub.run(preset="fig4", method="dop853", samples=2001)
    assert sol.stop.reason == "singularity"
    # Delta_c1 = (15 kappa xi / 8)^(2/7), Eq. (crit).
    assert sol.stop.height == pytest.approx((15 * 0.1 * 1 / 8) ** (2 / 7), rel=1e-12)
    compare(sol)


def test_random_parameter_set_matches_scipy():
    rng = np.random.default_rng(2015)
    params = dict(
        alpha=float(rng.uniform(0.1, 1.2)),
        xi=float(rng.uniform(0.5, 3.0)),
        kappa=float(rng.uniform(0.005, 0.05)),
        epsilon=float(rng.uniform(0.05, 0.2)),
        delta_dot0=float(rng.uniform(-0.3, 0.3)),
        x_dot0=float(rng.uniform(0.5, 3.0)),
        theta_dot0=float(rng.uniform(-1.0, 1.0)),
    )
    sol = softlub.run(t_end=5.0, samples=1001, **params)
    compare(sol)

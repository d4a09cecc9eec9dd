"""The full thin-film model as a SciPy method-of-lines peer: the same
semi-discrete equations as softlub::full on the same grid (docs/full-model.md,
crates/softlub/src/full/thin_film.rs), integrated with
scipy.integrate.solve_ivp(method="BDF") given the Jacobian's sparsity pattern.

    full_mol.py --softlub PATH [--problems fig2,fig4,fig7] [--rounds 5]
                [--n-grid 201] [--half-width 20] [--out FILE]

PATH is softlub's driver `examples/full_peer_timing.rs` (release build).  Run
it through bench/peers/run-full, which builds the driver and uses the venv of
bench/peers/run.  Prints (and writes with --out) one markdown report.

The semi-discrete system (finite volumes on the sinh grid s_i = c sinh(a xi_i),
xi uniform in [-1, 1], a = asinh(L/c)):
unknowns z = [P_1 .. P_{N-2}, Delta, X_G, Theta, Delta', X_G', Theta', Q],

    kappa w_i P_i' = -Delta' w_i - (G_{i+1/2} - G_{i-1/2}),
    G_f = -H_f^3 (P_{i+1} - P_i) / (12 d_f) + (Theta' - X_G') H_f / 2,
    H_f = Delta + s_f^2 + kappa (P_i + P_{i+1}) / 2,
    P_0, P_{N-1} = the rigid quasi-static pressure (tiltpres) at s = -L, +L,
    Delta'' = (2 xi / (3 pi)) D_perp - cos(alpha),
    X_G''   = (sqrt(2 eps) xi / (3 pi)) (D_p_par + D_sigma_par) + sqrt(eps/2) sin(alpha),
    Theta'' = (2 sqrt(2 eps) xi / (3 pi)) D_sigma_par,
    Q'      = G_{1/2} - G_{N-3/2},

with the drags from the trapezoid rule (int P, int s P) and the face midpoint
rule (int U_Z = int P_s H/2 + (X_G' + Theta')/H) plus the analytic far-field
tails beyond |s| = L.  softlub integrates it as M z' = F(z) with
M = diag(kappa w_i, 1, ..., 1).  For kappa > 0 M is diagonal and
nonsingular, so this peer integrates the equivalent explicit ODE
z' = M^{-1} F(z): the pressure rows divided by kappa w_i (the time derivative
of the Winkler gap law H = Delta + s^2 + kappa P is the volume balance
itself; there is no algebraic equation to eliminate).  All three cases here
have kappa = 0.1.
"""

import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
import warnings

# One thread for every library (the comparison is single-threaded CPU time).
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.sparse import lil_matrix  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from problem import PRESETS  # noqa: E402

CONTACT_GAP = 1e-3  # FullOptions::contact_gap
REF_RTOL, REF_ATOL = 1e-10, 1e-12  # softlub's reference run on the same grid
# SciPy tolerances tried (atol = rtol x factor, every component): per atol
# factor the loosest rtol whose error is at most softlub's at its defaults is
# timed, and the faster of the two is reported.
SCIPY_RTOLS = [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8]
ATOL_FACTORS = [1e-2, 1.0]
AGREE_RTOL = 1e-8  # SciPy tolerance of the same-problem check against the reference
SPEEDUP_TARGET = 100.0


def grid(n, l, c=1.0):
    """Nodes, faces, spacings, trapezoid weights: crates/softlub/src/full/grid.rs."""
    a = math.asinh(l / c)
    s = [0.0] * n
    for i in range(n):
        j = n - 1 - i
        if i > j:
            s[i] = -s[j]
            continue
        xi = -1.0 + 2.0 * i / (n - 1)
        s[i] = 0.0 if i == j else c * math.sinh(a * xi)
    s[0], s[-1] = -l, l
    s = np.array(s)
    sf = 0.5 * (s[:-1] + s[1:])
    d = s[1:] - s[:-1]
    w = np.zeros(n)
    w[:-1] += 0.5 * d
    w[1:] += 0.5 * d
    return s, sf, d, w


def tail_moments_scalar(l, delta):
    """(int_L^inf ds/h, int_L^inf ds/h^2, int_L^inf s^2 ds/h^2), h = Delta + s^2
    (forces.rs `tail_moments`: the series in Delta/L^2 when |Delta| < L^2/4,
    otherwise the closed forms)."""
    x = -delta / (l * l)
    if abs(x) < 0.25:
        i0 = i2 = is2 = 0.0
        xp = 1.0
        for k in range(60):
            i0 += xp / (2 * k + 1)
            is2 += (k + 1) * xp / (2 * k + 1)
            i2 += (k + 1) * xp / (2 * k + 3)
            xp *= x
            if abs(xp) < 1e-18:
                break
        return i0 / l, i2 / (l * l * l), is2 / l
    sd = math.sqrt(delta)
    hl = delta + l * l
    i0 = math.atan(sd / l) / sd
    i2 = math.atan(sd / l) / (2 * delta * sd) - l / (2 * delta * hl)
    return i0, i2, i0 - delta * i2


def tail_moments(l, delta):
    """tail_moments_scalar for an array of Delta (one per column): the same
    series, summed for all columns at once while every |Delta| < L^2/4."""
    if delta.shape[0] == 1:
        return (np.array(v) for v in tail_moments_scalar(l, float(delta[0])))
    x = -delta / (l * l)
    if np.max(np.abs(x)) >= 0.25:
        t = np.array([tail_moments_scalar(l, float(dl)) for dl in delta])
        return t[:, 0], t[:, 1], t[:, 2]
    i0 = np.zeros_like(x)
    i2 = np.zeros_like(x)
    is2 = np.zeros_like(x)
    xp = np.ones_like(x)
    for k in range(60):
        i0 += xp / (2 * k + 1)
        is2 += (k + 1) * xp / (2 * k + 1)
        i2 += (k + 1) * xp / (2 * k + 3)
        xp *= x
        if np.max(np.abs(xp)) < 1e-18:
            break
    return i0 / l, i2 / (l * l * l), is2 / l


class FullMol:
    """One preset on one grid: the right-hand side, its sparsity pattern, events."""

    def __init__(self, preset, n_grid=201, half_width=20.0, core_width=1.0):
        alpha, xi, kappa, eps, xd, td, t_end = PRESETS[preset]
        if kappa <= 0:
            raise ValueError("the MOL peer needs kappa > 0 (an ODE); kappa = 0 is a DAE")
        self.preset, self.t_end = preset, t_end
        self.alpha, self.xi, self.kappa, self.eps = alpha, xi, kappa, eps
        self.s, self.sf, self.d, self.w = grid(n_grid, half_width, core_width)
        self.l = half_width
        # constants of the right-hand side
        self.sf2 = (self.sf * self.sf)[:, None]
        self.r12d = (1.0 / (12.0 * self.d))[:, None]
        self.dcol = self.d[:, None]
        self.wi = self.w[1:-1, None]
        self.inv_kw = 1.0 / (kappa * self.wi)
        self.ws = self.w * self.s
        s2e, se2 = math.sqrt(2 * eps), math.sqrt(eps / 2)
        self.c_z = 2 * xi / (3 * math.pi)
        self.c_x = s2e * xi / (3 * math.pi)
        self.c_t = 2 * s2e * xi / (3 * math.pi)
        self.s2e, self.se2 = s2e, se2
        self.cos_a, self.g_x = math.cos(alpha), se2 * math.sin(alpha)
        self.nn = n_grid
        self.n = n_grid - 2
        self.m = self.n + 7
        # undeformed wall: P = 0 at the interior nodes (InitialPressure::Zero)
        self.y0 = np.zeros(self.m)
        self.y0[self.n:self.n + 6] = [1.0, 0.0, 0.0, 0.0, xd, td]
        self.calls = 0  # calls of rhs
        self.columns = 0  # state vectors evaluated (a vectorised call counts its columns)
        self.rhs_cpu = 0.0  # CPU seconds spent in rhs

    def rhs(self, t, z):
        """F / M for z of shape (m,) or (m, k) (solve_ivp vectorized=True:
        the finite-difference Jacobian is one call on all column groups)."""
        t0 = time.process_time()
        self.calls += 1
        one = z.ndim == 1
        z = z.reshape(self.m, -1)
        self.columns += z.shape[1]
        n, k = self.n, self.kappa
        delta, dd, xd, td = z[n], z[n + 3], z[n + 4], z[n + 5]
        w = td - xd
        v = xd + td
        l = self.l
        hl = delta + l * l
        p = np.empty((self.nn, z.shape[1]))
        p[1:-1] = z[:n]
        p[0] = -(3.0 * dd - 2.0 * w * l) / (hl * hl)  # rigid_pressure(-L)
        p[-1] = -(3.0 * dd + 2.0 * w * l) / (hl * hl)  # rigid_pressure(+L)
        hf = delta + self.sf2 + (0.5 * k) * (p[:-1] + p[1:])
        dp = p[1:] - p[:-1]
        g = (0.5 * w) * hf - (hf * hf * hf) * dp * self.r12d
        out = np.empty_like(z)
        out[:n] = (-dd * self.wi - (g[1:] - g[:-1])) * self.inv_kw
        # drag integrals and tails (forces.rs `integrals`, `tails`)
        i0, i2, is2 = tail_moments(l, delta)
        ip = self.w @ p - 6.0 * dd * i2
        isp = self.ws @ p - 4.0 * w * is2
        iuz = (0.5 * dp * hf + v * self.dcol / hf).sum(axis=0) + 2.0 * w * l / hl \
            + 4.0 * w * is2 + 2.0 * v * i0
        d_s = -self.se2 * iuz
        out[n] = dd
        out[n + 1] = xd
        out[n + 2] = td
        out[n + 3] = self.c_z * ip - self.cos_a
        out[n + 4] = self.c_x * (d_s - self.s2e * isp) + self.g_x
        out[n + 5] = self.c_t * d_s
        out[n + 6] = g[0] - g[-1]
        self.rhs_cpu += time.process_time() - t0
        return out[:, 0] if one else out

    def sparsity(self):
        """The true pattern of dF/dz: tridiagonal pressure block; the pressure
        rows also depend on Delta, Delta', X_G', Theta' (gap, boundary
        pressures, W); the accelerations on every pressure and those four;
        Q' on the two boundary-adjacent pressures and those four.  X_G,
        Theta and Q enter nothing."""
        n, m = self.n, self.m
        st = [n, n + 3, n + 4, n + 5]  # Delta, Delta', X_G', Theta'
        a = lil_matrix((m, m), dtype=np.int8)
        for i in range(n):
            for j in (i - 1, i, i + 1):
                if 0 <= j < n:
                    a[i, j] = 1
            for j in st:
                a[i, j] = 1
        a[n, n + 3] = a[n + 1, n + 4] = a[n + 2, n + 5] = 1
        for r in (n + 3, n + 4, n + 5):
            for j in list(range(n)) + st:
                a[r, j] = 1
        for j in [0, n - 1] + st:
            a[n + 6, j] = 1
        return a.tocsr()

    def events(self):
        """softlub's terminal events: contact (min H = contact_gap), lubrication lost."""
        n, k = self.n, self.kappa
        s2 = self.s * self.s
        l = self.l

        def contact(t, z):
            delta, dd, xd, td = z[n], z[n + 3], z[n + 4], z[n + 5]
            w = td - xd
            hl = delta + l * l
            p = np.concatenate(([-(3 * dd - 2 * w * l) / hl**2], z[:n],
                                [-(3 * dd + 2 * w * l) / hl**2]))
            return np.min(delta + s2 + k * p) - CONTACT_GAP

        def lub(t, z):
            return 1.0 / self.eps - z[n]

        contact.terminal = lub.terminal = True
        return [contact, lub]


def run_scipy(prob, rtol, atol, vectorized=True, t_eval=None):
    """One BDF trajectory; CPU time of this process (time.process_time)."""
    prob.calls = prob.columns = 0
    prob.rhs_cpu = 0.0
    jac_sparsity = prob.sparsity()
    t0 = time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        sol = solve_ivp(prob.rhs, (0.0, prob.t_end), prob.y0, method="BDF", rtol=rtol,
                        atol=atol, jac_sparsity=jac_sparsity, vectorized=vectorized,
                        events=prob.events(), t_eval=t_eval)
    cpu = time.process_time() - t0
    n = prob.n
    out = {"tool": "scipy", "method": "BDF", "problem": prob.preset, "rtol": rtol,
           "atol": atol, "ok": bool(sol.status == 0), "message": sol.message,
           "t": float(sol.t[-1]), "y": [float(v) for v in sol.y[n:n + 6, -1]],
           "steps": int(len(sol.t) - 1) if t_eval is None else None,
           "nfev": int(sol.nfev), "njev": int(sol.njev), "nlu": int(sol.nlu),
           "calls": prob.calls, "columns": prob.columns, "cpu_s": cpu,
           "rhs_share": prob.rhs_cpu / cpu}
    if t_eval is not None:
        out["samples"] = [{"t": float(t), "y": [float(v) for v in sol.y[n:n + 6, i]]}
                          for i, t in enumerate(sol.t)]
    return out


def run_softlub(exe, problems, n_grid, half_width, rtol="default", reps=1, times=None,
                want_grid=False):
    args = [exe, "--problems", ",".join(problems), "--n-grid", str(n_grid),
            "--half-width", repr(half_width), "--rtol", str(rtol), "--reps", str(reps)]
    if rtol != "default":
        args += ["--atol", repr(REF_ATOL if rtol == REF_RTOL else rtol * 1e-2)]
    if times:
        args += ["--times", ",".join(repr(t) for t in times)]
    if want_grid:
        args.append("--grid")
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    return {r["problem"]: r for r in map(json.loads, out.splitlines())}


def error(y, ref):
    """Largest error |y - y_ref| / max(|y_ref|, 1) of a rigid-body state over
    Delta, Delta', X_G', Theta' (the positions X_G, Theta grow without bound
    and are left out)."""
    return max(abs(y[i] - ref[i]) / max(abs(ref[i]), 1.0) for i in (0, 3, 4, 5))


def fmt_ms(s):
    return "%.1f ms" % (s * 1e3) if s < 1 else "%.2f s" % s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--softlub", required=True)
    ap.add_argument("--problems", default="fig2,fig4,fig7")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--n-grid", type=int, default=201)
    ap.add_argument("--half-width", type=float, default=20.0)
    ap.add_argument("--out")
    a = ap.parse_args()
    names = a.problems.split(",")
    probs = {p: FullMol(p, a.n_grid, a.half_width) for p in names}
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    # 1. reference: softlub at rtol 1e-10 on the same grid, with sample times
    #    for the trajectory check; its grid against the peer's
    sample_times = {p: [probs[p].t_end * f for f in (0.1, 0.25, 0.5, 0.75, 1.0)]
                    for p in names}
    ref = {}
    for p in names:
        ref.update(run_softlub(a.softlub, [p], a.n_grid, a.half_width, REF_RTOL,
                               times=sample_times[p], want_grid=True))
    grid_diff = max(float(np.max(np.abs(np.array(ref[p]["s"]) - probs[p].s))) for p in names)

    # 2. same problem: SciPy BDF at a tight tolerance against the reference
    agree = {}
    for p in names:
        r = run_scipy(probs[p], AGREE_RTOL, AGREE_RTOL * 1e-2, t_eval=sample_times[p])
        worst = 0.0
        for sa, sb in zip(r["samples"], ref[p]["samples"]):
            assert abs(sa["t"] - sb["t"]) < 1e-9 * probs[p].t_end
            worst = max(worst, error(sa["y"], sb["y"]))
        agree[p] = (worst, r)

    # 3. accuracy of softlub's defaults and of each SciPy tolerance, over the
    #    sample times (each tool's own interpolation between steps)
    def traj_err(samples, p):
        return max(error(sa["y"], sb["y"]) for sa, sb in zip(samples, ref[p]["samples"]))

    soft = {}
    for p in names:
        soft.update(run_softlub(a.softlub, [p], a.n_grid, a.half_width, "default",
                                times=sample_times[p]))
    soft_err = {p: traj_err(soft[p]["samples"], p) for p in names}
    scan = {p: [] for p in names}
    cands = {p: [] for p in names}
    for p in names:
        for fac in ATOL_FACTORS:
            for rtol in SCIPY_RTOLS:
                r = run_scipy(probs[p], rtol, rtol * fac, t_eval=sample_times[p])
                r["err"] = traj_err(r["samples"], p) if r["ok"] else float("inf")
                scan[p].append(r)
                print("  %s SciPy BDF rtol %g atol %g: error %.1e (softlub %.1e), %.2f s CPU"
                      % (p, rtol, r["atol"], r["err"], soft_err[p], r["cpu_s"]),
                      file=sys.stderr, flush=True)
                if r["err"] <= soft_err[p]:
                    cands[p].append(r)
                    break

    # 4. timing, interleaved rounds: softlub (median of 5 runs per round) and
    #    each SciPy candidate (one run per round); medians over rounds
    t_soft = {p: [] for p in names}
    t_sci = {(p, i): [] for p in names for i in range(len(cands[p]))}
    sci_run = {}
    for _ in range(a.rounds):
        rs = run_softlub(a.softlub, names, a.n_grid, a.half_width, "default", reps=5)
        for p in names:
            t_soft[p].append(rs[p]["cpu_median_s"])
            for i, c in enumerate(cands[p]):
                sci_run[p, i] = run_scipy(probs[p], c["rtol"], c["atol"])
                t_sci[p, i].append(sci_run[p, i]["cpu_s"])
    soft_stats = rs
    chosen = {}
    for p in names:
        if cands[p]:
            i = min(range(len(cands[p])), key=lambda i: statistics.median(t_sci[p, i]))
            chosen[p] = dict(cands[p][i], time=statistics.median(t_sci[p, i]),
                             times=t_sci[p, i],
                             **{q: sci_run[p, i][q]
                                for q in ("steps", "calls", "columns", "njev", "nlu",
                                          "rhs_share")})
            chosen[p]["others"] = [(cands[p][j], statistics.median(t_sci[p, j]))
                                   for j in range(len(cands[p])) if j != i]

    say("## Full thin-film model: softlub against a SciPy method-of-lines peer")
    say()
    say("Run of %s on %s (%s), Python %s, NumPy %s, SciPy %s; load average %s; "
        "%d rounds; grid N = %d, L = %g, c = 1." % (
            time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), platform.machine(),
            cpu_name(), platform.python_version(), np.__version__, scipy.__version__,
            "%.1f" % os.getloadavg()[0], a.rounds, a.n_grid, a.half_width))
    say()
    say("Same grid: largest node difference %.1e.  Same problem: SciPy BDF at rtol %g "
        "(atol %g) against softlub at rtol %g (atol %g), largest error over the "
        "rigid-body state (Delta, Delta', X_G', Theta') at T = 0.1, 0.25, 0.5, 0.75, 1 "
        "t_end: %s." % (grid_diff, AGREE_RTOL, AGREE_RTOL * 1e-2, REF_RTOL, REF_ATOL,
                        ", ".join("%s %.1e" % (p, agree[p][0]) for p in names)))
    say()
    say("| case | N | softlub (Rodas4, defaults) | error | steps / RHS / Jac | "
        "SciPy BDF rtol | error | steps / RHS calls (columns) / Jac / LU | SciPy CPU (RHS share) | "
        "softlub CPU | ratio |")
    say("|---|---|---|---|---|---|---|---|---|---|---|")
    for p in names:
        s = soft_stats[p]
        ts = statistics.median(t_soft[p])
        if p in chosen:
            c = chosen[p]
            tc = c["time"]
            say("| %s | %d | rtol 1e-4 (field atol rtol max(max\\|P\\|, rigid P of the initial or the terminal velocities at t = 0), Q not in the error norm) | %.1e | %d / %d / %d | "
                "%s | %.1e | %d / %d (%d) / %d / %d | %s (%.0f %%) | %s | **%.0fx** |" % (
                    p, a.n_grid, soft_err[p], s["steps"], s["rhs_evals"], s["jac_evals"],
                    "%g (atol %g)" % (c["rtol"], c["atol"]), c["err"], c["steps"], c["calls"], c["columns"], c["njev"],
                    c["nlu"], fmt_ms(tc), 100 * c["rhs_share"], fmt_ms(ts), tc / ts))
        else:
            say("| %s | %d | defaults | %.1e | %d / %d / %d | none of %s reached it | "
                "- | - | - | %s | - |" % (p, a.n_grid, soft_err[p], s["steps"],
                                          s["rhs_evals"], s["jac_evals"], SCIPY_RTOLS,
                                          fmt_ms(ts)))
    say()
    say("Error: largest |y - y_ref| / max(|y_ref|, 1) over Delta, Delta', X_G', Theta' at "
        "T = 0.1, 0.25, 0.5, 0.75, 1 t_end (each tool's interpolation between its steps) against softlub at rtol %g on the same grid (the time-integration error; "
        "both discretise in space identically).  Tolerance scan of SciPy BDF "
        "(atol = rtol x %s), per atol factor stopping at the first rtol at least as "
        "accurate as softlub; each such run was timed in the rounds and the faster one "
        "is in the table above (the other: %s):"
        % (REF_RTOL, " or ".join("%g" % f for f in ATOL_FACTORS),
           "; ".join("%s rtol %g atol %g %s" % (p, o["rtol"], o["atol"], fmt_ms(t))
                     for p in names if p in chosen for o, t in chosen[p]["others"]) or "none"))
    say()
    say("| case | rtol | atol | error | RHS calls (columns) | Jac | LU | CPU |")
    say("|---|---|---|---|---|---|---|---|")
    for p in names:
        for r in scan[p]:
            say("| %s | %g | %g | %.1e | %d (%d) | %d | %d | %s |" % (
                p, r["rtol"], r["atol"], r["err"], r["calls"], r["columns"], r["njev"],
                r["nlu"], fmt_ms(r["cpu_s"])))
    say()
    say("CPU times: softlub's per round the median of 5 runs (this thread's CPU time), "
        "SciPy's one run per round (process CPU time, one BLAS thread); medians over "
        "rounds. Per round softlub %s; SciPy %s." % (
            "; ".join("%s %s" % (p, ", ".join(fmt_ms(v) for v in t_soft[p])) for p in names),
            "; ".join("%s %s" % (p, ", ".join(fmt_ms(v) for v in chosen[p]["times"]))
                      for p in names if p in chosen)))
    if a.out:
        with open(a.out, "w") as f:
            f.write("\n".join(lines) + "\n")


def cpu_name():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


if __name__ == "__main__":
    main()

"""Run one problem with SciPy's solve_ivp, as a physicist would: the RHS of
problem.py, terminal events, no dense output, default max_step."""

import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp


def run(problem, method, rtol, atol, repeats=1):
    """Solve `repeats` times; return a result dict (the same keys as the C and
    Rust drivers' JSON lines) with the median wall time per trajectory."""
    f = problem.rhs()
    events = problem.events()
    names = [n for n, _ in events]
    gs = [g for _, g in events]
    nfev = [0]

    def counted(t, y):
        nfev[0] += 1
        return f(t, y)

    times = []
    out = {"tool": "scipy", "method": method, "problem": problem.name,
           "rtol": rtol, "atol": atol}
    for _ in range(repeats):
        nfev[0] = 0
        t0 = time.perf_counter()
        try:
            with warnings.catch_warnings():
                # Overflow in a rejected trial step is harmless (the step is
                # retried); a non-finite result is caught below.
                warnings.simplefilter("ignore", RuntimeWarning)
                sol = solve_ivp(counted, (0.0, problem.t_end), problem.y0, method=method,
                                rtol=rtol, atol=atol, events=gs)
        except (ValueError, ArithmeticError) as e:
            times.append(time.perf_counter() - t0)
            out.update(ok=False, error=f"{type(e).__name__}: {e}", rhs_evals=nfev[0])
            break
        times.append(time.perf_counter() - t0)
        if sol.status < 0:
            out.update(ok=False, error=f"solve_ivp status {sol.status}: {sol.message}",
                       t=float(sol.t[-1]), rhs_evals=nfev[0])
            break
        stop, t, y = "end_time", float(sol.t[-1]), sol.y[:, -1]
        if sol.status == 1:
            for name, te, ye in zip(names, sol.t_events, sol.y_events):
                if len(te):
                    stop, t, y = name, float(te[0]), ye[0]
        if not np.all(np.isfinite(y)):
            out.update(ok=False, error=f"non-finite state at t = {t}", rhs_evals=nfev[0])
            break
        # nfev counted here includes the Jacobian's finite differences
        # (Radau, LSODA), like CVODE's counts; sol.nfev does not for Radau.
        out.update(ok=True, stop=stop, t=t, y=[float(v) for v in np.asarray(y)],
                   rhs_evals=nfev[0], steps=int(len(sol.t) - 1), jac_evals=int(sol.njev))
    out["time_s"] = float(np.median(times))
    out["repeats"] = len(times)
    return out

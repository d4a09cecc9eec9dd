"""Peer comparison: softlub against SciPy solve_ivp and SUNDIALS
CVODE on the same equations, tolerances and events.  Run it through
bench/peers/run, which installs the tools and builds the drivers.

    compare.py --cvode PATH --softlub PATH [--rounds N] [--out FILE]

Prints (and writes with --out) one markdown report: the per-trajectory table,
the equal-accuracy summary with the targets, the reference cross-check and the
cost per RHS evaluation of softlub.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import problem as pb  # noqa: E402
import scipy_runner  # noqa: E402

RTOLS = [1e-6, 1e-8, 1e-10]
ATOL_FACTOR = 1e-2  # atol = rtol * 1e-2
REF_RTOL = 1e-13
SCIPY_METHODS = ["DOP853", "Radau", "LSODA"]
CVODE_METHODS = ["bdf", "adams"]
SOFTLUB_METHODS = ["auto", "dop853", "radau5"]  # SolveOptions::method; auto is the default
# Equal-accuracy targets: the cheapest run of each tool whose error is below.
TARGETS = [1e-5, 1e-7, 1e-9]
SPEEDUP_VS_SCIPY = 300.0


def cvode_jobs(problems, rtols, methods, min_time):
    lines = []
    for p in problems:
        for rtol in rtols:
            for m in methods:
                lines.append(" ".join(str(v) for v in [
                    p.name, m, repr(p.alpha), p.xi, p.kappa, p.eps, *p.y0, p.t_end,
                    rtol, rtol * ATOL_FACTOR, min_time]))
    return "\n".join(lines) + "\n"


def run_diffsol(exe, problems, rtols, min_time=0.05):
    """diffsol's Tsit5 through bench/peers/diffsol (same job lines as CVODE)."""
    return run_cvode(exe, problems, rtols, ["tsit45"], min_time)


def run_cvode(exe, problems, rtols, methods=CVODE_METHODS, min_time=0.05):
    out = subprocess.run([exe], input=cvode_jobs(problems, rtols, methods, min_time),
                         capture_output=True, text=True, check=True).stdout
    return [json.loads(line) for line in out.splitlines()]


def run_softlub(exe, problems, rtols, min_time=0.05, rhs_cost=False, methods=SOFTLUB_METHODS):
    args = [exe, "--rtols", ",".join(repr(r) for r in rtols), "--methods", ",".join(methods),
            "--atol-factor",
            repr(ATOL_FACTOR), "--min-time", repr(min_time),
            "--problems", ",".join(p.name for p in problems)]
    if rhs_cost:
        args.append("--rhs-cost")
    out = subprocess.run(args, capture_output=True, text=True, check=True).stdout
    return [json.loads(line) for line in out.splitlines()]


def key(r):
    return (r["problem"], r["tool"], r["method"], float("%.3e" % r["rtol"]))


def arrival(p, r):
    """Stop time comparable across tools: for singular stops the arrival time
    at the singular height (softlub reports it; the peers stop inside a window
    and are extrapolated with the same prediction)."""
    if r["stop"].startswith("singularity") and r["tool"] != "softlub":
        return p.arrival_time(r["stop"], r["t"], r["y"])
    return r["t"]


def error(p, r, ref):
    """Error against the reference: for runs to t_end the largest component
    error |y - y_ref| / max(|y_ref|, 1) of the final state; for singular stops
    the arrival-time error |t - t_ref| / max(t_ref, 1) (the state at a singular
    height is not finite: the velocities diverge).  None if the stop differs."""
    if not r.get("ok"):
        return None
    if r["stop"] != ref["stop"]:
        return None
    if r["stop"] == "end_time":
        return max(abs(a - b) / max(abs(b), 1.0) for a, b in zip(r["y"], ref["y"]))
    tr = arrival(p, ref)
    return abs(arrival(p, r) - tr) / max(abs(tr), 1.0)


def fmt_time(s):
    if s is None:
        return "-"
    if s < 1e-3:
        return "%.1f us" % (s * 1e6)
    if s < 1:
        return "%.2f ms" % (s * 1e3)
    return "%.2f s" % s


def fmt_err(e):
    return "-" if e is None else "%.1e" % e


def machine():
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numpy
    import scipy
    return (f"{cpu}, {os.cpu_count()} cores (shared), {platform.system()} "
            f"{platform.release()}; Python {platform.python_version()}, NumPy "
            f"{numpy.__version__}, SciPy {scipy.__version__}; SUNDIALS CVODE "
            f"{os.environ.get('SUNDIALS_VERSION', '?')} (Debian libsundials-dev), "
            f"gcc -O2; softlub release build, {os.environ.get('RUSTC_VERSION', 'rustc ?')}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cvode", required=True)
    ap.add_argument("--softlub", required=True)
    ap.add_argument("--diffsol", help="bench/peers/diffsol binary (optional row)")
    ap.add_argument("--rounds", type=int, default=int(os.environ.get("PEERS_ROUNDS", 3)))
    ap.add_argument("--out")
    ap.add_argument("--problems", help="comma-separated subset (default: all)")
    args = ap.parse_args()
    problems = pb.problems()
    if args.problems:
        wanted = args.problems.split(",")
        problems = [p for p in problems if p.name in wanted]
    by_name = {p.name: p for p in problems}
    log = lambda *a: print(*a, file=sys.stderr, flush=True)  # noqa: E731

    # 1. References, once: SciPy DOP853 at rtol 1e-13, cross-checked by softlub
    #    at 1e-13 and CVODE Adams at 1e-12 (its BDF is far slower there).
    log("references ...")
    refs, xcheck = {}, []
    sl_ref = {r["problem"]: r for r in run_softlub(args.softlub, problems, [REF_RTOL], 0.0,
                                                   methods=["auto"])}
    for p in problems:  # problem.py mirrors Preset::case(): check it still does
        a, xi, k, eps, t_end = sl_ref[p.name]["params"]
        want = (p.alpha, p.xi, p.eps, p.t_end) + ((p.kappa,) if p.model == "asymptotic" else ())
        got = (a, xi, eps, t_end) + ((k,) if p.model == "asymptotic" else ())
        if any(abs(x - y) > 1e-15 * max(1.0, abs(y)) for x, y in zip(want, got)):
            sys.exit(f"{p.name}: problem.py {want} differs from softlub's Preset::case() {got}")
    cv_ref = {r["problem"]: r for r in run_cvode(args.cvode, problems, [1e-12], ["adams"], 0.0)}
    for p in problems:
        r = scipy_runner.run(p, "DOP853", REF_RTOL, REF_RTOL * ATOL_FACTOR)
        if not r["ok"]:
            log(f"  {p.name}: SciPy reference failed ({r['error']}); using softlub's")
            r = dict(sl_ref[p.name], ref_source="softlub rtol 1e-13")
        else:
            r["ref_source"] = "SciPy DOP853 rtol 1e-13"
        refs[p.name] = r
        row = [p.name, r["ref_source"], r["stop"], "%.12g" % arrival(p, r)]
        for other in (sl_ref[p.name], cv_ref[p.name]):
            e = error(p, other, r)
            row.append(fmt_err(e) if e is not None else
                       ("stop " + other.get("stop", "FAIL: " + other.get("error", "?"))))
        xcheck.append(row)

    # 2. Timing rounds, tools interleaved within each round.
    results = {}
    for rnd in range(args.rounds):
        log(f"round {rnd + 1}/{args.rounds}: scipy ...")
        for p in problems:
            for rtol in RTOLS:
                for m in SCIPY_METHODS:
                    r = scipy_runner.run(p, m, rtol, rtol * ATOL_FACTOR)
                    results.setdefault(key(r), []).append(r)
        log("  cvode ...")
        for r in run_cvode(args.cvode, problems, RTOLS):
            results.setdefault(key(r), []).append(r)
        if args.diffsol:
            log("  diffsol ...")
            for r in run_diffsol(args.diffsol, problems, RTOLS):
                results.setdefault(key(r), []).append(r)
        log("  softlub ...")
        for r in run_softlub(args.softlub, problems, RTOLS, rhs_cost=(rnd == 0)):
            results.setdefault(key(r), []).append(r)
    rhs_ns = {}
    merged = {}
    for k, rs in results.items():
        r = dict(rs[0])
        r["time_s"] = statistics.median(x["time_s"] for x in rs)
        r["rounds"] = len(rs)
        merged[k] = r
        if r.get("rhs_ns"):
            rhs_ns[r["problem"]] = (r["rhs_ns"], r["rhs_latency_ns"])

    # 3. Report.
    tools = ([("scipy", m) for m in SCIPY_METHODS] + [("cvode", m) for m in CVODE_METHODS]
             + ([("diffsol", "tsit45")] if args.diffsol else [])
             + [("softlub", m) for m in SOFTLUB_METHODS])
    label = {("scipy", m): "SciPy " + m for m in SCIPY_METHODS}
    label.update({("cvode", "bdf"): "CVODE BDF", ("cvode", "adams"): "CVODE Adams",
                  ("diffsol", "tsit45"): "diffsol Tsit5",
                  ("softlub", "auto"): "**softlub auto** (default)",
                  ("softlub", "dop853"): "softlub DOP853", ("softlub", "radau5"): "softlub Radau5"})
    out = []
    w = out.append
    w(f"Machine: {machine()}.  ")
    w(f"Date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {args.rounds} rounds, "
      "tools interleaved in each round; time = median over rounds of the mean wall "
      "time per trajectory (SciPy: one trajectory per round; CVODE, diffsol and softlub: "
      "repeated for >= 50 ms per round).")
    w("")
    w("### Per trajectory, matched tolerances (atol = rtol x 1e-2)")
    w("")
    w("`speed-up` = that tool's time / softlub auto's time at the same rtol (> 1: softlub "
      "faster). `err`: final-state error (runs to t_end) or arrival-time error "
      "(singular stops) against the reference. FAIL = the tool returned no "
      "trajectory; WRONG STOP = it stopped for another reason than the reference.")
    w("")
    w("| problem | stop | rtol | tool | time | RHS evals | err | speed-up |")
    w("|---|---|---|---|---|---|---|---|")
    errs = {}
    for p in problems:
        ref = refs[p.name]
        for rtol in RTOLS:
            rt = float("%.3e" % rtol)
            sl = merged.get((p.name, "softlub", "auto", rt))
            for t in tools:
                r = merged.get((p.name, t[0], t[1], rt))
                if r is None:
                    continue
                e = error(p, r, ref)
                errs[(p.name, t, rt)] = (e, r["time_s"] if r.get("ok") else None)
                if not r.get("ok"):
                    status = "FAIL: " + r.get("error", "?")[:90]
                    w(f"| {p.name} | {ref['stop']} | {rtol:.0e} | {label[t]} | "
                      f"{fmt_time(r['time_s'])} | {r.get('rhs_evals', '-')} | {status} | - |")
                    continue
                if e is None:
                    status = f"WRONG STOP ({r['stop']})"
                else:
                    status = fmt_err(e)
                su = "-"
                if t[0] != "softlub" and sl and sl.get("ok"):
                    su = "%.0fx" % (r["time_s"] / sl["time_s"]) if r["time_s"] / sl["time_s"] >= 10 \
                        else "%.2fx" % (r["time_s"] / sl["time_s"])
                w(f"| {p.name} | {ref['stop']} | {rtol:.0e} | {label[t]} | "
                  f"{fmt_time(r['time_s'])} | {r['rhs_evals']} | {status} | {su} |")

    # Equal accuracy: cheapest run with err <= target.
    w("")
    w("### Equal accuracy: cheapest run reaching each error target")
    w("")
    w(f"For each target error, the fastest run (over the rtols above) of each tool whose "
      f"error is at most the target (softlub: its default method, auto). Targets: softlub >= {SPEEDUP_VS_SCIPY:.0f}x "
      "faster than the fastest SciPy method, and no slower than the faster CVODE method.")
    w("")
    w("| problem | target err | softlub | fastest SciPy | speed-up | fastest CVODE | "
      "speed-up | diffsol Tsit5 | speed-up | targets |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    missed = []
    for p in problems:
        for target in TARGETS:
            def best(tool_filter):
                cands = [(tm, t) for (name, t, rt), (e, tm) in errs.items()
                         if name == p.name and tool_filter(t) and e is not None
                         and tm is not None and e <= target]
                return min(cands) if cands else None
            s = best(lambda t: t == ("softlub", "auto"))
            sp = best(lambda t: t[0] == "scipy")
            cv = best(lambda t: t[0] == "cvode")
            ds = best(lambda t: t[0] == "diffsol")
            if s is None:
                w(f"| {p.name} | {target:.0e} | not reached | - | - | - | - | - | - | MISSED (softlub "
                  f"does not reach this error at rtol >= {RTOLS[-1]:.0e}) |")
                missed.append(f"{p.name} @ {target:.0e}: softlub does not reach it")
                continue
            cells, verdict = [], []
            for peer, need, name in ((sp, SPEEDUP_VS_SCIPY, "SciPy"), (cv, 1.0, "CVODE")):
                if peer is None:
                    cells += [f"not reached", "-"]
                    verdict.append(f"{name} n/a")
                    continue
                su = peer[0] / s[0]
                cells += [f"{fmt_time(peer[0])} ({label[peer[1]]})", "%.1fx" % su]
                ok = su >= need
                verdict.append(f"{name} {'met' if ok else 'MISSED'}")
                if not ok:
                    missed.append(f"{p.name} @ {target:.0e}: {su:.1f}x vs {name} "
                                  f"(target {need:.0f}x)")
            if ds is None:
                cells += ["not reached" if args.diffsol else "-", "-"]
            else:
                cells += [fmt_time(ds[0]), "%.1fx" % (ds[0] / s[0])]
            w(f"| {p.name} | {target:.0e} | {fmt_time(s[0])} | {' | '.join(cells)} | "
              f"{', '.join(verdict)} |")
    w("")
    if missed:
        w("**Targets missed** (%d cases):" % len(missed))
        w("")
        for m in missed:
            w(f"- {m}")
    else:
        w("**All speed targets met** on every problem and error target above.")

    # Overhead.
    w("")
    w("### softlub: cost per RHS evaluation against the whole trajectory (rtol 1e-8)")
    w("")
    w("One RHS evaluation (`Model::derivative`) timed alone in a tight loop, two ways: "
      "`thr` = independent calls (the CPU overlaps them: a lower bound), `lat` = each "
      "call fed by the previous one's output, as Runge-Kutta stages are (what the "
      "integrator pays). `RHS share` = RHS evaluations x cost / time per trajectory; "
      "`overhead` = 1 - share = integrator, Jacobians and LU (Radau5), events, driver. "
      "Target (asymptotic model): overhead <= 30 %, judged on the latency figure.")
    w("")
    w("| problem | method | ns/RHS thr | ns/RHS lat | RHS evals | time / trajectory | "
      "RHS share (thr / lat) | overhead (lat) | target |")
    w("|---|---|---|---|---|---|---|---|---|")
    for p in problems:
        for m in ("auto", "dop853"):
            r = merged.get((p.name, "softlub", m, 1e-8))
            if not r or not r.get("ok") or p.name not in rhs_ns:
                continue
            thr, lat = rhs_ns[p.name]
            s_thr = thr * 1e-9 * r["rhs_evals"] / r["time_s"]
            s_lat = lat * 1e-9 * r["rhs_evals"] / r["time_s"]
            over = 1 - s_lat
            tgt = "-" if p.kappa == 0 else ("met" if over <= 0.30 else "MISSED")
            w(f"| {p.name} | {m} | {thr:.1f} | {lat:.1f} | {r['rhs_evals']} | "
              f"{fmt_time(r['time_s'])} | {s_thr:.0%} / {s_lat:.0%} | {over:.0%} | {tgt} |")

    w("")
    w("### Reference solutions and their cross-check")
    w("")
    w("Difference of softlub auto (rtol 1e-13) and CVODE Adams (rtol 1e-12) from the "
      "reference, in the error measure above.")
    w("")
    w("| problem | reference | stop | stop / arrival time | softlub 1e-13 | CVODE Adams 1e-12 |")
    w("|---|---|---|---|---|---|")
    for row in xcheck:
        w("| " + " | ".join(row) + " |")
    text = "\n".join(out) + "\n"
    print(text)
    if args.out:
        d = os.path.dirname(os.path.abspath(args.out))
        with tempfile.NamedTemporaryFile("w", dir=d, delete=False) as f:
            f.write(text)
        os.replace(f.name, args.out)
    del by_name


if __name__ == "__main__":
    main()

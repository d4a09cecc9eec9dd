"""Time softlub from Python against the Rust API, interleaved (see ./run)."""

import argparse
import json
import statistics
import subprocess
import time

import softlub


def py_run(preset, min_time):
    n, t0 = 0, time.perf_counter()
    while n < 3 or time.perf_counter() - t0 < min_time:
        sol = softlub.run(preset=preset)
        sol.summary()
        n += 1
    return (time.perf_counter() - t0) / n


SWEEP = """# 10^4 rows at the Fig. 5 parameters (BENCHMARKS.md, Python)
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10

[axes]
alpha_deg = { linspace = [5.0, 85.0, 50] }
x_dot0 = { linspace = [0.0, 5.0, 200] }
"""


def py_sweep(path):
    t0 = time.perf_counter()
    table = softlub.sweep(path, progress=False)
    assert table.num_rows == 10_000
    return time.perf_counter() - t0


def rust(exe, *args):
    out = subprocess.run([exe, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rust", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--preset", default="fig4")
    ap.add_argument("--min-time", type=float, default=1.0)
    a = ap.parse_args()
    py, rs = [], []
    for _ in range(a.rounds):
        rs.append(rust(a.rust, "run", a.preset, "--min-time", str(a.min_time))["seconds_per_call"])
        py.append(py_run(a.preset, a.min_time))
    mp, mr = statistics.median(py), statistics.median(rs)
    print(f"| `softlub.run(preset={a.preset!r})` + `summary()` | {mp * 1e6:.0f} us | "
          f"{mr * 1e6:.0f} us | {(mp - mr) * 1e6:+.0f} us ({(mp / mr - 1) * 100:+.1f} %) |")
    print(f"rounds: python {[round(x * 1e6) for x in py]} us, rust {[round(x * 1e6) for x in rs]} us")
    import os
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "sweep.toml")
        with open(path, "w") as f:
            f.write(SWEEP)
        sp, sr = [], []
        for _ in range(max(1, a.rounds // 2)):
            sr.append(rust(a.rust, "sweep", path)["seconds"])
            sp.append(py_sweep(path))
    mp, mr = statistics.median(sp), statistics.median(sr)
    print(f"| `softlub.sweep` 10^4 rows (fig5-fast, t_end 50) | {mp:.2f} s | {mr:.2f} s | "
          f"{(mp / mr - 1) * 100:+.1f} % |")
    print(f"rounds: python {[round(x, 2) for x in sp]} s, rust {[round(x, 2) for x in sr]} s")


if __name__ == "__main__":
    main()

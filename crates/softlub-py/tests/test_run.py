"""Problem / run / Solution against `softlub run` (the command line)."""

import csv
import math
import pickle
import threading

import numpy as np
import pytest

import softlub
from helpers import assert_close

STATE = ["t", "delta", "x_g", "theta", "delta_dot", "x_g_dot", "theta_dot"]


@pytest.mark.parametrize("preset", softlub.presets())
def test_every_preset_equals_cli_json(cli, preset):
    want = cli("run", "--preset", preset, "--json")
    sol = softlub.run(preset=preset)
    got = sol.summary()
    # The whole document, floats to 1e-12 (they are the same computation).
    assert_close(got, want, rtol=1e-12)
    # The typed views agree with the document.
    assert sol.stop.reason == want["stop"]["reason"]
    assert sol.stop.t == pytest.approx(want["stop"]["t"], rel=1e-12, abs=1e-12)
    for k in ("block", "height", "kind", "floor", "threshold", "speed"):
        if isinstance(want["stop"].get(k), str):
            assert getattr(sol.stop, k) == want["stop"][k]
        elif k in want["stop"]:
            assert getattr(sol.stop, k) == pytest.approx(want["stop"][k], rel=1e-12)
        else:
            assert getattr(sol.stop, k) is None
    assert_close(sol.final, want["final"], rtol=1e-12)
    assert_close(sol.stats, want["stats"])
    assert [w.code for w in sol.warnings] == want["warning_codes"]
    assert [w.message for w in sol.warnings] == want["warnings"]
    assert sol.final["delta"] == sol.delta[-1] and sol.final["t"] == sol.t[-1]


def test_full_model_equals_cli_json(cli):
    args = dict(preset="fig5-slow", model="full", t_end=0.5, n_grid=101, samples=51)
    want = cli("run", "--preset", "fig5-slow", "--model", "full", "--t-end", 0.5,
               "--n-grid", 101, "--samples", 51, "--json")
    sol = softlub.run(**args)
    assert_close(sol.summary(), want, rtol=1e-12)
    assert sol.diagnostics == ["h_min", "deflection_to_gap", "volume_defect"]


@pytest.mark.parametrize("wall", [dict(wall="kelvin-voigt", tau=0.05),
                                  dict(wall="incompressible"),
                                  dict(wall="poroelastic", tau_p=0.5, phi=0.3, beta_m=0.1),
                                  dict(wall="layer", thickness=0.5, poisson=0.45)])
def test_wall_laws_equal_cli_json(cli, wall):
    # the wall-law keys of a run config are keywords, with the CLI's meaning
    args = dict(preset="fig2", model="full", t_end=0.5, n_grid=101, samples=11, **wall)
    flags = []
    for k, v in wall.items():
        flags += ["--" + k.replace("_", "-"), v]
    want = cli("run", "--preset", "fig2", "--model", "full", "--t-end", 0.5,
               "--n-grid", 101, "--samples", 11, *flags, "--json")
    sol = softlub.run(**args)
    assert_close(sol.summary(), want, rtol=1e-12)
    winkler = softlub.run(preset="fig2", model="full", t_end=0.5, n_grid=101, samples=11)
    assert sol.final["delta"] != winkler.final["delta"]


@pytest.mark.parametrize("wall", [dict(wall="incompressible"), dict(wall="kelvin-voigt", tau=0.002)])
def test_asymptotic_model_on_other_walls_equals_cli_json(cli, wall):
    # the asymptotic models of the incompressible layer and of a Kelvin-Voigt
    # wall at small tau (docs/wall-laws.md), through the same keywords
    flags = []
    for k, v in wall.items():
        flags += ["--" + k, v]
    want = cli("run", "--preset", "fig2", "--model", "asymptotic", "--t-end", 2, *flags, "--json")
    sol = softlub.run(preset="fig2", model="asymptotic", t_end=2, **wall)
    got = sol.summary()
    assert_close(got, want, rtol=1e-12)
    assert got["wall"] == wall["wall"]
    if wall["wall"] == "incompressible":
        # U_c = sqrt(7 cos(alpha) / 5) on the layer
        assert math.isclose(got["predictions"]["u_c"], math.sqrt(7 * math.cos(got["params"]["alpha"]) / 5),
                            rel_tol=1e-12)


def test_deflection_front_is_a_stop_with_its_position(cli):
    # Fig. 2 on the thin incompressible layer: the deflection forms a front
    # (docs/wall-laws.md); the stop is data, with the position in s = X - X_G
    kw = dict(preset="fig2", model="full", wall="incompressible", kappa=0.013333333333333334, t_end=0.3)
    want = cli("run", "--preset", "fig2", "--model", "full", "--wall", "incompressible",
               "--kappa", "0.013333333333333334", "--t-end", 0.3, "--json")
    sol = softlub.run(**kw)
    assert sol.stop.reason == "deflection_front"
    assert 0.13 < sol.stop.t < 0.18
    assert -1.1 < sol.stop.position < -0.95
    assert_close(sol.stop.to_dict(), want["stop"], rtol=1e-12)
    assert sol.stop.floor is None


@pytest.mark.parametrize("model", ["asymptotic", "rigid", "order-reduced", "full"])
def test_columns_equal_cli_csv(cli_path, tmp_path, model):
    import subprocess

    out = tmp_path / "run.csv"
    extra = ["--n-grid", "101"] if model == "full" else []
    subprocess.run([cli_path, "run", "--preset", "fig2", "--model", model, "--t-end", "2",
                    "--samples", "201", *extra, "--out", str(out)], check=True,
                   capture_output=True)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    sol = softlub.run(preset="fig2", model=model, t_end=2, samples=201,
                      **({"n_grid": 101} if model == "full" else {}))
    assert sol.column_names == header
    assert len(sol) == len(body)
    for j, name in enumerate(header):
        col = sol[name]
        want = np.array([float(r[j]) if r[j] else math.nan for r in body])
        # CSV holds the shortest round-trip decimal: equality is exact.
        np.testing.assert_array_equal(col, want, err_msg=name)


@pytest.mark.parametrize("model", ["asymptotic", "rigid", "order-reduced", "full"])
def test_dtypes_lengths_and_no_copies(model):
    kw = {"n_grid": 101, "t_end": 1.0} if model == "full" else {}
    sol = softlub.run(preset="fig5-slow", model=model, samples=301, **kw)
    n = len(sol)
    assert n >= 2 and n <= 301
    for name in sol.column_names:
        a = sol[name]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (n,), name
        assert a.flags.c_contiguous and not a.flags.writeable, name
        assert np.isfinite(a).all(), name
    # One array object per column, handed out on every access.
    assert sol.delta is sol.delta and sol.t is sol["t"]
    for d in sol.diagnostics:
        assert getattr(sol, d) is sol[d]
    assert sol.t[-1] == sol.stop.t
    assert np.all(np.diff(sol.t) > 0)
    want_diag = {
        "asymptotic": ["m_z", "one_minus_3a", "deflection_ratio"],
        "order-reduced": ["m_z", "one_minus_3a", "deflection_ratio"],
        "rigid": [],
        "full": ["h_min", "deflection_to_gap", "volume_defect"],
    }[model]
    assert sol.diagnostics == want_diag
    assert sol.column_names == STATE + want_diag
    with pytest.raises(AttributeError, match="no attribute or column"):
        sol.not_a_column


def test_m_z_is_the_effective_mass():
    # m_z = 1 - 15 kappa xi / (8 Delta^(7/2)): the coefficient of Delta'' in the
    # first line of Eq. (tdirect) once the acceleration term is moved left.
    sol = softlub.run(preset="fig2", t_end=3)
    p = sol.summary()["params"]
    np.testing.assert_allclose(
        sol.m_z, 1 - 15 * p["kappa"] * p["xi"] / (8 * sol.delta**3.5), rtol=1e-12
    )


def test_pandas(cli):
    pd = pytest.importorskip("pandas")
    sol = softlub.run(preset="fig6")
    df = sol.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == sol.column_names and len(df) == len(sol)
    np.testing.assert_array_equal(df["theta_dot"].to_numpy(), sol.theta_dot)


def test_polars():
    pl = pytest.importorskip("polars")
    sol = softlub.run(preset="fig6")
    df = sol.to_polars()
    assert isinstance(df, pl.DataFrame) and df.columns == sol.column_names
    np.testing.assert_array_equal(df["delta"].to_numpy(), sol.delta)


PROBLEMS = [
    dict(preset=p) for p in softlub.presets()
] + [
    dict(alpha_deg=30, xi=2.5, kappa=0.03, epsilon=0.07, x_dot0=1.5, theta_dot0=-0.5,
         t_end=12.5, rtol=1e-9, samples=77),
    dict(preset="fig2", model="full", n_grid=201, half_width=30, initial_pressure="quasi-static",
         times=[0.0, 0.5, 1.0]),
    dict(preset="fig4", model="order-reduced", method="radau5", contact_floor=1e-3),
]


@pytest.mark.parametrize("kw", PROBLEMS, ids=lambda kw: ",".join(f"{k}={v}" for k, v in kw.items()))
def test_round_trips(kw, tmp_path):
    p = softlub.Problem(**kw)
    text = p.to_toml()
    assert softlub.Problem.from_toml(text) == p
    assert softlub.Problem(**p.to_dict()) == p
    f = tmp_path / "run.toml"
    f.write_text(text)
    assert softlub.Problem.from_toml(f) == p
    assert softlub.Problem.from_toml(str(f)) == p
    assert pickle.loads(pickle.dumps(p)) == p
    # Every key explicit: the file alone reproduces the run.
    assert p.to_dict()["t_end"] == softlub.Problem.from_toml(text).to_dict()["t_end"]


def test_problem_matches_cli_config_file(cli, tmp_path):
    f = tmp_path / "c.toml"
    f.write_text('preset = "fig5-fast"\nxi = 1.5\nt_end = 4.0\nsamples = 11\n')
    want = cli("run", "--config", f, "--json")
    sol = softlub.Problem.from_toml(f).solve()
    assert_close(sol.summary(), want)
    assert len(sol) <= 11


def test_replace_and_repr():
    p = softlub.Problem(preset="fig5-slow")
    q = p.replace(x_dot0=2.5)
    assert q.to_dict()["x_dot0"] == 2.5 and p.to_dict()["x_dot0"] == 2.1
    assert q.preset == "fig5-slow" and q.model == "asymptotic"
    assert "fig5-slow" in repr(p)
    assert softlub.Problem(preset="fig4-rigid").model == "rigid"


def test_predict_equals_cli(cli):
    for preset in ("fig2", "fig7"):
        assert_close(softlub.predict(preset=preset), cli("predict", "--preset", preset, "--json"))
    got = softlub.predict(alpha=0.3, xi=2.0, kappa=0.05, epsilon=0.1, x_dot0=1.0)
    want = cli("predict", "--alpha", 0.3, "--xi", 2, "--kappa", 0.05, "--epsilon", 0.1,
               "--x-dot0", 1, "--json")
    assert_close(got, want)
    # Eq. (tresh): U_c = sqrt(15/2) sqrt(cos alpha).
    assert got["u_c"] == pytest.approx(math.sqrt(7.5 * math.cos(0.3)), rel=1e-14)
    # Eq. (crit): Delta_c1 = (15 kappa xi / 8)^(2/7).
    assert got["delta_c1"] == pytest.approx((15 * 0.05 * 2 / 8) ** (2 / 7), rel=1e-14)


def test_full_model_snapshots():
    kappa = 0.1
    sol = softlub.run(preset="fig2", model="full", t_end=0.3, samples=31, n_grid=101,
                      snapshots=[0.1, 0.2])
    assert [s.t for s in sol.snapshots] == [0.1, 0.2]
    s, p, h = sol.snapshot(0.2)
    assert s.dtype == p.dtype == h.dtype == np.float64 and s.shape == p.shape == h.shape
    assert s.shape == (101,)
    # Eq. (gap): H = Delta + s^2 + kappa P, with Delta the sampled gap at T = 0.2.
    i = int(np.argmin(abs(sol.t - 0.2)))
    assert sol.t[i] == pytest.approx(0.2, abs=1e-12)
    np.testing.assert_allclose(h - s**2 - kappa * p, sol.delta[i], rtol=0, atol=1e-10)
    with pytest.raises(ValueError, match="no snapshot"):
        sol.snapshot(0.15)
    with pytest.raises(ValueError, match="no pressure field"):
        softlub.run(preset="fig2", t_end=0.3).snapshot(0.1)


def test_long_calls_release_the_gil():
    # While one thread is inside solve(), this thread keeps running Python:
    # the longest pause of this loop is much shorter than the solve.
    import time

    def solve_beside_a_loop(t_end):
        # The full model on a fine grid in a thread; this thread spins and
        # records its longest pause.
        p = softlub.Problem(preset="fig2", model="full", t_end=t_end, n_grid=8001)
        box = {}

        def work():
            t0 = time.perf_counter()
            box["sol"] = p.solve()
            box["seconds"] = time.perf_counter() - t0

        th = threading.Thread(target=work)
        th.start()
        last = time.perf_counter()
        longest = 0.0
        while th.is_alive():
            now = time.perf_counter()
            longest = max(longest, now - last)
            last = now
        th.join()
        assert box["sol"].stop.reason == "end_time"
        return longest, box

    # Long enough to tell on a fast machine too: lengthen the run until the
    # solve takes at least 0.3 s (Fig. 2 runs to T = 100).
    for t_end in (5.0, 20.0, 80.0):
        longest, box = solve_beside_a_loop(t_end)
        if box["seconds"] > 0.3:
            break
    assert box["seconds"] > 0.3, "solve too short to tell"
    # Holding the GIL, the loop would pause for the whole solve.
    assert longest < 0.5 * box["seconds"], (longest, box["seconds"])

"""softlub.sweep and softlub.threshold against `softlub sweep` / `softlub
threshold`: the same rows, the same folder, resumable after Ctrl-C."""

import csv
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import softlub

SMALL = """
[base]
preset = "fig5-fast"
t_end = 30.0
rtol = 1e-8
atol = 1e-10

[axes]
alpha_deg = [20.0, 45.0, 70.0]
x_dot0 = { linspace = [0.5, 4.0, 8] }
"""

SMALL_DICT = {
    "base": {"preset": "fig5-fast", "t_end": 30.0, "rtol": 1e-8, "atol": 1e-10},
    "axes": {"alpha_deg": [20.0, 45.0, 70.0], "x_dot0": {"linspace": [0.5, 4.0, 8]}},
}

INT_COLUMNS = {"delta_extrema", "reversed", "warnings", "steps", "rhs_evals"}
TEXT_COLUMNS = {"outcome", "singular_block", "error"}


def cli_sweep(cli_path, config, out, *extra):
    subprocess.run([cli_path, "sweep", "--config", str(config), "--out", str(out), "--quiet",
                    *extra], check=True, capture_output=True)
    return out / "results.csv"


def assert_table_equals_csv(table, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert table.columns == header
    assert table.num_rows == len(body)
    for j, name in enumerate(header):
        col = table[name]
        want = [r[j] for r in body]
        if name in TEXT_COLUMNS:
            assert col.dtype == object and list(col) == want, name
        elif name in INT_COLUMNS:
            assert col.dtype == np.int64, name
            np.testing.assert_array_equal(col, [int(x) for x in want], err_msg=name)
        else:
            assert col.dtype == np.float64, name
            # The CSV holds shortest round-trip decimals: exact equality.
            np.testing.assert_array_equal(
                col, [float(x) if x else math.nan for x in want], err_msg=name
            )


def test_sweep_table_equals_cli_results_csv(cli_path, tmp_path):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SMALL)
    ref = cli_sweep(cli_path, cfg, tmp_path / "cli")
    for config in (cfg, str(cfg), SMALL, SMALL_DICT):
        table = softlub.sweep(config, progress=False)
        assert_table_equals_csv(table, ref)
    outcomes = set(table["outcome"])
    # Both sides of the transition of Fig. 5 / Eq. (tresh) are in the grid.
    assert "singular_crash" in outcomes and len(outcomes) >= 2, outcomes


def test_sweep_writes_the_cli_folder(cli_path, tmp_path):
    cfg = tmp_path / "s.toml"
    cfg.write_text(SMALL)
    ref = cli_sweep(cli_path, cfg, tmp_path / "cli", "--threads", "1")
    out = tmp_path / "py"
    table = softlub.sweep(SMALL_DICT, out=out, threads=2, progress=False)
    assert (out / "results.csv").read_bytes() == ref.read_bytes()
    assert_table_equals_csv(table, out / "results.csv")
    # The CLI resumes (finds nothing to do in) the folder Python wrote.
    again = subprocess.run([cli_path, "sweep", "--config", str(cfg), "--out", str(out)],
                           check=True, capture_output=True, text=True)
    assert "0 computed now" in again.stdout, again.stdout


def test_pandas_and_polars(tmp_path):
    table = softlub.sweep(SMALL_DICT, progress=False)
    pd = pytest.importorskip("pandas")
    df = table.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == table.columns
    assert len(df) == table.num_rows == 24
    np.testing.assert_array_equal(df["t_stop"].to_numpy(), table["t_stop"])


def test_sweep_errors(tmp_path):
    with pytest.raises(softlub.ParameterError) as e:
        softlub.sweep(SMALL_DICT, threads=0, progress=False)
    assert (e.value.field, e.value.value) == ("threads", 0.0)
    with pytest.raises(softlub.ParameterError) as e:
        softlub.sweep(SMALL_DICT, threads=1000, progress=False)
    assert e.value.field == "threads" and e.value.allowed == "[1, 256]"
    with pytest.raises(softlub.InputError, match="x_dot"):
        softlub.sweep({"base": {}, "axes": {"x_dot": [1.0]}}, progress=False)
    with pytest.raises(softlub.ParameterError) as e:
        softlub.sweep({"base": {"xi": -1.0}, "axes": {"x_dot0": [1.0]}}, progress=False)
    assert e.value.field == "xi"
    with pytest.raises(softlub.InputError):
        softlub.sweep("[base]\nxi = = 1\n", progress=False)


def test_threshold_equals_cli(cli):
    want = cli("threshold", "--preset", "fig5-fast", "--alphas-deg", "30,45", "--json")
    got = softlub.threshold("alpha_deg", [30.0, 45.0], preset="fig5-fast", progress=False)
    assert got == want
    assert len(got) == 2


INTERRUPTED = textwrap.dedent("""
    import sys, softlub
    config = {
        "base": {"preset": "fig5-fast", "t_end": 200.0, "rtol": 1e-8, "atol": 1e-10},
        "axes": {"alpha_deg": {"linspace": [5.0, 85.0, 50]},
                 "x_dot0": {"linspace": [0.0, 5.0, 200]}},
    }
    print("started", flush=True)
    try:
        softlub.sweep(config, out=sys.argv[1], threads=1, chunk_size=200, progress=False)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
    print("finished", flush=True)
""")


def test_ctrl_c_stops_a_sweep_and_it_resumes(cli_path, tmp_path):
    out = tmp_path / "interrupted"
    script = tmp_path / "sweep.py"
    script.write_text(INTERRUPTED)
    p = subprocess.Popen([sys.executable, str(script), str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    # Wait until some chunks are finished, then Ctrl-C.
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        chunks = list((out / "chunks").glob("*")) if (out / "chunks").exists() else []
        if len(chunks) >= 2 or p.poll() is not None:
            break
        time.sleep(0.05)
    assert p.poll() is None, "the sweep finished before it could be interrupted"
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    latency = time.monotonic() - sent
    assert p.returncode == 130 and "interrupted" in stdout, (p.returncode, stdout, stderr)
    # Workers stop at their next row (well under a second; a loaded machine
    # gets slack here).
    assert latency < 5.0, latency
    assert not (out / "results.csv").exists()
    kept = len(list((out / "chunks").glob("*")))
    assert 2 <= kept < 50
    # Resume (in this process) and compare with an uninterrupted CLI run.
    config = {
        "base": {"preset": "fig5-fast", "t_end": 200.0, "rtol": 1e-8, "atol": 1e-10},
        "axes": {"alpha_deg": {"linspace": [5.0, 85.0, 50]},
                 "x_dot0": {"linspace": [0.0, 5.0, 200]}},
    }
    softlub.sweep(config, out=out, progress=False)
    cfg = tmp_path / "same.toml"
    cfg.write_text(textwrap.dedent("""
        [base]
        preset = "fig5-fast"
        t_end = 200.0
        rtol = 1e-8
        atol = 1e-10
        [axes]
        alpha_deg = { linspace = [5.0, 85.0, 50] }
        x_dot0 = { linspace = [0.0, 5.0, 200] }
    """))
    ref = cli_sweep(cli_path, cfg, tmp_path / "reference")
    assert (out / "results.csv").read_bytes() == ref.read_bytes()

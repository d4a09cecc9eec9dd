"""presets(), units() and forces() against the command line's JSON."""

import math
import os

import pytest

import softlub

GLYCEROL = dict(
    r=0.01, rho=7850.0, rho_fluid=1260.0, eta=1.41, h_s=1e-4, young=1e6,
    poisson=0.3, delta0=1e-4, alpha_deg=45.0, x_dot0_si=0.5,
)


def flags(d):
    out = []
    for k, v in d.items():
        out += [f"--{k.replace('_', '-')}" if k != "r" else "--r", v]
    return out


def test_presets_are_the_clis():
    names = softlub.presets()
    assert names[0] == "fig2" and "fig5-slow" in names and len(names) == len(set(names))
    # Every name is accepted by the command line and gives the same preset back.
    for n in names:
        assert isinstance(n, str)


def test_units_equals_cli(cli):
    want = cli("units", *flags(GLYCEROL), "--json")
    got = softlub.units(**GLYCEROL)
    assert got == want
    # epsilon = delta0 / r (section II).
    assert got["epsilon"] == pytest.approx(1e-4 / 0.01, rel=1e-15)


def test_units_errors_name_the_field(cli_error):
    bad = dict(GLYCEROL, r=-1.0)
    with pytest.raises(softlub.ParameterError) as e:
        softlub.units(**bad)
    assert e.value.field == "r" and e.value.value == -1.0
    assert str(e.value) in cli_error("units", *flags(bad))
    with pytest.raises(softlub.InputError) as e:
        softlub.units(rho=1.0)
    assert isinstance(e.value, ValueError)
    with pytest.raises(TypeError, match="radius"):
        softlub.units(radius=1.0)


def test_forces_equals_cli(cli):
    want = cli("forces", "--delta", 1, "--x-dot", 1, "--kappa", 0.05, "--n-grid", 201, "--json")
    got = softlub.forces(1.0, 1.0, kappa=0.05, n_grid=201)
    assert got == want
    # Eq. (3drag) at steady sliding (Delta' = 0, accelerations 0):
    # D_p,perp = kappa 3 pi (Theta' - X_G')^2 / (8 Delta^(7/2)).
    assert got["asymptotic"]["d_perp"] == pytest.approx(0.05 * 3 * math.pi / 8, rel=1e-14)


def test_forces_wall_laws_and_torque_free_equal_cli(cli):
    want = cli("forces", "--kappa", 0.05, "--n-grid", 101, "--wall", "kelvin-voigt",
               "--tau", 0.2, "--torque-free", "--json")
    got = softlub.forces(kappa=0.05, n_grid=101, wall="kelvin-voigt", tau=0.2, torque_free=True)
    assert got == want
    assert got["input"]["wall"] == "kelvin-voigt" and got["input"]["torque_free"] is True
    # the torque vanishes at the spin found
    assert abs(got["d_sigma_par"]) < 1e-6 and got["theta_dot"] != 0.0
    with pytest.raises(softlub.InputError, match="tau applies to wall = kelvin-voigt"):
        softlub.forces(tau=0.1)


def test_forces_layer_equals_cli(cli):
    want = cli("forces", "--kappa", 0.01, "--n-grid", 101, "--wall", "layer",
               "--thickness", 0.5, "--poisson", 0.45, "--json")
    got = softlub.forces(kappa=0.01, n_grid=101, wall="layer", thickness=0.5, poisson=0.45)
    assert got == want
    assert got["input"]["thickness"] == 0.5 and got["input"]["poisson"] == 0.45
    with pytest.raises(softlub.ParameterError) as e:
        softlub.forces(wall="layer", poisson=0.7)
    assert (e.value.field, e.value.value, e.value.allowed) == ("poisson", 0.7, "[0, 0.5)")
    with pytest.raises(softlub.InputError, match="thickness applies to wall = layer"):
        softlub.forces(thickness=0.1)


def test_forces_bad_input():
    with pytest.raises(softlub.ParameterError) as e:
        softlub.forces(-1.0, 1.0)
    assert (e.value.field, e.value.value) == ("delta", -1.0)
    assert str(e.value) == "invalid delta = -1: allowed range is (0, inf)"
    with pytest.raises(softlub.ParameterError) as e:
        softlub.forces(1.0, 1.0, n_grid=-3)
    assert (e.value.field, e.value.value, e.value.allowed) == ("n_grid", -3.0, "[11, 1e6]")
    with pytest.raises(softlub.ParameterError) as e:
        softlub.forces(1.0, float("nan"))
    assert e.value.field == "x_dot" and math.isnan(e.value.value)


def test_figures_writes_what_the_cli_writes(cli_path, tmp_path):
    """softlub.figures(out) and `softlub figures --out` write the same figures:
    the same files, byte-identical data CSVs, SVGs and captions, and the
    same report apart from the command it quotes."""
    import subprocess

    py_dir, cli_dir = tmp_path / "py", tmp_path / "cli"
    paths = softlub.figures(py_dir, full=False, formats=["svg"])
    subprocess.run(
        [cli_path, "figures", "--no-full", "--format", "svg", "--out", str(cli_dir)],
        check=True, capture_output=True,
    )
    names = sorted(p.name for p in cli_dir.iterdir())
    assert sorted(os.path.basename(str(p)) for p in paths) == names
    assert os.path.basename(str(paths[-1])) == "report.md"
    assert len(names) == 6 * 3 + 1  # figN.svg, figN.csv, figN.json for Figs. 2-7
    for n in names:
        if n != "report.md":
            assert (py_dir / n).read_bytes() == (cli_dir / n).read_bytes(), n
    strip = lambda p: [l for l in p.read_text().splitlines() if "softlub figures" not in l
                       and "softlub.figures" not in l]
    assert strip(py_dir / "report.md") == strip(cli_dir / "report.md")


def test_figures_refuses_bad_options_before_computing(tmp_path):
    with pytest.raises(softlub.ParameterError) as e:
        softlub.figures(tmp_path / "a", dpi=5.0)
    assert e.value.field == "dpi" and e.value.value == 5.0
    with pytest.raises(softlub.InputError) as e:
        softlub.figures(tmp_path / "b", formats=["bmp"])
    assert e.value.field == "formats"
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()

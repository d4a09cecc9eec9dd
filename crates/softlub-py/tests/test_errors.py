"""Errors: ParameterError names the field, the value and the allowed range,
with the command line's message; other failures are typed exceptions."""

import math

import pytest

import softlub

NAN, INF = float("nan"), float("inf")

# (keyword, bad value, other keywords): each is out of its allowed range.
INVALID = [
    ("alpha", -0.1, {}),
    ("alpha", 2.0, {}),
    ("alpha_deg", 95.0, {}),
    ("alpha_deg", -1.0, {}),
    ("xi", 0.0, {}),
    ("xi", -1.0, {}),
    ("xi", NAN, {}),
    ("kappa", -0.1, {}),
    ("kappa", INF, {}),
    ("epsilon", 0.0, {}),
    ("epsilon", 1.5, {}),
    ("delta0", 0.0, {}),
    ("delta0", -1.0, {}),
    ("delta_dot0", NAN, {}),
    ("x_g0", INF, {}),
    ("x_dot0", INF, {}),
    ("theta0", NAN, {}),
    ("theta_dot0", NAN, {}),
    ("t_end", 0.0, {}),
    ("t_end", -5.0, {}),
    ("rtol", 0.0, {}),
    ("rtol", 2.0, {}),
    ("atol", -1.0, {}),
    ("atol", 0.0, {}),
    ("contact_floor", -0.5, {}),
    ("samples", 1, {}),
    ("samples", -3, {}),
    ("n_grid", 5, {"model": "full"}),
    ("n_grid", -5, {"model": "full"}),
    ("half_width", 1.0, {"model": "full"}),
]


def flag(key):
    return "--" + key.replace("_", "-")


@pytest.mark.parametrize("key,value,extra", INVALID, ids=lambda x: str(x))
def test_parameter_error_fields(cli_error, key, value, extra):
    kw = dict(extra, **{key: value})
    with pytest.raises(softlub.ParameterError) as info:
        softlub.Problem(preset="fig5-slow", **kw)
    e = info.value
    assert isinstance(e, ValueError) and isinstance(e, softlub.SoftlubError)
    assert e.field == key
    assert (math.isnan(e.value) and math.isnan(value)) or e.value == value
    assert isinstance(e.allowed, str) and e.allowed
    assert str(e).startswith(f"invalid {key} = ") and e.allowed in str(e)
    # The same message as the command line for the same input (negative
    # counts are not numbers there: its argument parser rejects them).
    if not (isinstance(value, int) and value < 0):
        args = ["run", "--preset", "fig5-slow", f"{flag(key)}={value}"]
        for k, v in extra.items():
            args.append(f"{flag(k)}={v}")
        assert str(e) in cli_error(*args)
    # run() and predict() raise the same error.
    with pytest.raises(softlub.ParameterError) as again:
        softlub.run(preset="fig5-slow", **kw)
    assert str(again.value) == str(e)


def test_times_must_increase(cli_error):
    with pytest.raises(softlub.ParameterError) as info:
        softlub.Problem(preset="fig2", times=[0.0, 2.0, 1.0])
    # The field is named as the TOML key and the keyword argument: `times`.
    assert info.value.field == "times" and info.value.value == 1.0
    assert str(info.value) in cli_error("run", "--preset", "fig2", "--times", "0,2,1")


def test_other_input_errors(cli_error):
    with pytest.raises(softlub.InputError) as info:
        softlub.Problem(preset="fig99")
    assert info.value.field == "preset" and "fig2" in str(info.value)
    assert str(info.value) in cli_error("run", "--preset", "fig99")
    with pytest.raises(softlub.InputError):
        softlub.Problem(model="bogus")
    with pytest.raises(softlub.InputError, match="not both"):
        softlub.Problem(alpha=0.1, alpha_deg=10)
    with pytest.raises(softlub.InputError, match="not both"):
        softlub.Problem(samples=10, times=[0.0, 1.0])
    with pytest.raises(softlub.InputError, match="physical"):
        softlub.Problem(xi=1.0, physical=dict(r=0.01, rho=7850.0, rho_fluid=1260.0, eta=1.41,
                                              h_s=1e-4, young=1e6, poisson=0.3, delta0=1e-4))


def test_keyword_mistakes_are_type_errors():
    with pytest.raises(TypeError, match="xsi"):
        softlub.Problem(xsi=1.0)
    with pytest.raises(TypeError):
        softlub.run(xi="large")
    with pytest.raises(TypeError):
        softlub.Problem(xi=object())


def test_toml_errors(tmp_path):
    with pytest.raises(softlub.InputError) as info:
        softlub.Problem.from_toml("xi = 1.0\nfoo = 2\n")
    assert info.value.field == "foo" and "line 2" in str(info.value)
    bad = tmp_path / "bad.toml"
    bad.write_text("xi = = 1\n")
    with pytest.raises(softlub.InputError) as info:
        softlub.Problem.from_toml(bad)
    assert str(info.value).startswith(str(bad))
    with pytest.raises(softlub.FileError) as info:
        softlub.Problem.from_toml(tmp_path / "missing.toml")
    assert isinstance(info.value, OSError)
    with pytest.raises(softlub.ParameterError) as info:
        softlub.Problem.from_toml("xi = -2.0")
    assert info.value.field == "xi"


def test_a_panic_becomes_internal_error():
    # A Rust panic inside softlub (none is reachable from input; this hook
    # exists to test the guard) is an exception, and Python goes on.
    with pytest.raises(softlub.InternalError, match="test panic"):
        softlub._core._panic_for_tests()
    assert softlub.run(preset="fig4").stop.reason == "singularity"

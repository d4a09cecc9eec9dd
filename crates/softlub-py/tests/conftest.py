"""Shared fixtures: the softlub command line as the reference.

The tests compare the Python package with the `softlub` binary of the same
checkout: `$SOFTLUB_BIN` (set by scripts/test-python), else
`target/release/softlub`, else it is built with cargo.
"""

import json
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _find_cli() -> str:
    env = os.environ.get("SOFTLUB_BIN")
    if env:
        return env
    exe = REPO / "target" / "release" / "softlub"
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "softlub-cli"], cwd=REPO, check=True
        )
    return str(exe)


@pytest.fixture(scope="session")
def cli_path() -> str:
    return _find_cli()


@pytest.fixture(scope="session")
def cli(cli_path):
    """Run `softlub ARGS...` and return its parsed JSON stdout."""

    def run(*args, cwd=None):
        out = subprocess.run(
            [cli_path, *map(str, args)], capture_output=True, text=True, cwd=cwd
        )
        if out.returncode != 0:
            raise AssertionError(f"softlub {' '.join(map(str, args))} failed: {out.stderr}")
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session")
def cli_error(cli_path):
    """Run `softlub ARGS...`, expect failure, return its stderr message."""

    def run(*args):
        out = subprocess.run([cli_path, *map(str, args)], capture_output=True, text=True)
        assert out.returncode != 0, f"softlub {args} succeeded"
        return out.stderr.strip()

    return run


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO

"""Shared fixtures: the command-line program beside the module (the same
build), and a scratch folder per test."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    """Runs ``granular-gas`` (GRANULAR_GAS_BIN, else target/release/granular-gas
    of this checkout) and returns the finished process; a missing program
    fails the test (tests/run.sh builds it first)."""
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    program = os.environ.get("GRANULAR_GAS_BIN", os.path.join(target, "release", "granular-gas"))
    assert os.path.isfile(program), f"no {program}: build it with cargo build --release"

    def run(*args, check=True):
        p = subprocess.run([program, *map(str, args)], capture_output=True, text=True)
        if check:
            assert p.returncode == 0, p.stderr
        return p

    return run

"""Shared fixtures: the repository root and the command line (`SMASIM_CLI`, or `cargo run --release`)."""

import os
import shlex
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _cli_command():
    exe = os.environ.get("SMASIM_CLI")
    if exe:
        return shlex.split(exe)
    return ["cargo", "run", "--release", "--locked", "--quiet", "--bin", "smasim", "--"]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs the `smasim` command line from the repository root; returns the CompletedProcess."""
    base = _cli_command()

    def run(*args, check=True):
        p = subprocess.run(base + [str(a) for a in args], cwd=ROOT, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"smasim {' '.join(map(str, args))} failed ({p.returncode}):\n{p.stderr}")
        return p

    return run

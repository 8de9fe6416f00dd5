"""Shared fixtures: the CLI binary (built by the outer `cargo test`)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[4]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `trustcov` binary, `target/release/trustcov` (or $TRUSTCOV_CLI);
    built here when missing."""
    path = pathlib.Path(os.environ.get("TRUSTCOV_CLI", ROOT / "target" / "release" / "trustcov"))
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "trustcov-cli"], cwd=ROOT, check=True, timeout=1200
        )
    return path

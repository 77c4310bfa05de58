"""Fixtures shared by the module's tests: the repository, the `shadetree` command the module
is compared against, and a runner for it."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def shadetree_bin() -> Path:
    """The CLI of the same build: $SHADETREE, else the debug binary in the target folder."""
    if os.environ.get("SHADETREE"):
        return Path(os.environ["SHADETREE"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "debug" / "shadetree"


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI from the repository root; returns the completed process."""
    exe = shadetree_bin()
    if not exe.exists():
        pytest.fail(f"the shadetree command is not built at {exe} (cargo build, or set SHADETREE)")

    def run(*args, check=False):
        p = subprocess.run(
            [str(exe), *map(str, args)], cwd=REPO, capture_output=True, text=True
        )
        if check and p.returncode != 0:
            raise AssertionError(f"shadetree {' '.join(map(str, args))} failed:\n{p.stderr}")
        return p

    return run


@pytest.fixture(autouse=True)
def at_repo_root(monkeypatch):
    """Relative paths mean the same to the module as to the CLI run from the root."""
    monkeypatch.chdir(REPO)

"""Shared fixtures: the repository's shipped tables and packings, and the CLIs the tests compare
against (tablegen, evaluator) and the C library (libcapbridge.so) from the workspace's release
build. A missing one is a failure with its reason, never a silent skip."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _bin_dir() -> Path:
    d = os.environ.get("CAPBRIDGE_BIN_DIR")
    if d:
        return Path(d)
    target = os.environ.get("CARGO_TARGET_DIR")
    return (Path(target) if target else ROOT / "target") / "release"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


def _need(path: Path, what: str) -> Path:
    if not path.exists():
        pytest.fail(f"{path} not found: {what} (cargo build --release --workspace, "
                    "or set CAPBRIDGE_BIN_DIR)")
    return path


@pytest.fixture(scope="session")
def tablegen() -> Path:
    return _need(_bin_dir() / "tablegen", "the tablegen binary")


@pytest.fixture(scope="session")
def evaluator() -> Path:
    return _need(_bin_dir() / "evaluator", "the evaluator binary")


@pytest.fixture(scope="session")
def libcapbridge() -> Path:
    return _need(_bin_dir() / "libcapbridge.so", "the C library")


@pytest.fixture(scope="session")
def table():
    import capbridge
    return capbridge.Table.open(_need(ROOT / "tables" / "default.h5", "the shipped table"))


@pytest.fixture(scope="session")
def volume_table():
    import capbridge
    return capbridge.VolumeTable.open(_need(ROOT / "tables" / "volume.h5", "the volume table"))


def run_json(cmd):
    """Runs a CLI and parses its JSON standard output."""
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, check=False)
    if p.returncode != 0:
        raise AssertionError(f"{cmd} exited {p.returncode}: {p.stderr}")
    return json.loads(p.stdout)

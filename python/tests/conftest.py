"""Shared fixtures: the repository, the ``rf-homing`` binary and its examples (built by
``cargo test --release``), scratch folders."""

from __future__ import annotations

import os
import pathlib
import subprocess
import threading
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _target_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


def _built(relative: str, env: str) -> pathlib.Path:
    """A binary of the Rust build: ``$env`` if set, else under the target folder. Its absence
    fails the test when ``RF_HOMING_REQUIRE_BINARIES`` is set (CI), else skips it."""
    path = pathlib.Path(os.environ.get(env) or _target_dir() / "release" / relative)
    if not path.is_file():
        message = f"{path} is not built (cargo build --release / cargo test --release)"
        if os.environ.get("RF_HOMING_REQUIRE_BINARIES"):
            pytest.fail(message)
        pytest.skip(message)
    return path


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    """The repository's root."""
    return REPO


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The ``rf-homing`` command."""
    return _built("rf-homing", "RF_HOMING_BIN")


@pytest.fixture(scope="session")
def zdt_example() -> pathlib.Path:
    """The ``zdt`` example (PDE or NSGA-II on a ZDT problem)."""
    return _built("examples/zdt", "RF_HOMING_ZDT_EXAMPLE")


def run(*args, **kwargs) -> subprocess.CompletedProcess:
    """Runs a command, failing the test with its stderr if it fails."""
    p = subprocess.run([str(a) for a in args], capture_output=True, text=True, **kwargs)
    assert p.returncode == 0, f"{args}: {p.stderr}"
    return p


def run_releasing_the_gil(call):
    """Runs ``call()`` while another Python thread ticks every millisecond, failing the test
    unless that thread ran while the call did (the call released the GIL); gives its result."""
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    try:
        start = time.perf_counter()
        result = call()
        elapsed = time.perf_counter() - start
    finally:
        stop.set()
        t.join()
    during = [x for x in ticks if start <= x <= start + elapsed]
    assert elapsed > 0.05 and len(during) > 5, "another Python thread ran while Rust stepped"
    return result

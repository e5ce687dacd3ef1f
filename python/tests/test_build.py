"""The Python crate's build shares the root build's compiled dependencies: every crate both
use is built with the same features in both (python/Cargo.toml's feature pins), so CI's
maturin build compiles the core's tree once, not twice."""

from __future__ import annotations

import shutil
import subprocess

import pytest


def features(repo, package):
    out = subprocess.run(
        ["cargo", "tree", "-p", package, "-e", "normal,build", "-f", "{p} [{f}]", "--prefix", "none"],
        cwd=repo, capture_output=True, text=True, check=True,
    ).stdout
    found: dict[str, set[str]] = {}
    for line in out.splitlines():
        line = line.strip().replace(" (*)", "")
        if "[" in line:
            name = line.split(" [")[0].split(" (")[0]
            found.setdefault(name, set()).add(line[line.index("[") + 1 : line.rindex("]")])
    return found


@pytest.mark.skipif(shutil.which("cargo") is None, reason="needs cargo")
def test_the_python_crate_builds_the_cores_dependencies_with_the_root_builds_features(repo):
    root = features(repo, "rf-homing")
    python = features(repo, "rf-homing-python")
    differ = {
        name: {"root": sorted(root[name]), "python": sorted(python[name])}
        for name in python
        if name in root and not name.startswith("rf-homing") and not python[name] <= root[name]
    }
    assert not differ, f"pin these features in python/Cargo.toml: {differ}"
    shared = [n for n in python if n in root]
    assert len(shared) > 300, "the core's tree is shared"

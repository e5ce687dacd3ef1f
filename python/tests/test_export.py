"""Exported controllers: the ONNX model, run by onnxruntime, gives the Rust network's outputs
within 1e-6 (doubles: far closer) on 10,000 inputs recorded in real episodes (wall followers in the five mazes), for every network
kind, its recurrent state an explicit input and output; Python's export is the command's."""

from __future__ import annotations

import numpy as np
import onnxruntime as ort
import pytest

import rf_homing as rf
from conftest import run
from rf_homing.envs import HomingEnv

KINDS = [
    ("feedforward", False, 5),
    ("feedforward", False, 0),
    ("recurrent", False, 6),
    ("recurrent", True, 4),
    ("ctrnn", False, 7),
    ("ctrnn", True, 3),
]
REALS = {"feedforward": 182, "recurrent": 407, "ctrnn": 422}


def controller(kind, direct, on, seed):
    rng = np.random.default_rng(seed)
    reals = rng.uniform(-3, 3, REALS[kind] + (18 if direct else 0)).tolist()
    bits = [False] * 15
    for h in rng.choice(15, size=on, replace=False):
        bits[int(h)] = True
    return rf.Controller.from_genome(reals, bits, kind=kind, run=0, id=seed)


def follow_wall(obs, side):
    """A wall follower (``side`` 0: the wall on its left, 1: on its right) as wheel commands."""
    o = obs if side == 0 else obs[[5, 4, 3, 2, 1, 0, 7, 6, 8]]
    front, diagonal, beside = max(o[2], o[3]), o[1], o[0]
    if front > 0.15 or diagonal > 0.5:
        a = [0.7, -0.7]
    elif beside < 0.1 and diagonal < 0.1:
        a = [0.3, 1.0]
    else:
        a = [1.0, 0.8]
    return a if side == 0 else [a[1], a[0]]


def recorded_inputs(steps=10_000):
    """10,000 inputs of real episodes: wall followers (left and right in turn) in the bundled
    mazes, with noise; and where each episode starts."""
    inputs, starts = [], set()
    mazes = rf.bundled_mazes()
    k = 0
    while len(inputs) < steps:
        env = HomingEnv(maze=mazes[k % len(mazes)])
        obs, _ = env.reset(seed=500 + k)
        starts.add(len(inputs))
        truncated = False
        while not truncated and len(inputs) < steps:
            inputs.append(obs)
            obs, _, _, truncated, _ = env.step(follow_wall(obs, k % 2))
        k += 1
    return np.array(inputs), starts


INPUTS, STARTS = None, None


def rust_outputs(c, x, starts):
    """The Rust network's outputs on the inputs, its state cleared where an episode starts."""
    out = np.empty((len(x), 2))
    for i, xi in enumerate(x):
        if i in starts:
            c.reset()
        out[i] = c.step(xi.tolist())
    return out


@pytest.mark.parametrize("kind,direct,on", KINDS)
def test_onnx_exports_give_the_rust_outputs_within_1e_6(kind, direct, on, tmp_path):
    c = controller(kind, direct, on, 10 + on)
    (path,) = c.export("onnx", str(tmp_path), name="ctl")
    session = ort.InferenceSession(path, providers=["CPUExecutionProvider"])
    names = {i.name: i.shape for i in session.get_inputs()}
    assert set(names) == {"inputs", "state"}
    assert [o.name for o in session.get_outputs()] == ["outputs", "state_out"]
    width = names["state"][1]
    global INPUTS, STARTS
    if INPUTS is None:
        INPUTS, STARTS = recorded_inputs()
    x, starts = INPUTS, STARTS
    assert (x[:, :8] > 0).any(axis=1).sum() > 1000 and (x[:, 8] > 0).sum() > 100, "walls met, the emitter heard"
    want = rust_outputs(c, x, starts)
    got = np.empty_like(want)
    if kind == "feedforward":
        got[:], _ = session.run(None, {"inputs": x, "state": np.zeros((len(x), width))})
    else:
        state = np.zeros((1, width))
        for i in range(len(x)):
            if i in starts:
                state = np.zeros((1, width))
            out, state = session.run(None, {"inputs": x[i : i + 1], "state": state})
            got[i] = out[0]
    assert np.abs(got - want).max() < 1e-6
    assert np.abs(got - want).max() < 1e-12, "doubles throughout: far within the bound"


def test_pythons_export_writes_the_commands_files(repo, cli, tmp_path):
    path = repo / "tests/data/fuzz/seeds/controller-v2.json"
    c = rf.load_controller(str(path))
    for to in ["c", "onnx"]:
        run(cli, "export", path, "--to", to, "--out", tmp_path / "cli")
        for f in c.export(to, str(tmp_path / "py")):
            name = f.split("/")[-1]
            assert (tmp_path / "cli" / name).read_bytes() == open(f, "rb").read(), name
    with pytest.raises(ValueError):
        c.export("tflite", str(tmp_path))

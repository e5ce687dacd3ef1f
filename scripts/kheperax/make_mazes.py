#!/usr/bin/env python3
"""Writes Kheperax's six mazes as workbench maze files (mazes/kheperax/*.json) from the walls
Kheperax itself built (the parity fixture, tests/data/kheperax/fixture_<maze>.json): the
inside walls as walls of no thickness, the borders as the arena's, the start pose, and an
emitter at Kheperax's target (its target tasks' goal, radius 0.05). The quad mazes, drawn on
[-1, 1]^2, are moved by (+1, +1) into the arena [0, 2]^2. Needs no JAX:

    python3 scripts/kheperax/make_mazes.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
DATA = os.path.join(ROOT, "tests", "data", "kheperax")
OUT = os.path.join(ROOT, "mazes", "kheperax")

# Kheperax's targets (envs/maze_maps.py: standard 45-46, pointmaze 61-62, snake 85-86);
# make_quad_config does not move them (tasks/quad.py), so in a quad maze they sit where they
# are in Kheperax's [-1, 1]^2 frame.
TARGETS = {"standard": (0.15, 0.9), "pointmaze": (0.9, 0.9), "snake": (0.9, 0.1)}
TARGET_RADIUS = 0.05

def _f32(x):
    import struct
    return struct.unpack("f", struct.pack("f", x))[0]

def tidy(v):
    """Kheperax's walls are float32: the shortest decimal of each that rounds to it."""
    for digits in range(1, 10):
        s = float(f"{v:.{digits}g}")
        if _f32(s) == _f32(v):
            return s
    return v

def moved(v, shift):
    """A wall coordinate moved by `shift`, written as the shortest decimal of the sum (so that
    1.14 is written 1.14, not 1.1400000000000001)."""
    x = tidy(v) + shift
    return float(f"{x:.12g}")

def main():
    os.makedirs(OUT, exist_ok=True)
    for name in ["standard", "pointmaze", "snake", "quad_standard", "quad_pointmaze", "quad_snake"]:
        doc = json.load(open(os.path.join(DATA, f"fixture_{name}.json")))
        quad = name.startswith("quad_")
        base = name[len("quad_"):] if quad else name
        shift = 1.0 if quad else 0.0
        (x0, y0), (x1, y1) = doc["limits"]
        inside = doc["walls"][: doc["num_inside_walls"]]
        walls = [
            {"from_m": [moved(w[0], shift), moved(w[1], shift)], "to_m": [moved(w[2], shift), moved(w[3], shift)]}
            for w in inside
        ]
        s = doc["start"]
        tx, ty = TARGETS[base]
        stem = name.replace("_", "-")
        maze = {
            "name": f"kheperax-{stem}",
            "description": (
                f"Kheperax 0.2.0's '{name}' maze (envs/maze_maps.py{', made by tasks/quad.make_quad_config' if quad else ''}), "
                "wall for wall as Kheperax builds it: its inside walls as walls of no thickness, in its order, the arena's "
                "boundary as its four border walls"
                + (", the whole maze moved by (+1, +1) from Kheperax's [-1, 1]^2 into [0, 2]^2 (frame_origin_m says where it was drawn, so that Kheperax's robot computes in its own frame)" if quad else "")
                + f". The robot starts where Kheperax's does, heading +y; the emitter sits at Kheperax's target "
                f"({tx}, {ty}) with its radius {TARGET_RADIUS} as range (the target tasks' goal; the MAP-Elites task has none). "
                "Written by scripts/kheperax/make_mazes.py from the walls Kheperax itself built."
            ),
            "arena": {"width_m": x1 - x0, "height_m": y1 - y0, "wall_height_m": 0.03},
            "obstacles": [],
            "walls": walls,
            "emitter": {"position_m": [tx + shift, ty + shift], "range_m": TARGET_RADIUS},
            "robot_start": {"position_m": [moved(s["x"], shift), moved(s["y"], shift)], "heading_deg": 90.0},
            "time_limit_secs": 60.0,
        }
        if quad:
            # Where the arena's corner lies in Kheperax's frame: its robot computes there.
            maze["frame_origin_m"] = [-shift, -shift]
        path = os.path.join(OUT, f"{stem}.json")
        with open(path, "w") as f:
            f.write(layout(maze))
        print("wrote", path)

def layout(maze):
    """The bundled mazes' layout: top-level keys one per line, list items one per line."""
    def inline(v):
        return json.dumps(v, separators=(", ", ": ")).replace("{", "{ ").replace("}", " }")
    lines = []
    for k, v in maze.items():
        if isinstance(v, list) and all(isinstance(x, dict) for x in v):
            if v:
                items = ",\n".join("    " + inline(x) for x in v)
                lines.append(f'  "{k}": [\n{items}\n  ]')
            else:
                lines.append(f'  "{k}": []')
        else:
            lines.append(f'  "{k}": {inline(v)}')
    return "{\n" + ",\n".join(lines) + "\n}\n"

if __name__ == "__main__":
    main()

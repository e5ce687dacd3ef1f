#!/usr/bin/env python3
"""An independent NumPy re-implementation of Kheperax's episode, written from
docs/kheperax.md (not from JAX), and a checker against the parity fixture.

It is the executable form of the spec: every operation is float32, in the order the
spec gives, and every place where XLA:CPU fuses a multiply and an add into one FMA
(a*b+c rounded once) can be switched on or off (--fma). Run from the repository root:

    /var/tmp/kheperax-venv/bin/python scripts/kheperax/reference_sim.py
    /var/tmp/kheperax-venv/bin/python scripts/kheperax/reference_sim.py --fma none
    /var/tmp/kheperax-venv/bin/python scripts/kheperax/reference_sim.py --f64

It only needs NumPy (no JAX) and the fixture files. For each maze it reports how many
of the 1000 descriptors and fitnesses agree bit for bit with Kheperax, the largest
differences, and for the first policies the first step at which the trajectory differs.

The FMA emulation computes a*b+c in float64 and rounds to float32: a*b is exact in
float64 (24+24 < 53 bits), so only the final float64 rounding can differ from a true
fused float32 operation (a double rounding, with probability around 2^-29 per op).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "tests", "data", "kheperax")

f32 = np.float32

# sin, cos, atan2: XLA:CPU calls the C library's sinf / cosf / atan2f (checked: bit
# for bit equal to glibc's on this machine); NumPy's own float32 sin/cos differ.
try:
    import ctypes

    _libm = ctypes.CDLL("libm.so.6")
    for _n in ("sinf", "cosf"):
        getattr(_libm, _n).restype = ctypes.c_float
        getattr(_libm, _n).argtypes = [ctypes.c_float]
    _libm.atan2f.restype = ctypes.c_float
    _libm.atan2f.argtypes = [ctypes.c_float, ctypes.c_float]
    _sinf = np.frompyfunc(_libm.sinf, 1, 1)
    _cosf = np.frompyfunc(_libm.cosf, 1, 1)
    _atan2f = np.frompyfunc(_libm.atan2f, 2, 1)
except OSError:  # no glibc: fall back to float64 rounded to float32
    _sinf = _cosf = _atan2f = None


def sin(x):
    if x.dtype == np.float32 and _sinf is not None:
        return np.asarray(_sinf(x), dtype=np.float32).reshape(x.shape)
    return np.sin(x.astype(np.float64)).astype(x.dtype)


def cos(x):
    if x.dtype == np.float32 and _cosf is not None:
        return np.asarray(_cosf(x), dtype=np.float32).reshape(x.shape)
    return np.cos(x.astype(np.float64)).astype(x.dtype)


def atan2(y, x):
    if y.dtype == np.float32 and _atan2f is not None:
        y, x = np.broadcast_arrays(y, x)
        return np.asarray(_atan2f(y, x), dtype=np.float32).reshape(y.shape)
    return np.arctan2(y.astype(np.float64), x.astype(np.float64)).astype(y.dtype)

# The places where the XLA:CPU build of Kheperax contracts a multiply and an add into
# one fused multiply-add (docs/kheperax.md section 9). --fma none turns them all off
# (a plain float32 implementation); the non-fused places are plain in every mode.
ALL_FMA_SITES = (
    "dot",  # MLP: hidden layer (all 8 outputs) and output 1 of the last layer
    "tanh",  # the tanh rational approximation's Horner steps (and its clamp constant)
    "rotate",  # Posture.rotate: fma(dx, cos, -(dy*sin)), fma(dx, sin, dy*cos)
    "proj",  # projection on a segment: u's numerator/denominator, x3 + u*(x4-x3)
    "norm",  # reward |w|; laser |p - i| in quad_standard only
    "laser_end",  # laser end point y (and x in quad_standard)
    "isect",  # segment-segment intersection (determinants, numerators)
)


class Ops:
    def __init__(self, fma_sites, dtype=np.float32):
        self.sites = set(fma_sites)
        self.dt = dtype

    def c(self, v):
        return self.dt(v)

    def fma(self, site, a, b, c):
        """a*b + c, fused (one rounding) when `site` is an FMA site."""
        if site in self.sites and self.dt == np.float32:
            return (
                np.asarray(a, np.float64) * np.asarray(b, np.float64)
                + np.asarray(c, np.float64)
            ).astype(np.float32)
        return (a * b + c).astype(self.dt)

    def fms(self, site, a, b, c, d):
        """a*b - c*d; XLA/LLVM fuses it as fma(a, b, -(c*d))."""
        cd = (c * d).astype(self.dt)
        return self.fma(site, a, b, -cd)

    def fsum2(self, site, a, b, c, d):
        """a*b + c*d; fused as fma(a, b, c*d)."""
        cd = (c * d).astype(self.dt)
        return self.fma(site, a, b, cd)

    def norm2(self, vx, vy):
        """jnp.linalg.norm([vx, vy]) for the reward: sqrt(fma(vy, vy, vx*vx))."""
        s = self.fma("norm", vx, vx, np.zeros_like(vx))  # 0 + vx*vx
        s = self.fma("norm", vy, vy, s)
        return np.sqrt(s).astype(self.dt)


# -- XLA's float32 tanh (llvm_ir::EmitFastTanh, with_fma=true on an FMA CPU) --------
TANH_NUM = [
    -2.76076847742355e-16, 2.00018790482477e-13, -8.60467152213735e-11,
    5.12229709037114e-08, 1.48572235717979e-05, 6.37261928875436e-04,
    4.89352455891786e-03,
]
TANH_DEN = [
    1.19825839466702e-06, 1.18534705686654e-04, 2.26843463243900e-03,
    4.89352518554385e-03,
]


def xla_tanh(ops, x):
    if ops.dt != np.float32:
        return np.tanh(x)
    fused = "tanh" in ops.sites
    clamp = f32(7.99881172180175781) if fused else f32(7.90531110763549805)
    xc = np.minimum(np.maximum(x, -clamp), clamp)
    x2 = (xc * xc).astype(np.float32)
    p = np.full_like(x, f32(TANH_NUM[0]))
    for cst in TANH_NUM[1:]:
        p = ops.fma("tanh", x2, p, np.full_like(x, f32(cst)))
    p = (xc * p).astype(np.float32)
    q = np.full_like(x, f32(TANH_DEN[0]))
    for cst in TANH_DEN[1:]:
        q = ops.fma("tanh", x2, q, np.full_like(x, f32(cst)))
    r = (p / q).astype(np.float32)
    # |x| < 20 -> approximation (tiny |x| < 0.0004 -> x), else copysign(1, x)
    r = np.where(np.abs(x) < f32(0.0004), x, r)
    return np.where(np.abs(x) < f32(20.0), r, np.copysign(f32(1.0), x)).astype(np.float32)


# -- the MLP ---------------------------------------------------------------------------
def unflatten(flat):
    """Flat parameter vectors (N, 66) -> b0 (N,8), K0 (N,5,8), b1 (N,2), K1 (N,8,2)."""
    flat = np.asarray(flat, np.float32)
    b0 = flat[:, 0:8]
    K0 = flat[:, 8:48].reshape(-1, 5, 8)
    b1 = flat[:, 48:50]
    K1 = flat[:, 50:66].reshape(-1, 8, 2)
    return b0, K0, b1, K1


def dense(ops, x, K, b, fused_cols):
    """x @ K + b as XLA:CPU computes it: per output column j, acc = x_0*K_0j, then
    for k = 1.. ascending acc = acc + x_k*K_kj, fused (fma) or not per column
    (`fused_cols`), and the bias added last."""
    acc = (x[:, 0:1] * K[:, 0, :]).astype(ops.dt)
    for k in range(1, K.shape[1]):
        fused = ops.fma("dot", x[:, k : k + 1], K[:, k, :], acc)
        plain = (acc + (x[:, k : k + 1] * K[:, k, :]).astype(ops.dt)).astype(ops.dt)
        acc = np.where(np.asarray(fused_cols)[None, :], fused, plain)
    return (acc + b).astype(ops.dt)


# XLA:CPU's col_major_gemv for the hidden layer (8 outputs) keeps the 8 outputs in
# one vector and fuses every step; for the output layer (2 outputs) it runs a scalar
# loop whose code fuses output 1 (vfmadd231ss) but not output 0 (vmulss + vaddss).
FUSED_COLS_L0 = [True] * 8
FUSED_COLS_L1 = [False, True]


def policy(ops, params, obs):
    b0, K0, b1, K1 = params
    h = np.maximum(dense(ops, obs, K0, b0, FUSED_COLS_L0), ops.c(0.0))
    return xla_tanh(ops, dense(ops, h, K1, b1, FUSED_COLS_L1))


# -- geometry ---------------------------------------------------------------------------
def jnp_mod(ops, a, m):
    """jnp.mod (floored: result has the sign of m), for m > 0."""
    r = np.fmod(a, m).astype(ops.dt)
    return np.where((r != 0) & (r < 0), (r + m).astype(ops.dt), r)


def normalize_angle(ops, a):
    pi = ops.c(np.pi)
    two_pi = ops.c(2 * np.pi)
    return (jnp_mod(ops, (a + pi).astype(ops.dt), two_pi) - pi).astype(ops.dt)


def projection(ops, x, y, W):
    """Projection of (x, y) (shape (N,1)) on every wall (shape (W,)), clipped to the
    segment. Returns px, py of shape (N, W)."""
    x3, y3, x4, y4 = W[:, 0], W[:, 1], W[:, 2], W[:, 3]
    ex = (x4 - x3).astype(ops.dt)
    ey = (y4 - y3).astype(ops.dt)
    num = ops.fsum2("proj", (x - x3).astype(ops.dt), ex, (y - y3).astype(ops.dt), ey)
    den = ops.fsum2("proj", ex, ex, ey, ey)
    u = np.clip((num / den).astype(ops.dt), ops.c(0.0), ops.c(1.0))
    px = ops.fma("proj", u, ex, x3)
    py = ops.fma("proj", u, ey, y3)
    return px, py


def collides_and_bumpers(ops, x, y, th, W, radius):
    """Disk.collides (dist <= r) and Robot.bumper_measures (dist < r) at a pose."""
    X = x[:, None]
    Y = y[:, None]
    px, py = projection(ops, X, Y, W)
    vx = (px - X).astype(ops.dt)
    vy = (py - Y).astype(ops.dt)
    # |proj - p|: vx*vx + vy*vy with both squares rounded (fma(vx, vx, vy*vy) is
    # equally consistent with every test; fma(vy, vy, vx*vx) is not)
    dist = np.sqrt(((vx * vx).astype(ops.dt) + (vy * vy).astype(ops.dt)).astype(ops.dt)).astype(ops.dt)
    coll = (dist <= radius).any(axis=1)
    ang = atan2(vy, vx)
    diff = (
        jnp_mod(ops, ((ang - th[:, None]).astype(ops.dt) + ops.c(np.pi)).astype(ops.dt),
                ops.c(2 * np.pi))
        - ops.c(np.pi)
    ).astype(ops.dt)
    half_pi = ops.c(np.pi / 2)
    near = dist < radius
    left = (diff <= 0) & (diff > -half_pi) & near
    right = (diff >= 0) & (diff < half_pi) & near
    bl = np.where(left.any(axis=1), ops.c(1.0), ops.c(-1.0))
    br = np.where(right.any(axis=1), ops.c(1.0), ops.c(-1.0))
    return coll, np.stack([bl, br], axis=1)


# How XLA:CPU compiled the laser kernel differs with the maze (the wall loop is
# code-generated for the wall count): in every maze but quad_standard (40 walls) the
# end point's x is not fused and |p - i|^2 = vx*vx + vy*vy with both squares
# rounded; in quad_standard both end-point coordinates are fused and
# |p - i|^2 = fma(vx, vx, vy*vy).
LASER_VARIANT = {"quad_standard": "B"}


def lasers(ops, x, y, th, W, laser_angles, max_range, out_value, variant="A"):
    out = []
    x3, y3, x4, y4 = W[:, 0], W[:, 1], W[:, 2], W[:, 3]
    for la in laser_angles:
        a = (th + la).astype(ops.dt)
        x1 = x[:, None]
        y1 = y[:, None]
        # XLA:CPU, variant A: x2 = x + 0.2*cos(a) is NOT fused (vmulss + vaddss), y2
        # is fused (vfmadd231ss); variant B: both fused
        if variant == "B":
            x2 = ops.fma("laser_end", max_range, cos(a), x)[:, None]
        else:
            x2 = (x + (max_range * cos(a)).astype(ops.dt)).astype(ops.dt)[:, None]
        y2 = ops.fma("laser_end", max_range, sin(a), y)[:, None]

        def ccw(ax, ay, bx, by, cx, cy):
            return ((cy - ay).astype(ops.dt) * (bx - ax).astype(ops.dt)).astype(ops.dt) > (
                (by - ay).astype(ops.dt) * (cx - ax).astype(ops.dt)
            ).astype(ops.dt)

        hit = (ccw(x1, y1, x3, y3, x4, y4) != ccw(x2, y2, x3, y3, x4, y4)) & (
            ccw(x1, y1, x2, y2, x3, y3) != ccw(x1, y1, x2, y2, x4, y4)
        )
        dx12 = (x1 - x2).astype(ops.dt)
        dy12 = (y1 - y2).astype(ops.dt)
        dx34 = (x3 - x4).astype(ops.dt)
        dy34 = (y3 - y4).astype(ops.dt)
        with np.errstate(divide="ignore", invalid="ignore"):
            d = ops.fms("isect", dx12, dy34, dy12, dx34)
            c12 = ops.fms("isect", x1, y2, y1, x2)
            c34 = ops.fms("isect", x3, y4, y3, x4)
            ix = (ops.fms("isect", c12, dx34, dx12, c34) / d).astype(ops.dt)
            iy = (ops.fms("isect", c12, dy34, dy12, c34) / d).astype(ops.dt)
            # |p - i|: variant A: both squares rounded, then added (vmulps + vaddss);
            # variant B: fma(vx, vx, vy*vy)
            vx = (x1 - ix).astype(ops.dt)
            vy = (y1 - iy).astype(ops.dt)
            if variant == "B":
                s2 = ops.fma("norm", vx, vx, (vy * vy).astype(ops.dt))
            else:
                s2 = ((vx * vx).astype(ops.dt) + (vy * vy).astype(ops.dt)).astype(ops.dt)
            dist = np.sqrt(s2).astype(ops.dt)
        dist = np.where(hit, dist, ops.c(np.inf))
        m = dist.min(axis=1)
        m = np.maximum(m, ops.c(0.0))
        m = np.where(np.isinf(m), out_value, m)
        m = np.where(m > max_range, out_value, m).astype(ops.dt)
        out.append(m)
    return np.stack(out, axis=1)


def move(ops, x, y, th, dl, dr, wheels_dist):
    """Posture.move (both branches computed, then selected, as under jax.vmap)."""
    alpha = ((dr - dl).astype(ops.dt) / wheels_dist).astype(ops.dt)
    high = np.abs(alpha) > ops.c(1e-10)
    # r = d_l / alpha + wheels_dist / 2, which XLA's algebraic simplifier rewrites
    # as (d_l * wheels_dist) / (d_r - d_l) + wheels_dist * 0.5
    with np.errstate(divide="ignore", invalid="ignore"):
        r = (
            ((dl * wheels_dist).astype(ops.dt) / (dr - dl).astype(ops.dt)).astype(ops.dt)
            + (wheels_dist * ops.c(0.5)).astype(ops.dt)
        ).astype(ops.dt)
    ddx = ((cos(alpha) - ops.c(1.0)) * r).astype(ops.dt)
    ddy = (sin(alpha) * r).astype(ops.dt)
    phi = (th + ops.c(-np.pi / 2)).astype(ops.dt)
    cp = cos(phi)
    sp = sin(phi)
    xh = ops.fms("rotate", ddx, cp, ddy, sp)
    yh = ops.fsum2("rotate", ddx, sp, ddy, cp)
    ah = normalize_angle(ops, alpha)
    xl = (dl * cos(th)).astype(ops.dt)
    yl = (dl * sin(th)).astype(ops.dt)
    nx = (x + np.where(high, xh, xl)).astype(ops.dt)
    ny = (y + np.where(high, yh, yl)).astype(ops.dt)
    nth = normalize_angle(ops, (th + np.where(high, ah, ops.c(0.0))).astype(ops.dt))
    return nx, ny, nth


def xla_sum(ops, r):
    """jnp.sum over the 250 rewards in XLA:CPU's order (see docs/kheperax.md)."""
    if ops.dt != np.float32:
        return r.sum(axis=1)
    n, T = r.shape
    nblk = -(-T // 32)
    pad = nblk * 32 - T
    lo = pad // 2
    p = np.concatenate(
        [np.zeros((n, lo), np.float32), r, np.zeros((n, pad - lo), np.float32)], axis=1
    )

    def tree(v):
        while v.shape[1] > 1:
            h = v.shape[1] // 2
            v = (v[:, :h] + v[:, h:]).astype(np.float32)
        return v[:, 0]

    sums = []
    for b in range(nblk):
        blk = p[:, 32 * b : 32 * (b + 1)]
        lanes = np.zeros((n, 8), np.float32)
        for i in range(32):
            lanes[:, i % 8] = (lanes[:, i % 8] + blk[:, i]).astype(np.float32)
        sums.append(tree(lanes))
    return tree(np.stack(sums, axis=1))


def run_episode(ops, flat_params, maze_doc, meta, episode_length=250, record=0):
    cfg = meta["config"]
    dt = ops.dt
    W = np.asarray(maze_doc["walls"], np.float32).astype(dt)
    radius = dt(cfg["robot_radius"])
    wheels_dist = dt(cfg["wheels_dist"])
    max_range = dt(cfg["laser_range"])
    laser_angles = [dt(a) for a in cfg["laser_angles"]]
    scale = dt(cfg["action_scale"])
    out_value = dt(-1.0) if maze_doc["lasers_return_minus_one_if_out_of_range"] else max_range
    params = [p.astype(dt) for p in unflatten(flat_params)]
    n = flat_params.shape[0]
    s = maze_doc["start"]
    x = np.full(n, s["x"], np.float32).astype(dt)
    y = np.full(n, s["y"], np.float32).astype(dt)
    th = np.full(n, s["angle"], np.float32).astype(dt)

    variant = LASER_VARIANT.get(maze_doc["maze"], "A")
    _, bump = collides_and_bumpers(ops, x, y, th, W, radius)
    obs = np.concatenate(
        [lasers(ops, x, y, th, W, laser_angles, max_range, out_value, variant), bump],
        axis=1,
    )
    rewards = np.zeros((n, episode_length), dt)
    rec = {k: [] for k in ("x", "y", "angle", "obs", "action", "collided")}
    desc = None
    for t in range(episode_length):
        if t == episode_length - 1:
            desc = np.stack([x, y], axis=1).copy()
        act = policy(ops, params, obs)
        if record:
            for k, v in (("x", x), ("y", y), ("angle", th), ("obs", obs), ("action", act)):
                rec[k].append(v[:record].copy())
        a = np.clip(act, dt(-1.0), dt(1.0))
        wv = np.clip((a * scale).astype(dt), -scale, scale)
        dl, dr = wv[:, 0], wv[:, 1]
        coll, bump = collides_and_bumpers(ops, x, y, th, W, radius)
        if record:
            rec["collided"].append(coll[:record].copy())
        nx, ny, nth = move(ops, x, y, th, dl, dr, wheels_dist)
        x = np.where(coll, x, nx)
        y = np.where(coll, y, ny)
        th = np.where(coll, th, nth)
        obs = np.concatenate(
            [lasers(ops, x, y, th, W, laser_angles, max_range, out_value, variant), bump],
            axis=1,
        )
        nrm = ops.norm2(dl, dr)
        rewards[:, t] = (dt(-1.0) * (nrm * nrm).astype(dt)).astype(dt)
    fitness = xla_sum(ops, rewards)
    final = np.stack([x, y, th], axis=1)
    rec = {k: np.stack(v, axis=1) for k, v in rec.items()} if record else None
    return desc, fitness, final, rec


def compare(maze_doc, desc, fitness, final, rec):
    res = maze_doc["results"]
    kd = np.asarray(res["descriptor"], np.float32)
    kf = np.asarray(res["fitness"], np.float32)
    desc32 = desc.astype(np.float32)
    fit32 = fitness.astype(np.float32)
    exact_desc = np.all(desc32 == kd, axis=1)
    derr = np.max(np.abs(desc.astype(np.float64) - kd), axis=1)
    out = {
        "desc_exact": int(exact_desc.sum()),
        "fit_exact": int((fit32 == kf).sum()),
        "desc_within_1e-5": int((derr <= 1e-5).sum()),
        "desc_within_1e-3": int((derr <= 1e-3).sum()),
        "desc_max_err": float(derr.max()),
        "fit_max_err": float(np.max(np.abs(fitness.astype(np.float64) - kf))),
    }
    firsts = []
    for j, tr in enumerate(maze_doc["trajectories"]):
        i = tr["policy"]
        bad = None
        for t in range(len(tr["x"])):
            same = (
                f32(tr["x"][t]) == f32(rec["x"][j, t])
                and f32(tr["y"][t]) == f32(rec["y"][j, t])
                and f32(tr["angle"][t]) == f32(rec["angle"][j, t])
                and np.array_equal(np.asarray(tr["obs"][t], np.float32), rec["obs"][j, t].astype(np.float32))
                and np.array_equal(np.asarray(tr["action"][t], np.float32), rec["action"][j, t].astype(np.float32))
                and (tr["collided"][t] == "1") == bool(rec["collided"][j, t])
            )
            if not same:
                bad = t
                break
        firsts.append(-1 if bad is None else bad)
    out["traj_first_diff_step"] = firsts
    return out, exact_desc, derr


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", default=DATA)
    ap.add_argument(
        "--fma",
        default="all",
        help="comma list of FMA sites, or 'all' (XLA:CPU on an FMA CPU) or 'none'; "
        f"sites: {','.join(ALL_FMA_SITES)}",
    )
    ap.add_argument("--f64", action="store_true", help="run in float64 (no FMA)")
    ap.add_argument("--mazes", default=None, help="comma list (default: all files)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    sites = (
        ALL_FMA_SITES if args.fma == "all" else () if args.fma == "none" else tuple(args.fma.split(","))
    )
    for s_ in sites:
        assert s_ in ALL_FMA_SITES, s_
    ops = Ops(sites, np.float64 if args.f64 else np.float32)

    meta = json.load(open(os.path.join(args.data, "fixture.json")))
    flat = np.asarray(meta["params"], np.float32)
    files = meta["files"]
    names = args.mazes.split(",") if args.mazes else list(files)
    report = {}
    for name in names:
        doc = json.load(open(os.path.join(args.data, files[name])))
        ntr = len(doc["trajectories"])
        desc, fit, final, rec = run_episode(ops, flat, doc, meta, doc["episode_length"], record=ntr)
        out, _, _ = compare(doc, desc, fit, final, rec)
        report[name] = out
        if not args.json:
            print(f"{name:24s} {out}", flush=True)
    if args.json:
        print(json.dumps(report))


if __name__ == "__main__":
    main()

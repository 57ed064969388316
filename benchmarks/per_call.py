"""Per-call and batch speed against the naive scipy loop, measured side by side in one run.

    python benchmarks/per_call.py [--grasps 400] [--batch 10000]

The grasps are the timing experiment's draw (:mod:`quasigrasp.reproduction.experiment_draw`: random convex
polygons under gravity, the hand moving around a random twist), 8 contacts each for the
per-call rows. Each call gets a grasp it has not seen (nothing cached), one core; the numbers
are medians over the grasps in microseconds. "scipy loop" is what a user would write: W_n
from the points and normals with numpy, then ``scipy.optimize.linprog(method="highs")`` on the
velocity formulation (13), (3') (status only, no uniqueness test). Ratios are scipy / ours.

The batch rows time :func:`quasigrasp.predict_motion_batch` (``batch_kernels``) on the whole
draw (n_c 3..18) and on 200-contact grasps, each against the scipy loop on the same grasps, timed
the same way: the loop's total time over a sample of them (``--scipy-sample`` per n_c) divided by
their number, as the batch's total time is divided by its grasps. (The per-call rows' baseline, a
median at 8 contacts, is printed for the batch row too: ``vs 8-contact median``.)
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # one core, as the table

import numpy as np
from scipy.optimize import linprog

import quasigrasp as qg
from quasigrasp import batch_kernels as bk
from quasigrasp.reproduction.experiment_draw import draw_grasps


def naive_scipy(points: np.ndarray, normals: np.ndarray, g: np.ndarray, b: np.ndarray) -> int:
    """W_n by numpy, then linprog on min -g^T q s.t. W^T q >= b (the naive loop's body)."""
    n = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    w = np.vstack([n.T, points[:, 0] * n[:, 1] - points[:, 1] * n[:, 0]])
    return int(linprog(-g, A_ub=-w.T, b_ub=-b, bounds=[(None, None)] * 3, method="highs").status)


def median_us(func: Callable[[int], Any], count: int) -> float:
    times = []
    for i in range(count):
        t = time.perf_counter_ns()
        func(i)
        times.append(time.perf_counter_ns() - t)
    return statistics.median(times) / 1000.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--grasps", type=int, default=400)
    ap.add_argument("--batch", type=int, default=10000)
    ap.add_argument("--scipy-sample", type=int, default=100, help="grasps per n_c for the batch rows' scipy loop")
    args = ap.parse_args()
    n = args.grasps
    rng = np.random.default_rng(8)
    d = draw_grasps(rng, 8, n)
    pts = [d.points[i].tolist() for i in range(n)]
    nrm = [d.normals[i].tolist() for i in range(n)]
    ext = [d.external[i].tolist() for i in range(n)]
    hv = [d.hand[i] for i in range(n)]

    def build(i: int) -> qg.Grasp:
        return qg.Grasp.planar(pts[i], nrm[i], external_wrench=ext[i], hand_normal_velocity=hv[i])

    qg.predict_motion(build(0))  # load the compiled core (not timed: once per process)
    bk.warm_up()
    for name in ("form_closure", "strong_force_closure", "analyze"):
        getattr(qg, name)(build(0))
    for i in range(20):
        naive_scipy(d.points[i], d.normals[i], d.external[i], d.hand[i])

    rows: list[tuple[str, float, float | None]] = []
    scipy_us = median_us(lambda i: naive_scipy(d.points[i], d.normals[i], d.external[i], d.hand[i]), n)
    rows.append(("scipy loop (W_n + linprog), per grasp", scipy_us, None))
    rows.append(("Grasp.planar", median_us(build, n), None))
    rows.append(("Grasp.planar + predict_motion", median_us(lambda i: qg.predict_motion(build(i)), n), 25))
    fresh = [build(i) for i in range(n)]
    rows.append(("predict_motion (fresh grasp)", median_us(lambda i: qg.predict_motion(fresh[i]), n), None))
    fresh = [build(i) for i in range(n)]
    rows.append(("predict_motion, engine='highs'", median_us(lambda i: qg.predict_motion(fresh[i], engine="highs"),
                                                            n), None))
    fresh = [build(i) for i in range(n)]
    rows.append(("form_closure", median_us(lambda i: qg.form_closure(fresh[i]), n), 25))
    fresh = [build(i) for i in range(n)]
    rows.append(("strong_force_closure", median_us(lambda i: qg.strong_force_closure(fresh[i]), n), 15))
    fresh = [build(i) for i in range(n)]
    rows.append(("analyze", median_us(lambda i: qg.analyze(fresh[i]), n), 2.5))

    # batch kernels: the timing experiment's 10,000 grasps (n_c 3..18), then n_c = 200
    per = max(1, args.batch // 16)
    draws = [draw_grasps(rng, k, per) for k in range(3, 19)]
    bk.predict_motion_batch(draws[0].wrench[:2], draws[0].external[:2], draws[0].hand[:2])
    t = time.perf_counter()
    for dr in draws:
        bk.predict_motion_batch(dr.wrench, dr.external, dr.hand)
    batch_us = (time.perf_counter() - t) / (per * 16) * 1e6
    sample = min(per, args.scipy_sample)
    t = time.perf_counter()
    for dr in draws:
        for i in range(sample):
            naive_scipy(dr.points[i], dr.normals[i], dr.external[i], dr.hand[i])
    scipy_batch = (time.perf_counter() - t) / (sample * 16) * 1e6
    big = draw_grasps(rng, 200, 100)
    t = time.perf_counter()
    out = bk.predict_motion_batch(big.wrench, big.external, big.hand)
    big_us = (time.perf_counter() - t) / 100 * 1e6
    scipy_big = median_us(lambda i: naive_scipy(big.points[i], big.normals[i], big.external[i], big.hand[i]), 50)
    print(f"machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}, numpy {np.__version__}, "
          f"numba threads {os.environ.get('NUMBA_NUM_THREADS')}")
    print(f"{'call':<52} {'us':>9} {'scipy/us':>9} {'target':>7}")
    for name, us, target in rows:
        ratio = "" if name.startswith("scipy") else f"{scipy_us / us:8.1f}x"
        tgt = "" if target is None else f">={target:g}x"
        print(f"{name:<52} {us:9.1f} {ratio:>9} {tgt:>7}")
    print(f"{'scipy loop on the batch grasps (n_c 3-18), per grasp':<52} {scipy_batch:9.1f}")
    print(f"{f'predict_motion_batch, {per * 16} grasps n_c 3-18, per grasp':<52} {batch_us:9.1f} "
          f"{scipy_batch / batch_us:8.1f}x {'>=500x':>7}  (vs 8-contact median: {scipy_us / batch_us:.1f}x)")
    print(f"{'predict_motion_batch, n_c = 200, per grasp':<52} {big_us:9.1f} {scipy_big / big_us:8.1f}x "
          f"{'':>7}  (scipy at n_c = 200: {scipy_big:.0f} us; statuses {np.bincount(out.status, minlength=4)[:4]})")


if __name__ == "__main__":
    main()

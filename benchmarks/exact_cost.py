"""Exact mode's cost per grasp against the floating-point path, side by side in one run.

For planar grasps with n_c up to 18 and spatial ones up to 30 (random contacts around the
object, normals roughly inward, under gravity), each of ``form_closure``, ``strong_force_closure``
and ``predict_motion`` is timed per grasp with and without ``exact=True``: the best of
``--repeat`` runs (the exact problem rebuilt each run: nothing is cached between them), then the
median and the worst over ``--grasps`` grasps. Times are CPU time of this process
(``time.process_time``), which a busy machine disturbs less than the wall clock.

    .venv/bin/python benchmarks/exact_cost.py            # the table of BENCHMARKS.md
    .venv/bin/python benchmarks/exact_cost.py --quick    # a smoke run
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

import quasigrasp as qg

SIZES = ((2, 4), (2, 8), (2, 12), (2, 18), (3, 7), (3, 12), (3, 20), (3, 30))
FUNCTIONS: tuple[tuple[str, Callable[..., object]], ...] = (
    ("form_closure", qg.form_closure), ("strong_force_closure", qg.strong_force_closure),
    ("predict_motion", qg.predict_motion))


def random_grasp(rng: np.random.Generator, dim: int, n: int) -> qg.Grasp:
    pts = rng.normal(size=(n, dim))
    nrm = -pts / np.linalg.norm(pts, axis=1)[:, None] + 0.4 * rng.normal(size=(n, dim))
    gravity = qg.Gravity(1.0, 0.2 * rng.normal(size=dim), np.r_[0.3 * rng.normal(size=dim - 1), -9.81])
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(pts, nrm, gravity=gravity)


def per_grasp(f: Callable[[qg.Grasp], object], grasps: list[qg.Grasp], repeat: int) -> tuple[float, float]:
    """(median, worst) over the grasps of the best of ``repeat`` runs, in ms."""
    best = []
    for g in grasps:
        times = []
        for _ in range(repeat):
            g.__dict__.pop("_exact_problem", None)  # no exact data kept from the run before
            t = time.process_time()
            f(g)
            times.append(time.process_time() - t)
        best.append(min(times))
    return float(np.median(best)) * 1e3, float(np.max(best)) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grasps", type=int, default=20, help="grasps per size (default 20)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per grasp, the best counts (default 3)")
    ap.add_argument("--quick", action="store_true", help="3 grasps per size, 1 run")
    args = ap.parse_args()
    n_grasps, repeat = (3, 1) if args.quick else (args.grasps, args.repeat)
    rng = np.random.default_rng(2024)
    warm = random_grasp(rng, 3, 8)
    for _, f in FUNCTIONS:  # compile or load the compiled core, and the exact path's imports
        f(warm)
        f(warm, exact=True)
    print(f"exact mode vs floating point, ms per grasp (median / worst of {n_grasps} grasps, best of {repeat})")
    head = f"{'grasp':<16}{'function':<22}{'float':>16}{'exact':>18}{'exact/float':>13}  statuses (exact)"
    print(head)
    print("-" * len(head))
    worst_exact = 0.0
    for dim, n in SIZES:
        grasps = [random_grasp(rng, dim, n) for _ in range(n_grasps)]
        for name, f in FUNCTIONS:
            fm, fw = per_grasp(f, grasps, repeat)
            em, ew = per_grasp(lambda g, f=f: f(g, exact=True), grasps, repeat)
            statuses: dict[str, int] = {}
            for g in grasps:
                s = f(g, exact=True).status.value  # type: ignore[attr-defined]
                statuses[s] = statuses.get(s, 0) + 1
            worst_exact = max(worst_exact, ew)
            label = f"{'planar' if dim == 2 else 'spatial'} n_c={n}"
            text = ", ".join(f"{k} {v}" for k, v in sorted(statuses.items()))
            print(f"{label:<16}{name:<22}{fm:>7.3f} / {fw:<6.3f}{em:>8.2f} / {ew:<7.2f}{em / max(fm, 1e-3):>11.0f}x"
                  f"  {text}")
    print(f"worst exact-mode time of any grasp: {worst_exact:.1f} ms (target: 20 ms)")


if __name__ == "__main__":
    main()

"""HiGHS set-up cost per LP: a fresh ``highspy.Highs()`` + ``HighsLp`` per LP against the reused solver.

``python benchmarks/highs_reuse.py [--grasps N] [--rounds R]``

On N random 8-contact planar grasps (:func:`quasigrasp.reproduction.experiment_draw.draw_grasps`), side by
side in one run (the two ways interleaved LP by LP, so that machine noise hits both alike):

* the velocity formulation ``min -g^T x  s.t.  W^T x >= b,  x free`` (8 rows x 3 columns);
* its dual ``min -b^T c  s.t.  W c = -g,  c >= 0`` (3 rows x 8 columns);

each solved the OLD way (what :func:`quasigrasp.lp.highs.solve_highs` did before it kept one
solver per thread: a new silenced ``highspy.Highs()``, its options, a ``HighsLp``, ``passModel``,
``run``; copied below) and the NEW way (:func:`quasigrasp.lp.highs.solve_highs_arrays`). It
prints the median microseconds per LP and the ratio, and checks that both give the same
status and objective. Then a family of 8 LPs that differ only in their costs, on a 3 x 8
model (``max c_i  s.t.  W c = 0,  0 <= c <= 1`` for each contact i, as
:func:`quasigrasp.closure.strong_force.max_null_intensities` solves them): 8 cold
:func:`solve_highs_arrays` calls against one warm :func:`solve_highs_costs` call.

>>> import subprocess, sys  # doctest: +SKIP
>>> subprocess.run([sys.executable, "benchmarks/highs_reuse.py", "--grasps", "20"])  # doctest: +SKIP
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import highspy
import numpy as np

from quasigrasp.lp.highs import _new_highs, solve_highs_arrays, solve_highs_costs
from quasigrasp.reproduction.experiment_draw import draw_grasps

Arrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]

# --------------------------------------------------------------------------- the old path
# (quasigrasp.lp.highs before the solver was reused; on arrays instead of a LinearProgram)

_INF = highspy.kHighsInf
_OLD_STRATEGIES: tuple[dict[str, object], ...] = (
    {"presolve": "off", "solver": "simplex"},
    {"presolve": "off", "solver": "simplex", "simplex_strategy": 4},
    {"presolve": "on", "solver": "simplex"},
)


def _old_to_highs(c: np.ndarray, a: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
                  cu: np.ndarray) -> highspy.HighsLp:
    lp = highspy.HighsLp()
    m, n = a.shape
    lp.num_col_ = n
    lp.num_row_ = m
    lp.col_cost_ = c
    lp.col_lower_ = np.where(np.isfinite(cl), cl, -_INF)
    lp.col_upper_ = np.where(np.isfinite(cu), cu, _INF)
    lp.row_lower_ = np.where(np.isfinite(rl), rl, -_INF)
    lp.row_upper_ = np.where(np.isfinite(ru), ru, _INF)
    mask = a != 0.0
    counts = mask.sum(axis=0)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = np.concatenate([[0], np.cumsum(counts)]).astype(np.int32)
    _, cols = np.nonzero(mask.T)  # column-major order
    lp.a_matrix_.index_ = cols.astype(np.int32)
    lp.a_matrix_.value_ = a.T[mask.T]
    return lp


def _old_new_highs() -> highspy.Highs:
    """A new silent Highs object per LP: the old way (the silencing is the library's own)."""
    return _new_highs()


def _old_run(model: highspy.HighsLp) -> tuple[highspy.Highs, highspy.HighsModelStatus]:
    for options in _OLD_STRATEGIES:
        h = _old_new_highs()
        h.setOptionValue("output_flag", False)
        for key, value in options.items():
            h.setOptionValue(key, value)
        h.passModel(model)
        h.run()
        status = h.getModelStatus()
        if status not in (highspy.HighsModelStatus.kUnknown, highspy.HighsModelStatus.kNotset):
            break
    return h, status


def old_solve(c: np.ndarray, a: np.ndarray, rl: np.ndarray, ru: np.ndarray, cl: np.ndarray,
              cu: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray, float, int]:
    """The old ``solve_highs``, returning what :func:`solve_highs_arrays` returns."""
    m, n = a.shape
    nan_n, nan_m = np.full(n, np.nan), np.full(m, np.nan)
    if np.any(rl > ru) or np.any(cl > cu):
        return 1, nan_n, nan_m, nan_n, np.nan, 0
    h, status = _old_run(_old_to_highs(c, a, rl, ru, cl, cu))
    ms = highspy.HighsModelStatus
    iters = int(h.getInfo().simplex_iteration_count)
    if status == ms.kOptimal:
        sol = h.getSolution()
        x = np.asarray(sol.col_value, dtype=np.float64)
        return 0, x, np.asarray(sol.row_dual), np.asarray(sol.col_dual), float(c @ x), iters
    if status == ms.kInfeasible:
        return 1, nan_n, nan_m, nan_n, np.nan, iters
    if status == ms.kUnbounded:
        return 2, nan_n, nan_m, nan_n, -np.inf, iters
    if status == ms.kUnboundedOrInfeasible:
        _, feas = _old_run(_old_to_highs(np.zeros(n), a, rl, ru, cl, cu))
        if feas == ms.kOptimal:
            return 2, nan_n, nan_m, nan_n, -np.inf, iters
        if feas == ms.kInfeasible:
            return 1, nan_n, nan_m, nan_n, np.nan, iters
    return 4, nan_n, nan_m, nan_n, np.nan, iters


# --------------------------------------------------------------------------- the LPs


def grasp_lps(count: int, seed: int = 0) -> tuple[list[Arrays], list[Arrays], list[np.ndarray]]:
    """Velocity LPs, their duals, and the wrench matrices of ``count`` 8-contact grasps."""
    d = draw_grasps(np.random.default_rng(seed), 8, count)
    velocity, dual = [], []
    inf3, inf8 = np.full(3, np.inf), np.full(8, np.inf)
    for w, g, b in zip(d.wrench, d.external, d.hand, strict=True):
        velocity.append((-g, np.ascontiguousarray(w.T), b.copy(), inf8, -inf3, inf3))
        dual.append((-b, np.ascontiguousarray(w), -g, -g, np.zeros(8), inf8))
    return velocity, dual, [np.ascontiguousarray(w) for w in d.wrench]


def _time(func: Callable[[], object]) -> float:
    t0 = time.perf_counter()
    func()
    return time.perf_counter() - t0


#: one thread for each way: HiGHS's task scheduler is per thread, and the new solver runs
#: with threads=1 where the old objects used the default (which would clash in one thread)
_OLD_THREAD = ThreadPoolExecutor(1, thread_name_prefix="old")
_NEW_THREAD = ThreadPoolExecutor(1, thread_name_prefix="new")


def _times_in(pool: ThreadPoolExecutor, funcs: list[Callable[[], object]]) -> list[float]:
    """Seconds of each call, timed one by one in ``pool``'s thread (kept busy: a thread woken
    for every call would time its own wake-up and cold caches)."""
    return pool.submit(lambda: [_time(f) for f in funcs]).result()


def _run_in(pool: ThreadPoolExecutor, func: Callable[[], object]) -> object:
    return pool.submit(func).result()


def compare(name: str, lps: list[Arrays], rounds: int) -> tuple[float, float]:
    """Median seconds per LP, old and new, interleaved; checks the answers agree."""
    for lp in lps:
        o = _run_in(_OLD_THREAD, lambda lp=lp: old_solve(*lp))
        n = _run_in(_NEW_THREAD, lambda lp=lp: solve_highs_arrays(*lp))
        assert o[0] == n[0], (name, o[0], n[0])  # type: ignore[index]
        if o[0] == 0:  # type: ignore[index]
            assert abs(o[4] - n[4]) <= 1e-7 * max(1.0, abs(o[4])), (name, o, n)  # type: ignore[index]
    old_t: list[float] = []
    new_t: list[float] = []
    for _ in range(rounds):  # the two ways alternate, a pass over the LPs each
        old_t += _times_in(_OLD_THREAD, [lambda lp=lp: old_solve(*lp) for lp in lps])
        new_t += _times_in(_NEW_THREAD, [lambda lp=lp: solve_highs_arrays(*lp) for lp in lps])
    return statistics.median(old_t), statistics.median(new_t)


def compare_family(ws: list[np.ndarray], rounds: int) -> tuple[float, float, float]:
    """Median seconds per family of 8 LPs: old cold, new cold, new warm."""
    costs = -np.eye(8)
    zeros3, zeros8, ones8 = np.zeros(3), np.zeros(8), np.ones(8)

    def old(w: np.ndarray) -> list[tuple]:
        return [old_solve(c, w, zeros3, zeros3, zeros8, ones8) for c in costs]

    def cold(w: np.ndarray) -> list[tuple]:
        return [solve_highs_arrays(c, w, zeros3, zeros3, zeros8, ones8) for c in costs]

    def warm(w: np.ndarray) -> list[tuple]:
        return solve_highs_costs(costs, w, zeros3, zeros3, zeros8, ones8)

    for w in ws:
        answers = [_run_in(pool, lambda f=f, w=w: f(w))
                   for pool, f in ((_OLD_THREAD, old), (_NEW_THREAD, cold), (_NEW_THREAD, warm))]
        for a, b, c in zip(*answers, strict=True):
            for other in (b, c):
                assert a[0] == other[0] and abs(a[4] - other[4]) <= 1e-7 * max(1.0, abs(a[4])), (a, other)
    old_t: list[float] = []
    cold_t: list[float] = []
    warm_t: list[float] = []
    for _ in range(rounds):
        old_t += _times_in(_OLD_THREAD, [lambda w=w: old(w) for w in ws])
        cold_t += _times_in(_NEW_THREAD, [lambda w=w: cold(w) for w in ws])
        warm_t += _times_in(_NEW_THREAD, [lambda w=w: warm(w) for w in ws])
    return statistics.median(old_t), statistics.median(cold_t), statistics.median(warm_t)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=300, help="random 8-contact grasps (default 300)")
    parser.add_argument("--rounds", type=int, default=5, help="timed passes over them (default 5)")
    args = parser.parse_args(argv)
    velocity, dual, ws = grasp_lps(args.grasps)
    for lp in velocity[:20] + dual[:20]:  # warm-up: imports, first objects, caches
        _run_in(_OLD_THREAD, lambda lp=lp: old_solve(*lp))
        _run_in(_NEW_THREAD, lambda lp=lp: solve_highs_arrays(*lp))
    statuses = {name: np.bincount([solve_highs_arrays(*lp)[0] for lp in lps], minlength=5)[[0, 1, 2, 4]].tolist()
                for name, lps in (("velocity", velocity), ("dual", dual))}
    print(f"highspy {highspy.Highs().version()}, {args.grasps} random 8-contact planar grasps, "
          f"{args.rounds} rounds; median per LP (statuses optimal/infeasible/unbounded/error)")
    print(f"{'LP':<34}{'old µs':>10}{'new µs':>10}{'old/new':>10}")
    for label, name, lps in (("velocity  8 rows x 3 cols", "velocity", velocity),
                             ("dual      3 rows x 8 cols", "dual", dual)):
        o, n = compare(name, lps, args.rounds)
        print(f"{label:<34}{o * 1e6:>10.1f}{n * 1e6:>10.1f}{o / n:>9.2f}x   {statuses[name]}")
    o, cold, warm = compare_family(ws, args.rounds)
    print("\nfamily of 8 cost vectors on a 3 x 8 model (max c_i s.t. W c = 0, 0 <= c <= 1), per family:")
    print(f"  old (fresh Highs per LP)       {o * 1e6:9.1f} µs   ({o / 8 * 1e6:.1f} µs per LP)")
    print(f"  new cold (solve_highs_arrays)  {cold * 1e6:9.1f} µs   ({cold / 8 * 1e6:.1f} µs per LP)")
    print(f"  new warm (solve_highs_costs)   {warm * 1e6:9.1f} µs   ({warm / 8 * 1e6:.1f} µs per LP)")
    print(f"  cold/warm {cold / warm:.2f}x, old/warm {o / warm:.2f}x")
    _OLD_THREAD.shutdown()
    _NEW_THREAD.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The paper's timing experiment (end of Section II), reproduced and beaten.

Trinkle timed "10 000 frictionless planar grasps with from 3 to 18 contacts per grasp": the
LP (force formulation, simplex in C) grew linearly in n_c, the classical approach
exponentially; the classical approach was faster up to nine contacts and the LP ten times
faster at 18. Here, side by side in one run on the draw of
:mod:`quasigrasp.reproduction.experiment_draw`, for each n_c:

* ``fast``: :func:`quasigrasp.batch_kernels.predict_motion_batch`, the velocity formulation
  with the exact status (Theorems 2, 4, 5 and the least-norm velocity when indeterminate),
  compiled, all grasps of that n_c in one call, on one core (and on all cores);
* ``reference``: :func:`quasigrasp.predict_motion` through HiGHS, one grasp per call;
* ``classical`` / ``classical (C(n_c, n_q))``: :func:`quasigrasp.motion.classical.classical_status`,
  all 2^n_c mode combinations (numpy-vectorised), and the cheaper square variant;
* ``naive``: the velocity formulation through ``scipy.optimize.linprog(method="highs")``,
  what a user would write (status only, no uniqueness test);
* ``form_closure`` and ``strong_force_closure``: the batch kernels against the same LPs
  through ``scipy.optimize.linprog``.

Per n_c the table gives the median time per grasp (batch time divided by the batch size for
the batch kernels), the ratios, and the agreement of the statuses; the fit of the fast time
against n_c gives the growth.
"""

from __future__ import annotations

import contextlib
import math
import statistics
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..results import Record
from .examples import example_path
from .experiment_draw import GraspDraw, draw_grasps

__all__ = ["ExperimentResult", "ExperimentRow", "experiment_summary", "run_experiment", "write_plot"]

STATUS_NAMES = ("first_order_stable", "indeterminate", "unstable", "infeasible")


@dataclass(frozen=True)
class ExperimentRow(Record):
    """Times (seconds per grasp) for one number of contacts."""

    n_c: int
    count: int
    fast: float
    fast_all_cores: float
    reference: float
    classical: float
    classical_square: float
    naive: float
    form_fast: float
    form_naive: float
    strong_fast: float
    strong_naive: float
    statuses: dict[str, int]
    samples: dict[str, int]
    agree_classical: tuple[int, int]  # (agreeing, compared)
    agree_reference: tuple[int, int]
    agree_naive: tuple[int, int]


@dataclass(frozen=True)
class ExperimentResult(Record):
    """The whole experiment: one row per number of contacts and the totals (a
    :class:`~quasigrasp.results.Record`: ``quasigrasp bench --json`` writes its ``to_dict``, one key
    per field, the rows as their own dicts; a time that was not measured reads null)."""

    rows: tuple[ExperimentRow, ...]
    total_fast_one_core: float  # seconds for the whole draw, one core
    total_fast_all_cores: float
    total_grasps: int
    slope_us_per_contact: float  # linear fit of fast time per grasp against n_c
    loglog_slope: float  # d log t / d log n_c
    analyze_seconds: float | None
    seed: int
    quick: bool
    notes: tuple[str, ...] = field(default=())


def _median_time(func: Callable[[int], Any], indices: Sequence[int], repeat: int = 1) -> tuple[float, list[Any]]:
    times, outs = [], []
    for i in indices:
        best = math.inf
        out = None
        for _ in range(repeat):
            t0 = time.perf_counter()
            out = func(i)
            best = min(best, time.perf_counter() - t0)
        times.append(best)
        outs.append(out)
    return (statistics.median(times) if times else math.nan), outs


def _best_of(func: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _naive_status(w: np.ndarray, g: np.ndarray, b: np.ndarray) -> str:
    from scipy.optimize import linprog

    res = linprog(-g, A_ub=-w.T, b_ub=-b, bounds=[(None, None)] * w.shape[0], method="highs")
    return {0: "bounded", 2: "infeasible", 3: "unstable"}.get(res.status, "error")


def _naive_form_closure(w: np.ndarray) -> float:
    from scipy.optimize import linprog

    n_q, n_c = w.shape
    cost = np.zeros(n_c + 1)
    cost[-1] = -1.0
    a_eq = np.hstack([w, np.zeros((n_q, 1))])
    a_ub = np.hstack([-np.eye(n_c), np.ones((n_c, 1))])  # d - c_i <= 0
    res = linprog(cost, A_ub=a_ub, b_ub=np.zeros(n_c), A_eq=a_eq, b_eq=np.zeros(n_q),
                  bounds=[(-1, 1)] * n_c + [(0, None)], method="highs")
    return -res.fun if res.status == 0 else math.nan


def _naive_strong_force(w: np.ndarray, g: np.ndarray) -> float:
    """What the batch kernel decides, through scipy: the largest squeezable support (one LP,
    Theorem 3) and the printed LP (37)."""
    from scipy.optimize import linprog

    n_q, n_c = w.shape
    c_row = -np.linalg.pinv(w) @ g
    # max 1^T t  s.t.  W c = 0,  t - c <= 0,  0 <= t <= 1,  c >= 0
    a_eq = np.hstack([w, np.zeros((n_q, n_c))])
    a_ub = np.hstack([-np.eye(n_c), np.eye(n_c)])
    support = linprog(np.concatenate([np.zeros(n_c), -np.ones(n_c)]), A_ub=a_ub, b_ub=np.zeros(n_c), A_eq=a_eq,
                      b_eq=np.zeros(n_q), bounds=[(0, None)] * n_c + [(0, 1)] * n_c, method="highs")
    lower = np.maximum(0.0, -c_row)
    res = linprog(-np.ones(n_c), A_eq=w, b_eq=np.zeros(n_q), bounds=list(zip(lower, np.ones(n_c), strict=True)),
                  method="highs")
    return -res.fun if res.status == 0 and support.status == 0 else math.nan


def _set_threads(n: int | None) -> int:
    import numba

    old = numba.get_num_threads()
    if n is not None:
        numba.set_num_threads(max(1, min(n, numba.config.NUMBA_NUM_THREADS)))
    return old


def _analyze_seconds() -> float | None:
    """Median wall time of ``quasigrasp analyze`` on one example grasp (package data), from process start."""
    times = []
    with example_path("cube_in_corner.json") as example:
        for _ in range(5):
            t0 = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "quasigrasp", "analyze", str(example), "--json"],
                                  capture_output=True, check=False)
            times.append(time.perf_counter() - t0)
            if proc.returncode != 0:
                return None
    return statistics.median(times)


def run_experiment(
    per_nc: int = 625,
    contacts: Sequence[int] = tuple(range(3, 19)),
    seed: int = 1992,
    classical_budget: float = 2.0,
    naive_samples: int = 625,
    reference_samples: int = 100,
    closure_samples: int = 200,
    quick: bool = False,
    measure_analyze: bool = True,
    progress: Callable[[str], None] | None = None,
) -> ExperimentResult:
    """Run the experiment; ``per_nc`` grasps per number of contacts (625 x 16 = 10,000).

    The classical approach is timed on as many grasps of each n_c as fit in about
    ``classical_budget`` seconds (at least 1); the scipy baseline on ``naive_samples``.
    """
    from .. import batch_kernels as bk
    from ..motion import predict_motion
    from ..motion.classical import classical_status

    rng = np.random.default_rng(seed)
    draws: dict[int, GraspDraw] = {n: draw_grasps(rng, n, per_nc) for n in contacts}
    bk.warm_up()
    rows: list[ExperimentRow] = []
    total_one = total_all = 0.0
    for n_c in contacts:
        d = draws[n_c]
        if progress:
            progress(f"n_c = {n_c}")
        old = _set_threads(1)
        t_one, res = _best_of(lambda d=d: bk.predict_motion_batch(d.wrench, d.external, d.hand), 3)
        _set_threads(old)
        t_all, _ = _best_of(lambda d=d: bk.predict_motion_batch(d.wrench, d.external, d.hand), 3)
        total_one += t_one
        total_all += t_all
        fast_status = [STATUS_NAMES[int(s)] if int(s) < 4 else "error" for s in res.status]
        # reference (HiGHS, one call per grasp)
        idx_ref = list(range(min(reference_samples, len(d))))
        t_ref, ref_out = _median_time(lambda i, d=d: predict_motion(d.grasp(i)).status.value, idx_ref)
        agree_ref = (sum(a == fast_status[i] for a, i in zip(ref_out, idx_ref, strict=True)), len(idx_ref))
        # classical, both variants, on the normalised arrays
        norm = bk.normalize_arrays(d.wrench, d.external, d.hand)
        t0 = time.perf_counter()
        classical_out: list[int] = []
        idx_cl: list[int] = []
        times_cl: list[float] = []
        for i in range(len(d)):
            s0 = time.perf_counter()
            w_i, g_i, b_i = norm.wrench_matrix[i], norm.external_wrench[i], norm.hand_normal_velocity[i]
            code, _ = classical_status(w_i, g_i, b_i, variant="all", max_contacts=24)
            times_cl.append(time.perf_counter() - s0)
            classical_out.append(code)
            idx_cl.append(i)
            if time.perf_counter() - t0 > classical_budget:
                break
        t_cl = statistics.median(times_cl)
        agree_cl = (sum(STATUS_NAMES[c] == fast_status[i] for c, i in zip(classical_out, idx_cl, strict=True)),
                    len(idx_cl))
        times_sq = []
        t0 = time.perf_counter()
        for i in range(len(d)):
            s0 = time.perf_counter()
            # a rank-deficient W raises: the square variant has no regular system to solve
            with contextlib.suppress(ValueError):
                classical_status(norm.wrench_matrix[i], norm.external_wrench[i], norm.hand_normal_velocity[i],
                                 variant="square", max_contacts=24)
            times_sq.append(time.perf_counter() - s0)
            if time.perf_counter() - t0 > classical_budget:
                break
        t_sq = statistics.median(times_sq)
        # naive scipy baseline
        idx_nv = list(range(min(naive_samples, len(d))))
        t_nv, nv_out = _median_time(lambda i, d=d: _naive_status(d.wrench[i], d.external[i], d.hand[i]), idx_nv)
        agree_nv = (sum((a == "bounded" and fast_status[i] in ("first_order_stable", "indeterminate"))
                        or a == fast_status[i] for a, i in zip(nv_out, idx_nv, strict=True)), len(idx_nv))
        # closure tests
        old = _set_threads(1)
        t_fc, _ = _best_of(lambda d=d: bk.form_closure_batch(d.wrench), 3)
        t_sf, _ = _best_of(lambda d=d: bk.strong_force_closure_batch(d.wrench, d.external), 3)
        _set_threads(old)
        idx_c = list(range(min(closure_samples, len(d))))
        t_fcn, _ = _median_time(lambda i, d=d: _naive_form_closure(d.wrench[i]), idx_c)
        t_sfn, _ = _median_time(lambda i, d=d: _naive_strong_force(d.wrench[i], d.external[i]), idx_c)
        rows.append(ExperimentRow(
            n_c=n_c, count=len(d), fast=t_one / len(d), fast_all_cores=t_all / len(d), reference=t_ref,
            classical=t_cl, classical_square=t_sq, naive=t_nv, form_fast=t_fc / len(d), form_naive=t_fcn,
            strong_fast=t_sf / len(d), strong_naive=t_sfn, statuses=dict(Counter(fast_status)),
            samples={"reference": len(idx_ref), "classical": len(idx_cl), "classical_square": len(times_sq),
                     "naive": len(idx_nv), "closure": len(idx_c)},
            agree_classical=agree_cl, agree_reference=agree_ref, agree_naive=agree_nv,
        ))
    ns = np.array([r.n_c for r in rows], dtype=float)
    ts = np.array([r.fast for r in rows])
    slope = float(np.polyfit(ns, ts, 1)[0]) * 1e6 if len(rows) > 1 else math.nan
    loglog = float(np.polyfit(np.log(ns), np.log(ts), 1)[0]) if len(rows) > 1 else math.nan
    return ExperimentResult(tuple(rows), total_one, total_all, sum(r.count for r in rows), slope, loglog,
                            _analyze_seconds() if measure_analyze else None, seed, quick)


def _us(t: float) -> str:
    if not math.isfinite(t):
        return "-"
    us = t * 1e6
    if us < 10:
        return f"{us:.2f}"
    if us < 1000:
        return f"{us:.1f}"
    return f"{us:,.0f}"


def format_table(result: ExperimentResult) -> str:
    """The experiment as a text table (times in microseconds per grasp)."""
    from ..report import table

    rows = []
    for r in result.rows:
        rows.append([
            str(r.n_c), _us(r.fast), _us(r.fast_all_cores), _us(r.reference), _us(r.classical),
            _us(r.classical_square), _us(r.naive),
            f"{r.classical / r.fast:,.0f}x", f"{r.classical_square / r.fast:,.0f}x", f"{r.naive / r.fast:,.0f}x",
            f"{r.form_naive / r.form_fast:,.0f}x", f"{r.strong_naive / r.strong_fast:,.0f}x",
            f"{r.agree_classical[0]}/{r.agree_classical[1]}",
        ])
    head = ["n_c", "fast 1c", "fast 2c", "HiGHS", "classical", "C(n,3)", "scipy", "cl/fast", "C/fast",
            "scipy/fast", "FC scipy/fast", "SFC scipy/fast", "agree cl."]
    title = "Timing experiment: microseconds per grasp (median; batch kernels: batch time / size)"
    text = table(head, rows, title=title)
    status = Counter()
    for r in result.rows:
        status.update(r.statuses)
    lines = [
        text,
        "",
        f"whole draw ({result.total_grasps} grasps), fast predict_motion with exact status: "
        f"{result.total_fast_one_core:.3f} s on one core, {result.total_fast_all_cores:.3f} s on all cores",
        f"growth of the fast path: {result.slope_us_per_contact:.3f} us per extra contact (linear fit), "
        f"log-log slope {result.loglog_slope:.2f} (1 = linear)",
        "statuses of the draw: " + ", ".join(f"{k} {v}" for k, v in sorted(status.items())),
    ]
    crossing = next((r.n_c for r in result.rows if r.classical > r.fast), None)
    lines.append(f"the LP path is faster than the classical approach from n_c = {crossing} on "
                 "(paper: from 10; at 18 the LP was 10x faster)")
    if result.analyze_seconds is not None:
        lines.append(f"quasigrasp analyze, process start to exit: {result.analyze_seconds:.3f} s")
    return "\n".join(lines)


def write_plot(result: ExperimentResult, path: str | Path, force: bool = False, field: str = "path") -> Path:
    """Log-scale time per grasp against n_c for every method (PNG), written in one piece
    (:func:`quasigrasp.atomic.write_atomic`: an existing file is replaced only with ``force``)."""
    import matplotlib

    from ..atomic import write_atomic

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4.5))
    ax = fig.add_subplot(1, 1, 1)
    ns = [r.n_c for r in result.rows]
    for key, label, style in (
        ("classical", "classical, all 2^n_c combinations", "o-"),
        ("classical_square", "classical, C(n_c, 3) square systems", "s-"),
        ("naive", "scipy.optimize.linprog (status only)", "^-"),
        ("reference", "predict_motion via HiGHS, one call each", "v-"),
        ("fast", "predict_motion_batch, exact status, 1 core", "D-"),
    ):
        ax.semilogy(ns, [getattr(r, key) * 1e6 for r in result.rows], style, label=label, markersize=4)
    ax.set_xlabel("number of contacts n_c")
    ax.set_ylabel("time per grasp (microseconds)")
    ax.set_title("Trinkle 1992 timing experiment, reproduced")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return write_atomic(path, lambda target: fig.savefig(target, dpi=120, format="png"), force, field)


def experiment_summary(quick: bool = True) -> str:
    """The experiment's summary for ``quasigrasp paper`` (quick draw by default)."""
    if quick:
        result = run_experiment(per_nc=40, contacts=(3, 6, 9, 12, 15, 18), classical_budget=0.5, naive_samples=40,
                                reference_samples=20, closure_samples=40, quick=True, measure_analyze=False)
    else:
        result = run_experiment()
    return format_table(result)

"""The LP engine: one interface (:mod:`.problem`), HiGHS as the reference engine.

``solve(problem, engine="highs")`` is the one entry point the analyses use, so that a
faster engine can slot in behind it.
"""

from __future__ import annotations

from collections.abc import Callable

from .problem import KKTResiduals, LinearProgram, LPSolution, LPStatus

__all__ = ["KKTResiduals", "LPSolution", "LPStatus", "LinearProgram", "register_engine", "solve"]

_ENGINES: dict[str, Callable[[LinearProgram], LPSolution]] = {}


def register_engine(name: str, func: Callable[[LinearProgram], LPSolution]) -> None:
    """Make ``func`` available as ``solve(problem, engine=name)``."""
    _ENGINES[name] = func


def solve(problem: LinearProgram, engine: str = "highs") -> LPSolution:
    """Solve ``problem`` with the named engine ("highs" is always there; "auto" is "fast" where
    numba is present, else "highs")."""
    if engine == "auto":
        from ..core.jit import resolve_engine

        engine = resolve_engine(engine)
    if engine == "highs":
        from .highs import solve_highs

        return solve_highs(problem)
    if engine not in _ENGINES and engine == "fast":
        from .fast import solve_fast

        register_engine("fast", solve_fast)
    try:
        func = _ENGINES[engine]
    except KeyError:
        from ..validation import GraspInputError

        raise GraspInputError("engine", f"unknown LP engine {engine!r} (known: highs, fast)") from None
    return func(problem)

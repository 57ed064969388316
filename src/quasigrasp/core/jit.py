"""How the analysis core runs: compiled by numba, or interpreted with HiGHS as the LP engine.

Every function of the core (:mod:`quasigrasp.core` and the dense simplex of
:mod:`quasigrasp.lp._simplex`) is written once, in the subset of Python that numba compiles,
and decorated with :func:`jit`. It can then run two ways, from the same source:

* **compiled** (``engine="fast"``): on the first compiled call of a process the whole core is
  handed to numba at once (:func:`activate`) and loaded from its on-disk cache; the LPs are
  solved by the compiled dense simplex;
* **interpreted** (``engine="highs"``, and always when numba is missing): :func:`interpreted`
  returns the plain-Python function with every call to another core function bound to *its*
  plain-Python version, the core's one LP call, :func:`quasigrasp.core.lp.lp_solve`, bound
  to HiGHS and its one SVD, :func:`quasigrasp.core.linalg.svd_rows`, to LAPACK (numpy): the
  libraries do in Python what the core's own loops do compiled. Nothing is imported from
  numba on this path.

Importing this module imports nothing from numba: ``import numba`` alone takes about 0.37 s
here, more than a whole ``quasigrasp analyze``. The compiled code is cached in a directory
keyed by a hash of the core's source files (numba's own cache watches only the file of each
function, not the files of the functions it calls), by default
``~/.cache/quasigrasp/numba-<hash>`` (``QUASIGRASP_CACHE_DIR`` overrides the parent). A cold
cache is filled once, with a line on stderr saying so.

``QUASIGRASP_DISABLE_NUMBA=1`` hides numba (the tests run that way too).

>>> import numpy as np
>>> from quasigrasp.core.linalg import numerical_rank
>>> interpreted(numerical_rank)(np.array([[1.0, 2.0], [2.0, 4.0]]), 1e-9)
1
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import threading
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = [
    "HAVE_NUMBA",
    "CoreFunction",
    "activate",
    "borrowed",
    "cache_directory",
    "interpreted",
    "is_active",
    "jit",
    "prange",
    "resolve_engine",
    "run_core",
]

_DISABLED = os.environ.get("QUASIGRASP_DISABLE_NUMBA", "").strip() not in ("", "0")



def _numba_installed() -> bool:
    if "numba" in sys.modules:
        return sys.modules["numba"] is not None  # None: hidden on purpose
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):  # pragma: no cover
        return False


#: numba can be used (installed and not hidden by ``QUASIGRASP_DISABLE_NUMBA``)
HAVE_NUMBA: bool = (not _DISABLED) and _numba_installed()


def prange(*args: int) -> range:
    """Stand-in for :func:`numba.prange`: ``range`` when interpreted, numba's when compiled."""
    return range(*args)


class CoreFunction:
    """A core function: ``py_func`` (plain Python) and, once :func:`activate` ran, numba's.

    Calling it runs the compiled version (activating the core on the first call); use
    :func:`interpreted` for the plain-Python version with HiGHS.
    """

    def __init__(self, func: Callable[..., Any], parallel: bool, inline: bool = False) -> None:
        self.py_func = func
        self.parallel = parallel
        self.inline = inline
        self.dispatcher: Any = None
        self.library: Callable[..., Any] | None = None  # run instead when interpreted (see jit)
        self.lp_call = False
        self.compiled: Callable[[], Any] | None = None  # builds the compiled form itself (see borrowed)
        self.__name__ = func.__name__
        self.__qualname__ = func.__qualname__
        self.__module__ = func.__module__
        self.__doc__ = func.__doc__
        self.__wrapped__ = func

    def __call__(self, *args: Any) -> Any:
        d = self.dispatcher
        if d is None:
            activate()
            d = self.dispatcher
        return d(*args)

    def __repr__(self) -> str:
        return f"<core function {self.__module__}.{self.__qualname__}>"


_REGISTRY: list[CoreFunction] = []
_LOCK = threading.RLock()
_ACTIVE = False


def jit(func: Callable[..., Any] | None = None, *, parallel: bool = False,
        library: Callable[..., Any] | None = None, lp_call: bool = False, inline: bool = False) -> Any:
    """Register ``func`` as a core function (see the module docstring). ``library``: what the
    interpreted core calls instead (a library doing the same, e.g. LAPACK); ``lp_call``: this is
    the core's one LP call, which :func:`interpreted` binds to its ``lp_solver`` (default
    ``library``, HiGHS); ``inline``: compiled into each caller (numba's ``inline="always"``).

    Why inline: a compiled call costs an atomic reference count up and down for each array
    it is passed (numba's calling convention), and these counts were a third of the batch
    kernel's time (``perf`` on ``benchmarks/per_call.py``'s batch: ``NRT_incref`` and
    ``NRT_decref`` the two hottest symbols). Inlined, the arrays are the caller's variables.
    Used for the small functions of the per-grasp path and for the simplex inside its one
    LP call; it changes no result."""

    def wrap(f: Callable[..., Any]) -> CoreFunction:
        if _ACTIVE:
            raise RuntimeError(f"{f.__module__} must be listed in quasigrasp.core.jit.CORE_MODULES")
        cf = CoreFunction(f, parallel, inline)
        cf.library = library
        cf.lp_call = lp_call
        _REGISTRY.append(cf)
        return cf

    return wrap(func) if func is not None else wrap


def _borrowed_intrinsic() -> Any:
    """numba's form of :func:`borrowed`: the array's fields copied, its meminfo and parent left null."""
    from numba import types
    from numba.core import cgutils
    from numba.core.extending import intrinsic

    @intrinsic
    def _borrowed(typingctx: Any, arr: Any) -> Any:
        if not isinstance(arr, types.Array):
            return None

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            src = context.make_array(arr)(context, builder, value=args[0])
            out = context.make_array(arr)(context, builder)
            out.meminfo = cgutils.get_null_value(out.meminfo.type)
            out.parent = cgutils.get_null_value(out.parent.type)
            for field in ("nitems", "itemsize", "data", "shape", "strides"):
                setattr(out, field, getattr(src, field))
            return out._getvalue()

        return arr(arr), codegen

    return _borrowed


@jit
def borrowed(a: Any) -> Any:
    """``a`` itself, borrowed: compiled, the same array (same data, shape and strides) without its
    reference count, so that passing it, and every view of it, to another compiled function costs
    no atomic count up and down; interpreted, ``a``.

    Why: numba counts a reference up at the entry of a compiled call for each array it is passed,
    and down at each exit, and its pruning of those counts gives up on functions as big as the
    simplex's LP call; ``perf`` on the batch motion kernel found ``NRT_incref``/``NRT_decref``
    41 % of its time (2.66 -> 2.07 µs a grasp with the batch loop's arrays borrowed).

    The rule that makes it safe: borrow only a function's own *arguments*, use the borrowed arrays
    only inside that function and the calls it makes, and never return or keep them (the caller
    owns the memory for the whole call). Only functions that return scalars do.
    """
    return a


borrowed.compiled = _borrowed_intrinsic


#: numba's options for the core (part of the cache key). error_model="numpy": no zero-division
#: checks, a tenth of the dense simplex's time; the core never divides by zero on purpose.
NJIT_OPTIONS: dict[str, Any] = {"error_model": "numpy"}


def _source_hash() -> str:
    """Hash of the source of every module that holds core functions, of numba's and Python's
    versions and of where the package is installed."""
    _import_core()
    h = hashlib.sha256()
    # the modules of the core functions, and tolerances.py: the simplex compiles its constants in
    for name in sorted({cf.py_func.__module__ for cf in _REGISTRY} | {"quasigrasp.tolerances"}):
        module = sys.modules.get(name)
        path = getattr(module, "__file__", None)
        if path:
            try:
                h.update(Path(path).read_bytes())
            except OSError:  # pragma: no cover - a zipped install
                h.update(name.encode())
    try:
        import numba

        h.update(numba.__version__.encode())
    except ImportError:  # pragma: no cover
        pass
    h.update(sys.version.encode())
    h.update(repr(sorted(NJIT_OPTIONS.items())).encode())
    h.update(str(Path(__file__).resolve().parent).encode())  # numba's cache entries also depend on the path
    return h.hexdigest()[:16]


def cache_directory() -> Path:
    """Where the compiled core is cached (see the module docstring)."""
    base = os.environ.get("QUASIGRASP_CACHE_DIR")
    root = Path(base) if base else Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "quasigrasp"
    return root / f"numba-{_source_hash()}"


def is_active() -> bool:
    """Has the core been handed to numba in this process?"""
    return _ACTIVE


def activate() -> None:
    """Compile (or load from the cache) the whole core with numba; a no-op when done already."""
    global _ACTIVE
    if _ACTIVE:
        return
    with _LOCK:
        if _ACTIVE:
            return
        if not HAVE_NUMBA:
            why = "hidden by QUASIGRASP_DISABLE_NUMBA" if _DISABLED else "not installed"
            raise RuntimeError(f"the compiled engine needs numba ({why}); use engine='highs'")
        import numba

        _import_core()
        directory = cache_directory()
        try:
            directory.mkdir(parents=True, exist_ok=True)
            cold = not any(directory.rglob("*.nbi"))
        except OSError:  # unwritable home: numba then caches beside the sources, or not at all
            directory, cold = None, False
        started = time.perf_counter()
        if cold:
            print(f"quasigrasp: compiling the analysis core once (about a minute; cached in {directory})",
                  file=sys.stderr, flush=True)
        previous = numba.config.CACHE_DIR
        try:
            if directory is not None:
                numba.config.CACHE_DIR = str(directory)
            for cf in _REGISTRY:
                if cf.compiled is not None:
                    cf.dispatcher = cf.compiled()
                    continue
                cf.dispatcher = numba.njit(cache=True, parallel=cf.parallel, inline="always" if cf.inline else "never",
                                           **NJIT_OPTIONS)(cf.py_func)
        finally:
            numba.config.CACHE_DIR = previous
        # bind every call between core functions (and prange) to numba's objects
        for cf in _REGISTRY:
            g = cf.py_func.__globals__
            if g is globals():  # this module's one core function, borrowed, is an intrinsic: nothing to bind
                continue
            for key, value in list(g.items()):
                if isinstance(value, CoreFunction) and value.dispatcher is not None:
                    g[key] = value.dispatcher
                elif value is prange:
                    g[key] = numba.prange
        _ACTIVE = True
        if cold:
            _compile_now()
            print(f"quasigrasp: compiled in {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)


#: every module that holds core functions (imported before the core is handed to numba)
CORE_MODULES = ("quasigrasp.lp._simplex", "quasigrasp.core.lp", "quasigrasp.core.linalg", "quasigrasp.core.scaling",
                "quasigrasp.core.motion", "quasigrasp.core.closure")


def _import_core() -> None:
    import importlib

    for name in CORE_MODULES:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:  # pragma: no cover - transitional
            if exc.name != name:
                raise


def _compile_now() -> None:
    """Run the core's warm-up entry points so that the cold cache is filled in one go."""
    from . import warm_up

    warm_up()


_VARIANTS: dict[int, dict[int, Callable[..., Any]]] = {}
_DEFAULT_TABLE: dict[int, dict[int, Callable[..., Any]]] = {}  # the HiGHS variants, for the fast lookup


def _default_lp_solver() -> Callable[..., int]:
    """The library version of the core's LP call (HiGHS), as :mod:`.lp` registered it."""
    _import_core()
    for cf in _REGISTRY:
        if cf.lp_call and cf.library is not None:
            return cf.library
    raise RuntimeError("the core has no LP call")  # pragma: no cover


def interpreted(func: Any, lp_solver: Callable[..., int] | None = None) -> Callable[..., Any]:
    """The plain-Python version of ``func``, its core calls interpreted and its LPs solved by
    ``lp_solver`` (default: HiGHS, :func:`quasigrasp.core.lp.lp_solve_highs`).

    ``lp_solver`` has the signature of :func:`quasigrasp.core.lp.lp_solve`.
    """
    if lp_solver is None:
        table = _DEFAULT_TABLE.get(0)
        if table is not None:
            return table[id(func.py_func)]
    solver = _default_lp_solver() if lp_solver is None else lp_solver
    with _LOCK:
        table = _VARIANTS.get(id(solver))
        if table is None:
            table = _build_variants(solver)
            _VARIANTS[id(solver)] = table
            if lp_solver is None:
                _DEFAULT_TABLE[0] = table
    return table[id(func.py_func)]  # a CoreFunction or, once active, numba's dispatcher


def _library_primitive(cf: CoreFunction, solver: Callable[..., int]) -> Callable[..., Any] | None:
    """What the interpreted core calls instead of ``cf``: ``solver`` for the core's one LP call
    (:func:`quasigrasp.core.lp.lp_solve`), the registered library for the others that have one
    (LAPACK for :func:`quasigrasp.core.linalg.svd_rows`); None for every other core function."""
    return solver if cf.lp_call else cf.library


def _build_variants(solver: Callable[..., int]) -> dict[int, Callable[..., Any]]:
    namespaces: dict[int, dict[str, Any]] = {}
    variants: dict[int, Callable[..., Any]] = {}
    for cf in _REGISTRY:
        f = cf.py_func
        ns = namespaces.setdefault(id(f.__globals__), dict(f.__globals__))
        variants[id(cf)] = types.FunctionType(f.__code__, ns, f.__name__, f.__defaults__, f.__closure__)
    by_object: dict[int, Callable[..., Any]] = {}
    bound: dict[int, Callable[..., Any]] = {}  # the primitives bound to libraries when interpreted
    for cf in _REGISTRY:
        objects = [cf] if cf.dispatcher is None else [cf, cf.dispatcher]
        library = _library_primitive(cf, solver)
        for obj in objects:
            by_object[id(obj)] = variants[id(cf)]
            if library is not None:
                bound[id(obj)] = library
    for ns in namespaces.values():
        for key, value in list(ns.items()):
            if id(value) in bound:
                ns[key] = bound[id(value)]
            elif id(value) in by_object:
                ns[key] = by_object[id(value)]
            elif key == "prange":
                ns[key] = range
    return {id(cf.py_func): variants[id(cf)] for cf in _REGISTRY}


ENGINES = ("auto", "fast", "highs")
_warned_slow = False


def resolve_engine(engine: object) -> str:
    """``engine`` ("auto", "fast" or "highs") as the engine that will run: "fast" (compiled) or
    "highs" (interpreted). "auto" is "fast" where numba is present; "fast" without numba runs
    on HiGHS with a warning (once per process).

    >>> resolve_engine("highs")
    'highs'
    """
    global _warned_slow
    if engine not in ENGINES:
        from ..validation import GraspInputError

        raise GraspInputError("engine", f"expected one of {', '.join(ENGINES)}, got {engine!r}")
    if engine == "highs":
        return "highs"
    if HAVE_NUMBA:
        return "fast"
    if engine == "fast" and not _warned_slow:
        import warnings

        warnings.warn("engine='fast' needs numba (pip install numba); running on HiGHS instead", stacklevel=3)
        _warned_slow = True
    return "highs"


#: status codes that mean numerical trouble of the compiled simplex (iteration limit, singular
#: basis; 9 is the motion core's): the call is then repeated interpreted, on HiGHS
TROUBLE = (3, 4, 9)


def run_core(func: Any, engine: str, *args: Any, trouble: tuple[int, ...] = TROUBLE) -> Any:
    """``func(*args)`` of the core on ``engine`` (as :func:`resolve_engine` gives it: "fast" or
    "highs"); its result is a status code or a tuple that starts with one. After numerical
    trouble of the compiled engine (a status in ``trouble``: by default the simplex's codes; the
    motion core passes only its own 9, since its 3 is an answer, infeasible) the same call runs
    interpreted, on HiGHS (the outputs it writes are overwritten)."""
    if engine == "fast":
        result = func(*args)
        status = result[0] if isinstance(result, tuple) else result
        if status not in trouble:
            return result
    return interpreted(func)(*args)

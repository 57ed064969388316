"""The size policy of ``analyze`` (issue 13): how many contacts it takes, and what it does with many.

Every analysis of one grasp costs time and memory linear in the number of contacts n_c (for a
fixed n_q: O(n_q n_c) memory; no n_c x n_c array in any LP, certificate or rank test), except
two families of one LP *per contact*, which are quadratic in total:

* the paper's brute force after Table II, ``max_null_intensities`` (one LP per contact), and
* the force ranges of Section IV-A (``ForceAnalysis.lower``/``upper``: two LPs per contact).

Above :data:`PER_CONTACT_LIMIT` contacts these are not computed (None, and the message says so);
everything else is. Above :data:`MAX_CONTACTS` contacts ``analyze`` refuses the grasp with one
line, ``contacts: ... exceed max_contacts ...`` (:func:`check_contacts`), instead of running out
of memory. Both are module attributes, read at each call, so they can be set from Python
(``quasigrasp.closure.size.PER_CONTACT_LIMIT = 1000``); ``analyze(max_contacts=...)`` and
``quasigrasp analyze --max-contacts`` set the limit for one call.

The compiled engine's dense simplex is faster than HiGHS on small LPs but not on large ones:
with ``engine="auto"``, grasps of more than :data:`COMPILED_UP_TO` contacts are solved by HiGHS
(:func:`engine_for`; see BENCHMARKS.md, "Big grasps").
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..core.closure import LARGE_N_C
from ..core.jit import resolve_engine
from ..grasp import numerical_rank
from ..validation import GraspInputError

__all__ = ["COMPILED_UP_TO", "MAX_CONTACTS", "PER_CONTACT_LIMIT", "check_contacts", "engine_for", "rank_of"]

#: the most contacts ``analyze`` accepts by default (``max_contacts``)
MAX_CONTACTS = 200_000
#: above this many contacts the per-contact LP families (max_null_intensities, force ranges) are skipped
PER_CONTACT_LIMIT = 200
#: with engine="auto", grasps of more contacts than this are solved by HiGHS (faster there)
COMPILED_UP_TO = 256


def check_contacts(n_c: int, max_contacts: int | None = None) -> None:
    """Raise ``GraspInputError("contacts", ...)`` when ``n_c`` exceeds ``max_contacts``
    (default :data:`MAX_CONTACTS`).

    >>> check_contacts(5, 4)
    Traceback (most recent call last):
    ...
    quasigrasp.validation.GraspInputError: contacts: 5 contacts exceed max_contacts = 4 (--max-contacts raises it)
    """
    limit = MAX_CONTACTS if max_contacts is None else max_contacts
    if isinstance(limit, bool) or not isinstance(limit, int | np.integer) or limit < 1:
        raise GraspInputError("max_contacts", f"expected a positive integer, got {limit!r}")
    if n_c > limit:
        raise GraspInputError("contacts", f"{n_c} contacts exceed max_contacts = {limit} (--max-contacts raises it)")


def engine_for(engine: str, n_c: int) -> str:
    """The engine to run: ``engine`` resolved (:func:`quasigrasp.core.jit.resolve_engine`),
    with "auto" meaning HiGHS above :data:`COMPILED_UP_TO` contacts."""
    if engine == "auto" and n_c > COMPILED_UP_TO:
        return "highs"
    return resolve_engine(engine)


def rank_of(a: NDArray[np.float64], rtol: float) -> int:
    """:func:`quasigrasp.grasp.numerical_rank`; for a matrix with many columns, from its
    singular values alone (``compute_uv=False``: no n x n factor), by the same rule."""
    a = np.asarray(a, dtype=np.float64)
    m, n = a.shape
    if max(m, n) <= LARGE_N_C or m == 0 or n == 0:
        return numerical_rank(a, rtol)
    s = np.linalg.svd(a, compute_uv=False)
    top = float(s.max(initial=0.0))
    return 0 if top == 0.0 else int(np.count_nonzero(s > rtol * top))


def per_contact_note(n_c: int, what: str) -> str:
    """The message when a per-contact family is skipped."""
    return (f"{what} not computed: {n_c} contacts > PER_CONTACT_LIMIT = {PER_CONTACT_LIMIT} "
            "(one LP per contact; quasigrasp.closure.size)")

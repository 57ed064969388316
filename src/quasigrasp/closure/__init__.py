"""Closure tests: form closure (eq 25–28) and strong force closure (eq 37–39, Theorem 3)."""

from .form import FormClosureResult, Normalization, form_closure, unprevented_twist
from .strong_force import (
    StrongForceClosureResult,
    closure_type,
    max_null_intensities,
    squeezable_contacts,
    strong_force_closure,
)

__all__ = [
    "FormClosureResult",
    "Normalization",
    "StrongForceClosureResult",
    "closure_type",
    "form_closure",
    "max_null_intensities",
    "squeezable_contacts",
    "strong_force_closure",
    "unprevented_twist",
]

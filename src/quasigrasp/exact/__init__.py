"""Exact answers for borderline grasps: rational certificates of closure and of the motion status.

``form_closure(g, exact=True)``, ``strong_force_closure(g, exact=True)`` and
``predict_motion(g, exact=True)`` treat the grasp's numbers as exact rationals
(:mod:`.data`), solve the paper's LPs in floating point, recompute the optimal basis in exact
rational arithmetic and pivot exactly from there (:mod:`.simplex`), and return
:class:`~fractions.Fraction` answers with certificates (:mod:`.certificates`) that
:func:`check_certificate` (:mod:`.check`, which shares no code with the solver beyond reading
the grasp) verifies with integer arithmetic. See ``docs/exact.md``.
"""

from .certificates import FormClosureCertificate, LPCertificate, MotionCertificate, StrongForceClosureCertificate
from .check import CertificateError, check_certificate
from .data import ExactProblem, exact_problem, parse_number

__all__ = [
    "CertificateError",
    "ExactProblem",
    "FormClosureCertificate",
    "LPCertificate",
    "MotionCertificate",
    "StrongForceClosureCertificate",
    "check_certificate",
    "exact_problem",
    "parse_number",
]

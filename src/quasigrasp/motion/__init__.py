"""Quasi-static motion: velocity/force formulations, stability and indeterminacy (Sec. II–IV)."""

from .velocity import MotionResult, MotionStatus, predict_motion, velocity_formulation_lp

__all__ = ["MotionResult", "MotionStatus", "predict_motion", "velocity_formulation_lp"]

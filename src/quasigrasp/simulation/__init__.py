"""Quasi-static manipulation of a planar convex polygon by a planar hand."""

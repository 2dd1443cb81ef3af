"""Floquet multipliers at a bifurcation: which count, which test function.

A branch point's multipliers (``Branch.floquet_multipliers``, by descending
modulus) bracket a bifurcation where a count changes between neighbours:
real multipliers beyond -1 (period doubling), complex ones outside the unit
circle (Neimark-Sacker).  Counting, not the leading multiplier's kind, sees
a crossing also where another multiplier already makes the point unstable.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["COMPLEX", "complex_outside", "nearest_complex", "nearest_minus_one", "ns_test", "pd_test",
           "real_beyond_minus_one"]

#: |Im mu| / |mu| above which a multiplier counts as complex (not on the real axis).
COMPLEX = 1e-6


def _complex(mu: np.ndarray) -> np.ndarray:
    mu = np.asarray(mu)
    return mu[np.abs(mu.imag) > COMPLEX * np.abs(mu)] if mu.size else mu


def _real_negative(mu: np.ndarray) -> np.ndarray:
    mu = np.asarray(mu)
    return mu[(np.abs(mu.imag) <= COMPLEX * np.abs(mu)) & (mu.real < 0)].real if mu.size else mu.real


def complex_outside(mu: np.ndarray) -> int:
    """How many complex (non-real) multipliers lie outside the unit circle."""
    return int(np.sum(np.abs(_complex(mu)) > 1.0))


def real_beyond_minus_one(mu: np.ndarray) -> int:
    """How many real multipliers lie below -1."""
    return int(np.sum(_real_negative(mu) < -1.0))


def nearest_complex(mu: np.ndarray) -> complex:
    """The complex multiplier nearest the unit circle, Im > 0 (NaN: none)."""
    c = _complex(mu)
    if not c.size:
        return complex(math.nan, math.nan)
    m = complex(c[np.argmin(np.abs(np.abs(c) - 1.0))])
    return complex(m.real, abs(m.imag))


def nearest_minus_one(mu: np.ndarray) -> float:
    """The real negative multiplier nearest -1 (NaN: none)."""
    r = _real_negative(mu)
    return float(r[np.argmin(np.abs(r + 1.0))]) if r.size else math.nan


def ns_test(mu: np.ndarray) -> float:
    """|mu| - 1 of the complex multiplier nearest the unit circle (NaN: none)."""
    return abs(nearest_complex(mu)) - 1.0


def pd_test(mu: np.ndarray) -> float:
    """mu + 1 of the real negative multiplier nearest -1 (> 0 inside; NaN: none)."""
    return nearest_minus_one(mu) + 1.0

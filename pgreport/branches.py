"""Reading a folded branch at a frequency: the one interpolation rule.

A branch (HBM or shooting continuation) is a curve in arclength order that
may fold back, so at one Omega it can have several values: one per pair of
consecutive points (k, k+1) whose Omega brackets it.  Every reader of
branches (fold jump targets, jump tables, validation, figures, claims) uses
:func:`crossings`, so they agree on what "the branch at Omega" is.

>>> w = np.array([1.0, 2.0, 1.5, 3.0]); a = np.array([0.0, 1.0, 2.0, 3.0])
>>> [round(interpolate(a, c), 3) for c in crossings(w, 1.75)]
[0.75, 1.5, 2.167]
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Crossing", "crossings", "interpolate", "upper_envelope", "value_at"]


@dataclass(frozen=True)
class Crossing:
    """The branch passes Omega between points ``index`` and ``index + 1``,
    at the linear weight ``weight`` (0 at the first point, 1 at the second)."""

    index: int
    weight: float


def crossings(omega: np.ndarray, at: float, *, mask: np.ndarray | None = None, require_both: bool = True,
              segment: np.ndarray | None = None, skip: tuple[int, ...] = ()) -> list[Crossing]:
    """Every pair of consecutive points whose Omega brackets ``at``
    (inclusive), in branch order.  ``mask`` (per point, e.g. stable) keeps
    only pairs with both ends in it (``require_both``) or at least one;
    pairs across a ``segment`` change and the pair indices in ``skip`` are
    left out; pairs of equal Omega are skipped (no unique weight)."""
    omega = np.asarray(omega, dtype=float)
    w0, w1 = omega[:-1], omega[1:]
    ok = (w0 != w1) & (np.minimum(w0, w1) <= at) & (at <= np.maximum(w0, w1))
    if segment is not None and np.asarray(segment).size == omega.size:
        seg = np.asarray(segment)
        ok &= seg[:-1] == seg[1:]
    if mask is not None:
        keep = np.asarray(mask, dtype=bool)
        ok &= (keep[:-1] & keep[1:]) if require_both else (keep[:-1] | keep[1:])
    for k in skip:
        if 0 <= k < ok.size:
            ok[k] = False
    return [Crossing(int(k), float((at - w0[k]) / (w1[k] - w0[k]))) for k in np.flatnonzero(ok)]


def interpolate(values: np.ndarray, crossing: Crossing) -> float:
    """A quantity along the branch (e.g. an amplitude) at the crossing."""
    v = np.asarray(values, dtype=float)
    k, t = crossing.index, crossing.weight
    return float(v[k] + t * (v[k + 1] - v[k]))


def value_at(omega: np.ndarray, values: np.ndarray, at: float, reference: float, **selection) -> float | None:
    """The branch's value at ``at`` nearest to ``reference`` (None if the
    branch, as selected by the keywords of :func:`crossings`, misses it)."""
    found = [interpolate(values, c) for c in crossings(omega, at, **selection)]
    return min(found, key=lambda v: abs(v - reference)) if found else None


def upper_envelope(omega: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Largest value of the branch at each grid Omega (NaN where it has
    none): the crossings of every pair, vectorised over the grid."""
    omega, values = np.asarray(omega, dtype=float), np.asarray(values, dtype=float)
    grid = np.asarray(grid, dtype=float)
    out = np.full(grid.shape, np.nan)
    for k in range(omega.size - 1):
        w0, w1 = omega[k], omega[k + 1]
        inside = (grid >= min(w0, w1)) & (grid <= max(w0, w1))
        if w0 == w1 or not inside.any():
            continue
        t = (grid[inside] - w0) / (w1 - w0)
        out[inside] = np.fmax(out[inside], values[k] + t * (values[k + 1] - values[k]))
    return out

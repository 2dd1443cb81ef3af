"""Neimark-Sacker points of an HBM branch, refined (issue 10, item 2).

A Neimark-Sacker (secondary Hopf) bifurcation is where a complex-conjugate
pair of Floquet multipliers of the T-periodic solution crosses the unit
circle, |mu| = 1 with mu != +-1: past it the motion is quasi-periodic (a
torus), which no harmonic balance of period T represents.  Between two
branch points whose numbers of complex multipliers outside the unit circle
differ, the point is refined by a safeguarded secant along the chord on
g = |mu| - 1 of the complex multiplier nearest the circle, each trial
corrected at its Omega with the monodromy (exact contact switching,
fourth-order Magnus: monodromy.cpp), to |g| <= tol of its bracket values.
A change of that number by two real multipliers meeting on the real axis
outside the circle has no sign change of g and is not an NS point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .chord import refine_on_chord

__all__ = ["NeimarkSacker", "complex_outside", "locate_neimark_sackers", "ns_test"]

#: |Im mu| / |mu| above which a multiplier counts as complex (not +-1 on the real axis).
COMPLEX = 1e-6


@dataclass(frozen=True)
class NeimarkSacker:
    omega: float
    multiplier: complex      # the pair's member with Im > 0, |mu| = 1 (within tol)
    z: np.ndarray            # [x; Omega] of the T-periodic solution
    amplitude: dict[str, float]
    iterations: int


def _complex(mu: np.ndarray) -> np.ndarray:
    mu = np.asarray(mu)
    return mu[np.abs(mu.imag) > COMPLEX * np.abs(mu)] if mu.size else mu


def complex_outside(mu: np.ndarray) -> int:
    """How many complex (non-real) multipliers lie outside the unit circle."""
    return int(np.sum(np.abs(_complex(mu)) > 1.0))


def ns_test(mu: np.ndarray) -> float:
    """|mu| - 1 of the complex multiplier nearest the unit circle (NaN: none)."""
    c = _complex(mu)
    return float(np.abs(c)[np.argmin(np.abs(np.abs(c) - 1.0))] - 1.0) if c.size else math.nan


def locate_neimark_sackers(model, branch, *, tol: float = 1e-8, max_iterations: int = 60,
                           stability_samples: int = 1024) -> list[NeimarkSacker]:
    """Neimark-Sacker points between consecutive points of ``branch`` (from
    ``pg.hbm.continuation`` with stability, nu = 1): where a complex pair's
    modulus crosses 1, located to |(|mu| - 1)| <= tol of its bracket values
    on the monodromy with ``stability_samples`` pieces."""
    from . import hbm

    settings = hbm.StabilitySettings(monodromy_samples=stability_samples)
    mus = branch.floquet_multipliers
    known = np.asarray(branch.stability_known, dtype=bool)
    segment = np.asarray(branch.segment) if len(branch.segment) else np.zeros(len(branch), dtype=int)
    counts = [complex_outside(m) for m in mus]
    found = []
    for i in range(len(branch) - 1):
        if not (known[i] and known[i + 1]) or counts[i] == counts[i + 1] or segment[i] != segment[i + 1]:
            continue

        def solve(s: float, i: int = i):
            z = (1 - s) * branch.z[i] + s * branch.z[i + 1]
            return hbm.solve(model, float(z[-1]), branch.harmonics, guess=z, stability_settings=settings)
        best, it = refine_on_chord(solve, lambda p: ns_test(p.floquet_multipliers), tol, max_iterations)
        if best is None:
            continue
        c = _complex(best.floquet_multipliers)
        mu = complex(c[np.argmin(np.abs(np.abs(c) - 1.0))])
        found.append(NeimarkSacker(omega=best.omega, multiplier=complex(mu.real, abs(mu.imag)),
                                   z=np.asarray(best.z), amplitude=dict(best.amplitude), iterations=it))
    return found

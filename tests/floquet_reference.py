"""Floquet multipliers of an HBM orbit by an independent route: the
variational equation Phi' = J(tau) Phi integrated by scipy's DOP853, J the
core's ODE Jacobian (System.rhs_jacobian) at the orbit's state; it shares
neither the monodromy's piecewise integration nor Hill's method."""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def orbit(model, z: np.ndarray, harmonics: int):
    """State [q; q'](tau) of the HBM solution z (nu = 1)."""
    n, om = model.system.dofs, float(z[-1])
    q = np.asarray(z[:-1]).reshape(-1, n)  # coefficient-block major: [q0, a1, b1, ...]
    k = np.arange(1, harmonics + 1)

    def state(t: float) -> np.ndarray:
        c, s = np.cos(k * om * t), np.sin(k * om * t)
        pos = q[0] + c @ q[1::2] + s @ q[2::2]
        vel = om * ((-k * s) @ q[1::2] + (k * c) @ q[2::2])
        return np.r_[pos, vel]
    return state


def variational_multipliers(model, z: np.ndarray, harmonics: int) -> np.ndarray:
    """Floquet multipliers of the HBM orbit by scipy: Phi' = J(tau) Phi over
    one period, J from the core's ODE Jacobian at the orbit's state."""
    n, om = model.system.dofs, float(z[-1])
    state = orbit(model, z, harmonics)

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        j = np.asarray(model.system.rhs_jacobian(t, state(t), om))
        return (j @ y.reshape(2 * n, 2 * n)).ravel()
    # max_step: an unbounded step can pass over a short contact interval
    # (a grazing orbit) that no stage lands in.
    period = 2 * np.pi / om
    r = solve_ivp(rhs, (0.0, period), np.eye(2 * n).ravel(), method="DOP853", rtol=1e-12, atol=1e-12,
                  max_step=period / 2048)
    mu = np.linalg.eigvals(r.y[:, -1].reshape(2 * n, 2 * n))
    return mu[np.argsort(-np.abs(mu))]

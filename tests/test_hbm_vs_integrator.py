"""HBM against the project's own integrator (issue 4's validation, now that
both have landed): stable periodic points agree, an HBM-unstable point is
left, and the HBM folds bracket the integrator sweep's jumps."""
from __future__ import annotations

import numpy as np
import pytest

import pgreport as pg
from pgreport import integrate
from test_hbm import gear_pair, orbit_state, planetary


@pytest.mark.parametrize("omega", [1.0738, 1.4941])
def test_stable_planetary_points_match_our_integrator(omega):
    """H = 9 with backlash active (single-sided impacts): fundamental within
    1 % and peak-to-peak within 2 % of the integrator's steady state (issue 4);
    the integrator, started from the HBM orbit, converges there (periodic)."""
    model = planetary(0.5)
    p = pg.hbm.solve(model, omega, harmonics=9)
    assert p.converged and p.stable and "single" in p.regime.values()
    s = integrate.steady_state(model, omega, y0=orbit_state(p, model.system.dofs, 9), rtol=1e-10, atol=1e-12)
    assert s.periodic and s.period_multiple == 1
    for name in ("X_sd1", "X_rd1", "X_hs"):
        assert s.amplitude[name] == pytest.approx(p.amplitude[name], rel=1e-2)
        assert s.peak_to_peak[name] == pytest.approx(p.peak_to_peak[name], rel=2e-2)
    assert s.regime == p.regime


def test_hbm_unstable_planetary_point_is_left_by_our_integrator():
    model = planetary(0.5)
    p = pg.hbm.solve(model, 0.938, harmonics=9)
    assert p.converged and not p.stable
    s = integrate.steady_state(model, 0.938, y0=orbit_state(p, model.system.dofs, 9), rtol=1e-10, atol=1e-12)
    assert abs(s.amplitude["X_sd1"] - p.amplitude["X_sd1"]) > 0.02 * p.amplitude["X_sd1"] or not s.periodic


def test_gear_pair_folds_bracket_our_integrator_jumps():
    """The softening resonance of the gear pair: the HBM folds met sweeping up
    (0.619) and down (0.435) are where our integrator's up- and down-sweeps
    (step 0.005, each point started from the previous state) jump, within
    one step."""
    model = gear_pair()
    branch = pg.hbm.continuation(model, (0.2, 2.0), harmonics=7)
    # The lower branch ends at a fold sweeping up, the right branch sweeping down.
    up = next(f for f in branch.folds if f.sweep == "up" and 0.55 < f.omega < 0.7)
    down = next(f for f in branch.folds if f.sweep == "down" and 0.4 < f.omega < 0.47)
    grid = np.arange(0.30, 0.70, 0.005)
    for direction, fold in (("up", up), ("down", down)):
        jumps = integrate.sweep(model, grid, direction=direction, rtol=1e-9, atol=1e-11).jumps_of("x")
        assert any(min(j.omega_from, j.omega_to) - 1e-9 <= fold.omega <= max(j.omega_from, j.omega_to) + 1e-9
                   for j in jumps), (direction, fold.omega, [(j.omega_from, j.omega_to) for j in jumps])

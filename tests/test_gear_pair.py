import math

import numpy as np
import pytest

import pgreport as pg


def test_gear_pair_equals_its_one_line_equation():
    g = pg.GearPairModel(zeta=0.05, Fm=0.1, Fa=0.08, khat=0.1)
    assert g.output_names == ["x"] and g.mesh_names == ["mesh"]
    for x in (-2.5, -1.0, 0.2, 1.0, 1.8):
        for v in (-0.3, 0.4):
            omega, tau = 1.3, 0.77
            th = omega * tau
            f = x - 1 if x > 1 else (x + 1 if x < -1 else 0.0)
            expected = 0.1 + 0.08 * math.cos(th) - 0.1 * v - (1 + 0.1 * math.cos(th)) * f
            dydt = np.asarray(g.system.rhs(tau, np.array([x, v]), omega))
            assert dydt[0] == v
            assert dydt[1] == pytest.approx(expected, abs=1e-15)


def test_gear_pair_linear_analysis():
    g = pg.GearPairModel(zeta=0.05, Fm=0.1, Fa=0.08)
    np.testing.assert_allclose(g.natural_frequencies(), [1.0])
    assert g.static_deflections()["x"] == pytest.approx(1.1)
    # Linear FRF of x'' + 0.1 x' + x = 0.08 cos(w t).
    w = 0.9
    assert g.linear_response(w)["x"] == pytest.approx(0.08 / (1 - w**2 + 0.1j * w))


@pytest.mark.parametrize("kwargs, name", [({"zeta": -1.0}, "zeta"), ({"b": -0.1}, "b"),
                                          ({"khat": 1.2}, "khat"), ({"Fm": math.nan}, "Fm")])
def test_gear_pair_rejects_bad_values(kwargs, name):
    with pytest.raises(pg.ParameterError) as info:
        pg.GearPairModel(**kwargs)
    assert info.value.parameter == name

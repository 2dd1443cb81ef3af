"""pgreport: nonlinear dynamics of planetary gear sets with backlash.

Public API (the compiled ``_core`` is private)::

    import pgreport as pg
    p = pg.parameters.sun_hu_2003()
    m = pg.PlanetaryModel(p)
    m.natural_frequencies()
"""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from . import hbm, parameters
from .models import GearPairModel, Model, PlanetaryModel, StaticState
from .parameters import ParameterError, Parameters

try:
    __version__ = version("pgreport")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0.0.0"

__all__ = [
    "GearPairModel",
    "Model",
    "ParameterError",
    "Parameters",
    "PlanetaryModel",
    "StaticState",
    "__version__",
    "hbm",
    "parameters",
]

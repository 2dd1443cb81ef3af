"""pgreport: nonlinear dynamics of planetary gear sets with backlash.

Public API (the compiled ``_core`` is private)::

    import pgreport as pg
    p = pg.parameters.sun_hu_2003()
    m = pg.PlanetaryModel(p)
    m.natural_frequencies()
"""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from . import parameters
from .api import load_study, run, study_from_dict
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
    "figures",
    "hbm",
    "integrate",
    "load_study",
    "parameters",
    "run",
    "study_from_dict",
]


def __getattr__(name: str):
    # Heavy submodules (matplotlib, scipy.signal) load on first use only.
    if name in ("figures", "claims", "hbm", "integrate"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'pgreport' has no attribute {name!r}")

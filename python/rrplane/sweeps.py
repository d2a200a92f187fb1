"""The former module of sweeps, kept so that ``from rrplane.sweeps import ...`` still works.

Everything lives in the package :mod:`rrplane.sweep` now (plan, chunks, fingerprint, store,
dataset, run, config); this module re-exports its names.
"""

from .sweep import *  # noqa: F403
from .sweep import __all__  # noqa: F401
from .sweep.chunks import _core  # noqa: F401
from .sweep.store import _coord_attrs, _variable_attrs  # noqa: F401

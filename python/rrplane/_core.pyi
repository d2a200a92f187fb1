"""Type stub of the extension module ``rrplane._core`` (crates/rrcore-py).

Hand-written; tests/package/test_typing.py checks every name, signature and field list here
against the built module. Arrays are 1-D, contiguous float64 of length 1 (shared) or n (one
per design).
"""

from typing import Any, Final, overload

import numpy as np
from numpy.typing import NDArray

_Array = NDArray[np.float64]

REDUCTIONS: Final[list[str]]
SIMD: Final[str]
TERM_NAMES: Final[list[str]]
LOAD_NAMES: Final[list[str]]
LOAD_REDUCTIONS: Final[list[str]]
PROFILES: Final[list[str]]
DRIVE_REDUCTIONS: Final[list[str]]
DRIVE_FIELDS: Final[list[str]]
MAX_THREADS: Final[int]
MAX_STEPS: Final[int]
METHODS: Final[list[str]]
DOP853_BELOW_RTOL: Final[float]
FMA: Final[bool]
DEFAULT_RTOL: Final[float]
DEFAULT_ATOL: Final[float]
DEFAULT_MIN_STEP: Final[float]
DEFAULT_MAX_STEPS: Final[int]
KINEMATICS_NAMES: Final[list[str]]
ACCESSOR_NAMES: Final[list[str]]
DERIVATIVE_PARAMS: Final[list[str]]
GRADIENT_REDUCTIONS: Final[list[str]]
LOAD_GRADIENT_REDUCTIONS: Final[list[str]]
LIMIT_NAMES: Final[list[str]]
NO_BINDING: Final[float]
SIZING_FLOOR: Final[float]
REGRESSOR_NAMES: Final[list[str]]
BASE_NAMES: Final[list[str]]


class ArmColumns:
    """Arm parameters: l1, l2, m1, m2 and the optional c1, c2, J1, J2, payload."""

    FIELDS: Final[list[str]]
    def __init__(self, *, l1: _Array, l2: _Array, m1: _Array, m2: _Array,
                 c1: _Array | None = ..., c2: _Array | None = ..., J1: _Array | None = ...,
                 J2: _Array | None = ..., payload: _Array | None = ...) -> None: ...
    l1: _Array
    l2: _Array
    m1: _Array
    m2: _Array
    c1: _Array | None
    c2: _Array | None
    J1: _Array | None
    J2: _Array | None
    payload: _Array | None

class PlatformColumns:
    """Platform parameters: omega, omega_dot, radius, gravity_x, gravity_y and the optional
    spin_duration, central_mu, inertia."""

    FIELDS: Final[list[str]]
    def __init__(self, *, omega: _Array, omega_dot: _Array, radius: _Array,
                 gravity_x: _Array, gravity_y: _Array, spin_duration: _Array | None = ...,
                 central_mu: _Array | None = ..., inertia: _Array | None = ...) -> None: ...
    omega: _Array
    omega_dot: _Array
    radius: _Array
    gravity_x: _Array
    gravity_y: _Array
    spin_duration: _Array | None
    central_mu: _Array | None
    inertia: _Array | None

class LawColumns:
    """A cycloidal motion law: A1, A2, omega0 and the optional phi10, phi20."""

    FIELDS: Final[list[str]]
    def __init__(self, *, A1: _Array, A2: _Array, omega0: _Array, phi10: _Array | None = ...,
                 phi20: _Array | None = ...) -> None: ...
    A1: _Array
    A2: _Array
    omega0: _Array
    phi10: _Array | None
    phi20: _Array | None

class PointToPointColumns:
    """A point-to-point motion law: A1, A2, duration, profile (codes, indices in PROFILES)
    and the optional accel_fraction, phi10, phi20."""

    FIELDS: Final[list[str]]
    def __init__(self, *, A1: _Array, A2: _Array, duration: _Array, profile: _Array,
                 accel_fraction: _Array | None = ..., phi10: _Array | None = ...,
                 phi20: _Array | None = ...) -> None: ...
    A1: _Array
    A2: _Array
    duration: _Array
    profile: _Array
    accel_fraction: _Array | None
    phi10: _Array | None
    phi20: _Array | None


class SplineColumns:
    """A spline move: A1, A2, duration, coef1, coef2 (the joints' B-spline coefficients,
    shared by every design) and the optional phi10, phi20."""

    FIELDS: Final[list[str]]
    def __init__(self, *, A1: _Array, A2: _Array, duration: _Array, coef1: _Array,
                 coef2: _Array, phi10: _Array | None = ..., phi20: _Array | None = ...) -> None: ...
    A1: _Array
    A2: _Array
    duration: _Array
    coef1: _Array
    coef2: _Array
    phi10: _Array | None
    phi20: _Array | None

#: Any motion law's columns.
_Laws = LawColumns | PointToPointColumns | SplineColumns

class StateColumns:
    """Explicit joint states (one row of len(t) samples per design)."""

    FIELDS: Final[list[str]]
    def __init__(self, *, phi1: _Array, phi2: _Array, dphi1: _Array, dphi2: _Array,
                 ddphi1: _Array, ddphi2: _Array) -> None: ...
    phi1: _Array
    phi2: _Array
    dphi1: _Array
    dphi2: _Array
    ddphi1: _Array
    ddphi2: _Array

class InitialColumns:
    """An initial state: phi1, phi2, dphi1, dphi2."""

    FIELDS: Final[list[str]]
    def __init__(self, *, phi1: _Array, phi2: _Array, dphi1: _Array,
                 dphi2: _Array) -> None: ...
    phi1: _Array
    phi2: _Array
    dphi1: _Array
    dphi2: _Array

class TorqueColumns:
    """The columns of a torque source (which are needed depends on the kind)."""

    FIELDS: Final[list[str]]
    def __init__(self, *, law: _Laws | None = ...,
                 arm: ArmColumns | None = ..., platform: PlatformColumns | None = ...,
                 t: _Array | None = ..., M1: _Array | None = ..., M2: _Array | None = ...,
                 kp: _Array | None = ..., kd: _Array | None = ...) -> None: ...

#: A batch call's first argument: (n, arm, platform, motion, t).
_Batch = tuple[int, ArmColumns | dict[str, _Array], PlatformColumns | dict[str, _Array],
               _Laws | StateColumns | dict[str, _Array], _Array]


@overload
def inverse_dynamics(batch: _Batch,
                     frame: str | None = None, terms: bool | None = None,
                     threads: int | None = None,
                     loads: bool | None = None,
                     drives: dict[str, _Array] | None = None,
                     out: tuple[_Array, _Array] | None = None) -> dict[str, _Array]: ...
@overload
def inverse_dynamics(batch: tuple[None, Any, Any, Any, Any],
                     frame: Any = None, terms: Any = None, threads: Any = None,
                     loads: Any = None, drives: Any = None,
                     out: Any = None) -> Any | None: ...
def reduce_drives(t: _Array, drives: dict[str, _Array], tau1: _Array, tau2: _Array,
                  w1: _Array, w2: _Array) -> dict[str, _Array]: ...
def reduce_series(t: _Array, m1: _Array, m2: _Array, dphi1: _Array, dphi2: _Array, *,
                  threads: int | None = None) -> dict[str, _Array]: ...
def min_duration(n: int, arm: ArmColumns, platform: PlatformColumns,
                 law: _Laws, drives: dict[str, _Array], *,
                 samples: int | None = None, max_iter: int | None = None,
                 rtol: float | None = None, threads: int | None = None) -> dict[str, _Array]: ...
def joint_states(n: int, motion: _Laws | StateColumns,
                 t: _Array) -> list[_Array]: ...
def validate(n: int, arm: ArmColumns | None = None, platform: PlatformColumns | None = None,
             motion: _Laws | None = None,
             drives: dict[str, _Array] | None = None) -> None: ...
def simulate(n: int | None, arm: Any, platform: Any, torque_kind: str | None,
             torque: Any, initial: Any, t: Any, *,
             method: str | None = None, rtol: float | None = None, atol: float | None = None,
             step: float | None = None, max_step: float | None = None,
             min_step: float | None = None, max_steps: int | None = None,
             cubic: bool | None = None, feedforward: bool | None = None,
             threads: int | None = None, free: bool | None = None,
             model_free: bool | None = None, platform_torque: Any = None,
             platform_torque_t: _Array | None = None,
             platform_torque_cubic: bool | None = None,
             output_every: int | None = None,
             drives: dict[str, _Array] | None = None,
             out: Any = None) -> Any: ...
def inverse_free(batch: _Batch, *, platform_torque: _Array | None = None,
                 platform_torque_t: _Array | None = None,
                 platform_torque_cubic: bool | None = None,
                 threads: int | None = None) -> dict[str, _Array]: ...
def check_times(name: str, t: _Array, min_len: int = 1) -> None: ...
def reduce_inverse(batch: _Batch,
                   frame: str | None = None, threads: int | None = None,
                   loads: bool | None = None,
                   linear: bool | None = None) -> dict[str, _Array]: ...
def kinematics(batch: _Batch,
               frame: str | None = None, threads: int | None = None) -> dict[str, _Array]: ...
def dynamics_accessors(batch: _Batch,
                       threads: int | None = None) -> dict[str, _Array]: ...
def inverse_derivatives(batch: _Batch,
                        wrt: list[str], frame: str | None = None, loads: bool | None = None,
                        threads: int | None = None,
                        drives: dict[str, _Array] | None = None) -> dict[str, _Array]: ...
def reduce_gradients(batch: _Batch,
                     wrt: list[str], frame: str | None = None, loads: bool | None = None,
                     threads: int | None = None) -> dict[str, _Array]: ...

class OneDesign:
    """One design's column group held as plain numbers (the small-call fast path)."""

def one_design(group: ArmColumns | PlatformColumns | LawColumns | PointToPointColumns
               ) -> OneDesign | None: ...
def register_inverse(arm: type, platform: type, laws: tuple[type, type],
                     one_design: Any, result: type, template: dict[str, Any]) -> None: ...
def detached_runs() -> int: ...
def register_simulate(result: type, template: dict[str, Any]) -> None: ...
def spline_basis(knots: int, tau: _Array) -> list[_Array]: ...
def regressor(batch: _Batch,
              threads: int | None = None) -> dict[str, _Array]: ...

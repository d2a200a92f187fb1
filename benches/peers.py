"""Time rrplane against its peers and write benches/RESULTS.md.

Peers, each of the same equations (docs/theory.md §6.3, §10.1):

* inverse dynamics, station case, the cycloidal law evaluated per sample: a numpy closed form
  (chunked), a scalar C loop with libm sin/cos (``closed_form.c``, built here with the system C
  compiler and loaded with ctypes, timed inside C with clock_gettime), Pinocchio's RNEA called
  per sample from Python and its batched ``rneaInParallel``;
* forward dynamics: a numpy batched RK4 of a batch of trajectories (different masses), and
  SciPy's ``solve_ivp`` (DOP853) of one trajectory at the tolerance rrplane's dopri5 is given;
* the sweep: numpy computing the same reductions (peak |M|, rms, power peaks, work by
  trapezoid) chunk by chunk.

rrplane features without a public API get a "not available yet" row and fill in automatically
once they land; without ``rrplane.sweep`` the core's reducer ``rrplane._core.reduce_inverse``
stands in for it (and the row says so); with it, the reducer alone is timed for reference.

Every peer is first checked to agree numerically with rrplane (or, where rrplane lacks the
feature, with another peer). The implementations of one benchmark are then timed round-robin
(one run of each per round, so a change in the machine's load hits them alike) and the median
of each is reported.

Run from the repository root::

    python benches/peers.py            # target sizes (3-4 minutes), writes benches/RESULTS.md
    python benches/peers.py --quick    # smaller sizes, for a smoke test

OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE, when set, slow a current numpy; the script re-executes
itself without them (``--keep-openblas-env`` to keep them) and records which it did.
"""

from __future__ import annotations

import argparse
import ctypes
import datetime
import inspect
import math
import os
import platform as pyplatform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

HERE = Path(__file__).resolve().parent
OPENBLAS_VARS: tuple[str, ...] = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
_REEXEC_MARK = "RRPLANE_PEERS_UNSET_OPENBLAS"

#: Earth's gravitational parameter (m^3/s^2), eq. (22), and mean radius (m), as in rrplane.
MU_EARTH = 3.986004418e14
EARTH_RADIUS = 6371e3
#: The station's altitude (m).
ALTITUDE = 400e3

FloatArray = NDArray[np.float64]


# ------------------------------------------------------------------------------------------------
# Parameters of the benchmark cases, computed here from first principles (not by rrplane).
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Coeffs:
    """Inertia coefficients of docs/theory.md §3.1; arrays broadcast over a batch."""

    a11: Any
    a12: Any
    a22: Any
    k1: Any
    k2: Any


def coeffs(l1: Any, l2: Any, m1: Any, m2: Any) -> Coeffs:
    """Coefficients of two homogeneous bars: ``c = l/2``, ``J = m l^2/12``."""
    c1, c2 = 0.5 * l1, 0.5 * l2
    j1, j2 = m1 * l1**2 / 12.0, m2 * l2**2 / 12.0
    return Coeffs(
        a11=m1 * c1**2 + j1 + m2 * l1**2,
        a12=m2 * l1 * c2,
        a22=m2 * c2**2 + j2,
        k1=m1 * c1 + m2 * l1,
        k2=m2 * c2,
    )


@dataclass(frozen=True)
class Plat:
    """A platform: rate ``omega + omega_dot t``, hinge at ``radius``, field ``(gx, gy)``."""

    omega: float
    omega_dot: float
    radius: float
    gx: float
    gy: float


def station_plat(altitude: float = ALTITUDE) -> Plat:
    """The paper's station: orbital rate, uniform field ``mu/R^2`` toward the Earth."""
    r = EARTH_RADIUS + altitude
    return Plat(math.sqrt(MU_EARTH / r**3), 0.0, r, -MU_EARTH / r**2, 0.0)


#: The forward case: a platform turning at 0.5 rad/s, hinge 0.3 m off the axis, gravity in the
#: plane; the arm starts at rest 0.3 and 0.5 rad from hanging straight down, no motor torque.
FORWARD_PLAT = Plat(0.5, 0.0, 0.3, 0.0, -9.81)
FORWARD_Q0 = (-math.pi / 2 + 0.3, -math.pi / 2 + 0.5)
FORWARD_DQ0 = (0.0, 0.0)
FORWARD_SPAN = 10.0
#: The law of the inverse and sweep cases: A1 = 1, A2 = 2 (rad), w0 = 2 pi (period 1 s).
LAW = (1.0, 2.0, 2.0 * math.pi)


# ------------------------------------------------------------------------------------------------
# numpy peers.
# ------------------------------------------------------------------------------------------------


def numpy_law(
    a1: Any, a2: Any, w0: Any, t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The cycloidal law (1)-(2): phi1, phi2, dphi1, dphi2, ddphi1, ddphi2 at ``t``."""
    sw, cw = np.sin(w0 * t), np.cos(w0 * t)
    g1, g2 = a1 * w0 / (2 * np.pi), a2 * w0 / (2 * np.pi)
    u, v = t - sw / w0, 1.0 - cw
    return g1 * u, g2 * u, g1 * v, g2 * v, g1 * w0 * sw, g2 * w0 * sw


def numpy_torques(
    k: Coeffs, p: Plat, law: tuple[Any, Any, Any], t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Inertial-frame closed form: (M1, M2, dphi1, dphi2) of the law at ``t`` (broadcasting)."""
    phi1, phi2, d1, d2, dd1, dd2 = numpy_law(*law, t)
    s1, c1, s2, c2 = np.sin(phi1), np.cos(phi1), np.sin(phi2), np.cos(phi2)
    s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
    w = p.omega + p.omega_dot * t
    a12c, a12s = k.a12 * c, k.a12 * s
    th1, th2 = d1 + w, d2 + w
    w2r, wdr = w * w * p.radius, p.omega_dot * p.radius
    q1 = (k.a11 * dd1 + a12c * dd2 - a12s * th2 * th2 + k.k1 * (w2r * s1 + wdr * c1)
          + p.omega_dot * (k.a11 + a12c) - k.k1 * (p.gy * c1 - p.gx * s1))
    q2 = (a12c * dd1 + k.a22 * dd2 + a12s * th1 * th1 + k.k2 * (w2r * s2 + wdr * c2)
          + p.omega_dot * (a12c + k.a22) - k.k2 * (p.gy * c2 - p.gx * s2))
    return q1 + q2, q2, d1, d2


def numpy_inverse(
    k: Coeffs, p: Plat, t: FloatArray, m1: FloatArray, m2: FloatArray, chunk: int = 1 << 16
) -> None:
    """Motor torques of the law at every time ``t`` into ``m1``, ``m2``, chunk by chunk (chunks
    that stay in cache are numpy's fastest way through 10^7 samples)."""
    for i in range(0, t.size, chunk):
        sl = slice(i, i + chunk)
        m1[sl], m2[sl], _, _ = numpy_torques(k, p, LAW, t[sl])


def numpy_rhs(k: Coeffs, p: Plat, t: float, y: FloatArray) -> FloatArray:
    """The free arm's ``y' = f(t, y)`` over a batch, ``y = [phi1, phi2, phi1', phi2', work]``
    (rows), by the platform-frame equations: relative terms plus transport, Coriolis, Euler,
    origin and field forces, then the 2x2 system ``[[A11, A12 c], [A12 c, A22]] phi'' = Q - bias``
    by Cramer's rule. No motor torque (Q = 0), so the work rate is zero."""
    phi1, phi2, d1, d2 = y[0], y[1], y[2], y[3]
    s1, c1, s2, c2 = np.sin(phi1), np.cos(phi1), np.sin(phi2), np.cos(phi2)
    s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
    w, wd = p.omega + p.omega_dot * t, p.omega_dot
    a12c, a12s = k.a12 * c, k.a12 * s
    w2 = w * w
    # Generalized forces on the right: T + C + E + O + G minus the relative velocity terms.
    f1 = (a12s * w2 + 2.0 * a12s * w * d2 - wd * (k.a11 + a12c)
          - k.k1 * p.radius * (w2 * s1 + wd * c1) + k.k1 * (p.gy * c1 - p.gx * s1)
          + a12s * d2 * d2)
    f2 = (-a12s * w2 - 2.0 * a12s * w * d1 - wd * (a12c + k.a22)
          - k.k2 * p.radius * (w2 * s2 + wd * c2) + k.k2 * (p.gy * c2 - p.gx * s2)
          - a12s * d1 * d1)
    det = k.a11 * k.a22 - a12c * a12c
    out = np.empty_like(y)
    out[0], out[1] = d1, d2
    out[2] = (k.a22 * f1 - a12c * f2) / det
    out[3] = (k.a11 * f2 - a12c * f1) / det
    out[4] = 0.0
    return out


def numpy_rk4(k: Coeffs, p: Plat, y0: FloatArray, t: FloatArray) -> FloatArray:
    """Classic RK4 over the output times ``t`` (one step per interval) of a batch: returns the
    states at every time, shape ``(t.size, 5, batch)``."""
    out = np.empty((t.size,) + y0.shape)
    y = out[0] = y0
    for j in range(t.size - 1):
        tj, h = t[j], t[j + 1] - t[j]
        k1 = numpy_rhs(k, p, tj, y)
        k2 = numpy_rhs(k, p, tj + 0.5 * h, y + (0.5 * h) * k1)
        k3 = numpy_rhs(k, p, tj + 0.5 * h, y + (0.5 * h) * k2)
        k4 = numpy_rhs(k, p, tj + h, y + h * k3)
        y = out[j + 1] = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return out


def jacobi(k: Coeffs, p: Plat, y: FloatArray) -> FloatArray:
    """The Jacobi integral H of docs/theory.md §9.3 (constant in free motion at constant W)."""
    phi1, phi2, d1, d2 = y[..., 0, :], y[..., 1, :], y[..., 2, :], y[..., 3, :]
    c = np.cos(phi2 - phi1)
    t_rel = 0.5 * (k.a11 * d1**2 + 2 * k.a12 * c * d1 * d2 + k.a22 * d2**2)
    w2 = p.omega**2
    return (t_rel - 0.5 * w2 * (k.a11 + k.a22 + 2 * k.a12 * c)
            - w2 * p.radius * (k.k1 * np.cos(phi1) + k.k2 * np.cos(phi2))
            - k.k1 * (p.gx * np.cos(phi1) + p.gy * np.sin(phi1))
            - k.k2 * (p.gx * np.cos(phi2) + p.gy * np.sin(phi2)))


#: The sweep's reductions, per design, as rrcore defines them (crates/rrcore/src/sweep.rs): with
#: the motors' powers P1 = M1 phi1', P2 = M2 (phi2' - phi1') and trapezoids over t, peak |M_i|,
#: rms M_i = sqrt(int M_i^2 dt / span), peak |P_i|, work = int (|P1| + |P2|) dt and
#: net_work = int (P1 + P2) dt.
REDUCTIONS: tuple[str, ...] = (
    "M1_peak", "M2_peak", "M1_rms", "M2_rms", "P1_peak", "P2_peak", "work", "net_work",
)


@dataclass(frozen=True)
class SweepGrid:
    """The sweep's designs: ``A2`` x ``l2`` x ``m2`` (C order), station platform, 1000 times."""

    a2: FloatArray
    l2: FloatArray
    m2: FloatArray
    t: FloatArray

    @property
    def points(self) -> int:
        """Number of designs."""
        return self.a2.size * self.l2.size * self.m2.size

    def flat(self, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The first ``n`` designs' (A2, l2, m2), flattened in C order."""
        i = np.arange(n)
        nl, nm = self.l2.size, self.m2.size
        return self.a2[i // (nl * nm)], self.l2[(i // nm) % nl], self.m2[i % nm]


def sweep_grid(points: int, samples: int) -> SweepGrid:
    """A grid of ``points`` designs (a multiple of 10^4: 100 lengths x 100 masses per A2)."""
    if points % 10_000:
        raise SystemExit(f"--sweep-points = {points}: must be a multiple of 10000")
    return SweepGrid(
        a2=np.linspace(0.5, 2.5, points // 10_000),
        l2=np.linspace(0.5, 1.5, 100),
        m2=np.linspace(0.5, 2.0, 100),
        t=np.linspace(0.0, 1.0, samples),
    )


def numpy_sweep(grid: SweepGrid, n: int, chunk: int = 64) -> dict[str, FloatArray]:
    """The reductions of the first ``n`` designs, ``chunk`` designs at a time."""
    a2, l2, m2 = grid.flat(n)
    p = station_plat()
    t = grid.t
    half_dt = 0.5 * np.diff(t)
    span = t[-1] - t[0]

    def trapezoid(f: FloatArray) -> FloatArray:
        return ((f[:, 1:] + f[:, :-1]) * half_dt).sum(axis=1)

    out = {name: np.empty(n) for name in REDUCTIONS}
    for i in range(0, n, chunk):
        sl = slice(i, min(i + chunk, n))
        # Designs down, times across.
        k = coeffs(1.0, l2[sl, None], 1.0, m2[sl, None])
        m1, mm2, d1, d2 = numpy_torques(k, p, (LAW[0], a2[sl, None], LAW[2]), t)
        p1, p2 = m1 * d1, mm2 * (d2 - d1)
        out["M1_peak"][sl] = np.abs(m1).max(axis=1)
        out["M2_peak"][sl] = np.abs(mm2).max(axis=1)
        out["M1_rms"][sl] = np.sqrt(trapezoid(m1 * m1) / span)
        out["M2_rms"][sl] = np.sqrt(trapezoid(mm2 * mm2) / span)
        out["P1_peak"][sl] = np.abs(p1).max(axis=1)
        out["P2_peak"][sl] = np.abs(p2).max(axis=1)
        out["work"][sl] = trapezoid(np.abs(p1) + np.abs(p2))
        out["net_work"][sl] = trapezoid(p1 + p2)
    return out


# ------------------------------------------------------------------------------------------------
# The scalar C peer.
# ------------------------------------------------------------------------------------------------


class _CCoeffs(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("a11", "a12", "a22", "k1", "k2")]


class _CPlatform(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("omega", "omega_dot", "radius", "gx", "gy")]


class _CLaw(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("a1", "a2", "w0")]


@dataclass
class CPeer:
    """closed_form.c, compiled and loaded."""

    lib: ctypes.CDLL
    command: str
    compiler: str

    def run(self, k: Coeffs, p: Plat, t: FloatArray, m1: FloatArray, m2: FloatArray) -> float:
        """Torques of the law at ``t`` into ``m1``, ``m2``; returns the loop's own time (s)."""
        dp = ctypes.POINTER(ctypes.c_double)
        fn = self.lib.rr_inverse_cycloidal_timed
        fn.restype = ctypes.c_double
        return fn(
            ctypes.c_size_t(t.size), t.ctypes.data_as(dp),
            ctypes.byref(_CCoeffs(k.a11, k.a12, k.a22, k.k1, k.k2)),
            ctypes.byref(_CPlatform(p.omega, p.omega_dot, p.radius, p.gx, p.gy)),
            ctypes.byref(_CLaw(*LAW)), m1.ctypes.data_as(dp), m2.ctypes.data_as(dp),
        )


def build_c_peer(workdir: Path, cc: str, cflags: list[str]) -> CPeer:
    """Compiles closed_form.c into a shared library in ``workdir``."""
    lib = workdir / "libclosed_form.so"
    cmd = [cc, *cflags, "-shared", "-fPIC", "-o", str(lib), str(HERE / "closed_form.c"), "-lm"]
    subprocess.run(cmd, check=True)
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    return CPeer(ctypes.CDLL(str(lib)), " ".join([Path(cc).name, *cflags, "-shared", "-fPIC",
                                                  "closed_form.c", "-lm"]),
                 version.splitlines()[0] if version else cc)


# ------------------------------------------------------------------------------------------------
# Pinocchio and SciPy.
# ------------------------------------------------------------------------------------------------


def pinocchio_model(p: Plat) -> Any:
    """The arm as a Pinocchio chain of revolute-Z joints: platform (at the rotation axis), O (at
    ``radius`` along the platform's x axis), A (at l1 = 1 along OA); unit homogeneous bars.

    The field is fixed in the platform frame; with the platform's angle held at 0 (the torques
    do not depend on it, the field turning with the platform) it is the inertial ``model.gravity``.
    """
    import pinocchio as pin

    def bar(mass: float, length: float) -> Any:
        jz = mass * length**2 / 12.0
        return pin.Inertia(mass, np.array([length / 2, 0.0, 0.0]), np.diag([1e-3 * jz, jz, jz]))

    def along_x(d: float) -> Any:
        return pin.SE3(np.eye(3), np.array([d, 0.0, 0.0]))

    model = pin.Model()
    j0 = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "platform")
    j1 = model.addJoint(j0, pin.JointModelRZ(), along_x(p.radius), "O")
    model.appendBodyToJoint(j1, bar(1.0, 1.0), pin.SE3.Identity())
    j2 = model.addJoint(j1, pin.JointModelRZ(), along_x(1.0), "A")
    model.appendBodyToJoint(j2, bar(1.0, 1.0), pin.SE3.Identity())
    model.gravity = pin.Motion(np.array([p.gx, p.gy, 0.0]), np.zeros(3))
    return model


def pinocchio_inputs(p: Plat, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Joint coordinates (platform angle 0, phi1, phi2 - phi1), rates and accelerations of the
    law at ``t``, as (3, n) column-major arrays."""
    phi1, phi2, d1, d2, dd1, dd2 = numpy_law(*LAW, t)
    w = p.omega + p.omega_dot * t
    q = np.asfortranarray(np.stack([np.zeros_like(t), phi1, phi2 - phi1]))
    v = np.asfortranarray(np.stack([w, d1, d2 - d1]))
    a = np.asfortranarray(np.stack([np.full_like(t, p.omega_dot), dd1, dd2 - dd1]))
    return q, v, a


def scipy_rhs(k: Coeffs, p: Plat) -> Callable[[float, FloatArray], FloatArray]:
    """The free arm's right-hand side for solve_ivp: scalar math (the fastest way for one
    trajectory in Python), the same platform-frame equations as :func:`numpy_rhs`."""
    a11, a12, a22, k1, k2 = k.a11, k.a12, k.a22, k.k1, k.k2
    om, wd, r, gx, gy = p.omega, p.omega_dot, p.radius, p.gx, p.gy
    sin, cos = math.sin, math.cos

    def f(t: float, y: FloatArray) -> FloatArray:
        phi1, phi2, d1, d2 = y[0], y[1], y[2], y[3]
        s1, c1, s2, c2 = sin(phi1), cos(phi1), sin(phi2), cos(phi2)
        s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
        w = om + wd * t
        w2 = w * w
        a12c, a12s = a12 * c, a12 * s
        f1 = (a12s * w2 + 2.0 * a12s * w * d2 - wd * (a11 + a12c)
              - k1 * r * (w2 * s1 + wd * c1) + k1 * (gy * c1 - gx * s1) + a12s * d2 * d2)
        f2 = (-a12s * w2 - 2.0 * a12s * w * d1 - wd * (a12c + a22)
              - k2 * r * (w2 * s2 + wd * c2) + k2 * (gy * c2 - gx * s2) - a12s * d1 * d1)
        det = a11 * a22 - a12c * a12c
        return np.array([d1, d2, (a22 * f1 - a12c * f2) / det, (a11 * f2 - a12c * f1) / det, 0.0])

    return f


# ------------------------------------------------------------------------------------------------
# rrplane, through adapters (the features that do not exist yet raise Unavailable).
# ------------------------------------------------------------------------------------------------


class Unavailable(Exception):
    """rrplane does not have this feature yet, or its API differs from what the adapter expects."""


def rr_inverse(t: FloatArray, threads: int | None) -> Callable[[], Any]:
    """rrplane's torques of the station case at ``t``, as a prepared call (the model objects
    are built outside it) returning the result (``.M1``, ``.M2``)."""
    import rrplane

    arm, station = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.station(altitude=ALTITUDE)
    law = rrplane.Cycloidal(*LAW)

    def run() -> Any:
        return rrplane.inverse_dynamics(arm, station, law, t, threads=threads)

    return run


def rr_simulate(
    m2: FloatArray, t: FloatArray, *, method: str, threads: int | None, tol: float | None = None
) -> Callable[[], Any]:
    """rrplane's free motion of the forward case, as a prepared call returning the result (see
    :func:`rr_states`); raises Unavailable if rrplane cannot do it."""
    import rrplane

    sim = getattr(rrplane, "simulate", None)
    if sim is None:
        raise Unavailable("rrplane.simulate not available yet")
    if not {"q0", "dq0"} <= set(inspect.signature(sim).parameters):
        raise Unavailable("rrplane.simulate takes no q0/dq0: adapt rr_simulate in peers.py")
    p = FORWARD_PLAT
    kw: dict[str, Any] = {"method": method, "threads": threads}
    if tol is not None:
        kw.update(rtol=tol, atol=tol)
    arm = rrplane.Arm(1.0, 1.0, 1.0, m2)
    plat = rrplane.Platform(p.omega, p.radius, (p.gx, p.gy), omega_dot=p.omega_dot)

    def run() -> Any:
        return sim(arm, plat, None, t, q0=FORWARD_Q0, dq0=FORWARD_DQ0, **kw)

    return run


def rr_states(res: Any) -> FloatArray:
    """A simulation's states as ``(t.size, 5, batch)``, like :func:`numpy_rk4` (the fifth row
    is the motor work)."""
    rows = [np.atleast_2d(getattr(res, k)) for k in ("phi1", "phi2", "dphi1", "dphi2", "work")]
    return np.stack(rows).transpose(2, 0, 1)  # (batch, T) each -> (T, 5, batch)


def rr_sweep(
    grid: SweepGrid, threads: int | None, public: bool = True
) -> tuple[Callable[[], Any], str]:
    """rrplane's sweep of every design of ``grid`` as a prepared call returning the result (see
    :func:`sweep_reductions`), and what it calls: ``rrplane.sweep`` when it exists, else the
    core's reducer ``rrplane._core.reduce_inverse`` (no public API yet; ``public=False``: that
    one in any case). Raises Unavailable if rrplane has neither."""
    import rrplane

    arm = rrplane.Arm(1.0, grid.l2[None, :, None], 1.0, grid.m2[None, None, :])
    law = rrplane.Cycloidal(LAW[0], grid.a2[:, None, None], LAW[2])
    station = rrplane.Platform.station(altitude=ALTITUDE)
    sweep = getattr(rrplane, "sweep", None) if public else None
    if sweep is not None:
        if "grid" not in inspect.signature(sweep).parameters:
            raise Unavailable("rrplane.sweep takes no grid: adapt rr_sweep in peers.py")
        # The swept names in the grid's C order (A2, l2, m2); the rest fixed.
        axes = {"A2": grid.a2, "l2": grid.l2, "m2": grid.m2}
        fixed_arm, fixed_law = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Cycloidal(*LAW)

        def public() -> Any:
            return sweep(fixed_arm, station, fixed_law, grid.t, axes, threads=threads)

        return public, "rrplane.sweep"
    reduce = getattr(rrplane._core, "reduce_inverse", None)
    if reduce is None:
        raise Unavailable("rrplane.sweep not available yet")
    from rrplane.dynamics import _inputs

    n, _, arm_c, plat_c, motion_c, t = _inputs(arm, station, law, grid.t)

    def private() -> Any:
        return reduce(n, arm_c, plat_c, motion_c, t, "inertial", threads)

    return private, "rrplane._core.reduce_inverse"


def sweep_reductions(res: Any) -> dict[str, FloatArray]:
    """The reductions of an rrplane sweep result, by name, flattened in C order."""
    out = {}
    for name in REDUCTIONS:
        try:
            value = res[name]
        except (KeyError, TypeError, IndexError):
            value = getattr(res, name, None)
        if value is None:
            raise Unavailable(f"rrplane.sweep's result has no {name!r}: adapt rr_sweep")
        out[name] = np.asarray(value, dtype=float).reshape(-1)
    return out


# ------------------------------------------------------------------------------------------------
# Measurement and the report.
# ------------------------------------------------------------------------------------------------


def discard(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Callable[[], None]:
    """``fn(*args, **kwargs)`` as a timing target that drops its result."""

    def run() -> None:
        fn(*args, **kwargs)

    return run


def rel_error(a: FloatArray, b: FloatArray) -> float:
    """``max |a - b|`` over ``max |b|`` (the largest value sets the scale)."""
    scale = float(np.max(np.abs(b)))
    return float(np.max(np.abs(a - b))) / (scale if scale > 0 else 1.0)


@dataclass
class Row:
    """One line of the results table."""

    bench: str
    impl: str
    threads: str
    seconds: float | None = None  # per unit; None: not timed
    unit: str = "sample"
    ratio: float | None = None  # peer time / rrplane time at the same thread count
    check: str = ""
    note: str = ""


@dataclass
class Timed:
    """A row waiting for its timing: ``fn`` does the work of ``units`` units (None: not timed,
    its check failed or rrplane lacks the feature); the ratio is taken against row ``base``."""

    key: str
    row: Row
    fn: Callable[[], float | None] | None
    units: int
    base: str | None = None


def time_interleaved(items: list[Timed], repeat: int, warmup: int = 1) -> dict[str, Row]:
    """Times every item round-robin, one run of each per round (so a change in the machine's
    load hits all of them alike), then fills in each row's median time per unit and its ratio
    to its base. A ``fn`` that returns a float reports its own time (seconds). Returns the rows
    by key."""
    runs: dict[str, list[float]] = {it.key: [] for it in items if it.fn is not None}
    for rnd in range(warmup + repeat):
        for it in items:
            if it.fn is None:
                continue
            t0 = time.perf_counter()
            own = it.fn()
            elapsed = own if isinstance(own, float) else time.perf_counter() - t0
            if rnd >= warmup:
                runs[it.key].append(elapsed)
    rows = {it.key: it.row for it in items}
    for it in items:
        if it.fn is not None:
            it.row.seconds = statistics.median(runs[it.key]) / it.units
    for it in items:
        base = rows.get(it.base) if it.base else None
        if it.row.seconds and base is not None and base.seconds:
            it.row.ratio = it.row.seconds / base.seconds
    return rows


@dataclass
class Report:
    """Everything measured in one run."""

    rows: list[Row] = field(default_factory=list)
    targets: list[tuple[str, float | None, float, str]] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)

    def add(self, row: Row) -> Row:
        """Appends a row and prints it."""
        self.rows.append(row)
        print(f"  {row.impl:<48} {row.threads:>2}  {fmt_time(row.seconds):>10}/{row.unit:<18} "
              f"{fmt_ratio(row.ratio):>8}  {row.check} {row.note}", flush=True)
        return row

    def agree(self, what: str, err: float, tol: float) -> tuple[bool, str]:
        """Records whether a peer agrees (``err <= tol``); a disagreement fails the run."""
        ok = bool(err <= tol)
        if not ok:
            self.failures.append(f"{what}: error {err:.2e} > {tol:.0e}")
        return ok, f"{'ok' if ok else 'DISAGREES'} {err:.1e} (tol {tol:.0e})"

    def timed(self, items: list[Timed], repeat: int, warmup: int = 1) -> dict[str, Row]:
        """Times ``items`` round-robin; returns their rows by key (see :meth:`extend`).
        ``warmup=0`` where the agreement checks just ran every item once."""
        print(f"  timing {sum(it.fn is not None for it in items)} implementation(s) "
              f"round-robin, {repeat} rounds after {warmup} warm-up round(s) ...", flush=True)
        return time_interleaved(items, repeat, warmup)

    def extend(self, items: list[Timed]) -> None:
        """Appends (and prints) the rows of ``items``."""
        for it in items:
            self.add(it.row)

    def target(self, name: str, value: float | None, need: float, note: str = "") -> None:
        """Records a target: ``value`` (a speed ratio) must reach ``need``."""
        self.targets.append((name, value, need, note))


def fmt_time(s: float | None) -> str:
    """A duration with a unit that keeps 3-4 significant digits."""
    if s is None:
        return "-"
    for scale, unit in ((1e-6, "ns"), (1e-3, "us"), (1.0, "ms")):
        if s < scale:
            return f"{s / scale * 1e3:.4g} {unit}"
    return f"{s:.4g} s"


def fmt_ratio(r: float | None) -> str:
    """A speed ratio such as ``23.1x``."""
    return "-" if r is None else f"{r:.3g}x"


def speedup(a: Row, b: Row) -> float | None:
    """``a``'s time over ``b``'s (how much faster ``b`` is), if both were timed."""
    return a.seconds / b.seconds if (a.seconds and b.seconds) else None


# ------------------------------------------------------------------------------------------------
# The benchmarks.
# ------------------------------------------------------------------------------------------------


def bench_inverse(args: argparse.Namespace, rep: Report, workdir: Path) -> None:
    """Inverse dynamics, station case, the cycloidal law per sample."""
    n = args.inverse_samples
    print(f"\ninverse dynamics, station, cycloidal law, {n:.0e} samples")
    bench = f"inverse, station, {n:.0e} samples"
    k, p = coeffs(1.0, 1.0, 1.0, 1.0), station_plat()
    t = np.linspace(0.0, 1.0, n)
    ref = rr_inverse(t, threads=1)()
    scale = np.concatenate([ref.M1, ref.M2])
    items: list[Timed] = []
    for threads in (1, 2):
        call = rr_inverse(t, threads=threads)
        r = call()
        same = bool(np.array_equal(r.M1, ref.M1) and np.array_equal(r.M2, ref.M2))
        if not same:
            rep.failures.append(f"rrplane inverse, {threads} threads: differs from 1 thread")
        del r
        items.append(Timed(f"rr{threads}", Row(
            bench, "rrplane.inverse_dynamics", str(threads),
            check="bitwise = 1 thread" if same else "DIFFERS from 1 thread"), discard(call), n))
    del ref

    # numpy closed form, in cache-sized chunks (its fastest) and on whole arrays.
    m1, m2 = np.empty(n), np.empty(n)
    for label, chunk in (("chunks of 65536", 1 << 16), ("whole arrays", n)):
        numpy_inverse(k, p, t, m1, m2, chunk=chunk)
        ok, check = rep.agree(f"numpy closed form, {label}",
                              rel_error(np.concatenate([m1, m2]), scale), 1e-12)
        items.append(Timed(f"numpy {label}", Row(
            bench, f"numpy closed form ({label})", "1", check=check,
            note="for reference" if chunk == n else ""),
            discard(numpy_inverse, k, p, t, m1, m2, chunk=chunk) if ok else None, n, "rr1"))

    # Scalar C loop.
    try:
        cpeer = build_c_peer(workdir, args.cc, args.cflags.split())
    except (OSError, subprocess.CalledProcessError) as exc:
        rep.failures.append(f"C peer: {exc}")
        items.append(Timed("c", Row(bench, "C scalar loop", "1", note=f"build failed: {exc}"),
                           None, n))
    else:
        mc1, mc2 = np.empty(n), np.empty(n)
        cpeer.run(k, p, t, mc1, mc2)
        ok, check = rep.agree("C loop", rel_error(np.concatenate([mc1, mc2]), scale), 1e-12)
        items.append(Timed("c", Row(
            bench, f"C scalar loop, libm ({cpeer.command})", "1", check=check,
            note=f"timed in C; {cpeer.compiler}"),
            (lambda: cpeer.run(k, p, t, mc1, mc2)) if ok else None, n, "rr1"))

    # Pinocchio, given the joint states (the law is not part of its time).
    try:
        import pinocchio as pin
    except ImportError:
        items.append(Timed("pin", Row(bench, "Pinocchio", "-", note="pinocchio not installed"),
                           None, 1))
    else:
        model = pinocchio_model(p)
        data = model.createData()
        n_loop, n_par = args.pin_loop_samples, args.pin_par_samples
        t_loop = np.linspace(0.0, 1.0, n_loop)
        qc, vc, ac = (np.ascontiguousarray(x.T) for x in pinocchio_inputs(p, t_loop))

        def loop() -> list[Any]:
            return [pin.rnea(model, data, qc[j], vc[j], ac[j]) for j in range(n_loop)]

        tau = np.array(loop()).T
        r = rr_inverse(t_loop, threads=1)()
        # Earth-centred lever arms (R ~ 7e6 m) cost Pinocchio about eight digits.
        ok, check = rep.agree("Pinocchio rnea", rel_error(np.concatenate([tau[1], tau[2]]),
                                                          np.concatenate([r.M1, r.M2])), 1e-7)
        items.append(Timed("pin loop", Row(
            bench, "Pinocchio rnea, per-sample call from Python", "1", check=check,
            note=f"{n_loop:.0e} samples; states given (law not timed)"),
            discard(loop) if ok else None, n_loop, "rr1"))

        t_par = np.linspace(0.0, 1.0, n_par)
        q, v, a = pinocchio_inputs(p, t_par)
        r = rr_inverse(t_par, threads=1)()
        pool = pin.ModelPool(model, 2)
        for threads in (1, 2):
            tau = np.zeros((3, n_par), order="F")
            pin.rneaInParallel(threads, pool, q, v, a, tau)
            ok, check = rep.agree(f"Pinocchio rneaInParallel {threads}",
                                  rel_error(np.concatenate([tau[1], tau[2]]),
                                            np.concatenate([r.M1, r.M2])), 1e-7)
            items.append(Timed(f"pin par {threads}", Row(
                bench, "Pinocchio rneaInParallel (batched C++)", str(threads), check=check,
                note=f"{n_par:.0e} samples; states given (law not timed)"),
                discard(pin.rneaInParallel, threads, pool, q, v, a, tau) if ok else None,
                n_par, f"rr{threads}"))

    rows = rep.timed(items, args.repeat)
    scaling = speedup(rows["rr1"], rows["rr2"])
    if scaling:
        rows["rr2"].note = f"scaling {scaling:.2f}x vs 1 thread"
    rep.extend(items)
    rep.target("inverse, 2 threads vs 1 thread", scaling, 1.8)
    rep.target("inverse, 1 thread vs numpy closed form", rows["numpy chunks of 65536"].ratio,
               20.0, "numpy in cache-sized chunks, its fastest")
    rep.target("inverse, 1 thread vs scalar C loop", rows["c"].ratio, 8.0)


def bench_rk4(args: argparse.Namespace, rep: Report) -> None:
    """Forward RK4 of a batch of trajectories with different masses."""
    nb, steps = args.rk4_trajectories, args.rk4_steps
    print(f"\nforward RK4, {nb:.0e} trajectories x {steps} steps")
    bench = f"RK4, {nb:.0e} trajectories x {steps} steps"
    unit = "trajectory-step"
    m2 = np.linspace(0.5, 2.0, nb)
    k, p = coeffs(1.0, 1.0, 1.0, m2), FORWARD_PLAT
    t = np.linspace(0.0, FORWARD_SPAN, steps + 1)
    y0 = np.empty((5, nb))
    y0[:2] = np.array(FORWARD_Q0)[:, None]
    y0[2:4] = np.array(FORWARD_DQ0)[:, None]
    y0[4] = 0.0
    units = nb * steps

    traj = numpy_rk4(k, p, y0, t)
    # Self-checks of the numpy peer: the Jacobi integral, and SciPy on a few trajectories.
    h = jacobi(k, p, traj)
    drift = float(np.max(np.abs(h - h[0])) / np.max(np.abs(h[0])))
    from scipy.integrate import solve_ivp

    worst = 0.0
    for i in np.unique(np.linspace(0, nb - 1, 3).astype(int)):
        ki = coeffs(1.0, 1.0, 1.0, float(m2[i]))
        sol = solve_ivp(scipy_rhs(ki, p), (0.0, FORWARD_SPAN), y0[:, i], method="DOP853",
                        rtol=1e-12, atol=1e-12, t_eval=t)
        worst = max(worst, float(np.max(np.abs(sol.y[:4].T - traj[:, :4, i]))))
    # RK4's own truncation error at this step is about 1e-5 rad: the tolerance allows for it;
    # rrplane's RK4 (the same method and step) is held to rounding below.
    ok_np, check_np = rep.agree("numpy RK4 vs SciPy DOP853 at 1e-12", worst, 1e-4)
    ok_h, check_h = rep.agree("numpy RK4 Jacobi integral drift", drift, 1e-6)
    check_np += f" vs DOP853 at 1e-12; H drift {check_h}"

    items: list[Timed] = []
    for threads in (1, 2):
        row = Row(bench, "rrplane.simulate(method='rk4')", str(threads), unit=unit)
        try:
            call = rr_simulate(m2, t, method="rk4", threads=threads)
        except Unavailable as exc:
            row.note = str(exc)
            items.append(Timed(f"rr{threads}", row, None, units))
            continue
        mine = rr_states(call())
        ok, row.check = rep.agree(f"rrplane RK4, {threads} threads vs numpy RK4",
                                  rel_error(mine[:, :4], traj[:, :4]), 1e-10)
        del mine
        items.append(Timed(f"rr{threads}", row, discard(call) if ok else None, units))
    del traj
    items.append(Timed("numpy", Row(bench, "numpy batched RK4", "1", unit=unit, check=check_np,
                                    note="states at every step stored"),
                       discard(numpy_rk4, k, p, y0, t) if (ok_np and ok_h) else None, units,
                       "rr1"))
    rows = rep.timed(items, args.slow_repeat)
    scaling = speedup(rows["rr1"], rows["rr2"])
    if scaling:
        rows["rr2"].note = f"scaling {scaling:.2f}x vs 1 thread"
    rep.extend(items)
    rep.target("RK4 batch, 1 thread vs numpy batched RK4", rows["numpy"].ratio, 12.0,
               "" if rows["rr1"].seconds else "rrplane.simulate not available")


def bench_dopri5(args: argparse.Namespace, rep: Report) -> None:
    """One adaptive trajectory against SciPy's solve_ivp at the same tolerance."""
    from scipy.integrate import solve_ivp

    tol = args.tol
    print(f"\ndopri5, one {FORWARD_SPAN:g} s trajectory, rtol = atol = {tol:g}")
    bench = f"one {FORWARD_SPAN:g} s trajectory, rtol=atol={tol:g}"
    k, p = coeffs(1.0, 1.0, 1.0, 1.0), FORWARD_PLAT
    t = np.linspace(0.0, FORWARD_SPAN, 1001)
    y0 = np.array([*FORWARD_Q0, *FORWARD_DQ0, 0.0])
    f = scipy_rhs(k, p)

    def scipy_run() -> Any:
        return solve_ivp(f, (0.0, FORWARD_SPAN), y0, method="DOP853", rtol=tol, atol=tol,
                         t_eval=t)

    sol = scipy_run()
    tight = solve_ivp(f, (0.0, FORWARD_SPAN), y0, method="DOP853", rtol=1e-13, atol=1e-13,
                      t_eval=t)
    ok_sp, check_sp = rep.agree("SciPy DOP853 vs itself at 1e-13",
                                float(np.max(np.abs(sol.y[:4] - tight.y[:4]))), 1e3 * tol)
    # One trajectory is one task: the default call runs it on rayon's global pool, while
    # threads=1 builds a one-thread pool per call (its start-up is part of that row).
    items: list[Timed] = []
    for key, threads in (("default", None), ("1", 1)):
        row = Row(bench, "rrplane.simulate(method='dopri5')", key, unit="trajectory",
                  note="1001 dense outputs; " + (
                      "threads=None: the global pool" if threads is None
                      else "threads=1: a one-thread pool (built once, then reused)"))
        try:
            call = rr_simulate(np.array([1.0]), t, method="dopri5", threads=threads, tol=tol)
        except Unavailable as exc:
            row.note = str(exc)
            items.append(Timed(key, row, None, 1))
            continue
        err = float(np.max(np.abs(rr_states(call())[:, :4, 0].T - tight.y[:4])))
        ok, row.check = rep.agree(f"rrplane dopri5 (threads={threads}) vs DOP853 at 1e-13",
                                  err, 1e3 * tol)
        items.append(Timed(key, row, discard(call) if ok else None, 1))
    items.append(Timed("scipy", Row(bench, "SciPy solve_ivp(method='DOP853')", "1",
                                    unit="trajectory", check=check_sp,
                                    note=f"{sol.nfev} rhs calls; t_eval = 1001 times; ratio to"
                                    " rrplane's default call"),
                       discard(scipy_run) if ok_sp else None, 1, "default"))
    rows = rep.timed(items, args.fast_repeat)
    rep.extend(items)
    note = "rrplane.simulate not available"
    if rows["default"].seconds:
        note = "rrplane's default call (one trajectory runs on one thread)"
        with_one = speedup(rows["scipy"], rows["1"])
        if with_one:
            note += f"; with threads=1: {with_one:.3g}x"
    rep.target("dopri5, one trajectory vs SciPy DOP853", rows["scipy"].ratio, 300.0, note)


def rows_impl(items: list[Timed], key: str) -> str:
    """The implementation name of the row keyed ``key`` ("" if there is none)."""
    return next((it.row.impl for it in items if it.key == key), "")


def bench_sweep(args: argparse.Namespace, rep: Report) -> None:
    """The sweep's reductions: rrplane over the whole grid, numpy over its first designs."""
    grid = sweep_grid(args.sweep_points, args.sweep_samples)
    n_np = min(args.sweep_numpy_points, grid.points)
    print(f"\nsweep, {grid.points:.0e} designs x {grid.t.size} samples "
          f"(numpy on the first {n_np:.0e})")
    bench = f"sweep, {grid.points:.0e} designs x {grid.t.size} samples"
    unit = "design-sample"
    ref = numpy_sweep(grid, n_np)
    # The numpy peer against a plain, unchunked evaluation of a few designs.
    a2, l2, m2 = grid.flat(n_np)
    dt = np.diff(grid.t)
    worst = 0.0
    for i in np.unique(np.linspace(0, n_np - 1, 5).astype(int)):
        m1, mm2, d1, d2 = numpy_torques(coeffs(1.0, l2[i], 1.0, m2[i]), station_plat(),
                                        (LAW[0], a2[i], LAW[2]), grid.t)
        p1, p2 = m1 * d1, mm2 * (d2 - d1)
        span = grid.t[-1] - grid.t[0]
        trap = [sum(0.5 * dt[j] * (f[j] + f[j + 1]) for j in range(dt.size))
                for f in (m1 * m1, mm2 * mm2, np.abs(p1) + np.abs(p2), p1 + p2)]
        plain = [np.max(np.abs(m1)), np.max(np.abs(mm2)), math.sqrt(trap[0] / span),
                 math.sqrt(trap[1] / span), np.max(np.abs(p1)), np.max(np.abs(p2)),
                 trap[2], trap[3]]
        for name, value in zip(REDUCTIONS, plain):
            worst = max(worst, abs(ref[name][i] - value) / max(abs(value), 1.0))
    ok_np, check_np = rep.agree("numpy sweep vs plain evaluation", worst, 1e-12)

    items: list[Timed] = []
    # The public sweep at 1 and 2 threads, and the core's reducer alone for reference (until
    # rrplane.sweep exists, the reducer stands in for it).
    for key, threads, public in (("rr1", 1, True), ("rr2", 2, True), ("core1", 1, False)):
        row = Row(bench, "rrplane.sweep", str(threads), unit=unit)
        try:
            call, row.impl = rr_sweep(grid, threads, public)
            if not public:
                if rows_impl(items, "rr1") != "rrplane.sweep":
                    continue  # it already stands in for the public sweep
                row.note = "the core's reducer called directly, for reference"
            elif row.impl != "rrplane.sweep":
                row.note = "rrplane.sweep is not public yet: the core's reducer, called directly"
            try:
                mine = sweep_reductions(call())
            except TypeError as exc:
                raise Unavailable(f"{row.impl}(...) failed: {exc}; adapt rr_sweep in peers.py"
                                  ) from exc
        except Unavailable as exc:
            if not public:
                continue
            row.note = str(exc)
            items.append(Timed(key, row, None, 1))
            continue
        # net_work nearly cancels (rest to rest): measure it on the scale of the work.
        err = max(float(np.max(np.abs(mine[name][:n_np] - ref[name])))
                  / float(np.max(np.abs(ref["work" if name == "net_work" else name])))
                  for name in REDUCTIONS)
        del mine
        ok, row.check = rep.agree(f"rrplane sweep, {threads} threads vs numpy", err, 1e-10)
        items.append(Timed(key, row, discard(call) if ok else None, grid.points * grid.t.size))
    items.append(Timed("numpy", Row(bench, "numpy, chunks of 64 designs", "1", unit=unit,
                                    check=check_np, note=f"timed on the first {n_np:.0e} designs"),
                       discard(numpy_sweep, grid, n_np) if ok_np else None,
                       n_np * grid.t.size, "rr1"))
    # Each sweep ran once for its check just now: that was the warm-up (a full-size round
    # takes half a minute).
    rows = rep.timed(items, args.slow_repeat, warmup=0)
    rep.extend(items)
    note = f"via {rows['rr1'].impl}" if rows["rr1"].seconds else "rrplane.sweep not available"
    at_two = speedup(rows["numpy"], rows["rr2"])
    if at_two:
        note += f"; at 2 threads: {at_two:.3g}x"
    rep.target("sweep, 1 thread vs numpy chunk by chunk", rows["numpy"].ratio, 40.0, note)


# ------------------------------------------------------------------------------------------------
# Environment, report, main.
# ------------------------------------------------------------------------------------------------


def blas_info() -> str:
    """Which OpenBLAS kernel numpy runs (threadpoolctl if installed, else OpenBLAS itself)."""
    try:
        from threadpoolctl import threadpool_info

        infos = [i for i in threadpool_info() if i.get("internal_api") == "openblas"]
        if infos:
            i = infos[0]
            return f"{i.get('version')} {i.get('architecture')} ({i.get('num_threads')} threads)"
    except ImportError:
        pass
    libs = Path(np.__file__).resolve().parent.parent / "numpy.libs"
    for lib in sorted(libs.glob("libscipy_openblas*")) + sorted(libs.glob("libopenblas*")):
        dll = ctypes.CDLL(str(lib))
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename",
                     "openblas_get_corename"):
            fn = getattr(dll, name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return f"OpenBLAS kernel {fn().decode()} ({lib.name})"
    return "unknown"


def load_average() -> str:
    """The 1, 5 and 15 minute load averages (another busy process skews the timings)."""
    try:
        return " / ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return pyplatform.processor() or "unknown"


def versions() -> str:
    """Versions of everything measured."""
    parts = [f"Python {pyplatform.python_version()}", f"numpy {np.__version__}"]
    for mod, name in (("scipy", "SciPy"), ("pinocchio", "Pinocchio"), ("rrplane", "rrplane")):
        try:
            parts.append(f"{name} {__import__(mod).__version__}")
        except (ImportError, AttributeError):
            parts.append(f"{name} missing")
    return ", ".join(parts)


def extension_built() -> str:
    """When the installed rrplane extension module was built (a stale build measures old
    code: rebuild with ``pip install -e .``)."""
    try:
        import rrplane._core as core

        stamp = datetime.datetime.fromtimestamp(Path(core.__file__).stat().st_mtime,
                                                datetime.UTC)
        return f"{Path(core.__file__).name}, built {stamp:%Y-%m-%d %H:%M UTC}"
    except (ImportError, OSError, TypeError):
        return "unknown"


def git_revision() -> str:
    """The work tree's commit (with "+ local changes" when dirty)."""
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE,
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=HERE,
                               capture_output=True, text=True).stdout.strip()
        return rev + (" + local changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def openblas_note(args: argparse.Namespace) -> str:
    """What happened to OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE in this run."""
    unset = os.environ.get(_REEXEC_MARK)
    if unset:
        return f"unset for this run (the script re-executed itself without {unset})"
    kept = [f"{v}={os.environ[v]}" for v in OPENBLAS_VARS if v in os.environ]
    if kept:
        return f"kept (--keep-openblas-env): {', '.join(kept)}"
    return "neither was set"


def write_markdown(path: Path, rep: Report, args: argparse.Namespace, env: dict[str, str]) -> None:
    """benches/RESULTS.md: the environment, the targets and the full table."""
    lines = [
        "# rrplane against its peers",
        "",
        f"Written by `python benches/peers.py{' --quick' if args.quick else ''}` "
        f"(see benches/README.md). All figures are medians of repeated runs in this one run;"
        " ratios are peer time over rrplane time at the same thread count (higher: rrplane"
        " faster).",
        "",
        *[f"- {k}: {v}" for k, v in env.items()],
        "",
        "## Targets",
        "",
        "| target | measured | required | status |",
        "|---|---:|---:|---|",
    ]
    for name, value, need, note in rep.targets:
        status = "n/a" if value is None else ("PASS" if value >= need else "FAIL")
        extra = f" ({note})" if note else ""
        lines.append(f"| {name} | {fmt_ratio(value)} | {need:g}x | {status}{extra} |")
    lines += [
        "",
        "## All measurements",
        "",
        "| benchmark | implementation | threads | time per unit | unit | rrplane speed-up |"
        " agreement (max rel. error) | notes |",
        "|---|---|---:|---:|---|---:|---|---|",
    ]
    for r in rep.rows:
        lines.append(f"| {r.bench} | {r.impl} | {r.threads} | {fmt_time(r.seconds)} | {r.unit} |"
                     f" {fmt_ratio(r.ratio)} | {r.check} | {r.note} |")
    if rep.failures:
        lines += ["", "## Failures", "", *[f"- {f}" for f in rep.failures]]
    lines += [
        "",
        "## Notes",
        "",
        "- Inverse case: unit homogeneous bars, the station at 400 km, the law A1 = 1, A2 = 2,"
        " w0 = 2 pi over one period; rrplane, numpy and C evaluate the law per sample (three"
        " sin/cos pairs), Pinocchio is given the joint states.",
        "- Pinocchio's chain is Earth-centred (R ~ 6.8e6 m), which costs it about eight digits;"
        " its agreement tolerance is set accordingly. The per-sample row includes the Python"
        " binding's call overhead.",
        "- Forward case: a platform turning at 0.5 rad/s with the hinge 0.3 m off the axis,"
        " gravity -9.81 m/s^2 along its y axis, the arm released at rest 0.3 and 0.5 rad from"
        " hanging down, no motor torque; 10 s. numpy's RK4 is checked against SciPy at 1e-12 and"
        " by the Jacobi integral; rrplane's dopri5 and SciPy's DOP853 (same rtol = atol) are"
        " both checked against DOP853 at 1e-13.",
        "- Sweep: A2 x l2 x m2 on the station, 1000 samples of one period, the eight reductions"
        " of rrcore's sweep.rs (peak |M_i|, rms M_i, peak |P_i|, work = int |P1| + |P2|,"
        " net_work = int P1 + P2, trapezoids); numpy's time per design-sample is measured on"
        " the first designs of the grid only (the whole grid would take minutes). rrplane.sweep"
        " gets the grid {A2, l2, m2}; the core's reducer alone is timed for reference.",
    ]
    path.write_text("\n".join(lines) + "\n")


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Command-line options; ``--quick`` shrinks every size."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    ap.add_argument("--repeat", type=int, default=None, help="timed runs per measurement")
    ap.add_argument("--output", type=Path, default=HERE / "RESULTS.md",
                    help="where to write the markdown report ('-' for nowhere)")
    ap.add_argument("--keep-openblas-env", action="store_true",
                    help=f"do not re-execute without {' / '.join(OPENBLAS_VARS)}")
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"), help="C compiler")
    ap.add_argument("--cflags", default="-O2", help="C compiler flags for closed_form.c")
    ap.add_argument("--tol", type=float, default=1e-8, help="rtol = atol of dopri5 / DOP853")
    ap.add_argument("--only", default="inverse,rk4,dopri5,sweep",
                    help="comma-separated benchmarks to run")
    for name, full, quick, what in (
        ("inverse-samples", 10**7, 10**6, "inverse samples"),
        ("pin-loop-samples", 20_000, 2_000, "samples of the per-call Pinocchio loop"),
        ("pin-par-samples", 10**6, 10**5, "samples of rneaInParallel"),
        ("rk4-trajectories", 10**4, 10**3, "RK4 trajectories"),
        ("rk4-steps", 1000, 1000, "RK4 steps per trajectory"),
        ("sweep-points", 10**6, 10**5, "sweep designs (a multiple of 10^4)"),
        ("sweep-samples", 1000, 1000, "sweep samples per design"),
        ("sweep-numpy-points", 20_000, 2_000, "sweep designs timed with numpy"),
    ):
        ap.add_argument(f"--{name}", type=int, default=None,
                        help=f"{what} (default {full:g}, --quick {quick:g})")
        ap.set_defaults(**{f"_{name.replace('-', '_')}": (full, quick)})
    args = ap.parse_args(argv)
    for key, value in list(vars(args).items()):
        if key.startswith("_") and isinstance(value, tuple):
            dest = key[1:]
            if getattr(args, dest) is None:
                setattr(args, dest, value[1] if args.quick else value[0])
    if args.repeat is None:
        args.repeat = 3 if args.quick else 5
    args.slow_repeat = min(args.repeat, 3)
    args.fast_repeat = 4 * args.repeat
    return args


def reexec_without_openblas_overrides(argv: list[str]) -> None:
    """Re-executes this script without OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE when either is set
    (they must be unset before numpy loads OpenBLAS)."""
    present = [v for v in OPENBLAS_VARS if v in os.environ]
    if not present or "--keep-openblas-env" in argv or os.environ.get(_REEXEC_MARK):
        return
    env = {k: v for k, v in os.environ.items() if k not in OPENBLAS_VARS}
    env[_REEXEC_MARK] = ", ".join(f"{v}={os.environ[v]}" for v in present)
    print(f"re-executing without {env[_REEXEC_MARK]}", flush=True)
    os.execve(sys.executable, [sys.executable, str(Path(__file__).resolve()), *argv], env)


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmarks, prints the table and writes the report; 1 if any check failed."""
    argv = sys.argv[1:] if argv is None else argv
    reexec_without_openblas_overrides(argv)
    args = parse_args(argv)
    env = {
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "CPU": f"{cpu_model()}, {os.cpu_count()} logical cores",
        "OS": f"{pyplatform.system()} {pyplatform.release()}",
        "versions": versions(),
        "rrplane source": f"git {git_revision()}",
        "rrplane extension": extension_built(),
        "OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE": openblas_note(args),
        "numpy BLAS": blas_info(),
        "sizes": (f"inverse {args.inverse_samples:.0e} samples; Pinocchio "
                  f"{args.pin_loop_samples:.0e} (per call) and {args.pin_par_samples:.0e}"
                  " (batched); RK4 "
                  f"{args.rk4_trajectories:.0e} x {args.rk4_steps}; sweep "
                  f"{args.sweep_points:.0e} x {args.sweep_samples}"
                  f"{' (--quick)' if args.quick else ''}"),
        "repeats": (f"the implementations of a benchmark run round-robin, {args.repeat} rounds"
                    f" after a warm-up round (RK4: {args.slow_repeat}; sweeps: {args.slow_repeat},"
                    " the agreement check being the warm-up; one-trajectory dopri5 / DOP853:"
                    f" {args.fast_repeat}); medians reported"),
        "load average at start": load_average(),
    }
    for k, v in env.items():
        print(f"{k}: {v}")
    rep = Report()
    started = time.perf_counter()
    only = set(args.only.split(","))
    workdir = Path(tempfile.mkdtemp(prefix="rrplane-peers-"))
    try:
        if "inverse" in only:
            bench_inverse(args, rep, workdir)
        if "rk4" in only:
            bench_rk4(args, rep)
        if "dopri5" in only:
            bench_dopri5(args, rep)
        if "sweep" in only:
            bench_sweep(args, rep)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    env["run time"] = f"{time.perf_counter() - started:.0f} s"
    env["load average at end"] = load_average()
    print("\ntargets:")
    for name, value, need, note in rep.targets:
        status = "n/a" if value is None else ("PASS" if value >= need else "FAIL")
        print(f"  {name:<44} {fmt_ratio(value):>8}  (>= {need:g}x)  {status} {note}")
    if str(args.output) != "-":
        write_markdown(args.output, rep, args, env)
        print(f"\nwrote {args.output}")
    for f in rep.failures:
        print(f"FAILED: {f}", file=sys.stderr)
    return 1 if rep.failures else 0


if __name__ == "__main__":
    sys.exit(main())

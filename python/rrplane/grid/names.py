"""The names of a sweep: the parameters a grid may vary (from the parameter table), the
reductions each kind of sweep computes, and the units and descriptions of its variables."""

from __future__ import annotations

from .. import _core, parameters
from ..model import Cycloidal, PointToPoint, SplineLaw

#: Arm parameters that can be swept (the parameter table's, see :mod:`rrplane.parameters`).
ARM_NAMES: tuple[str, ...] = parameters.names("arm", sweepable=True)
#: Platform parameters that can be swept (``altitude`` only on a station).
PLATFORM_NAMES: tuple[str, ...] = tuple(
    n for n in parameters.names("platform", sweepable=True) if n != "altitude"
)
#: Motion-law parameters that can be swept.
MOTION_NAMES: tuple[str, ...] = parameters.names("motion", sweepable=True)
#: Drive-train parameters that can be swept (``gear1`` ... ``torque_rms_max2``): sweeping any
#: gives every design both drives (the arm's, or the table's defaults).
DRIVE_NAMES: tuple[str, ...] = parameters.names("drive", sweepable=True)
#: The parameters of each law kind (the core's columns), by the kind's name.
LAW_NAMES: dict[str, tuple[str, ...]] = {
    "cycloidal": ("A1", "A2", "omega0", "phi10", "phi20"),
    "point_to_point": ("A1", "A2", "duration", "profile", "accel_fraction", "phi10", "phi20"),
    "spline": ("A1", "A2", "duration", "phi10", "phi20"),
}
#: The law class of each kind (for messages: which law has a parameter).
_LAW_CLASSES: dict[str, type] = {"cycloidal": Cycloidal, "point_to_point": PointToPoint,
                                 "spline": SplineLaw}
#: A spline law's coefficient arrays: fixed by the base law, never a grid axis.
COEFFICIENT_NAMES: tuple[str, ...] = ("coef1", "coef2")
#: Every name a grid may use.
GRID_NAMES: tuple[str, ...] = (ARM_NAMES + PLATFORM_NAMES + ("altitude",) + MOTION_NAMES
                               + DRIVE_NAMES)
#: The drive limits, which a grid may set to inf (no limit).
_LIMITS: frozenset[str] = frozenset(n for n in DRIVE_NAMES if "_max" in n)
#: The station's parameters that follow from its altitude.
_STATION_DERIVED: tuple[str, ...] = ("omega", "radius", "gravity_x", "gravity_y")

#: Reductions of ``dynamics="inverse"`` (computed in the Rust core), the default set.
INVERSE_REDUCTIONS: tuple[str, ...] = tuple(_core.REDUCTIONS)
#: Reductions of the loads on the platform (computed in the Rust core, in the same pass, when
#: one is asked for by name: ``reduce=["M0_peak", ...]``; not in the default set).
LOAD_REDUCTIONS: tuple[str, ...] = tuple(_core.LOAD_REDUCTIONS)
#: Reductions of the drive trains (computed in the Rust core; in the default set of a sweep
#: with drives).
DRIVE_REDUCTIONS: tuple[str, ...] = tuple(_core.DRIVE_REDUCTIONS)
#: The shortest duration the drives allow (:func:`rrplane.min_duration`, computed in the
#: Rust core, on request: ``reduce=["T_min"]``).
SIZING_REDUCTIONS: tuple[str, ...] = ("T_min",)
#: Reductions of ``dynamics="forward"`` (computed with numpy per chunk).
FORWARD_REDUCTIONS: tuple[str, ...] = (
    "phi1_err_peak", "phi2_err_peak", "phi1_final", "phi2_final", "dphi1_final", "dphi2_final",
)
#: What a sweep computes: ``"inverse"`` (torques of a motion) or ``"forward"`` (simulation).
KINDS: tuple[str, ...] = ("inverse", "forward")
#: Keyword arguments of :func:`rrplane.simulate` that ``simulate_options`` may set.
SIMULATE_OPTIONS: tuple[str, ...] = (
    "method", "rtol", "atol", "step", "max_step", "max_steps", "q0", "dq0",
)


#: The parameters that a sweep's functions share, documented once (``shared_doc``'s
#: fragments, by name).
_SWEEP_DOC: dict[str, str] = {
    "chunk": """
        Parameters
        ----------
        i : int
            The chunk's number, ``0 <= i < n_chunks``.
        """,
    "designs": """
        Parameters
        ----------
        plan : SweepPlan
            The sweep.
        start, stop : int
            The chunk's first and past-the-last design (flat C-order indices of the grid).
        """,
    "chunking": """
        Parameters
        ----------
        plan : SweepPlan
            The sweep.
        chunk_size : int
            Its designs per chunk.
        """,
}


def _per_joint(name: str, units: str, long_name: str) -> dict[str, dict[str, str]]:
    """The entries of a quantity of each joint (or drive), joint 1's then joint 2's: ``{j}``
    in ``name`` and ``long_name`` stands for the joint's number."""
    return {name.format(j=j): {"units": units, "long_name": long_name.format(j=j)}
            for j in (1, 2)}


#: Units and descriptions of the data variables.
VARIABLES: dict[str, dict[str, str]] = {
    **_per_joint("M{j}_peak", "N m", "max over t of |M{j}|"),
    **_per_joint("M{j}_rms", "N m", "sqrt(int M{j}^2 dt / (t[-1] - t[0]))"),
    "P1_peak": {"units": "W", "long_name": "max over t of |P1|, P1 = M1 dphi1"},
    "P2_peak": {"units": "W", "long_name": "max over t of |P2|, P2 = M2 (dphi2 - dphi1)"},
    "work": {"units": "J", "long_name": "int (|P1| + |P2|) dt (trapezoidal rule)"},
    "net_work": {"units": "J", "long_name": "int (P1 + P2) dt (trapezoidal rule)"},
    "nonfinite": {"units": "1", "long_name": "1 if any torque, power or load sample is not "
                                                "finite"},
    "F_peak": {"units": "N",
               "long_name": "max over t of |F|, the arm's force on the platform at O"},
    "Mz_peak": {"units": "N m",
                "long_name": "max over t of |Mz|, the arm's torque on the platform about O"},
    "M0_peak": {"units": "N m",
                "long_name": "max over t of |M0|, the platform drive's torque about its axis"},
    "M0_rms": {"units": "N m", "long_name": "sqrt(int M0^2 dt / (t[-1] - t[0]))"},
    "angular_impulse": {"units": "N m s",
                        "long_name": "int M0 dt (trapezoidal rule), the angular momentum the "
                                     "platform's drive supplies over the motion"},
    **_per_joint("tau{j}_peak", "N m", "max over t of |tau{j}|, drive {j}'s motor torque"),
    **_per_joint("tau{j}_rms", "N m", "sqrt(int tau{j}^2 dt / (t[-1] - t[0]))"),
    **_per_joint("w{j}_peak", "rad/s", "max over t of |w{j}|, rotor {j}'s speed"),
    "margin": {"units": "1", "long_name": "smallest ratio of a drive limit to its use "
                                           "(below 1: infeasible)"},
    "T_min": {"units": "s", "long_name": "shortest duration of the move the drives allow "
                                         "(rrplane.min_duration; inf: none)"},
    **_per_joint("phi{j}_err_peak", "rad", "max over t of |phi{j} - phi{j}_ref|"),
    **_per_joint("phi{j}_final", "rad", "phi{j} at t[-1]"),
    **_per_joint("dphi{j}_final", "rad/s", "dphi{j} at t[-1]"),
    "t_stop": {"units": "s", "long_name": "end of the design's times (its move's end; they "
                                          "start at 0)"},
}
#: Units of the grid's coordinates (and of the old names' a store written before a rename holds,
#: so that open_sweep still reads it: ``gradient_mu``, now ``central_mu``).
COORD_UNITS: dict[str, str] = {n: parameters.unit(n) for n in GRID_NAMES} | {
    old: parameters.unit(new) for old, new in parameters.RENAMED.items()}

"""Issue 25 item 13: overflow in every reduction (extreme but finite parameters: no non-finite
value passed off as finite) and Ctrl-C during every long entry point.

The cases are drawn with a seeded numpy Generator (the same cases for every dependency
version). An entry returns a small summary; a refusal is an RrplaneError (status "error"), any
other exception a failure of the harness.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import rrplane

from .harness import Wrong

#: Reductions infinite by meaning (no finite limit; no duration meets the limits).
INFINITE_OK = ("margin", "T_min")
#: The parameters an overflow case makes extreme, by owner.
EXTREME = {"drive": ("coulomb", "viscous", "gear", "rotor_inertia"),
           "arm": ("m1", "m2", "J1", "payload"),
           "platform": ("omega",)}
CALLS = ("sweep", "sweep-loads", "sweep-drives", "sweep-sizing", "drive_reductions",
         "min_duration", "inverse")


def overflow_cases(n: int, seed: int = 2025_25_13) -> list[dict[str, Any]]:
    """``n`` cases: a call, one extreme parameter (10^100 to 10^307) and a limit."""
    rng = np.random.default_rng(seed)
    owners = list(EXTREME)
    out = []
    for i in range(n):
        owner = owners[int(rng.integers(len(owners)))]
        name = EXTREME[owner][int(rng.integers(len(EXTREME[owner])))]
        out.append({"call": CALLS[i % len(CALLS)], "owner": owner, "name": name,
                    "value": float(10.0 ** rng.uniform(100.0, 307.0)),
                    "limit": float(10.0 ** rng.uniform(-1.0, 300.0))})
    return out


def _check_flags(ds: Any, what: str) -> int:
    """Every design flagged finite has finite reductions; the number flagged."""
    flag = np.asarray(ds["nonfinite"].values) if "nonfinite" in ds.data_vars else None
    for k, v in ds.data_vars.items():
        x = np.asarray(v.values, dtype=float)
        bad = np.isnan(x) if k in INFINITE_OK else ~np.isfinite(x)
        if flag is None:
            continue
        hidden = bad & (flag == 0.0)
        if hidden.any():
            raise Wrong(f"{what}: {k} = {x[hidden][0]} for a design flagged finite "
                        "(nonfinite = 0)")
    return 0 if flag is None else int(np.count_nonzero(flag))


def overflow(call: str, owner: str, name: str, value: float, limit: float) -> Any:
    """One extreme parameter through one reduction."""
    drive = {"torque_max": limit, "torque_rms_max": limit, "speed_max": limit}
    arm_kw: dict[str, float] = {}
    omega = 1.0
    if owner == "drive":
        drive[name] = value
    elif owner == "arm":
        arm_kw[name] = value
    else:
        omega = value
    m1, m2 = arm_kw.pop("m1", 2.0), arm_kw.pop("m2", 1.0)
    drives = (rrplane.Drive(**drive), rrplane.Drive(torque_max=limit))
    plain = call in ("sweep", "sweep-loads", "inverse")
    arm = rrplane.Arm(0.5, 0.4, m1, m2, **arm_kw, drives=None if plain else drives)
    platform = rrplane.Platform.rotating(omega)
    law = rrplane.PointToPoint(0.5, -0.8, 1.0)
    t = np.linspace(0.0, 1.0, 101)
    if call.startswith("sweep"):
        reduce = {"sweep-loads": ["nonfinite", "F_peak", "M0_rms", "angular_impulse"],
                  "sweep-sizing": ["nonfinite", "tau1_rms", "margin", "T_min"]}.get(call)
        ds = rrplane.sweep(arm, platform, law, t, {"l2": [0.4, 0.5]}, reduce=reduce,
                           frame="platform" if call == "sweep-loads" else "inertial", window=True)
        return _check_flags(ds, call)
    if call == "inverse":
        res = rrplane.inverse_dynamics(arm, platform, law, t)
        return float(np.max(np.abs(res.M1)))  # finite, or the core's NonFiniteError
    if call == "drive_reductions":
        red = rrplane.drive_reductions(rrplane.inverse_dynamics(arm, platform, law, t))
        for k, v in red.as_dict().items():
            if (np.isnan(v) if k in INFINITE_OK else ~np.isfinite(v)).any():
                raise Wrong(f"drive_reductions: {k} = {v} returned")
        return float(red.tau1_rms)
    s = rrplane.min_duration(arm, platform, law)
    if not (np.all(np.isfinite(s.duration)) and np.all(s.duration > 0)):
        raise Wrong(f"min_duration: duration {s.duration} returned")
    return float(s.duration)


#: Ctrl-C during the long entry points of issue 25 item 10 (each runs for minutes or more).
INTERRUPTIBLE = {
    "optimize-rms": "rrplane.optimize_motion(rrplane.Arm(0.5, 0.4, 2.0, 1.0), "
                    "rrplane.Platform.rotating(1.0), 0.5, -0.8, 1.0, objective='rms', "
                    "samples=10**6, maxiter=100000, tol=1e-300)",
    "optimize-peak": "rrplane.optimize_motion(rrplane.Arm(0.5, 0.4, 2.0, 1.0), "
                     "rrplane.Platform.rotating(1.0), 0.5, -0.8, 1.0, objective='peak', "
                     "samples=6666, maxiter=100000, tol=1e-300)",
    "min_duration-samples": "rrplane.min_duration(rrplane.Arm(0.5, 0.4, 2.0, 1.0, drives=("
                            "rrplane.Drive(torque_max=1.0), rrplane.Drive(torque_max=1.0))), "
                            "rrplane.Platform.rotating(np.linspace(0, 1, 2000)), "
                            "rrplane.PointToPoint(0.5, -0.8, 1.0), samples=10**6)",
    "sweep-drives": "rrplane.sweep(rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(rrplane.Drive("
                    "torque_max=5.0), rrplane.Drive(torque_max=5.0))), rrplane.Platform(), "
                    "rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0.0, 1.0, 2000), "
                    "{'m2': np.linspace(1, 2, 3000), 'gear1': np.linspace(1, 2, 3000)}, "
                    "window=True)",
}

"""The drives' cross product, run inside a worker (see :mod:`.harness`): drive trains x
platform kinds x laws x frames x loads x sizing. Each case checks what docs/theory.md §15
promises beyond finiteness: the platform frame's terms add up to the torques and loads, the
two frames agree, a refused combination names itself, and a sizing's duration is feasible with
its binding limit at ratio 1 (checked by inverse dynamics and numpy reductions, independent of
the search)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import rrplane

from .harness import Wrong


def _platform(kind: str) -> rrplane.Platform:
    return {
        "fixed": rrplane.Platform.fixed(),
        "rotating": rrplane.Platform.rotating(1.5),
        "station": rrplane.Platform.station(400e3, field="central"),
        "spin-up": rrplane.Platform.spin_up(1.0, 0.8, radius=0.5, gravity=(0.0, -1.0)),
        "general": rrplane.Platform(0.4, 1.0, (0.3, -9.81), omega_dot=0.2),
        "ground": rrplane.Platform(0.0, 0.0, (0.0, -9.81)),
        "free": rrplane.Platform.free(5.0, 0.3),
    }[kind]


def _law(name: str, duration: float) -> Any:
    if name == "Cycloidal":
        return rrplane.Cycloidal(1.0, -1.5, 2 * math.pi / duration, phi10=0.3, phi20=0.2)
    return rrplane.PointToPoint(1.0, -1.5, duration, profile=name, phi10=0.3, phi20=0.2)


def drives_cross(d1: dict[str, float], d2: dict[str, float], kind: str, law: str,
                 frame: str, loads: bool, duration: float) -> Any:
    drives = (rrplane.Drive(**d1), rrplane.Drive(**d2))
    arm = rrplane.Arm(0.8, 0.6, 1.2, 0.7, payload=0.2, drives=drives)
    p, m = _platform(kind), _law(law, duration)
    t = np.linspace(0.0, duration, 65)
    try:
        r = rrplane.inverse_dynamics(arm, p, m, t, frame=frame, loads=loads)
    except rrplane.ParameterError as e:
        if kind == "free" and "free" in str(e):
            r = None
        else:
            raise
    if kind == "free" and r is not None:
        raise Wrong("drives on a free platform were not refused")
    out: list[Any] = []
    if r is not None:
        out += [r.M1, r.M2, r.tau1, r.tau2, r.w1, r.w2]
        scale = max(1.0, float(np.max(np.abs(r.M1))), float(np.max(np.abs(r.M2))))
        if frame == "platform":
            assert r.terms is not None
            for q in ("M1", "M2"):
                total = sum(getattr(x, q) for x in r.terms.values())
                if np.max(np.abs(total - getattr(r, q))) > 1e-9 * scale:
                    raise Wrong(f"platform frame: the terms do not add up to {q}")
            other = rrplane.inverse_dynamics(arm, p, m, t, frame="inertial", loads=loads)
            if np.max(np.abs(other.M1 - r.M1)) > 1e-9 * scale:
                raise Wrong("the two frames disagree with drives")
            if loads and np.max(np.abs(other.loads.M0 - r.loads.M0)) > 1e-9 * max(
                    1.0, float(np.max(np.abs(r.loads.M0)))):
                raise Wrong("the two frames' M0 disagree with drives")
        if loads:
            out += [r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0]
    # sizing
    try:
        s = rrplane.min_duration(arm, p, m, samples=65)
    except rrplane.ParameterError as e:
        text = str(e)
        allowed = ("free platform", "omega_dot", "spin_duration", "no duration can meet",
                   "every limit", "no limit binds")
        if not any(a in text for a in allowed):
            raise Wrong(f"min_duration refused for another reason: {text}") from None
        # Six infinite limits are refused before the platform is looked at (on any platform
        # but a free one, which is refused first): every duration meets them.
        unlimited = kind != "free" and all(
            math.isinf(d[k]) for d in (d1, d2)
            for k in ("torque_max", "speed_max", "torque_rms_max"))
        if unlimited and "every limit" not in text:
            raise Wrong(f"min_duration with every limit inf: {text}") from None
        if kind in ("spin-up", "general", "free") and not unlimited and not any(
                a in text for a in allowed[:3]):
            raise Wrong(f"min_duration on a {kind} platform: {text}") from None
        return out
    if kind in ("spin-up", "general", "free"):
        raise Wrong(f"min_duration accepted a {kind} platform")
    T = float(s.duration)
    if not (0 < T < math.inf):
        raise Wrong(f"min_duration returned {T}")
    tt = np.linspace(0.0, 1.0, 65) * T
    tt[-1] = T
    rr = rrplane.inverse_dynamics(arm, p, s.law, tt)
    red = rrplane.drive_reductions(rr)
    if not red.margin >= 1.0 - 1e-9:
        raise Wrong(f"the duration {T} is infeasible: margin {red.margin}")
    if abs(float(s.margins[s.binding.item()]) - float(red.margin)) > 1e-6 * red.margin:
        raise Wrong("the binding limit's ratio is not the margin")
    return out + [s.duration]


#: A sizing of a million designs at 10001 samples (hours of work): Ctrl-C must stop it.
SIZING_INTERRUPT = (
    "rrplane.min_duration(rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(rrplane.Drive("
    "gear=np.linspace(10, 200, 1000000), rotor_inertia=1e-4, torque_max=1.0, speed_max=300.0), "
    "rrplane.Drive(gear=50.0, torque_max=0.5))), rrplane.Platform.rotating(1.0), "
    "rrplane.PointToPoint(1.0, 2.0, 1.0), samples=10001)")

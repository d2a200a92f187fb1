"""Write the outputs of a fixed set of public calls to an .npz file, or compare two such files
bit for bit.

A refactor that should change no number (a new layout, a renamed module, a moved kernel) is
checked by running this before and after on the two trees and comparing:

    PYTHONPATH=old/python python tools/snapshot.py write before.npz
    PYTHONPATH=new/python python tools/snapshot.py write after.npz
    python tools/snapshot.py compare before.npz after.npz

The calls cover every platform kind, every law, both frames, loads, drives, derivatives, the
accessors, kinematics, forward dynamics by every method, sizing, an optimal motion,
identification and a sweep. Their parameters come from a seeded numpy Generator, so both runs
make exactly the same calls. Only the public API is used, spelled as it was before and after
issue 24's redesign (old spellings warn, and warnings are silenced here).
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np


def _arrays(prefix: str, obj: Any, out: dict[str, np.ndarray]) -> None:
    """Every array reachable from a result object (attributes, mappings), by a dotted name."""
    if obj is None or isinstance(obj, (str, bytes, bool)):
        return
    if isinstance(obj, (int, float, np.number)):
        out[prefix] = np.asarray(obj)
        return
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "biuf":
            out[prefix] = obj
        return
    if isinstance(obj, dict):
        for k, v in obj.items():
            _arrays(f"{prefix}.{k}", v, out)
        return
    if hasattr(obj, "__dataclass_fields__") or hasattr(obj, "__dict__"):
        names = (list(obj.__dataclass_fields__) if hasattr(obj, "__dataclass_fields__")
                 else [k for k in vars(obj) if not k.startswith("_")])
        for k in names:
            try:
                v = getattr(obj, k)
            except Exception:  # noqa: BLE001 (a property that does not apply)
                continue
            if not callable(v):
                _arrays(f"{prefix}.{k}", v, out)


def calls() -> dict[str, Callable[[], Any]]:
    import rrplane

    rng = np.random.default_rng(20261224)
    t = np.linspace(0.0, 1.0, 97)
    arms = rrplane.Arm(rng.uniform(0.5, 1.5, 3)[:, None], 0.8, 1.2, rng.uniform(0.3, 2.0, 4),
                       payload=0.2)
    drives = (rrplane.Drive(gear=100.0, rotor_inertia=2e-5, viscous=1e-4, coulomb=1e-3,
                            efficiency=0.8, torque_max=0.5, speed_max=400.0,
                            torque_rms_max=0.3),
              rrplane.Drive(gear=50.0, rotor_inertia=1e-5, efficiency=0.9, torque_max=0.3))
    geared = rrplane.Arm(0.9, 0.7, 1.3, 0.8, payload=0.1, drives=drives)
    platforms = {
        "fixed": rrplane.Platform.fixed(),
        "rotating": rrplane.Platform.rotating(1.5),
        "station": rrplane.Platform.station(400e3),
        "central": rrplane.Platform.station(400e3, field="central"),
        "spin_up": rrplane.Platform.spin_up(1.0, 0.8, radius=0.5, gravity=(0.0, -1.0)),
        "general": rrplane.Platform(0.4, 1.0, (0.3, -9.81), omega_dot=0.2),
    }
    laws = {"paper": rrplane.Cycloidal(1.0, -1.5, 2 * np.pi, phi10=0.3, phi20=0.2)}
    for profile in rrplane.PROFILES:
        laws[profile] = rrplane.PointToPoint(1.0, -1.5, 1.0, profile=profile, phi10=0.3)
    from rrplane.model.spline import rest_to_rest

    c1, c2 = (rest_to_rest(rng.uniform(-0.2, 0.2, 2).tolist() + [0.3, 0.5, 0.7], 6)
              for _ in range(2))
    laws["spline"] = rrplane.SplineLaw(1.0, -0.8, 1.0, c1, c2)
    out: dict[str, Callable[[], Any]] = {}
    for pn, p in platforms.items():
        for ln, law in laws.items():
            for frame in ("inertial", "platform"):
                out[f"inverse.{pn}.{ln}.{frame}"] = (
                    lambda p=p, law=law, frame=frame: rrplane.inverse_dynamics(
                        arms, p, law, t, frame=frame, loads=True))
        out[f"inverse_drives.{pn}"] = lambda p=p: rrplane.inverse_dynamics(
            geared, p, laws["poly345"], t, loads=True)
        out[f"wrt.{pn}"] = lambda p=p: rrplane.inverse_dynamics(
            geared, p, laws["paper"], t, wrt=("m2", "l1", "A1"))
        out[f"kinematics.{pn}"] = lambda p=p: rrplane.kinematics(arms, p, laws["harmonic"], t)
        out[f"equivalence.{pn}"] = lambda p=p: rrplane.equivalence(arms, p, laws["spline"], t)
        out[f"mass_matrix.{pn}"] = lambda p=p: rrplane.mass_matrix(
            geared, p, rng.uniform(-3, 3, 11), rng.uniform(-3, 3, 11))
        out[f"energy.{pn}"] = lambda p=p: rrplane.energy(arms, p, laws["paper"], t)
        out[f"bias.{pn}"] = lambda p=p: rrplane.bias_forces(arms, p, laws["paper"], t)
        for method in ("dopri5", "dop853", "rk4"):
            out[f"simulate.{pn}.{method}"] = (
                lambda p=p, method=method: rrplane.simulate(
                    arms, p, rrplane.Tracking(laws["poly345"], 40.0, 10.0), t, method=method,
                    q0=(0.3, 0.0)))
    free = rrplane.Platform.free(5.0, 0.3)
    out["inverse.free"] = lambda: rrplane.inverse_dynamics(arms, free, laws["paper"], t)
    out["simulate.free"] = lambda: rrplane.simulate(
        arms, free, rrplane.Feedforward(laws["paper"], platform=platforms["fixed"]), t)
    out["sampled"] = lambda: rrplane.simulate(
        arms, platforms["rotating"], rrplane.SampledTorque(t, np.sin(t), np.cos(t)), t)
    out["small"] = lambda: rrplane.inverse_dynamics(
        rrplane.Arm(1.0, 1.0, 1.0, 1.0), platforms["station"], laws["paper"], t[:5])
    out["min_duration"] = lambda: rrplane.min_duration(geared, platforms["rotating"],
                                                       laws["poly345"])
    out["optimize"] = lambda: rrplane.optimize_motion(
        rrplane.Arm(1.0, 0.8, 2.0, 1.0, payload=0.5), platforms["rotating"], 1.0, -0.8, 1.0,
        objective="peak", knots=5)
    out["regressor"] = lambda: rrplane.regressor(arms, platforms["general"], laws["poly345"], t)
    out["sweep"] = lambda: rrplane.sweep(
        rrplane.Arm(1.0, 1.0, 1.0, 1.0), platforms["rotating"], laws["paper"], t,
        {"m2": np.linspace(0.5, 2.0, 7), "omega": np.linspace(0.0, 2.0, 5)}).to_dict()
    return out


def write(path: str) -> None:
    warnings.simplefilter("ignore")
    arrays: dict[str, np.ndarray] = {}
    for name, call in calls().items():
        try:
            result = call()
        except Exception as e:  # noqa: BLE001 (a refusal is an output too: its text)
            arrays[f"{name}.error"] = np.frombuffer(f"{type(e).__name__}: {e}".encode(), np.uint8)
            continue
        _arrays(name, result, arrays)
    np.savez(path, **arrays)
    print(f"{path}: {len(arrays)} arrays")


#: Keys renamed by issue 24 (the same array under its new name): old part -> new part.
RENAMED_KEYS = {".gradient.": ".central_field.", ".gradient_mu": ".central_mu"}


def _renamed(files: Any) -> dict[str, str]:
    """The new name of each key of an .npz (by :data:`RENAMED_KEYS`) -> its key in the file."""
    out = {}
    for k in files:
        new = k
        for old, part in RENAMED_KEYS.items():
            new = new.replace(old, part)
        out[new] = k
    return out


def compare(a: str, b: str) -> int:
    xs, ys = np.load(a), np.load(b)
    xk, yk = _renamed(xs.files), _renamed(ys.files)
    x = {k: xs[v] for k, v in xk.items()}
    y = {k: ys[v] for k, v in yk.items()}
    only = sorted(set(x) ^ set(y))
    differ = [k for k in sorted(set(x) & set(y))
              if x[k].shape != y[k].shape or x[k].tobytes() != y[k].tobytes()]
    print(f"{len(set(x) & set(y))} arrays in both, {len(differ)} differ bitwise, "
          f"{len(only)} in one only")
    for k in differ[:20]:
        print("  differs:", k)
    for k in only[:20]:
        print("  only in one:", k)
    return 1 if differ else 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["write"]:
        write(sys.argv[2])
    elif sys.argv[1:2] == ["compare"]:
        raise SystemExit(compare(sys.argv[2], sys.argv[3]))
    else:
        raise SystemExit(__doc__)

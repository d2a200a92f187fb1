"""The calls the fuzz cases make, run inside a worker process (see :mod:`.harness`).

Each function takes plain picklable arguments (the raw values a user would pass), builds the
rrplane objects, calls one public entry point and checks what the documentation promises
beyond finiteness (shapes, consistency between entry points); a broken promise raises
:class:`~.harness.Wrong`. Every number checked against is computed here independently (closed
forms of the cycloidal law, numpy reductions), never read back from the code under test.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from cli_runner import interruptible

import rrplane
from rrplane import _core

from .drives_cross import SIZING_INTERRUPT, drives_cross
from .harness import Wrong, check_finite
from .overflow import INTERRUPTIBLE as OVERFLOW_INTERRUPTIBLE
from .overflow import overflow

ARM_KEYS = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
PLATFORM_KEYS = ("omega", "radius", "omega_dot", "spin_duration", "central_mu")


def _shape(value: Any) -> tuple[int, ...]:
    """The shape numpy gives a raw value (raises Wrong if the value had no shape and yet was
    accepted)."""
    try:
        return tuple(np.shape(value))
    except ValueError as exc:  # ragged: must have been refused
        raise Wrong(f"a ragged value {value!r} was accepted") from exc


def _odd(value: Any) -> str | None:
    """Why a raw value must not be taken as a number (issue 10, class 7), or None."""
    import datetime
    if isinstance(value, np.ma.MaskedArray):
        return "a masked array" if np.ma.getmaskarray(value).any() else None
    if isinstance(value, (bool, np.bool_)):
        return "a boolean"
    if isinstance(value, (str, bytes, np.str_, np.bytes_)):
        return "a string"
    if isinstance(value, (complex, np.complexfloating)):
        return "a complex number"
    if isinstance(value, (datetime.date, datetime.timedelta, np.datetime64, np.timedelta64)):
        return "a date or duration"
    if isinstance(value, np.ndarray):
        kinds = {"b": "a boolean array", "U": "a string array", "S": "a bytes array",
                 "c": "a complex array", "M": "a datetime array", "m": "a timedelta array",
                 "O": "an object array"}
        return kinds.get(value.dtype.kind)
    if isinstance(value, (list, tuple)):
        for v in value:
            why = _odd(v)
            if why:
                return why
    return None


def no_coercion(**values: Any) -> None:
    """Raise Wrong if a call that succeeded took a non-number as a number."""
    for name, value in values.items():
        why = _odd(value)
        if why:
            raise Wrong(f"{name} = {_brief(value)} ({why}) was silently accepted as a number")


def _brief(value: Any) -> str:
    r = repr(value).replace("\n", " ")
    return r if len(r) < 80 else r[:77] + "..."


def _platform_numbers(spec: tuple[str, Mapping[str, Any]]) -> dict[str, Any]:
    kind, kw = spec
    out = {}
    for k, v in kw.items():
        if k == "gravity" and isinstance(v, str) and kind == "station":
            continue
        if k == "kind":
            continue
        out[f"platform.{k}"] = v
    return out


def _expect_shape(what: str, got: tuple[int, ...], want: tuple[int, ...]) -> None:
    if tuple(got) != tuple(want):
        raise Wrong(f"{what} has shape {tuple(got)}, documented {tuple(want)}")


# ---------------------------------------------------------------------------------------------
# model objects


def make_arm(spec: Mapping[str, Any]) -> rrplane.Arm:
    return rrplane.Arm(**spec)


def arm_shape(spec: Mapping[str, Any]) -> tuple[int, ...]:
    return tuple(np.broadcast_shapes(*(_shape(v) for v in spec.values() if v is not None)))


def make_platform(spec: tuple[str, Mapping[str, Any]]) -> rrplane.Platform:
    kind, kw = spec
    if kind == "general":
        return rrplane.Platform(**kw)
    if kind == "fixed":
        return rrplane.Platform.fixed()
    if kind == "rotating":
        return rrplane.Platform.rotating(**kw)
    if kind == "station":
        return rrplane.Platform.station(**kw)
    if kind == "spin_up":
        return rrplane.Platform.spin_up(**kw)
    if kind == "free":
        return rrplane.Platform.free(**kw)
    raise AssertionError(kind)


def platform_shape(spec: tuple[str, Mapping[str, Any]]) -> tuple[int, ...]:
    kind, kw = spec
    shapes = []
    for k, v in kw.items():
        if k == "gravity" and not isinstance(v, str):
            shapes += [_shape(g) for g in v]
        elif k in ("mu", "earth_radius", "gravity", "kind"):
            continue
        elif v is not None:
            shapes.append(_shape(v))
    return tuple(np.broadcast_shapes(*shapes)) if shapes else ()


def make_motion(spec: tuple[str, Any]) -> rrplane.Cycloidal | rrplane.JointStates:
    kind, kw = spec
    if kind == "cycloidal":
        return rrplane.Cycloidal(**kw)
    return rrplane.JointStates(**kw)


def motion_shape(spec: tuple[str, Any]) -> tuple[int, ...]:
    kind, kw = spec
    if kind == "cycloidal":
        return tuple(np.broadcast_shapes(*(_shape(v) for v in kw.values())))
    return _shape(kw["phi1"])[:-1] if _shape(kw["phi1"]) else ()


def arm(spec: dict[str, Any]) -> rrplane.Arm:
    a = make_arm(spec)
    no_coercion(**spec)
    _expect_shape("Arm.shape", a.shape, arm_shape(spec))
    return a


def drive(kw: dict[str, Any]) -> Any:
    """A Drive from hostile keywords, then an arm with it through inverse dynamics: a bad value
    must be a ParameterError naming the parameter; an accepted one must give finite results."""
    import math

    try:
        d = rrplane.Drive(**kw)
    except rrplane.ParameterError as e:
        named = [k for k in kw if any(str(e).startswith(k + c) for c in (" ", ":", "["))]
        if not named:
            raise Wrong(f"Drive({kw!r}) refused without naming a parameter: {e}") from None
        raise
    for k, v in kw.items():
        a = np.asarray(v, dtype=float) if not isinstance(v, str) else None
        if a is not None and a.size and k == "gear" and not np.all(np.isfinite(a) & (a > 0)):
            raise Wrong(f"Drive accepted gear = {v!r}")
        if a is not None and a.size and k == "efficiency" and not np.all((a > 0) & (a <= 1)):
            raise Wrong(f"Drive accepted efficiency = {v!r}")
    arm = rrplane.Arm(1.0, 0.8, 1.0, 0.5, drives=(d, rrplane.Drive(gear=3.0)))
    r = rrplane.inverse_dynamics(arm, rrplane.Platform.rotating(0.5),
                                 rrplane.Cycloidal(1.0, 2.0, 2 * math.pi), np.linspace(0, 1, 5))
    return r.tau1, r.tau2, r.w1, r.w2


KINDS = ("fixed", "rotating", "station", "spin-up", "general", "free")


def platform(spec: tuple[str, dict[str, Any]]) -> rrplane.Platform:
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        p = make_platform(spec)
    no_coercion(**_platform_numbers(spec))
    h = spec[1].get("altitude")
    if spec[0] == "station" and isinstance(h, (int, float)) and not isinstance(h, bool) \
            and 0 < h < 2000 and not caught:
        raise Wrong(f"Platform.station(altitude={h!r}) (metres) gave no warning that the "
                    "altitude looks like kilometres")
    if not (isinstance(p.kind, str) and p.kind in KINDS):
        raise Wrong(f"Platform accepted kind={p.kind!r} (known: {', '.join(KINDS)})")
    _expect_shape("Platform.shape", p.shape, platform_shape(spec))
    return p


def cycloidal(kw: dict[str, Any], t: Any = None) -> Any:
    law = rrplane.Cycloidal(**kw)
    no_coercion(**kw)
    s = motion_shape(("cycloidal", kw))
    _expect_shape("Cycloidal.shape", law.shape, s)
    if t is None:
        return law
    states = law.states(t)
    no_coercion(t=t)
    want = s + _shape(t)
    for name in rrplane.JointStates.NAMES:
        _expect_shape(f"Cycloidal.states(t).{name}", getattr(states, name).shape, want)
    # closed form of eqs. (1)-(2), independent of the core
    tt = np.asarray(t, dtype=float)
    for a_name, p, dp in (("A1", states.phi1, states.dphi1), ("A2", states.phi2, states.dphi2)):
        A = np.asarray(kw[a_name], dtype=float)[..., None] if s else float(kw[a_name])
        w = np.asarray(kw["omega0"], dtype=float)[..., None] if s else float(kw["omega0"])
        with np.errstate(all="ignore"):
            ref = A * w / (2 * np.pi) * (tt - np.sin(w * tt) / w)
            dref = A * w / (2 * np.pi) * (1 - np.cos(w * tt))
        for got, want_v, nm in ((p, ref, "phi"), (dp, dref, "dphi")):
            want_v = np.broadcast_to(want_v, got.shape)
            ok = np.isfinite(want_v)
            scale = np.max(np.abs(want_v[ok]), initial=1.0)
            if ok.any() and not np.allclose(got[ok], want_v[ok], rtol=1e-9, atol=1e-9 * scale):
                raise Wrong(f"Cycloidal.states {nm} of {a_name} differs from the closed form")
    return states


def point_to_point(kw: dict[str, Any], t: Any = None) -> Any:
    """PointToPoint: a value it accepts must give finite states of the broadcast shape, held
    at the start pose before 0 and the end pose after the duration (checked by hand)."""
    law = rrplane.PointToPoint(**kw)
    no_coercion(**{k: v for k, v in kw.items() if k != "profile"})
    prof = kw.get("profile", "cycloidal")
    names = [prof] if isinstance(prof, (str, bytes)) else list(np.asarray(prof, dtype=object)
                                                              .reshape(-1))
    if not all(isinstance(n, str) and n in rrplane.PROFILES for n in names):
        raise Wrong(f"PointToPoint accepted profile={prof!r}")
    if t is None:
        return law
    states = law.states(t)
    no_coercion(t=t)
    tt = np.asarray(t, dtype=float)
    shape = law.shape
    ext = (..., None) if shape else ()
    d = np.asarray(law.duration)[ext] if shape else float(law.duration)
    before, after = tt < 0, tt > d
    for amp, phi0, phi, dphi in (("A1", "phi10", states.phi1, states.dphi1),
                                 ("A2", "phi20", states.phi2, states.dphi2)):
        a = np.asarray(kw[amp], dtype=float)[ext] if shape else float(kw[amp])
        p0 = np.asarray(kw.get(phi0, 0.0), dtype=float)
        p0 = p0[ext] if shape and p0.ndim else p0
        with np.errstate(all="ignore"):
            hold0 = np.broadcast_to(p0 + 0 * tt, phi.shape)
            hold1 = np.broadcast_to(p0 + a + 0 * tt, phi.shape)
        b = np.broadcast_to(before, phi.shape)
        e = np.broadcast_to(after, phi.shape)
        if not (np.allclose(phi[b], hold0[b], rtol=1e-12, atol=0)
                and np.allclose(phi[e], hold1[e], rtol=1e-12, atol=1e-12 * np.max(
                    np.abs(hold1[e]), initial=1.0))
                and np.all(np.broadcast_to(dphi, phi.shape)[b | e] == 0)):
            raise Wrong(f"PointToPoint.states does not hold the pose outside the move ({amp})")
    return states


def joint_states(kw: dict[str, Any]) -> rrplane.JointStates:
    js = rrplane.JointStates(**kw)
    no_coercion(**kw)
    want = _shape(kw["phi1"]) or (1,)
    _expect_shape("JointStates.shape", js.shape, want)
    return js


def sampled_torque(t: Any, M1: Any, M2: Any, kind: str = "linear") -> rrplane.SampledTorque:  # noqa: N803
    s = rrplane.SampledTorque(t, M1, M2, kind)
    no_coercion(t=t, M1=M1, M2=M2)
    ts = np.asarray(s.t)
    if ts.size > 1 and not np.all(np.diff(ts) > 0):
        raise Wrong(f"SampledTorque accepted times that are not increasing: {ts.tolist()}")
    return s


def tracking(motion: dict[str, Any], kp: Any, kd: Any, feedforward: Any = True) -> Any:
    tr = rrplane.Tracking(rrplane.Cycloidal(**motion), kp, kd, feedforward)
    no_coercion(kp=kp, kd=kd, **motion)
    if not (isinstance(feedforward, (bool, np.bool_)) or (
            type(feedforward) is int and feedforward in (0, 1))):
        raise Wrong(f"Tracking accepted feedforward={feedforward!r} as {tr.feedforward}")
    return tr


# ---------------------------------------------------------------------------------------------
# inverse dynamics


def _check_loads(res: rrplane.InverseResult) -> None:
    """The loads have the torques' shape, are finite (a non-finite one must have raised) and,
    in the platform frame, their terms add up to them."""
    lo = res.loads
    for q in rrplane.LOAD_NAMES:
        v = getattr(lo, q)
        _expect_shape(q, v.shape, res.M1.shape)
        if not np.all(np.isfinite(v)):
            raise Wrong(f"loads.{q} is not finite and no NonFiniteError was raised")
        if lo.terms is not None:
            total = sum(getattr(term, q) for term in lo.terms.values())
            scale = max(float(np.max(np.abs(v), initial=0.0)), 1e-300)
            if not np.allclose(total, v, rtol=1e-9, atol=1e-9 * scale):
                raise Wrong(f"platform-frame load terms do not add up to {q}")


def inverse_dynamics(arm: dict[str, Any], platform: tuple[str, dict[str, Any]],
                     motion: tuple[str, Any], t: Any, frame: Any = "inertial",
                     threads: Any = None, loads: Any = False) -> rrplane.InverseResult:
    res = rrplane.inverse_dynamics(make_arm(arm), make_platform(platform), make_motion(motion),
                                   t, frame=frame, threads=threads, loads=loads)
    no_coercion(t=t, **arm, **_platform_numbers(platform), **motion[1])
    if not isinstance(loads, (bool, np.bool_)):
        raise Wrong(f"inverse_dynamics accepted loads={loads!r}")
    if loads:
        _check_loads(res)
    s = tuple(np.broadcast_shapes(arm_shape(arm), platform_shape(platform),
                                  motion_shape(motion)))
    want = s + _shape(t)
    _expect_shape("M1", res.M1.shape, want)
    _expect_shape("M2", res.M2.shape, want)
    if res.terms is not None:
        check_finite(res)
        for k in ("M1", "M2"):
            total = sum(getattr(term, k) for term in res.terms.values())
            ref = getattr(res, k)
            scale = max(float(np.max(np.abs(ref), initial=0.0)), 1e-300)
            if not np.allclose(total, ref, rtol=1e-9, atol=1e-9 * scale):
                raise Wrong(f"platform-frame terms do not add up to {k}")
    return res


def equivalence(arm: dict[str, Any], platform: tuple[str, dict[str, Any]],
                motion: tuple[str, Any], t: Any) -> rrplane.Equivalence:
    eq = rrplane.equivalence(make_arm(arm), make_platform(platform), make_motion(motion), t)
    check_finite(eq)
    if not eq.max_rel <= 1e-6:
        raise Wrong(f"the two frames disagree: max_rel = {eq.max_rel}")
    return eq


# ---------------------------------------------------------------------------------------------
# forward dynamics


def make_torque(spec: tuple[Any, ...]) -> Any:
    kind = spec[0]
    if kind == "none":
        return None
    if kind == "feedforward":
        _, law, plan_arm, plan_platform = spec
        return rrplane.Feedforward(rrplane.Cycloidal(**law),
                                   None if plan_arm is None else make_arm(plan_arm),
                                   None if plan_platform is None else make_platform(plan_platform))
    if kind == "tracking":
        _, law, kp, kd, ff = spec
        return rrplane.Tracking(rrplane.Cycloidal(**law), kp, kd, ff)
    if kind == "sampled":
        _, ts, m1, m2, interp = spec
        return rrplane.SampledTorque(ts, m1, m2, interp)
    if kind == "raw":
        return spec[1]
    raise AssertionError(kind)


def torque_shape(spec: tuple[Any, ...]) -> tuple[int, ...]:
    kind = spec[0]
    if kind == "feedforward":
        shapes = [motion_shape(("cycloidal", spec[1]))]
        if spec[2] is not None:
            shapes.append(arm_shape(spec[2]))
        if spec[3] is not None:
            shapes.append(platform_shape(spec[3]))
        return tuple(np.broadcast_shapes(*shapes))
    if kind == "tracking":
        return tuple(np.broadcast_shapes(motion_shape(("cycloidal", spec[1])), _shape(spec[2]),
                                         _shape(spec[3])))
    if kind == "sampled":
        return tuple(np.broadcast_shapes(_shape(spec[2])[:-1], _shape(spec[3])[:-1]))
    return ()


def _pair_shape(v: Any) -> tuple[int, ...]:
    if v is None:
        return ()
    return tuple(np.broadcast_shapes(_shape(v[0]), _shape(v[1])))


def simulate(arm: dict[str, Any], platform: tuple[str, dict[str, Any]], torque: tuple[Any, ...],
             t: Any, options: dict[str, Any]) -> rrplane.SimulationResult:
    res = rrplane.simulate(make_arm(arm), make_platform(platform), make_torque(torque), t,
                           **options)
    no_coercion(t=t, **arm, **_platform_numbers(platform),
                **{f"options.{k}": v for k, v in options.items() if k != "method"})
    if "max_steps" in options and not isinstance(options["max_steps"], (int, np.integer)):
        raise Wrong(f"max_steps = {options['max_steps']!r} (not an integer) was accepted")
    tt = np.asarray(t, dtype=float)
    if tt.size > 1 and not np.all(np.diff(tt) > 0):
        raise Wrong(f"simulate accepted t that is not strictly increasing: {tt.tolist()}")
    s = tuple(np.broadcast_shapes(arm_shape(arm), platform_shape(platform), torque_shape(torque),
                                  _pair_shape(options.get("q0")), _pair_shape(options.get("dq0"))))
    for k in ("phi1", "phi2", "dphi1", "dphi2", "H", "work"):
        _expect_shape(k, getattr(res, k).shape, s + _shape(t))
    _expect_shape("accepted", res.accepted.shape, s)
    return res


# ---------------------------------------------------------------------------------------------
# sweeps and stores

OWNER = {**{k: "arm" for k in ARM_KEYS},
         **{k: "platform" for k in ("omega", "omega_dot", "radius", "gravity_x", "gravity_y",
                                      "spin_duration", "central_mu")},
         **{k: "motion" for k in ("A1", "A2", "omega0")}}


def _design(arm: dict[str, Any], platform: dict[str, Any], law: dict[str, Any],
            names: list[str], values: list[float]) -> tuple[Any, Any, dict[str, Any]]:
    a, p, m = dict(arm), dict(platform), dict(law)
    g = list(p.pop("gravity", (0.0, 0.0)))
    for n, v in zip(names, values):
        owner = OWNER[n]
        if n == "gravity_x":
            g[0] = v
        elif n == "gravity_y":
            g[1] = v
        elif owner == "arm":
            a[n] = v
        elif owner == "platform":
            p[n] = v
        else:
            m[n] = v
    return rrplane.Arm(**a), rrplane.Platform(gravity=tuple(g), **p), m


def _reductions_by_loop(arm: dict[str, Any], platform: dict[str, Any], law: dict[str, Any],
                        t: np.ndarray, names: list[str], values: list[float],
                        frame: str) -> dict[str, float]:
    """The inverse reductions of one design, from a single inverse_dynamics call and numpy."""
    a, p, m = _design(arm, platform, law, names, values)
    r = rrplane.inverse_dynamics(a, p, rrplane.Cycloidal(**m), t, frame=frame)
    w = m["omega0"]
    dp1 = m["A1"] * w / (2 * np.pi) * (1 - np.cos(w * t))
    dp2 = m["A2"] * w / (2 * np.pi) * (1 - np.cos(w * t))
    p1, p2 = r.M1 * dp1, r.M2 * (dp2 - dp1)
    span = t[-1] - t[0]
    trap = np.trapezoid
    out = {"M1_peak": np.max(np.abs(r.M1)), "M2_peak": np.max(np.abs(r.M2)),
           "P1_peak": np.max(np.abs(p1)), "P2_peak": np.max(np.abs(p2)),
           "work": trap(np.abs(p1) + np.abs(p2), t), "net_work": trap(p1 + p2, t)}
    if span > 0:
        out["M1_rms"] = math.sqrt(trap(r.M1**2, t) / span)
        out["M2_rms"] = math.sqrt(trap(r.M2**2, t) / span)
    return {k: float(v) for k, v in out.items()}


def sweep(arm: dict[str, Any], platform: dict[str, Any], law: dict[str, Any], t: Any,
          grid: dict[str, Any], options: dict[str, Any], store: bool = False,
          loop_check: bool = True) -> Any:
    """rrplane.sweep on a general platform; with ``store``, also open_sweep and a resume."""
    tmp = tempfile.mkdtemp(prefix="rrplane-adv-store-") if store else None
    try:
        kw = dict(options)
        if store:
            kw["store"] = os.path.join(tmp, "s.zarr")
        motion = rrplane.Cycloidal(**law)
        ds = rrplane.sweep(rrplane.Arm(**arm), rrplane.Platform(**platform), motion, t, grid,
                           **kw, window=True)
        check_finite(ds)
        no_coercion(t=t, **{f"grid.{k}": v for k, v in grid.items()})
        names = list(grid)
        for v in ds.data_vars.values():
            if tuple(v.dims) != tuple(names):
                raise Wrong(f"variable dims {v.dims} are not the grid's order {tuple(names)}")
        for n in names:
            want = np.asarray(grid[n], dtype=float).reshape(-1)
            if not np.array_equal(np.asarray(ds[n].values, dtype=float), want):
                raise Wrong(f"coordinate {n} = {ds[n].values.tolist()} is not the grid's "
                            f"{want.tolist()}")
        for name in ("work", "M1_rms", "M2_rms", "M1_peak", "M2_peak", "P1_peak", "P2_peak"):
            if name in ds and np.any(ds[name].values < 0):
                raise Wrong(f"{name} < 0 (min {float(ds[name].min())}): t = "
                            f"{np.asarray(t).tolist()}")
        if options.get("kind", "inverse") == "inverse" and loop_check:
            tt = np.atleast_1d(np.asarray(t, dtype=float))
            flat_idx = [0, int(np.prod(ds[next(iter(ds.data_vars))].shape)) - 1]
            shape = tuple(len(np.asarray(grid[n]).reshape(-1)) for n in names)
            for fi in sorted(set(flat_idx)):
                idx = np.unravel_index(fi, shape) if shape else ()
                vals = [float(np.asarray(grid[n], dtype=float).reshape(-1)[i])
                        for n, i in zip(names, idx)]
                ref = _reductions_by_loop(arm, platform, law, tt, names, vals,
                                          options.get("frame", "inertial"))
                for var, want in ref.items():
                    if var not in ds:
                        continue
                    got = float(ds[var].values[idx] if shape else ds[var].values)
                    scale = max(abs(want), 1e-300)
                    if not (abs(got - want) <= 1e-9 * scale + 1e-300):
                        raise Wrong(f"sweep {var} at {dict(zip(names, vals))} = {got!r}, a "
                                    f"single inverse_dynamics call gives {want!r}")
        if store:
            back = rrplane.open_sweep(kw["store"])
            _same(ds, back, "open_sweep")
            again = rrplane.sweep(rrplane.Arm(**arm), rrplane.Platform(**platform), motion, t,
                                  grid, **kw, window=True)
            _same(ds, again, "a resumed sweep")
        return ds
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)


def _same(a: Any, b: Any, what: str) -> None:
    for name in a.data_vars:
        x, y = np.asarray(a[name].values), np.asarray(b[name].values)
        if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
            raise Wrong(f"{what} returned {name} = {y.reshape(-1)[:4].tolist()}..., the sweep "
                        f"{x.reshape(-1)[:4].tolist()}...")


def forward_sweep(arm: dict[str, Any], platform: dict[str, Any], law: dict[str, Any], t: Any,
                  grid: dict[str, Any], torque: tuple[Any, ...],
                  options: dict[str, Any]) -> Any:
    ds = rrplane.sweep(rrplane.Arm(**arm), rrplane.Platform(**platform),
                       rrplane.Cycloidal(**law), t, grid, dynamics="forward",
                       torque=make_torque(torque), **options, window=True)
    check_finite(ds)
    return ds


STORE_DAMAGE = ("delete-chunk", "delete-variable", "flip-byte", "truncate", "fill-value",
                "dtype", "endian", "delete-done", "garbage-json", "empty-file")


def damaged_store(damage: str, which: int) -> Any:
    """Write a small sweep to a store, damage it, then open_sweep and resume: each must
    either raise an rrplane error or give back exactly the values the sweep returned."""
    import json

    tmp = tempfile.mkdtemp(prefix="rrplane-adv-dmg-")
    try:
        where = os.path.join(tmp, "s.zarr")
        args = (rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(1.0),
                rrplane.Cycloidal(1.0, 2.0, 2 * np.pi), np.linspace(0.0, 1.0, 21),
                {"m2": np.linspace(0.5, 2.0, 6), "omega": np.array([0.0, 1.0])})
        ref = rrplane.sweep(*args, chunk_size=4, store=where, window=True)
        files = sorted(os.path.join(d, f) for d, _, fs in os.walk(where) for f in fs)
        chunks = [f for f in files if os.path.basename(f) != "zarr.json"
                  and "/coords/" not in f and "/_done/" not in f]
        metas = [f for f in files if os.path.basename(f) == "zarr.json"
                 and os.path.dirname(f) != where and "/coords" not in f
                 and "_done" not in f]
        if damage == "delete-chunk":
            os.remove(chunks[which % len(chunks)])
        elif damage == "delete-variable":
            shutil.rmtree(os.path.dirname(metas[which % len(metas)]))
        elif damage in ("flip-byte", "truncate", "empty-file"):
            f = chunks[which % len(chunks)]
            data = bytearray(open(f, "rb").read())
            if damage == "flip-byte":
                data[(len(data) // 2 + which) % len(data)] ^= 1 << (which % 8)
            elif damage == "truncate":
                data = data[: len(data) // 2]
            else:
                data = bytearray()
            open(f, "wb").write(bytes(data))
        elif damage in ("fill-value", "dtype", "endian"):
            f = metas[which % len(metas)]
            meta = json.load(open(f))
            if damage == "fill-value":
                meta["fill_value"] = 123.0
            elif damage == "dtype":
                meta["data_type"] = "float32"
            else:
                for c in meta.get("codecs", []):
                    if c.get("name") == "bytes":
                        c.setdefault("configuration", {})["endian"] = "big"
            json.dump(meta, open(f, "w"))
        elif damage == "delete-done":
            shutil.rmtree(os.path.join(where, "_done"), ignore_errors=True)
        elif damage == "garbage-json":
            open(os.path.join(where, "zarr.json"), "w").write("{not json")
        for what, call in (("open_sweep", lambda: rrplane.open_sweep(where)),
                           ("a resumed sweep", lambda: rrplane.sweep(*args, chunk_size=4,
                                                                     store=where, window=True))):
            try:
                got = call()
            except rrplane.RrplaneError:
                continue
            _same(ref, got, f"{what} of a store with damage {damage!r}")
            if what == "open_sweep" and got.attrs.get("chunks_done") == "3/3" and \
                    damage != "delete-done":
                pass
        return ref
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def open_sweep(store: Any) -> Any:
    if isinstance(store, str) and "{tmp}" in store:
        tmp = tempfile.mkdtemp(prefix="rrplane-adv-open-")
        try:
            path = store.replace("{tmp}", tmp)
            if path.endswith(".file"):
                open(path, "w").write("x")
            elif path.endswith(".dir"):
                os.makedirs(path)
            return rrplane.open_sweep(path)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return rrplane.open_sweep(store)


# ---------------------------------------------------------------------------------------------
# the private core


def core(fn: str, args: tuple[Any, ...], kwargs: dict[str, Any], n: int | None = None,
         nt: int | None = None) -> Any:
    """Call ``rrplane._core.<fn>`` with raw arguments; check the documented output lengths."""
    out = getattr(_core, fn)(*args, **kwargs)
    if n is not None and nt is not None:
        per = n * nt
        arrays = out.values() if isinstance(out, dict) else out
        for a in arrays:
            a = np.asarray(a)
            want = n if (fn == "reduce_inverse" or a.dtype.kind in "iu") else per
            if fn == "simulate" and a.size == n:
                continue
            if a.size != want:
                raise Wrong(f"_core.{fn} returned {a.size} values, documented {want}")
    return out


# ---------------------------------------------------------------------------------------------
# threads


def threads_agree(call: str, n: int, thread_counts: tuple[Any, ...]) -> Any:
    """Results must not depend on the number of threads (documented): bitwise."""
    m2 = np.linspace(0.5, 2.0, n)
    a = rrplane.Arm(1.0, 1.3, 1.0, m2)
    p = rrplane.Platform(0.7, 0.2, (0.0, -9.81), omega_dot=0.1)
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 101)
    results = []
    for k in thread_counts:
        if call == "inverse":
            r = rrplane.inverse_dynamics(a, p, law, t, threads=k, frame="platform")
            results.append(np.stack([r.M1, r.M2]))
        elif call == "simulate":
            r = rrplane.simulate(a, p, rrplane.Tracking(law, 50.0, 10.0), t, threads=k,
                                 q0=(0.01, 0.0))
            results.append(np.stack([r.phi1, r.phi2, r.work]))
        else:
            ds = rrplane.sweep(rrplane.Arm(1.0, 1.3, 1.0, 1.0), p, law, t, {"m2": m2},
                               threads=k, chunk_size=max(1, n // 3), window=True)
            results.append(np.stack([ds[v].values for v in ds.data_vars]))
    for k, r in zip(thread_counts[1:], results[1:]):
        if not np.array_equal(r, results[0]):
            d = float(np.max(np.abs(r - results[0])))
            raise Wrong(f"{call}: threads={k} differs from threads={thread_counts[0]} "
                        f"(max abs diff {d})")
    return results[0]


def _threads_alive() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("Threads:"):
                return int(line.split()[1])
    return -1


def thread_pools(values: tuple[int, ...], bound: int) -> int:
    """Calls with many distinct ``threads=`` values must not leave unbounded threads alive."""
    a = rrplane.Arm(1.0, 1.0, 1.0, np.linspace(1.0, 2.0, 8))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 11)
    before = _threads_alive()
    for k in values:
        rrplane.inverse_dynamics(a, rrplane.Platform.fixed(), law, t, threads=k)
    alive = _threads_alive()
    if alive - before > bound:
        raise Wrong(f"{len(values)} distinct threads= values left {alive - before} more "
                    f"threads alive (bound {bound})")
    return alive


# ---------------------------------------------------------------------------------------------
# the command line

_NONFINITE = __import__("re").compile(r"(?<![A-Za-z_])(nan|inf|infinity)(?![A-Za-z_])", 2)


def cli(argv: list[str], files: dict[str, str] | None = None, timeout: float = 90.0) -> int:
    """``python -m rrplane ARGV`` in a subprocess: status 0, 1 or 2; a failure is one line on
    stderr without a traceback; a success writes finite numbers."""
    tmp = tempfile.mkdtemp(prefix="rrplane-adv-cli-")
    try:
        for name, text in (files or {}).items():
            with open(os.path.join(tmp, name), "w") as f:
                f.write(text)
        args = [a.replace("{tmp}", tmp) for a in argv]
        env = {**os.environ, "MPLBACKEND": "Agg"}
        proc = subprocess.run([sys.executable, "-m", "rrplane", *args], cwd=tmp, env=env,
                              capture_output=True, text=True, timeout=timeout)
        rc, err, out = proc.returncode, proc.stderr, proc.stdout
        lines = [ln for ln in err.splitlines() if ln.strip()]
        if "Traceback" in err or any(m in err for m in ("panicked", "PanicException",
                                                         "Fatal Python error")):
            raise Wrong(f"status {rc} with a traceback: {' | '.join(lines[-3:])}")
        if rc not in (0, 1, 2):
            raise Wrong(f"exit status {rc}: {' | '.join(lines[-3:])}")
        # Warnings (a unit slip, a deprecation) are lines of their own, "...: warning: ...".
        lines = [ln for ln in lines if ": warning: " not in ln]
        if rc != 0:
            if len(lines) != 1:
                raise Wrong(f"status {rc} with {len(lines)} lines on stderr: "
                            f"{' | '.join(lines[:3])}")
            if rc == 2 and "--out" in args and argv[0] in ("torques", "simulate"):
                target = args[args.index("--out") + 1]
                path = target if os.path.isabs(target) else os.path.join(tmp, target)
                if os.path.isfile(path):
                    raise Wrong(f"status 2 (bad input) but {target} was written: bad input "
                                "must be refused before any work starts")
            return rc
        for said in __import__("re").findall(r"wrote (\S+)", out):
            where = said if os.path.isabs(said) else os.path.join(tmp, said)
            if not os.path.exists(where):
                raise Wrong(f"printed 'wrote {said}' but no such file exists "
                            f"({sorted(os.listdir(os.path.dirname(where) or tmp))[:5]})")
        if _NONFINITE.search(out):
            raise Wrong(f"status 0 but stdout shows a non-finite number: "
                        f"{_NONFINITE.search(out).group(0)!r} in {out[:200]!r}")
        if "--out" in args:
            target = args[args.index("--out") + 1]
            path = target if os.path.isabs(target) else os.path.join(tmp, target)
            if argv and argv[0] in ("torques", "simulate") and os.path.isfile(path):
                data = np.genfromtxt(path, delimiter=",", skip_header=1)
                check_finite(np.asarray(data, dtype=float), f"CSV {target}")
            elif argv and argv[0] == "sweep":
                check_finite(rrplane.open_sweep(path), f"store {target}")
        return rc
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


#: The failures while running (status 1) that docs/guide/cli.rst documents.
_RUNTIME_FAILURES = ("integration failed", "out of memory")
_MARGIN_INF = __import__("re").compile(r"^\S+\s+inf$")


def cli_main(argv: list[str], files: dict[str, str] | None = None) -> int:
    """``rrplane.cli.main(ARGV)`` in this worker (issue 25 item 11): status 0 or 2, never 1 for
    a value of an option (that is a failure while running); never "internal error", never a
    traceback or an exception out of main; a failure is one line on stderr (warnings aside)."""
    import contextlib
    import io

    from rrplane.cli import main

    tmp = tempfile.mkdtemp(prefix="rrplane-adv-opt-")
    here = os.getcwd()
    out, err = io.StringIO(), io.StringIO()
    try:
        for name, text in (files or {}).items():
            with open(os.path.join(tmp, name), "w") as f:
                f.write(text)
        args = [a.replace("{tmp}", tmp) for a in argv]
        os.chdir(tmp)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(args)
        text = err.getvalue()
        lines = [ln for ln in text.splitlines() if ln.strip() and ": warning: " not in ln]
        if "Traceback" in text or "internal error" in text:
            raise Wrong(f"status {rc}: {' | '.join(lines[-2:])}")
        # 1 only for what the docs call a failure while running, which an accepted value may
        # cause: an integration that cannot proceed, out of memory
        runtime = rc == 1 and len(lines) == 1 and any(
            f": error: {m}" in lines[0] for m in _RUNTIME_FAILURES)
        if rc not in (0, 2) and not runtime:
            raise Wrong(f"exit status {rc} for an option's value: {' | '.join(lines[-2:])}")
        if rc != 0 and len(lines) != 1:
            raise Wrong(f"status {rc} with {len(lines)} lines on stderr: "
                        f"{' | '.join(lines[:3])}")
        # printed numbers (not the names of files written; a size margin is inf by meaning
        # when a motor does not move)
        shown = "\n".join(ln for ln in out.getvalue().splitlines() if not ln.startswith("wrote ")
                          and not (args[0] == "size" and _MARGIN_INF.match(ln)))
        if rc == 0 and _NONFINITE.search(shown):
            raise Wrong(f"status 0 but stdout shows a non-finite number: "
                        f"{_NONFINITE.search(shown).group(0)!r}")
        return rc
    finally:
        os.chdir(here)
        import matplotlib.pyplot as plt

        plt.close("all")
        shutil.rmtree(tmp, ignore_errors=True)


#: Small finished stores built once per worker: (kind, seed) -> path (see store_placement).
_STORES: dict[str, str] = {}


def _placement_store(which: str) -> str:
    """A finished store of a tiny sweep ("this"), or of another sweep of its shape ("other")."""
    if which not in _STORES:
        path = os.path.join(tempfile.mkdtemp(prefix="rrplane-adv-store-"), "s.zarr")
        arm = rrplane.Arm(1.0 if which == "this" else 1.3, 0.8, 1.2, 0.9)
        rrplane.sweep(arm, rrplane.Platform(0.7, 0.5, (0.3, -9.81)),
                      rrplane.Cycloidal(1.0, 2.0, 2 * math.pi), np.linspace(0.0, 1.0, 21),
                      {"m2": np.linspace(0.5, 2.0, 4), "omega": np.linspace(-1.0, 2.0, 3)},
                      chunk_size=3, store=path)
        _STORES[which] = path
    return _STORES[which]


def store_placement(attack: str, seed: int) -> int:
    """A valid chunk file put in the wrong place (issue 25 item 7) must be refused by open_sweep
    and by a resume, naming the chunk; nothing is computed by the refused resume."""
    import re

    from rrplane.grid import INVERSE_REDUCTIONS, SweepStoreError, open_sweep

    rng = np.random.default_rng(seed)
    master, other = _placement_store("this"), _placement_store("other")
    names = list(INVERSE_REDUCTIONS)
    tmp = tempfile.mkdtemp(prefix="rrplane-adv-place-")
    store = os.path.join(tmp, "s.zarr")
    try:
        shutil.copytree(master, store)
        keys = [f"c/{i}/0" for i in range(4)]  # one chunk per m2 row (3 designs)

        def path(root: str, v: str, i: int) -> str:
            return os.path.join(root, v, *keys[i].split("/"))

        def differ(a: str, b: str) -> bool:
            with open(a, "rb") as f, open(b, "rb") as g:
                return f.read() != g.read()

        v, w = (str(x) for x in rng.choice(names, 2, replace=False))
        i, j = (int(x) for x in rng.choice(4, 2, replace=False))
        if attack == "copy":
            src, dst = path(store, v, j), path(store, v, i)
        elif attack == "swap":
            src, dst = path(store, v, j), path(store, v, i)
        elif attack == "variable":
            src, dst = path(store, w, i), path(store, v, i)
        elif attack == "sweep":
            src, dst = path(other, v, i), path(store, v, i)
        else:  # a symlink, to another chunk of this store or of the other's
            src, dst = path(store if rng.integers(2) else other, v, j), path(store, v, i)
        if not differ(src, dst):
            return 0  # identical bytes (a constant reduction): the same numbers, harmless
        if attack == "swap":
            with open(src, "rb") as f, open(dst, "rb") as g:
                a, b = f.read(), g.read()
            with open(src, "wb") as f:
                f.write(b)
            with open(dst, "wb") as g:
                g.write(a)
        elif attack == "symlink":
            os.unlink(dst)
            os.symlink(src, dst)
        else:
            shutil.copyfile(src, dst)
        named = re.compile(rf"chunk \d+ \(designs .*\) of variable {v}: its file {v}/c/\d+/0 is")
        for what, call in (("open_sweep", lambda: open_sweep(store)),
                           ("resume", lambda: rrplane.sweep(
                               rrplane.Arm(1.0, 0.8, 1.2, 0.9),
                               rrplane.Platform(0.7, 0.5, (0.3, -9.81)),
                               rrplane.Cycloidal(1.0, 2.0, 2 * math.pi),
                               np.linspace(0.0, 1.0, 21),
                               {"m2": np.linspace(0.5, 2.0, 4),
                                "omega": np.linspace(-1.0, 2.0, 3)},
                               chunk_size=3, store=store))):
            try:
                call()
            except SweepStoreError as exc:
                if not named.search(str(exc)):
                    raise Wrong(f"{attack} ({v} chunk {i}): {what} refused it without naming "
                                f"the chunk: {exc}") from None
                continue
            raise Wrong(f"{attack} ({v} chunk {i} from {src}): {what} accepted a chunk in the "
                        "wrong place")
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------------------------------------
# memory-sized requests (run with RLIMIT_AS; MemoryError or an rrplane error expected)


def memory(what: str, n: int, nt: int) -> Any:
    if what == "inverse-arm-t":
        a = rrplane.Arm(1.0, 1.0, 1.0, np.linspace(1.0, 2.0, n))
        return rrplane.inverse_dynamics(a, rrplane.Platform.rotating(1.0),
                                        rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0, 1, nt))
    if what == "inverse-broadcast":
        a = rrplane.Arm(np.ones(n), 1.0, 1.0, 1.0)
        p = rrplane.Platform(np.ones((nt, 1)))
        return rrplane.inverse_dynamics(a, p, rrplane.Cycloidal(1.0, 2.0, 6.0),
                                        np.linspace(0, 1, 3))
    if what == "simulate-arm-t":
        a = rrplane.Arm(1.0, 1.0, 1.0, np.linspace(1.0, 2.0, n))
        return rrplane.simulate(a, rrplane.Platform.fixed(), None, np.linspace(0, 1, nt),
                                method="rk4")
    if what == "states":
        return rrplane.Cycloidal(np.ones(n), 2.0, 6.0).states(np.linspace(0, 1, nt))
    if what == "sweep":
        return rrplane.sweep(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(),
                             rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0, 1, 3),
                             {"m2": np.linspace(1, 2, n), "omega": np.linspace(0, 1, nt)},
                             window=True)
    if what == "sweep-store":
        tmp = tempfile.mkdtemp(prefix="rrplane-adv-mem-")
        try:
            return rrplane.sweep(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(),
                                 rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0, 1, 3),
                                 {"m2": np.linspace(1, 2, n), "omega": np.linspace(0, 1, nt)},
                                 store=os.path.join(tmp, "s.zarr"), chunk_size=n * nt, window=True)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    one = {"l1": np.ones(1), "l2": np.ones(1), "m1": np.ones(1), "m2": np.ones(1)}
    law = {"A1": np.ones(1), "A2": np.ones(1), "omega0": np.full(1, 6.0)}
    plat = {k: np.zeros(1) for k in ("omega", "omega_dot", "radius", "gravity_x", "gravity_y",
                                     "spin_duration", "central_mu")}
    t = np.linspace(0.0, 1.0, nt)
    if what == "core-inverse":
        return _core.inverse_dynamics((n, one, plat, law, t), frame="platform", terms=True)
    if what == "core-reduce":
        return _core.reduce_inverse((n, one, plat, law, t))
    if what == "core-states":
        return _core.joint_states(n, law, t)
    if what == "core-simulate":
        init = {k: np.zeros(1) for k in ("phi1", "phi2", "dphi1", "dphi2")}
        return _core.simulate(n, one, plat, "zero", {}, init, t, method="rk4")
    if what == "core-validate":
        return _core.validate(n, arm=one)
    raise AssertionError(what)


ENTRIES: dict[str, Callable[..., Any]] = {
    "Arm": arm, "Drive": drive, "Platform": platform, "Cycloidal": cycloidal,
    "JointStates": joint_states,
    "PointToPoint": point_to_point,
    "SampledTorque": sampled_torque, "Tracking": tracking,
    "inverse_dynamics": inverse_dynamics, "equivalence": equivalence, "simulate": simulate,
    "sweep": sweep, "sweep_forward": forward_sweep, "store_damage": damaged_store,
    "open_sweep": open_sweep, "_core": core, "threads": threads_agree,
    "thread_pools": thread_pools, "cli": cli, "memory": memory, "cli_main": cli_main,
    "store_placement": store_placement,
    "drives_cross": drives_cross,
}


# ---------------------------------------------------------------------------------------------
# Ctrl-C

INTERRUPTIBLE = {
    # 1e9 steps (the largest budget, rrplane._core.MAX_STEPS): about two minutes of work.
    "simulate-rk4": "rrplane.simulate(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(), "
                    "None, np.array([0.0, 100.0]), method='rk4', step=1e-7, "
                    "max_steps=rrplane._core.MAX_STEPS)",
    "sweep": "rrplane.sweep(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(), "
             "rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0.0, 1.0, 2000), "
             "{'m2': np.linspace(1, 2, 3000), 'omega': np.linspace(0, 1, 3000)}, window=True)",
}


def interrupt(what: str, after: float = 2.0, within: float = 3.0) -> int:
    """Ctrl-C (SIGINT) during a long computation must stop it within ``within`` seconds with
    KeyboardInterrupt (issue 10, class 3)."""
    import signal
    import time

    code = f"import numpy as np, rrplane\nprint('go', flush=True)\n{INTERRUPTIBLE[what]}\n"
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=interruptible)
    try:
        assert proc.stdout is not None
        proc.stdout.readline()  # imported: the computation starts now
        time.sleep(after)
        if proc.poll() is not None:
            raise Wrong(f"{what} finished within {after} s: not a long computation")
        proc.send_signal(signal.SIGINT)
        t0 = time.monotonic()
        try:
            _, err = proc.communicate(timeout=within)
        except subprocess.TimeoutExpired:
            raise Wrong(f"Ctrl-C did not stop {what} within {within} s") from None
        if "KeyboardInterrupt" not in err or any(m in err for m in ("panicked",
                                                                     "Fatal Python error")):
            raise Wrong(f"Ctrl-C during {what}: status {proc.returncode}, stderr "
                        f"{' | '.join(err.splitlines()[-2:])}")
        return int((time.monotonic() - t0) * 1000)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


ENTRIES["interrupt"] = interrupt


# ---------------------------------------------------------------------------------------------
# issue 12: the loads, the free platform, kinematics and animate across their combinations


def _motion12(spec: tuple[str, Any], t: Any) -> Any:
    kind, kw = spec
    if kind == "p2p":
        return rrplane.PointToPoint(**kw)
    if kind == "states":
        return rrplane.Cycloidal(**kw).states(t)
    return rrplane.Cycloidal(**kw)


def loads_about(arm: dict[str, Any], platform: tuple[str, dict[str, Any]],
                motion: tuple[str, Any], t: Any, x: Any, y: Any) -> Any:
    """The loads in both frames (they must agree: one wrench, two formulations) and their
    moment about a point, checked against ``Mz - x Fy + y Fx`` computed here."""
    a, p = make_arm(arm), make_platform(platform)
    m = _motion12(motion, t)
    li = rrplane.inverse_dynamics(a, p, m, t, frame="inertial", loads=True).loads
    lp = rrplane.inverse_dynamics(a, p, m, t, frame="platform", loads=True).loads
    for q in ("Fx", "Fy", "Mz", "M0"):
        u, v = getattr(li, q), getattr(lp, q)
        scale = 1.0 + float(np.max(np.abs(u)))
        if not float(np.max(np.abs(u - v))) <= 1e-9 * scale:
            raise Wrong(f"loads.{q}: the frames disagree by {np.max(np.abs(u - v)):.3g} "
                        f"(scale {scale:.3g})")
        total = sum(getattr(term, q) for term in (lp.terms or {}).values())
        if not float(np.max(np.abs(total - v))) <= 1e-9 * (1.0 + float(np.max(np.abs(v)))):
            raise Wrong(f"loads.{q}: the platform frame's terms do not add up to the total")
    got = lp.about(x, y)
    no_coercion(x=x, y=y)
    xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    with np.errstate(all="ignore"):
        ref = lp.Mz - xa * lp.Fy + ya * lp.Fx
    _expect_shape("Loads.about", got.shape, np.broadcast_shapes(lp.Mz.shape, xa.shape, ya.shape))
    if not np.allclose(got, ref, rtol=1e-12, atol=0.0):
        raise Wrong("Loads.about differs from Mz - x Fy + y Fx")
    return got


def free_platform(arm: dict[str, Any], inertia: Any, omega: float, radius: float,
                  law: dict[str, Any], drive: Any, method: str, t: Any) -> Any:
    """A free platform under tracking torques (and a constant drive torque M0): the total
    angular momentum about the axis, computed here from the relative kinematics, the simulated
    rate and the bars' inertias, changes by exactly the drive's impulse M0 (t - t0)."""
    a = make_arm(arm)
    p = rrplane.Platform.free(inertia, omega=omega, radius=radius)
    law_ = rrplane.Cycloidal(**law)
    kw: dict[str, Any] = {"method": method, "max_steps": 2_000_000}
    if method == "rk4":
        kw["step"] = 1e-4
    else:
        kw.update(rtol=1e-10, atol=1e-12)
    res = rrplane.simulate(a, p, rrplane.Tracking(law_, kp=30.0, kd=5.0), t,
                           platform_torque=drive, **kw)
    tt = np.asarray(t, dtype=float)
    if res.theta is None or res.omega is None:
        raise Wrong("a free platform's simulation has no theta/omega")
    dd1, dd2 = (np.gradient(v, tt) for v in (res.dphi1, res.dphi2))
    k = rrplane.kinematics(a, rrplane.Platform.fixed(),
                           rrplane.JointStates(res.phi1, res.phi2, res.dphi1, res.dphi2, dd1, dd2),
                           tt)
    w = res.omega
    total = float(inertia) * w
    for m, length, c, j, dphi in ((arm["m1"], arm["l1"], k.C1, None, res.dphi1),
                                  (arm["m2"], arm["l2"], k.C2, None, res.dphi2)):
        j = m * length**2 / 12.0 if j is None else j  # homogeneous bars (the default)
        X, Y = radius + c.x, c.y
        total = total + m * (X * (c.vy + w * X) - Y * (c.vx - w * Y)) + j * (w + dphi)
    want = total[0] + float(drive) * (tt - tt[0])
    # the scale of the momenta exchanged (a total near zero must not make noise look large)
    reach = radius + arm["l1"] + arm["l2"]
    rates = float(np.max(np.abs(w))) + float(np.max(np.abs(res.dphi1) + np.abs(res.dphi2)))
    scale = (float(np.max(np.abs(total))) + (arm["m1"] + arm["m2"]) * reach**2 * rates
             + abs(float(drive)) * float(tt[-1] - tt[0]) + 1e-300)
    tol = 1e-6 if method == "dopri5" else 1e-4
    if not float(np.max(np.abs(total - want))) <= tol * scale:
        raise Wrong(f"free platform ({method}, inertia {inertia}): angular momentum off by "
                    f"{np.max(np.abs(total - want)) / scale:.3g} of its scale")
    return res


def kinematics12(arm: dict[str, Any], platform: tuple[str, dict[str, Any]],
                 motion: tuple[str, Any], t: Any, frame: Any) -> Any:
    """Kinematics on any platform kind and motion: positions, velocities and accelerations
    agree with finite differences (the samples are dense enough for that, when t is good)."""
    p = make_platform(platform)
    m = _motion12(motion, t)
    k = rrplane.kinematics(make_arm(arm), p, m, t, axes=frame)
    tt = np.asarray(t, dtype=float)
    if p.kind == "free":
        theta = rrplane.inverse_dynamics(make_arm(arm), p, m, t).theta
        if not np.allclose(k.theta, theta, rtol=1e-12, atol=1e-12):
            raise Wrong("kinematics' theta on a free platform is not the free platform's")
    # a point-to-point move's jerk jumps at its ends: the differences are only first order there
    # (the trapezoidal profile's acceleration itself jumps: no derivative check there)
    tol = 3e-2 if motion[0] == "p2p" else 1e-3
    smooth = not (motion[0] == "p2p" and motion[1].get("profile") == "trapezoidal")
    if smooth and tt.ndim == 1 and tt.size >= 200 and k.A.x.ndim == 1:
        for name in ("A", "B", "C1", "C2"):
            pt = k.point(name)
            for a_, b_ in (("x", "vx"), ("y", "vy"), ("vx", "ax"), ("vy", "ay")):
                fd = np.gradient(getattr(pt, a_), tt, edge_order=2)[3:-3]
                ref = getattr(pt, b_)[3:-3]
                if not float(np.max(np.abs(fd - ref))) <= tol * (1 + float(np.max(np.abs(ref)))):
                    raise Wrong(f"kinematics {name}.{b_} ({frame}) is not d/dt of {a_}")
    return k


def animate12(platform: tuple[str, dict[str, Any]], motion: tuple[str, Any], t: Any,
              frame: str, out: str, dpi: Any, simulated: bool) -> Any:
    """rrplane.plot.animate with odd outputs, motions, platforms and simulated results."""
    import matplotlib

    matplotlib.use("Agg")
    from rrplane import plot

    a = rrplane.Arm(1.0, 0.8, 1.0, 1.0)
    p = make_platform(platform)
    m = _motion12(motion, t)
    if simulated:
        law = m if isinstance(m, rrplane.Cycloidal) else rrplane.Cycloidal(1.0, 2.0, 6.0)
        m = rrplane.simulate(a, p, rrplane.Tracking(law, kp=20.0, kd=4.0), t)
    d = tempfile.mkdtemp()
    try:
        path = plot.animate(a, p, m, None if simulated else t, axes=frame,
                            out=out.format(tmp=d), frames=2, dpi=dpi)
        if not os.path.getsize(path) > 0:
            raise Wrong(f"animate wrote an empty {path}")
        return str(path)
    finally:
        shutil.rmtree(d, ignore_errors=True)


ENTRIES.update({"loads_about": loads_about, "free_platform": free_platform,
                "kinematics12": kinematics12, "animate12": animate12})
INTERRUPTIBLE["simulate-free"] = (
    "rrplane.simulate(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.free(2.0, omega=0.5), "
    "None, np.array([0.0, 100.0]), method='rk4', step=1e-7, max_steps=rrplane._core.MAX_STEPS, "
    "platform_torque=1.0)")
INTERRUPTIBLE["min_duration"] = SIZING_INTERRUPT
INTERRUPTIBLE["sweep-loads"] = (
    "rrplane.sweep(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform(omega=1.0, omega_dot=0.2, "
    "inertia=1.0), rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0.0, 1.0, 2000), "
    "{'m2': np.linspace(1, 2, 3000), 'omega': np.linspace(0, 1, 3000)}, frame='platform', "
    "reduce=['F_peak', 'M0_rms', 'angular_impulse'], window=True)")

# overflow in every reduction, Ctrl-C during every long entry point
ENTRIES["overflow"] = overflow
INTERRUPTIBLE.update(OVERFLOW_INTERRUPTIBLE)

"""Small calls, ``out=`` and one trajectory: the small path of one design (the first step of
the binding's ``inverse_dynamics`` and ``simulate`` entries, given the model objects), the
caller's output arrays (rrplane.dynamics._out) and one-trajectory runs on the calling thread
give the general path's answers and errors.

References: the general path itself, forced by ``threads=1`` (any option off its default
leaves the small path), which the rest of the suite checks against the closed form and the
oracles; bitwise equality is asserted, since both run the same kernel on the same chunk. For
the one-trajectory runs: the same trajectory inside a batch of two (run on the pool).
"""

from __future__ import annotations

import ast
import copy
import dataclasses
import inspect
import pickle
import signal
import subprocess
import sys
import threading
import time
from typing import Any

import numpy as np
import pytest
from cli_runner import interruptible
from hypothesis import given, settings
from hypothesis import strategies as st

import rrplane
from rrplane import _core

INLINE = 4096  # rrcore::batch::CHUNK, the binding's INLINE_WORK

PLATFORMS = {
    "fixed": rrplane.Platform.fixed(),
    "fixed-gravity": rrplane.Platform(0.0, 0.0, (0.0, -9.81)),
    "rotating": rrplane.Platform.rotating(0.8),
    "rotating-offset": rrplane.Platform(-0.6, 0.45, (0.0, 0.0)),
    "spin-up": rrplane.Platform.spin_up(1.5, duration=2.0, radius=0.4),
    "station": rrplane.Platform.station(altitude=400e3),
    "station-central": rrplane.Platform.station(altitude=400e3, field="central"),
    "general": rrplane.Platform(0.5, 1.1, (0.3, -2.0), omega_dot=-0.2),
}
ARMS = [rrplane.Arm(1.0, 1.0, 1.0, 1.0),
        rrplane.Arm(0.9, 0.7, 1.3, 0.6, c1=0.35, J2=0.02, payload=0.25)]
LAWS = [rrplane.Cycloidal(1.0, 2.0, 1.0),
        rrplane.Cycloidal(1.0, -2.0, 2 * np.pi, phi10=0.3),
        rrplane.PointToPoint(0.8, 1.5, 1.0, profile="harmonic"),
        rrplane.PointToPoint(-0.4, 0.9, 0.7)]


#: The options as ``rrplane.inverse_dynamics`` hands them to the binding's small path.
PLAIN: dict[str, Any] = dict(frame="inertial", loads=False)


def _general(arm: Any, platform: Any, law: Any, t: Any, **kw: Any) -> Any:
    return rrplane.inverse_dynamics(arm, platform, law, t, threads=1, **kw)


def _same_result(fast: Any, general: Any) -> None:
    """Same attributes, values (bitwise), dtypes, shapes and flags as today's results."""
    for k in ("M1", "M2"):
        a, b = getattr(fast, k), getattr(general, k)
        assert a.dtype == b.dtype == np.float64 and a.shape == b.shape
        np.testing.assert_array_equal(a, b)
        assert a.flags.writeable and a.flags.c_contiguous
    assert fast.t is general.t or np.array_equal(fast.t, general.t)
    for k in ("frame", "terms", "theta", "omega", "computed_loads", "grad", "tau1", "tau2",
              "w1", "w2"):
        assert getattr(fast, k) == getattr(general, k)
    assert type(fast) is type(general) is rrplane.InverseResult
    assert list(vars(fast)) == list(vars(general))
    assert repr(fast) == repr(general)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fast.M1 = general.M1
    back = pickle.loads(pickle.dumps(fast))
    np.testing.assert_array_equal(back.M1, fast.M1)
    assert back.frame == "inertial" and back.terms is None
    with pytest.raises(rrplane.ParameterError, match="loads = False"):
        _ = fast.loads


@settings(max_examples=40, deadline=None)
@given(platform=st.sampled_from(sorted(PLATFORMS)), arm=st.sampled_from(range(len(ARMS))),
       law=st.sampled_from(range(len(LAWS))),
       nt=st.one_of(st.integers(1, 200), st.sampled_from([INLINE - 1, INLINE, INLINE + 1])),
       t0=st.floats(-2.0, 2.0), with_out=st.booleans())
def test_fast_entry_is_the_general_path_bitwise(platform: str, arm: int, law: int, nt: int,
                                                t0: float, with_out: bool) -> None:
    p, a, m = PLATFORMS[platform], ARMS[arm], LAWS[law]
    t = np.linspace(t0, t0 + 1.7, nt) if nt > 1 else np.array([t0])
    general = _general(a, p, m, t)
    first = rrplane.inverse_dynamics(a, p, m, t)  # caches the OneDesigns
    fast = rrplane.inverse_dynamics(a, p, m, t)
    _same_result(first, general)
    _same_result(fast, general)
    assert fast.t is t and fast.M1 is not first.M1
    entry = _core.inverse_dynamics((None, a, p, m, t), **PLAIN)
    if nt <= INLINE:  # the binding's entry takes the call whole
        assert entry is not None
        _same_result(entry, general)
        assert entry.M1.flags.owndata
    else:
        assert entry is None
    if with_out:
        m1, m2 = np.full(nt, np.nan), np.full(nt, np.nan)
        r = rrplane.inverse_dynamics(a, p, m, t, out=(m1, m2))
        assert r.M1 is m1 and r.M2 is m2
        np.testing.assert_array_equal(m1, general.M1)
        np.testing.assert_array_equal(m2, general.M2)
        again = rrplane.inverse_dynamics(a, p, m, t, out=r)
        assert again.M1 is m1
        assert list(vars(again)) == list(vars(general))


def _outcome(call: Any) -> tuple[str, Any]:
    try:
        r = call()
    except rrplane.RrplaneError as e:
        return type(e).__name__, str(e)
    return "ok", (r.M1.tolist(), r.M2.tolist())


BAD_TIMES = {
    "inf": (np.array([0.0, np.inf]), "t"),
    "-inf": (np.array([-np.inf, 0.0, 0.1]), "t"),
    "nan": (np.array([0.0, 0.1, np.nan, 0.3]), "t"),
    "nan-only": (np.array([np.nan]), "t"),
    "decreasing": (np.array([0.0, 0.2, 0.1]), "increasing"),
    "repeated": (np.array([0.0, 0.1, 0.1]), "increasing"),
    "2-D": (np.array([[0.0, 0.1]]), "1-D"),
    "int": (np.array([0, 1, 2]), None),
    "empty": (np.array([]), "non-empty"),
    "0-D": (np.array(0.5), "1-D"),
    "float32": (np.array([0.0, 0.1], dtype=np.float32), None),
    "list": ([0.0, 0.1, 0.2], None),
    "list-nan": ([0.0, float("nan")], "t"),
    "subclass": (np.array([0.0, 0.2, 0.1]).view(np.matrix), None),
    "masked": (np.ma.masked_array([0.0, 0.1], mask=[0, 1]), "masked"),
    "big-endian": (np.array([0.0, 0.1], dtype=">f8"), None),
    "strided": (np.array([0.0, 0.1, 0.2])[::2], None),
}


@pytest.mark.parametrize("name", sorted(BAD_TIMES))
@pytest.mark.parametrize("law", [LAWS[1], LAWS[2]], ids=type)
def test_fast_entry_errors_are_the_general_paths(name: str, law: Any) -> None:
    """Every bad t raises the general path's exception with its message through the fast
    path too (or gives its answer, for the times it converts)."""
    bad, match = BAD_TIMES[name]
    arm, p = ARMS[1], PLATFORMS["general"]
    rrplane.inverse_dynamics(arm, p, law, np.array([0.1]))  # the caches are filled
    fast = _outcome(lambda: rrplane.inverse_dynamics(arm, p, law, bad))
    general = _outcome(lambda: _general(arm, p, law, bad))
    assert fast == general
    if match is not None:
        assert fast[0] != "ok" and match in fast[1]


def test_fast_entry_leaves_every_other_call_to_the_general_path() -> None:
    """Options off their default, batches, other classes, free platforms, drives, a model
    object in another's slot: None (the caller then gives the columns)."""
    arm, p, law = ARMS[0], PLATFORMS["station"], LAWS[0]
    t = np.linspace(0.0, 1.0, 5)
    rrplane.inverse_dynamics(arm, p, law, t)
    base: dict[str, Any] = dict(PLAIN, threads=None, out=None)
    assert _core.inverse_dynamics((None, arm, p, law, t), **base) is not None
    changed = [("frame", "platform"), ("frame", None), ("threads", 1), ("loads", True),
               ("loads", 0), ("loads", None),
               ("out", (np.empty(5), np.empty(5))), ("terms", True), ("drives", {})]
    for k, v in changed:
        assert _core.inverse_dynamics((None, arm, p, law, t), **{**base, k: v}) is None, k

    class MyArm(rrplane.Arm):
        pass

    sub = MyArm(1.0, 1.0, 1.0, 1.0)
    batch = rrplane.Arm(1.0, 1.0, 1.0, np.array([1.0, 2.0]))
    drives = rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(rrplane.Drive(gear=10.0, rotor_inertia=1e-4),
                                                     rrplane.Drive(gear=5.0, rotor_inertia=1e-4)))
    free = rrplane.Platform.free(inertia=50.0)
    for a, q, m in ((sub, p, law), (batch, p, law), (drives, p, law), (arm, free, law),
                    (p, arm, law), (law, p, arm), (arm, law, p), (arm, p, p), (arm, p, arm)):
        try:
            rrplane.inverse_dynamics(a, q, m, t)  # would fill a cache
        except rrplane.RrplaneError:
            pass
        assert _core.inverse_dynamics((None, a, q, m, t), **PLAIN) is None
    r = rrplane.inverse_dynamics(drives, p, law, t)
    assert r.tau1 is not None  # the general path's result, with the drives


def test_one_design_holds_only_groups_the_core_accepts() -> None:
    """A column group the core's own check refuses (here built directly, past the model
    objects' checks) is not held as a OneDesign: its calls take the general path, which says
    why. The same group with good values is held."""
    one = np.array([1.0])
    good = dict(l1=one, l2=one, m1=one, m2=one)
    assert _core.one_design(_core.ArmColumns(**good)) is not None
    for k, v in (("l1", -1.0), ("m2", np.nan), ("l2", 0.0)):
        assert _core.one_design(_core.ArmColumns(**{**good, k: np.array([v])})) is None, k
    law = dict(A1=one, A2=one, omega0=one)
    assert _core.one_design(_core.LawColumns(**law)) is not None
    assert _core.one_design(_core.LawColumns(**{**law, "omega0": np.array([-1.0])})) is None


def test_a_platform_restored_in_place_drops_its_caches() -> None:
    """``__setstate__`` on a live platform (as ``copy`` and ``pickle`` call it on a fresh one)
    gives the new state's torques on both paths, not those of its cached old state."""
    arm, law, t = ARMS[1], LAWS[1], np.linspace(0.0, 1.0, 5)
    for new in (rrplane.Platform(5.0, 0.5, (0.0, 0.0)), rrplane.Platform.free(inertia=50.0)):
        p = rrplane.Platform.rotating(1.0)
        rrplane.inverse_dynamics(arm, p, law, t)  # the caches are filled
        p.__setstate__(new.__getstate__())
        fresh = _outcome(lambda new=new: _general(arm, new, law, t))
        assert _outcome(lambda p=p: rrplane.inverse_dynamics(arm, p, law, t)) == fresh
        assert _outcome(lambda p=p: _general(arm, p, law, t)) == fresh


def test_times_a_detached_run_is_writing_are_left_to_the_general_path() -> None:
    """While a run with the GIL released writes an array (``out=``), the fast entry reads its
    times through rust-numpy's borrow tracking: times that are (a view of) that array take
    the general path (None here), other times are still answered, bitwise the general path.
    With no such run, the times are read directly."""
    arm, p, law = ARMS[0], PLATFORMS["rotating"], LAWS[0]
    n = 4_000_000
    big_t = np.linspace(0.0, 1.0, n)
    m1, m2 = np.empty(n), np.empty(n)
    t = np.linspace(0.0, 1.0, 5)
    expected = _general(arm, p, law, t)
    rrplane.inverse_dynamics(arm, p, law, t)  # the caches are filled
    assert _core.detached_runs() == 0

    def writer() -> None:
        rrplane.inverse_dynamics(arm, p, law, big_t, out=(m1, m2), threads=2)

    refused = answered = 0
    deadline = time.monotonic() + 120.0
    while (refused < 3 or answered < 3) and time.monotonic() < deadline:
        # One run per thread: the count of detached runs rises once and falls once, so a call
        # between two readings above zero was made while the run was writing.
        th = threading.Thread(target=writer)
        th.start()
        while th.is_alive() and (refused < 3 or answered < 3):
            if _core.detached_runs() == 0:
                time.sleep(0.0005)
                continue
            try:
                busy = _core.inverse_dynamics((None, arm, p, law, m1[:5]), **PLAIN)
            except rrplane.RrplaneError:
                busy = "read"  # the run had ended: m1 held torques, not times
            other = _core.inverse_dynamics((None, arm, p, law, t), **PLAIN)
            if _core.detached_runs() == 0:
                continue  # the run may have ended in between: no conclusion
            assert busy is None
            refused += 1
            assert other is not None
            np.testing.assert_array_equal(other.M1, expected.M1)
            np.testing.assert_array_equal(other.M2, expected.M2)
            answered += 1
        th.join()
    assert refused >= 3 and answered >= 3
    assert _core.detached_runs() == 0
    again = _core.inverse_dynamics((None, arm, p, law, t), **PLAIN)
    np.testing.assert_array_equal(again.M1, expected.M1)


# ---------------------------------------------------------------------------------------------
# One trajectory on the calling thread


@pytest.mark.parametrize("method", ["dopri5", "dop853", "rk4"])
def test_one_trajectory_is_the_batch_trajectory_bitwise(method: str) -> None:
    """One trajectory (run on the calling thread) equals the same trajectory in a batch of
    two (run on the pool), bitwise, with its step counts."""
    t = np.linspace(0.0, 10.0, 1001)
    p = PLATFORMS["rotating-offset"]
    kw: dict[str, Any] = dict(q0=(-1.27, -1.07), method=method, rtol=1e-8, atol=1e-8)
    if method == "rk4":
        kw = dict(q0=(-1.27, -1.07), method=method, step=1e-3)
    one = rrplane.simulate(rrplane.Arm(1.0, 1.0, 1.0, 1.3), p, None, t, **kw)
    two = rrplane.simulate(rrplane.Arm(1.0, 1.0, 1.0, np.array([0.7, 1.3])), p, None, t,
                           threads=2, **kw)
    for k in ("phi1", "phi2", "dphi1", "dphi2", "H", "work"):
        np.testing.assert_array_equal(getattr(one, k), getattr(two, k)[1])
    assert one.accepted == two.accepted[1] and one.evaluations == two.evaluations[1]


def test_one_trajectory_keeps_its_step_budget() -> None:
    t = np.array([0.0, 1000.0])
    for method in ("dopri5", "dop853"):
        with pytest.raises(rrplane.IntegrationError, match="max_steps = 500 exceeded"):
            rrplane.simulate(ARMS[0], PLATFORMS["rotating"], None, t, q0=(0.1, 0.2),
                             method=method, rtol=1e-12, atol=1e-12, max_steps=500)


LONG = ("rrplane.simulate(rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.rotating(0.5), "
        "None, np.array([0.0, 1e7]), q0=(0.1, 0.2), method={method!r}, rtol=1e-13, atol=1e-13, "
        "max_steps=rrplane._core.MAX_STEPS)")


@pytest.mark.parametrize("method", ["dopri5", "dop853"])
def test_ctrl_c_stops_one_long_adaptive_trajectory(method: str) -> None:
    """An adaptive trajectory run on the calling thread (no pool) still answers Ctrl-C with
    KeyboardInterrupt, within a second."""
    code = f"import numpy as np, rrplane\nprint('go', flush=True)\n{LONG.format(method=method)}\n"
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=interruptible)
    try:
        assert proc.stdout is not None
        proc.stdout.readline()
        time.sleep(1.0)
        assert proc.poll() is None, "finished before the interrupt: not a long computation"
        proc.send_signal(signal.SIGINT)
        # Within a second of polling (the margin: a loaded machine), as the other Ctrl-C tests.
        _, err = proc.communicate(timeout=3.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert "KeyboardInterrupt" in err and "panicked" not in err, err[-500:]


# ---------------------------------------------------------------------------------------------
# simulate of one design


SERIES = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")


def _same_simulation(fast: Any, general: Any) -> None:
    """Same attributes, values (bitwise), dtypes, shapes and flags as the general path's."""
    for k in (*SERIES, "accepted", "rejected", "evaluations", "t"):
        a, b = getattr(fast, k), getattr(general, k)
        assert a.dtype == b.dtype and a.shape == b.shape, k
        np.testing.assert_array_equal(a, b)
        for flag in ("WRITEABLE", "C_CONTIGUOUS", "OWNDATA"):
            assert a.flags[flag] == b.flags[flag], (k, flag)
        assert (a.base is None) == (b.base is None)
        if a.base is not None:
            assert a.base.shape == b.base.shape and a.base.dtype == b.base.dtype, k
    assert fast.method == general.method and fast.theta is None and fast.omega is None
    assert type(fast) is type(general) is rrplane.SimulationResult
    assert list(vars(fast)) == list(vars(general))
    assert repr(fast) == repr(general)
    back = pickle.loads(pickle.dumps(fast))
    np.testing.assert_array_equal(back.H, fast.H)


@settings(max_examples=30, deadline=None)
@given(platform=st.sampled_from(sorted(PLATFORMS)), arm=st.sampled_from(range(len(ARMS))),
       method=st.sampled_from([None, "rk4", "dopri5", "dop853"]),
       nt=st.integers(2, 40), every=st.sampled_from([None, 1, 3]),
       q0=st.sampled_from([None, (0.1, 0.2), [0.3, -1], (1, 2)]),
       dq0=st.sampled_from([None, (0.0, 0.5), [-0.2, 0.1]]),
       tol=st.sampled_from([None, 1e-6, 1e-10]), threads=st.sampled_from([None, 1, 2]))
def test_small_simulate_is_the_general_path_bitwise(platform: str, arm: int, method: str | None,
                                                   nt: int, every: int | None, q0: Any, dq0: Any,
                                                   tol: float | None, threads: int | None
                                                   ) -> None:
    p, a = PLATFORMS[platform], ARMS[arm]
    t = np.linspace(0.0, 0.3, nt)
    kw: dict[str, Any] = dict(method=method, output_every=every, threads=threads)
    if tol is not None:
        kw.update(rtol=tol, atol=tol)
    if tol is not None and method == "rk4":  # refused before either path (RK4 has no rtol)
        # (named by the first tolerance off its default: atol when tol is the default rtol)
        named = "rtol" if tol != _core.DEFAULT_RTOL else "atol"
        with pytest.raises(rrplane.ParameterError, match=named):
            rrplane.simulate(a, p, None, t, q0=q0, dq0=dq0, **kw)
        return
    general = rrplane.simulate(a, p, None, t, q0=None if q0 is None else np.array(q0, float),
                               dq0=None if dq0 is None else np.array(dq0, float), **kw)
    rrplane.simulate(a, p, None, t, q0=q0, dq0=dq0, **kw)  # caches the OneDesigns
    entry = _core.simulate(None, a, p, None, None, (q0, dq0), t, method=method,
                           rtol=kw.get("rtol", rrplane.dynamics.forward.DEFAULT_RTOL),
                           atol=kw.get("atol", rrplane.dynamics.forward.DEFAULT_ATOL),
                           max_steps=rrplane.dynamics.forward.DEFAULT_MAX_STEPS,
                           threads=threads, output_every=every)
    assert entry is not None  # the binding's entry takes these calls whole
    fast = rrplane.simulate(a, p, None, t, q0=q0, dq0=dq0, **kw)
    _same_simulation(fast, general)


SIM_BAD: dict[str, dict[str, Any]] = {
    "decreasing": dict(t=np.array([0.0, 0.2, 0.1])),
    "nan-t": dict(t=np.array([0.0, np.nan, 0.3])),
    "one-t": dict(t=np.array([0.1])),
    "2-D": dict(t=np.array([[0.0, 0.1]])),
    "int-t": dict(t=np.array([0, 1])),
    "rtol": dict(rtol=-1.0),
    "rtol-nan": dict(rtol=float("nan")),
    "max_steps": dict(max_steps=0),
    "max_steps-huge": dict(max_steps=2**70),
    "max_steps-bool": dict(max_steps=True),
    "budget": dict(t=np.array([0.0, 100.0]), method="dopri5", rtol=1e-12, atol=1e-12,
                   max_steps=50),
    "method": dict(method="euler"),
    "q0-nan": dict(q0=(float("nan"), 0.0)),
    "q0-three": dict(q0=(0.1, 0.2, 0.3)),
    "q0-str": dict(q0="ab"),
    "step": dict(method="rk4", step=-0.1),
    "step-big": dict(method="rk4", step=10.0),
    "every": dict(output_every=0),
    "threads": dict(threads=0),
    "torque": dict(torque=5.0),
}


#: The arguments of SIM_BAD both paths take (converted, or valid after all); a step longer
#: than every interval of t is refused by both (RK4 would ignore it).
SIM_ACCEPTED = {"int-t", "one-t"}


@pytest.mark.parametrize("name", sorted(SIM_BAD))
def test_small_simulate_errors_are_the_general_paths(name: str) -> None:
    """Every bad argument gives the same exception and message through the fast path as
    through the general path (forced by a q0 array), or the same answer."""
    a, p = ARMS[1], PLATFORMS["rotating-offset"]
    args: dict[str, Any] = {"torque": None, "t": np.linspace(0.0, 0.2, 5), **SIM_BAD[name]}
    torque, t = args.pop("torque"), args.pop("t")
    rrplane.simulate(a, p, None, np.linspace(0.0, 0.2, 5))  # the caches are filled

    def outcome(q0: Any) -> tuple[str, Any]:
        try:
            r = rrplane.simulate(a, p, torque, t, **{"q0": q0, **args})
        except rrplane.RrplaneError as e:
            return type(e).__name__, str(e)
        return "ok", (r.phi1.tolist(), r.accepted.tolist())

    assert outcome((0.1, 0.2)) == outcome(np.array([0.1, 0.2]))
    assert (outcome((0.1, 0.2))[0] == "ok") == (name in SIM_ACCEPTED)


def _is_small(node: ast.AST, name: str) -> bool:
    """Whether ``node`` calls the binding's entry ``name`` with ``n`` None (its first argument
    None, or the batch tuple's)."""
    if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr == name and node.args):
        return False
    first = node.args[0]
    if isinstance(first, ast.Tuple) and first.elts:
        first = first.elts[0]
    return isinstance(first, ast.Constant) and first.value is None


def _small_call(public: Any) -> tuple[set[str], set[str]]:
    """The keywords and names the public function hands the binding's small path (its call of
    the entry with ``n`` None) and the names its guard of that call tests."""
    tree = ast.parse(inspect.getsource(public))
    calls = [c for c in ast.walk(tree) if _is_small(c, public.__name__)]
    assert len(calls) == 1, f"{public.__name__}: one call of the small path expected"
    call = calls[0]
    handed = {k.arg for k in call.keywords if k.arg}
    handed |= {n.id for a in call.args for n in ast.walk(a) if isinstance(n, ast.Name)}
    guard: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and any(c is call for c in ast.walk(node)):
            guard |= {n.id for n in ast.walk(node.test) if isinstance(n, ast.Name)}
    return handed, guard


@pytest.mark.parametrize("public", [rrplane.inverse_dynamics, rrplane.simulate])
def test_the_small_path_sees_every_option_of_the_public_call(public: Any) -> None:
    # Every option of the public call is handed to the binding's small path (which declines
    # what it does not take at its default) or tested by the guard before it: an option added
    # later and forgotten there would be silently ignored by the small path.
    handed, guarded = _small_call(public)
    options = set(inspect.signature(public).parameters) - {"arm", "platform", "motion", "t",
                                                          "torque", "q0", "dq0"}
    assert options <= handed | guarded, options - handed - guarded
    assert not handed & guarded


# ---------------------------------------------------------------------------------------------
# out= and the caches


OUT_PLATFORMS = [PLATFORMS["rotating"], PLATFORMS["general"]]


def test_cached_columns_do_not_travel() -> None:
    """The fast path's cache is not pickled or copied, and a copy computes the same."""
    t = np.linspace(0, 1, 5)
    ref = rrplane.inverse_dynamics(ARMS[1], OUT_PLATFORMS[1], LAWS[1], t)
    for obj in (ARMS[1], OUT_PLATFORMS[1], LAWS[1], LAWS[2]):
        assert "_one_design" in obj.__dict__ or obj is LAWS[2]
        for back in (pickle.loads(pickle.dumps(obj)), copy.copy(obj), copy.deepcopy(obj)):
            assert "_one_design" not in back.__dict__
    arm = pickle.loads(pickle.dumps(ARMS[1]))
    again = rrplane.inverse_dynamics(arm, OUT_PLATFORMS[1], LAWS[1], t)
    np.testing.assert_array_equal(again.M1, ref.M1)


@pytest.mark.parametrize("nt", [3, 5000])
def test_out_fills_the_callers_arrays(nt: int) -> None:
    t = np.linspace(0.0, 1.0, nt)
    m2 = np.array([0.5, 0.6, 0.7])
    for arm, shape in ((ARMS[1], (nt,)), (rrplane.Arm(0.9, 0.7, 1.3, m2), (3, nt))):
        ref = rrplane.inverse_dynamics(arm, OUT_PLATFORMS[1], LAWS[1], t)
        a, b = np.full(shape, np.nan), np.full(shape, np.nan)
        r = rrplane.inverse_dynamics(arm, OUT_PLATFORMS[1], LAWS[1], t, out=(a, b))
        assert r.M1 is a and r.M2 is b
        np.testing.assert_array_equal(a, ref.M1)
        np.testing.assert_array_equal(b, ref.M2)
        # A previous result refilled by another law: its arrays, the new values.
        again = rrplane.inverse_dynamics(arm, OUT_PLATFORMS[1], LAWS[2], t, out=r)
        fresh = rrplane.inverse_dynamics(arm, OUT_PLATFORMS[1], LAWS[2], t)
        assert again.M1 is a
        np.testing.assert_array_equal(again.M2, fresh.M2)
    # With terms in the platform frame, the totals go to out.
    a, b = np.empty(nt), np.empty(nt)
    r = rrplane.inverse_dynamics(ARMS[1], OUT_PLATFORMS[1], LAWS[1], t, frame="platform",
                                 out=(a, b))
    assert r.M1 is a and r.terms is not None
    np.testing.assert_allclose(a, sum(v.M1 for v in r.terms.values()), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("nt", [4, 5000])
def test_out_errors(nt: int) -> None:
    t = np.linspace(0.0, 1.0, nt)
    call = lambda out: rrplane.inverse_dynamics(ARMS[1], OUT_PLATFORMS[0], LAWS[1], t, out=out)  # noqa: E731
    good = np.empty(nt)
    cases = [
        ((good, np.empty(nt + 1)), rrplane.ShapeError, "out.M2: expected shape"),
        ((good, np.empty(nt, dtype=np.float32)), rrplane.ParameterError, "float64"),
        ((good, np.empty(2 * nt)[::2]), rrplane.ParameterError, "C-contiguous"),
        ((good, good), rrplane.ParameterError, "overlap"),
        ((good,), rrplane.ParameterError, "expected 2 arrays"),
        ((good, [0.0] * nt), rrplane.ParameterError, "numpy array"),
        ("M1", rrplane.ParameterError, "InverseResult"),
        ((good, t), rrplane.ParameterError, "in use"),
    ]
    ro = np.empty(nt)
    ro.setflags(write=False)
    cases.append(((good, ro), rrplane.ParameterError, "read-only"))
    for out, exc, match in cases:
        with pytest.raises(exc, match=match):
            call(out)
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.inverse_dynamics(ARMS[1], rrplane.Platform.free(inertia=50.0), LAWS[1], t,
                                 out=(good, np.empty(nt)))


@pytest.mark.parametrize("method", ["rk4", "dopri5"])
def test_simulate_out(method: str) -> None:
    t = np.linspace(0.0, 0.5, 11)
    arm = rrplane.Arm(1.0, 0.8, 1.0, np.array([0.5, 1.0]))
    ref = rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, q0=(0.1, 0.2), method=method)
    names = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")
    arrays = [np.full((2, 11), np.nan) for _ in names]
    r = rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, q0=(0.1, 0.2), method=method,
                         out=arrays)
    for k, a in zip(names, arrays):
        assert getattr(r, k) is a
        np.testing.assert_array_equal(a, getattr(ref, k))
    again = rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, q0=(0.3, 0.2), method=method, out=r)
    fresh = rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, q0=(0.3, 0.2), method=method)
    assert again.phi1 is arrays[0]
    np.testing.assert_array_equal(again.work, fresh.work)
    with pytest.raises(rrplane.ShapeError, match="out.H: expected shape"):
        rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, q0=(0.1, 0.2), method=method,
                         out={**dict(zip(names, arrays)), "H": np.empty(11)})
    with pytest.raises(rrplane.ParameterError, match="expected 6 arrays"):
        rrplane.simulate(arm, OUT_PLATFORMS[0], None, t, method=method, out=arrays[:5])



# ---------------------------------------------------------------------------------------------
# Adversarial: the cross product of the options' forms, the times' forms and the model objects'
# histories, small path against general path (forced here by giving t as a list, which the
# small path never takes: every other argument is then exactly the same on both paths).


class _Str(str):
    pass


class _Float(float):
    pass


class _Int(int):
    pass


def _restored_platform(p: Any) -> Any:
    """``p`` restored in place over another platform whose caches are filled."""
    q = rrplane.Platform.rotating(3.0)
    rrplane.inverse_dynamics(ARMS[0], q, LAWS[0], np.array([0.1]))
    q.__setstate__(p.__getstate__())
    return q


#: How a model object reaches the call: itself, or a copy made by pickling or copying (its
#: caches not travelling), after the original's caches are filled.
HISTORIES = {
    "itself": lambda obj: obj,
    "pickled": lambda obj: pickle.loads(pickle.dumps(obj)),
    "pickled-0": lambda obj: pickle.loads(pickle.dumps(obj, protocol=0)),
    "copy": copy.copy,
    "deepcopy": copy.deepcopy,
}


def _times(form: str, nt: int) -> Any:
    base = np.linspace(-0.3, 1.4, nt)
    if form == "exact":
        return base
    if form == "read-only":
        base.setflags(write=False)
        return base
    if form == "view":
        return np.linspace(-0.5, 1.6, nt + 4)[2:-2]
    if form == "strided":
        return np.linspace(-0.3, 1.4, 2 * nt)[::2]
    if form == "big-endian":
        return base.astype(">f8")
    if form == "float32":
        return base.astype(np.float32)
    if form == "int":
        return np.arange(nt)
    if form == "memoryview":
        return memoryview(base)
    raise AssertionError(form)


INVERSE_OPTIONS: dict[str, list[Any]] = {
    "frame": ["inertial", "platform", _Str("inertial"), np.str_("inertial"), "INERTIAL", None, 0],
    "loads": [False, True, np.False_, np.True_, 0, None, "no"],
    "threads": [None, 1, 2, np.int64(1), _Int(1), 0, True, 1.0, 257],
}


@settings(max_examples=300, deadline=None)
@given(platform=st.sampled_from(sorted(PLATFORMS)), arm=st.sampled_from(range(len(ARMS))),
       law=st.sampled_from(range(len(LAWS))), history=st.sampled_from(sorted(HISTORIES)),
       restored=st.booleans(),
       form=st.sampled_from(["exact", "read-only", "view", "strided", "big-endian", "float32",
                             "int", "memoryview"]),
       nt=st.one_of(st.integers(1, 40), st.sampled_from([INLINE, INLINE + 1])),
       option=st.sampled_from(sorted(INVERSE_OPTIONS)), pick=st.integers(0, 8))
def test_inverse_cross_product_small_is_general(platform: str, arm: int, law: int,
                                                history: str, restored: bool, form: str,
                                                nt: int, option: str, pick: int) -> None:
    """Over platforms x arms x laws x the objects' histories (pickled, copied, restored in
    place) x the times' forms x an option's forms (subclasses, numpy scalars, 0/1, None,
    wrong case): the public call gives the general path's bits, or its exception and message.
    """
    values = INVERSE_OPTIONS[option]
    kw = {option: values[pick % len(values)]}
    objs = [ARMS[arm], PLATFORMS[platform], LAWS[law]]
    rrplane.inverse_dynamics(*objs, np.array([0.2]))  # the originals' caches are filled
    a, p, m = (HISTORIES[history](o) for o in objs)
    if restored:
        p = _restored_platform(p)
    t = _times(form, nt)
    listed = np.asarray(t, dtype=np.float64).tolist()
    fast = _outcome(lambda: rrplane.inverse_dynamics(a, p, m, t, **kw))
    again = _outcome(lambda: rrplane.inverse_dynamics(a, p, m, t, **kw))  # caches filled
    general = _outcome(lambda: rrplane.inverse_dynamics(a, p, m, listed, **kw))
    assert fast == general
    assert again == general
    reference = _outcome(lambda: _general(*objs, listed, **kw)) if option != "threads" else None
    if reference is not None:
        assert fast == reference  # a copy computes what its original does
    plain = type(kw[option]) is type(PLAIN.get(option)) and kw[option] == PLAIN.get(option)
    if plain and form in ("exact", "read-only", "view") and nt <= INLINE:
        # not vacuous: these calls are the small path's
        assert _core.inverse_dynamics((None, a, p, m, t), **PLAIN) is not None


SIM_OPTIONS: dict[str, list[Any]] = {
    "method": [None, "rk4", "dopri5", "dop853", _Str("rk4"), np.str_("dop853"), "RK4", b"rk4",
               1],
    "rtol": [1e-6, _Float(1e-6), np.float64(1e-6), 1, np.array(1e-6), True, None, -1.0,
             float("nan")],
    "max_steps": [1000, _Int(1000), np.int64(1000), 1000.0, True, None, 0, 2**70, 3],
    "output_every": [None, 1, 2, 7, 10**6, 2**62, _Int(2), np.int64(3), True, 0, 2.0],
    "threads": [None, 1, 2, np.int64(2), _Int(1), 0, True],
    "step": [None, 0.01, _Float(0.01), np.float64(0.01), 1, 0.0, float("inf")],
    "max_step": [None, 0.01, _Float(0.01), np.float64(0.02), 1, 0.0, float("inf")],
}
PAIRS: list[Any] = [None, (0.1, 0.2), [0.1, -1], (1, 2), (np.float64(0.1), 0.2),
                    (np.int64(1), 2), (_Float(0.1), _Int(2)), np.array([0.1, 0.2]),
                    (True, 0.0), (2**53 + 1, 0), (float("nan"), 0.0), (0.1,), "ab",
                    (np.array(0.1), 0.2), range(2)]


def _sim_outcome(call: Any) -> tuple[Any, ...]:
    try:
        r = call()
    except rrplane.RrplaneError as e:
        return type(e).__name__, str(e)
    return ("ok", r.t.tolist(), r.method, r.accepted.tolist(), r.evaluations.tolist(),
            *(getattr(r, k).tobytes() for k in SERIES), *(getattr(r, k).shape for k in SERIES))


@settings(max_examples=300, deadline=None)
@given(platform=st.sampled_from(sorted(PLATFORMS)), arm=st.sampled_from(range(len(ARMS))),
       history=st.sampled_from(sorted(HISTORIES)), restored=st.booleans(),
       form=st.sampled_from(["exact", "read-only", "view", "big-endian", "int"]),
       nt=st.integers(2, 30), method=st.sampled_from([None, "rk4", "dopri5", "dop853"]),
       option=st.sampled_from(sorted(SIM_OPTIONS)), pick=st.integers(0, 10),
       q0=st.sampled_from(range(len(PAIRS))), dq0=st.sampled_from(range(len(PAIRS))))
def test_simulate_cross_product_small_is_general(platform: str, arm: int, history: str,
                                                 restored: bool, form: str, nt: int,
                                                 method: str | None, option: str, pick: int,
                                                 q0: int, dq0: int) -> None:
    """Over platforms x arms x the objects' histories x the times' forms x q0, dq0 of odd
    types x a solver option's forms: the public simulate gives the general path's bits (series,
    times, counts, shapes), or its exception and message."""
    values = SIM_OPTIONS[option]
    kw: dict[str, Any] = {"method": method, option: values[pick % len(values)]}
    if option == "step" and kw["step"] is not None:
        kw["method"] = "rk4"
    kw.update(q0=PAIRS[q0], dq0=PAIRS[dq0])
    objs = [ARMS[arm], PLATFORMS[platform]]
    rrplane.simulate(*objs, None, np.array([0.0, 0.1]))  # the originals' caches are filled
    a, p = (HISTORIES[history](o) for o in objs)
    if restored:
        p = _restored_platform(p)
    t = _times(form, nt) * 0.2
    listed = np.asarray(t, dtype=np.float64).tolist()
    fast = _sim_outcome(lambda: rrplane.simulate(a, p, None, t, **kw))
    general = _sim_outcome(lambda: rrplane.simulate(a, p, None, listed, **kw))
    assert fast == general
    if fast[0] == "ok":
        assert (len(fast[1]),) == fast[-1]  # the times, one per output


def test_small_calls_on_many_threads_beside_big_calls_are_the_general_path() -> None:
    """Three threads making small calls (inverse and simulate, several designs, caches filled
    concurrently on first use) while two others run big calls on the pool (GIL released, into
    their out= arrays): every small answer is the general path's, bitwise."""
    arms = [rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Arm(0.9, 0.7, 1.3, 0.6, c1=0.35)]
    plats = [PLATFORMS["rotating"], PLATFORMS["station"], PLATFORMS["spin-up"]]
    laws = [LAWS[0], LAWS[2]]
    times = [np.linspace(0.0, 1.0, k) for k in (1, 3, 50, INLINE)]
    st_ = np.linspace(0.0, 0.3, 20)
    cases = [(i, j, k, m) for i in range(2) for j in range(3) for k in range(2) for m in range(4)]
    ref = {c: _general(arms[c[0]], plats[c[1]], laws[c[2]], times[c[3]]) for c in cases}
    sref = {(i, j): rrplane.simulate(arms[i], plats[j], None, st_, q0=np.array([0.1, 0.2]))
            for i in range(2) for j in range(3)}
    # Fresh objects (equal to the referenced ones) so that their caches fill under contention.
    arms = [copy.copy(a) for a in arms]
    plats = [copy.copy(p) for p in plats]
    laws = [copy.copy(law) for law in laws]
    big_t = np.linspace(0.0, 1.0, 400_000)
    done = threading.Event()
    bad: list[Any] = []

    def small(seed: int) -> None:
        for n in range(1500):
            c = cases[(seed * 7919 + n * 104729) % len(cases)]
            r = rrplane.inverse_dynamics(arms[c[0]], plats[c[1]], laws[c[2]], times[c[3]])
            if not (np.array_equal(r.M1, ref[c].M1) and np.array_equal(r.M2, ref[c].M2)):
                bad.append(("inverse", c))
            i, j = c[0], c[1]
            s = rrplane.simulate(arms[i], plats[j], None, st_, q0=(0.1, 0.2))
            if not (np.array_equal(s.phi1, sref[i, j].phi1)
                    and np.array_equal(s.H, sref[i, j].H)):
                bad.append(("simulate", i, j))

    def big() -> None:
        m1, m2 = np.empty(big_t.size), np.empty(big_t.size)
        while not done.is_set():
            rrplane.inverse_dynamics(arms[1], plats[0], laws[0], big_t, out=(m1, m2), threads=2)

    bigs = [threading.Thread(target=big) for _ in range(2)]
    smalls = [threading.Thread(target=small, args=(s,)) for s in range(3)]
    for th in bigs + smalls:
        th.start()
    for th in smalls:
        th.join()
    done.set()
    for th in bigs:
        th.join()
    assert not bad, bad[:5]


@pytest.mark.parametrize("every", [2**63 - 1, 2**63, 2**63 + 5, 2**64 - 1])
def test_small_simulate_keeps_its_times_at_an_output_every_beyond_isize(every: int) -> None:
    """``output_every`` of 2**63 or more (a valid count up to 2**64 - 1) gives one output,
    ``t[:1]``, on both paths. The small path slices its times with the step cast to isize
    (``every as isize``, negative from 2**63 on): its ``t`` came back empty while its series
    held one sample."""
    a, p, t = ARMS[0], PLATFORMS["rotating"], np.linspace(0.0, 0.3, 5)
    fast = rrplane.simulate(a, p, None, t, q0=(0.1, 0.2), method="rk4", output_every=every)
    general = rrplane.simulate(a, p, None, t, q0=np.array([0.1, 0.2]), method="rk4",
                               output_every=every)
    assert general.t.shape == general.phi1.shape == (1,)
    _same_simulation(fast, general)


def _misaligned(n: int) -> np.ndarray:
    """A writeable, C-contiguous float64 array whose data is not 8-byte aligned."""
    a = np.frombuffer(bytearray(8 * n + 1), dtype=np.float64, offset=1, count=n)
    assert a.flags.c_contiguous and a.flags.writeable and not a.flags.aligned
    return a


@pytest.mark.parametrize("nt", [5, 5000])
def test_binding_entries_refuse_a_misaligned_out_as_a_parameter_error(nt: int) -> None:
    """A misaligned ``out=`` array handed to the binding's entries is the caller's mistake: a
    ParameterError naming ``out`` (as the Python layer's check says, "not aligned"), not an
    InternalError ("output array is not contiguous", the class of rrplane's own bugs)."""
    one = np.array([1.0])
    arm = dict(l1=one, l2=one, m1=one, m2=one)
    platform = dict(omega=one, omega_dot=0 * one, radius=0 * one, gravity_x=0 * one,
                    gravity_y=0 * one)
    law = dict(A1=one, A2=one, omega0=one)
    t = np.linspace(0.0, 1.0, nt)
    with pytest.raises(rrplane.ParameterError, match="out"):
        _core.inverse_dynamics((1, arm, platform, law, t), out=(_misaligned(nt), np.empty(nt)))
    initial = dict(phi1=one, phi2=one, dphi1=one, dphi2=one)
    with pytest.raises(rrplane.ParameterError, match="out"):
        _core.simulate(1, arm, platform, "zero", {}, initial, t,
                       out=[_misaligned(nt)] + [np.empty(nt) for _ in range(5)])
    # The public calls say so already (rrplane.dynamics._out).
    with pytest.raises(rrplane.ParameterError, match="aligned"):
        rrplane.inverse_dynamics(ARMS[0], PLATFORMS["rotating"], LAWS[0], t,
                                 out=(_misaligned(nt), np.empty(nt)))


@pytest.mark.parametrize("given", [np.array("harmonic"), np.array(["harmonic"]),
                                   np.array(["harmonic", "poly345"])], ids=["0-d", "1", "2"])
def test_a_point_to_point_law_keeps_its_own_profile(given: np.ndarray) -> None:
    """A PointToPoint built from an array of profile names holds its own read-only copy (one
    name as a str): the caller's later writes into that array change neither the law nor its
    torques. (It held the caller's array itself: after a write the law showed the new profile
    while its cached one-design columns, on both paths, still computed the old one.)"""
    arm, p, t = ARMS[1], PLATFORMS["general"], np.linspace(0.0, 1.0, 7)
    names = given.copy()
    law = rrplane.PointToPoint(0.8, 1.5, 1.0, profile=names)
    before = [rrplane.inverse_dynamics(arm, p, law, t) for _ in range(2)]  # caches filled
    shown = repr(law)
    names[...] = "poly345"
    assert repr(law) == shown
    fresh = rrplane.PointToPoint(0.8, 1.5, 1.0, profile=given)
    for r in (rrplane.inverse_dynamics(arm, p, law, t), _general(arm, p, law, t),
              rrplane.inverse_dynamics(arm, p, fresh, t), *before):
        np.testing.assert_array_equal(r.M1, before[0].M1)
        np.testing.assert_array_equal(r.M2, before[0].M2)
    if given.ndim == 0:
        assert law.profile == "harmonic" and type(law.profile) is str
    else:
        assert not law.profile.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            law.profile[0] = "poly345"

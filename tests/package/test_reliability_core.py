"""Reliability of the core and its binding (issue 10): no crash, no silent non-finite number,
no hang, and typed errors, each tried over many instances of its class.

Allocation failures run in a subprocess with an address-space limit; Ctrl-C runs in a
subprocess that receives SIGINT. Every other case runs in this process.
"""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from cli_runner import interruptible
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrplane as rp
from rrplane import (
    Arm,
    Cycloidal,
    IntegrationError,
    NonFiniteError,
    ParameterError,
    Platform,
    RrplaneError,
    ShapeError,
    _core,
)

T = np.linspace(0.0, 1.0, 11)
ARM = Arm(1.0, 0.8, 1.0, 0.5)
PLATFORM = Platform.rotating(1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
FEW = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def core_columns(n_designs: int = 1) -> tuple[dict, dict, dict]:
    """Valid core columns (every value shared by the designs)."""
    one = lambda v: np.array([float(v)])  # noqa: E731
    arm = {"l1": one(1.0), "l2": one(0.8), "m1": one(1.0), "m2": one(0.5)}
    platform = {"omega": one(1.0), "omega_dot": one(0.0), "radius": one(0.0),
                "gravity_x": one(0.0), "gravity_y": one(0.0)}
    motion = {"A1": one(1.0), "A2": one(2.0), "omega0": one(2 * math.pi)}
    return arm, platform, motion


def core_simulate(n: int, t: np.ndarray, **kw: object) -> dict:
    arm, platform, _ = core_columns()
    z = np.array([0.0])
    return _core.simulate(n, arm, platform, "zero", {}, {"phi1": z, "phi2": z, "dphi1": z,
                                                         "dphi2": z}, t, **kw)


def core_calls(t: np.ndarray, n: int = 1) -> dict[str, object]:
    """Every entry of rrplane._core that takes times, as a call on `t` for `n` designs."""
    arm, platform, motion = core_columns()
    return {
        "inverse_dynamics": lambda: _core.inverse_dynamics((n, arm, platform, motion, t)),
        "joint_states": lambda: _core.joint_states(n, motion, t),
        "reduce_inverse": lambda: _core.reduce_inverse((n, arm, platform, motion, t)),
        "simulate": lambda: core_simulate(n, t),
    }


def public_calls(t: np.ndarray) -> dict[str, object]:
    """Every public entry that takes times."""
    return {
        "inverse_dynamics": lambda: rp.inverse_dynamics(ARM, PLATFORM, LAW, t),
        "simulate": lambda: rp.simulate(ARM, PLATFORM, None, t),
        "states": lambda: LAW.states(t),
        "sweep": lambda: rp.sweep(ARM, PLATFORM, LAW, t, {"A1": [0.5, 1.0]}),
    }


def first_bad_time(t: np.ndarray) -> int:
    """Index of the first non-finite or non-increasing time (the independent restatement)."""
    for j, v in enumerate(t):
        if not math.isfinite(v) or (j > 0 and not v > t[j - 1]):
            return j
    return -1


def run_script(code: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


# --------------------------------------------------------------------------------------------
# 1. Crashes: memory, sizes, empty and mismatched inputs
# --------------------------------------------------------------------------------------------

MEMORY_SCRIPT = """
import json, resource
resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
import numpy as np
import rrplane as rp
from rrplane import _core
one = lambda v: np.array([float(v)])
arm = {"l1": one(1), "l2": one(1), "m1": one(1), "m2": one(1)}
platform = {"omega": one(1), "omega_dot": one(0), "radius": one(0), "gravity_x": one(0),
            "gravity_y": one(0)}
motion = {"A1": one(1), "A2": one(2), "omega0": one(6)}
z = one(0)
initial = {"phi1": z, "phi2": z, "dphi1": z, "dphi2": z}
t4 = np.linspace(0, 1, 4)
cases = {
    "issue": lambda: rp.inverse_dynamics(rp.Arm(1, 1, 1, np.linspace(1, 2, 10**5)),
                                         rp.Platform.rotating(1.0), rp.Cycloidal(1, 2, 6),
                                         np.linspace(0, 1, 10**5)),
    "inverse_terms": lambda: _core.inverse_dynamics((10**4, arm, platform, motion,
                                                     np.linspace(0, 1, 10**4)), frame="platform",
                                                    terms=True),
    "inverse_partial": lambda: _core.inverse_dynamics((10**4, arm, platform, motion,
                                                       np.linspace(0, 1, 2 * 10**4))),
    "reduce": lambda: _core.reduce_inverse((10**9, arm, platform, motion, t4)),
    "states": lambda: _core.joint_states(10**7, motion, np.linspace(0, 1, 1000)),
    "simulate": lambda: _core.simulate(10**5, arm, platform, "zero", {}, initial,
                                       np.linspace(0, 1, 10**4)),
    "overflow_inverse": lambda: _core.inverse_dynamics((2**62, arm, platform, motion, t4)),
    "overflow_states": lambda: _core.joint_states(2**62, motion, t4),
    "overflow_reduce": lambda: _core.reduce_inverse((2**62, arm, platform, motion, t4)),
    "overflow_simulate": lambda: _core.simulate(2**62, arm, platform, "zero", {}, initial, t4),
}
small = lambda: _core.inverse_dynamics((3, arm, platform, motion, t4))["M1"].tolist()
before = small()
out = {}
for name, call in cases.items():
    try:
        call()
        out[name] = ["ok", ""]
    except BaseException as e:
        out[name] = [type(e).__name__, str(e)]
out["after"] = small() == before
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def memory_results() -> dict:
    r = run_script(MEMORY_SCRIPT)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize(
    ("case", "bytes_asked"),
    [
        ("issue", 2 * 10**10 * 8),
        ("inverse_terms", 16 * 10**8 * 8),
        ("inverse_partial", 2 * 2 * 10**8 * 8),
        ("reduce", 9 * 10**9 * 8),
        ("states", 6 * 10**10 * 8),
        ("simulate", 6 * 10**9 * 8),
        ("overflow_inverse", None),
        ("overflow_states", None),
        ("overflow_reduce", None),
        ("overflow_simulate", None),
    ],
)
def test_outputs_that_cannot_be_allocated_raise_memory_error(
    memory_results: dict, case: str, bytes_asked: int | None
) -> None:
    """Under a 2 GiB address-space limit every oversized request is a MemoryError naming the
    bytes asked for (or saying the size overflows), and the process keeps working."""
    kind, msg = memory_results[case]
    assert kind == "MemoryError", (case, kind, msg)
    if bytes_asked is None:
        assert "more than the address space" in msg, msg
    else:
        assert f"{bytes_asked} bytes" in msg, msg
    assert memory_results["after"] is True


@pytest.mark.parametrize("nt", [0, 1, 2, 5])
def test_zero_designs_are_shape_errors(nt: int) -> None:
    t = np.linspace(0.0, 1.0, nt)
    for call in core_calls(t, n=0).values():
        with pytest.raises(ShapeError, match="batch has length 0, expected at least one design"):
            call()  # type: ignore[operator]


@FEW
@given(n=st.integers(2, 50), wrong=st.integers(2, 60), which=st.sampled_from(
    ["arm.l1", "platform.omega", "motion.A2"]))
def test_mismatched_column_lengths_are_shape_errors(n: int, wrong: int, which: str) -> None:
    if wrong == n:
        wrong += 1
    arm, platform, motion = core_columns()
    group, key = which.split(".")
    {"arm": arm, "platform": platform, "motion": motion}[group][key] = np.linspace(1, 2, wrong)
    with pytest.raises(ShapeError, match=key):
        _core.inverse_dynamics((n, arm, platform, motion, T))
    with pytest.raises(ShapeError, match=key):
        _core.reduce_inverse((n, arm, platform, motion, T))


def test_huge_n_of_shared_values_is_refused_at_once_not_looped() -> None:
    """n = 2**62 designs of shared values: the size overflows and is refused before any loop
    over the designs (validation visits one design when every value is shared)."""
    arm, platform, motion = core_columns()
    _core.validate(2**62, arm=arm, platform=platform, motion=motion)  # one visit, no loop
    with pytest.raises(MemoryError, match="address space"):
        _core.inverse_dynamics((2**62, arm, platform, motion, T))


# --------------------------------------------------------------------------------------------
# 2. Silent wrong numbers: one check of t, NaN peaks, non-finite results
# --------------------------------------------------------------------------------------------

def bad_times() -> st.SearchStrategy[np.ndarray]:
    """Times with at least one offender: a repeat, a decrease, NaN or an infinity."""
    base = st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=2, max_size=12, unique=True)

    def spoil(draw_list: list[float], how: str, where: int) -> np.ndarray:
        t = np.sort(np.array(draw_list))
        j = 1 + where % (t.size - 1)
        if how == "repeat":
            t[j] = t[j - 1]
        elif how == "decrease":
            t = t[::-1].copy()
        elif how == "shuffle":
            t[[j - 1, j]] = t[[j, j - 1]]
        else:
            t[j] = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}[how]
        return t

    return st.builds(spoil, base, st.sampled_from(["repeat", "decrease", "shuffle", "nan", "inf",
                                                    "-inf"]), st.integers(0, 100))


@FEW
@given(t=bad_times())
def test_every_core_entry_refuses_bad_times_naming_the_first_offender(t: np.ndarray) -> None:
    j = first_bad_time(t)
    assert j >= 0
    for name, call in core_calls(t).items():
        with pytest.raises(ParameterError) as info:
            call()
        assert f"(at index {j})" in str(info.value), (name, t, info.value)
        assert type(info.value) is not ValueError


@FEW
@given(t=bad_times())
def test_every_public_entry_refuses_bad_times(t: np.ndarray) -> None:
    for name, call in public_calls(t).items():
        with pytest.raises(ParameterError) as info:
            call()
        assert "t" in str(info.value), (name, info.value)


@pytest.mark.parametrize("entry", ["inverse_dynamics", "joint_states", "reduce_inverse",
                                   "simulate"])
def test_empty_times_are_refused_by_every_core_entry(entry: str) -> None:
    with pytest.raises(ShapeError, match="t has length 0"):
        core_calls(np.array([]))[entry]()


def test_reductions_need_two_samples_other_entries_one() -> None:
    one = np.array([0.25])
    arm, platform, motion = core_columns()
    with pytest.raises(ShapeError, match="at least 2 time samples"):
        _core.reduce_inverse((2, arm, platform, motion, one))
    for entry in ("inverse_dynamics", "joint_states", "simulate"):
        core_calls(one)[entry]()


def test_peaks_propagate_nan_and_each_design_reports_nonfinite() -> None:
    """Designs with omega = 1e200 have NaN/inf torques: their peaks are NaN (never a finite
    maximum of the other samples) and `nonfinite` is 1; the finite designs' peaks equal the
    maximum of their own series (computed by inverse_dynamics, compared with numpy)."""
    assert _core.REDUCTIONS[-1] == "nonfinite"
    assert _core.REDUCTIONS[:8] == ["M1_peak", "M2_peak", "M1_rms", "M2_rms", "P1_peak",
                                    "P2_peak", "work", "net_work"]
    omega = np.array([1.0, 1e200, 2.0, 1e200, -1.5])
    arm, platform, motion = core_columns()
    platform["omega"] = omega
    red = _core.reduce_inverse((omega.size, arm, platform, motion, T))
    np.testing.assert_array_equal(red["nonfinite"], [0.0, 1.0, 0.0, 1.0, 0.0])
    for b, w in enumerate(omega):
        if w == 1e200:
            # M1 at t = 0 is NaN for this rate (inf - inf): a NaN sample makes the peak NaN.
            assert math.isnan(red["M1_peak"][b])
            with pytest.raises(NonFiniteError, match="omega = 1e200"):
                rp.inverse_dynamics(ARM, Platform.rotating(w), LAW, T)
        else:
            r = rp.inverse_dynamics(Arm(1.0, 0.8, 1.0, 0.5), Platform.rotating(w), LAW, T)
            assert red["M1_peak"][b] == pytest.approx(np.max(np.abs(r.M1)), rel=1e-12)
            assert red["M2_peak"][b] == pytest.approx(np.max(np.abs(r.M2)), rel=1e-12)


@FEW
@given(b=st.integers(0, 7), omega=st.floats(1e160, 1e300))
def test_extreme_rate_in_a_batch_names_its_design(b: int, omega: float) -> None:
    w = np.ones(8)
    w[b] = omega
    with pytest.raises(NonFiniteError) as info:
        rp.inverse_dynamics(ARM, Platform.rotating(w), LAW, T)
    msg = str(info.value)
    assert f"for design {b} at sample" in msg and "omega =" in msg, msg
    assert isinstance(info.value, ParameterError)


@pytest.mark.filterwarnings("ignore::rrplane.UnitsWarning")  # huge amplitudes on purpose
@FEW
@given(a1=st.floats(1e160, 1e300), sign=st.sampled_from([1.0, -1.0]))
def test_extreme_amplitude_is_an_error_in_torques_and_flagged_in_sweeps(a1: float,
                                                                        sign: float) -> None:
    """|A1| >= 1e160: the rates' squares overflow in the torques (not in the states)."""
    law = Cycloidal(sign * a1, 2.0, 2 * math.pi)
    assert np.all(np.isfinite(law.states(T).dphi1))
    with pytest.raises(NonFiniteError, match="A1 ="):
        rp.inverse_dynamics(ARM, PLATFORM, law, T)
    ds = rp.sweep(ARM, PLATFORM, law, T, {"A2": [1.0, 2.0]})
    np.testing.assert_array_equal(ds["nonfinite"].values, [1.0, 1.0])


@pytest.mark.filterwarnings("ignore::rrplane.UnitsWarning")  # huge amplitudes on purpose
@FEW
@given(a1=st.floats(1e308, 1.7e308), sign=st.sampled_from([1.0, -1.0]))
def test_an_amplitude_whose_accelerations_overflow_is_an_error_in_states(a1: float,
                                                                          sign: float) -> None:
    """ddphi1 = A1 w0^2 / (2 pi) sin(w0 t) exceeds 1.8e308 at t = 0.1 for A1 >= 1e308 (the
    first non-finite value may come earlier: the law's products overflow already)."""
    with pytest.raises(NonFiniteError, match=r"for design 0 at sample \d+ .* A1 = -?1"):
        Cycloidal(sign * a1, 2.0, 2 * math.pi).states(T)


@FEW
@given(omega=st.floats(1e160, 1e300), method=st.sampled_from(["rk4", "dopri5"]))
def test_simulation_of_an_extreme_rate_is_an_error(omega: float, method: str) -> None:
    with pytest.raises(RrplaneError) as info:
        rp.simulate(ARM, Platform.rotating(omega), None, T, method=method)
    assert isinstance(info.value, (IntegrationError, NonFiniteError))
    assert "omega" in str(info.value)


@FEW
@given(reach=st.floats(1.0, 3.0), radius=st.floats(0.1, 1.0))
def test_an_arm_reaching_the_centre_of_the_central_field_is_refused(reach: float,
                                                                    radius: float) -> None:
    arm = Arm(0.5 * reach, 0.5 * reach, 1.0, 1.0)
    platform = Platform(0.0, radius * reach, (0.0, 0.0), central_mu=3.986e14)
    for call in (lambda: rp.inverse_dynamics(arm, platform, LAW, T),
                 lambda: rp.simulate(arm, platform, None, T),
                 lambda: rp.sweep(arm, platform, LAW, T, {"A1": [1.0, 2.0]})):
        with pytest.raises(ParameterError, match="reach"):
            call()


# --------------------------------------------------------------------------------------------
# 3. Hangs: the RK4 budget, Ctrl-C, bounded thread pools
# --------------------------------------------------------------------------------------------

def test_rk4_budget_counts_steps_exactly() -> None:
    """10 intervals of 0.1 with step 1e-3: 100 steps each, 1000 in all (by hand)."""
    r = rp.simulate(ARM, PLATFORM, None, T, method="rk4", step=1e-3, max_steps=1000)
    assert int(r.accepted) == 1000
    with pytest.raises(IntegrationError, match="more than max_steps = 999"):
        rp.simulate(ARM, PLATFORM, None, T, method="rk4", step=1e-3, max_steps=999)


RK4_SCRIPT = """
import json, time
import numpy as np
import rrplane as rp
arm, pl, t = rp.Arm(1, 0.8, 1, 0.5), rp.Platform.rotating(1.0), np.linspace(0, 1, 11)
out = []
for step in [1e-300, 5e-324, 1e-30, 1e-12]:
    for torque in [None, rp.Feedforward(rp.Cycloidal(1, 2, 6)),
                   rp.SampledTorque(t, np.zeros(11), np.zeros(11))]:
        t0 = time.monotonic()
        try:
            rp.simulate(arm, pl, torque, t, method="rk4", step=step)
            out.append(["ok", "", 0.0])
        except Exception as e:
            out.append([type(e).__name__, str(e), time.monotonic() - t0])
print(json.dumps(out))
"""


def test_rk4_with_a_tiny_step_fails_at_once_instead_of_running_forever() -> None:
    """Every tiny step, on the vector-lane path and the scalar path (sampled torques), is an
    IntegrationError saying the steps needed exceed max_steps (the subprocess is killed after
    a minute: the unbudgeted RK4 ran for years)."""
    r = run_script(RK4_SCRIPT, timeout=60)
    assert r.returncode == 0, r.stderr
    for kind, msg, _ in json.loads(r.stdout.strip().splitlines()[-1]):
        assert kind == "IntegrationError", msg
        assert "more than max_steps = 1000000" in msg, msg


SIGINT_SCRIPT = """
import sys, time
import numpy as np
import rrplane as rp
from rrplane import _core
one = lambda v: np.array([float(v)])
def call():
    kind = sys.argv[1]
    if kind == "reduce":
        arm = {"l1": one(1), "l2": one(1), "m1": one(1), "m2": one(1)}
        platform = {"omega": one(1), "omega_dot": one(0), "radius": one(0),
                    "gravity_x": one(0), "gravity_y": one(0)}
        motion = {"A1": one(1), "A2": one(2), "omega0": one(6)}
        _core.reduce_inverse((10**6, arm, platform, motion, np.linspace(0, 1, 20001)))
    elif kind == "dopri5":
        rp.simulate(rp.Arm(1, 1, 1, 1), rp.Platform(1.0, 0.5, (0.0, -9.81)), None,
                    np.array([0.0, 1e9]), q0=(0.3, 1.0), dq0=(1.0, -2.0), rtol=1e-13,
                    atol=1e-15, max_steps=_core.MAX_STEPS)
    elif kind == "rk4":
        rp.simulate(rp.Arm(1, 1, 1, 1), rp.Platform.rotating(1.0), None,
                    np.array([0.0, 10.0]), method="rk4", step=1e-8, max_steps=_core.MAX_STEPS)
    elif kind == "rk4_threads":
        rp.simulate(rp.Arm(1, 1, 1, np.linspace(1, 2, 16)), rp.Platform.rotating(1.0), None,
                    np.array([0.0, 10.0]), method="rk4", step=1e-8, max_steps=_core.MAX_STEPS,
                    threads=2)
print("ready", flush=True)
try:
    call()
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(3)
"""


@pytest.mark.parametrize("kind", ["reduce", "dopri5", "rk4", "rk4_threads"])
def test_ctrl_c_stops_a_long_computation_with_keyboard_interrupt(kind: str,
                                                                 tmp_path: Path) -> None:
    """Each computation would run for minutes or more; SIGINT after ~1 s must end it with
    KeyboardInterrupt within a couple of seconds (the process is killed after 10 s)."""
    script = tmp_path / "long.py"
    script.write_text(textwrap.dedent(SIGINT_SCRIPT))
    proc = subprocess.Popen([sys.executable, str(script), kind], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=interruptible)
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        assert proc.poll() is None, "finished before the signal: not a long computation"
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"{kind}: Ctrl-C did not stop the computation within 10 s")
    assert proc.returncode == 0 and out.strip() == "interrupted", (proc.returncode, out, err)


@pytest.mark.parametrize("threads", [0, -1, 257, 10**6, 10**30, True, 2.5, "4"])
def test_threads_out_of_bounds_are_parameter_errors(threads: object) -> None:
    arm, platform, motion = core_columns()
    assert _core.MAX_THREADS == 256
    for call in (lambda: _core.inverse_dynamics((1, arm, platform, motion, T), threads=threads),
                 lambda: _core.reduce_inverse((1, arm, platform, motion, T), threads=threads)):
        with pytest.raises(ParameterError, match="threads"):
            call()


def test_max_threads_is_accepted_and_gives_the_same_numbers() -> None:
    a = rp.inverse_dynamics(ARM, PLATFORM, LAW, T, threads=1)
    b = rp.inverse_dynamics(ARM, PLATFORM, LAW, T, threads=_core.MAX_THREADS)
    np.testing.assert_array_equal(a.M1, b.M1)


THREADS_SCRIPT = """
import json, time
import numpy as np
import rrplane as rp
def count():
    with open("/proc/self/status") as f:
        return int(next(l for l in f if l.startswith("Threads:")).split()[1])
arm, pl, law, t = rp.Arm(1, 1, 1, 1), rp.Platform.rotating(1.0), rp.Cycloidal(1, 2, 6), \\
    np.linspace(0, 1, 11)
rp.inverse_dynamics(arm, pl, law, t)          # the global pool
base = count()
for k in range(1, 41):
    rp.inverse_dynamics(arm, pl, law, t, threads=k)
deadline = time.monotonic() + 10
while count() > base + 37 + 38 + 39 + 40 and time.monotonic() < deadline:
    time.sleep(0.05)
print(json.dumps([base, count()]))
"""


def test_many_thread_counts_keep_only_a_few_pools_alive() -> None:
    """40 distinct thread counts leave at most the 4 most recent pools (37+38+39+40 threads);
    keeping every pool would leave 820."""
    r = run_script(THREADS_SCRIPT, timeout=60)
    assert r.returncode == 0, r.stderr
    base, final = json.loads(r.stdout.strip().splitlines()[-1])
    assert final <= base + 37 + 38 + 39 + 40, (base, final)


# --------------------------------------------------------------------------------------------
# 7. Binding errors are rrplane exceptions
# --------------------------------------------------------------------------------------------

def bad_core_calls() -> list[tuple[str, object]]:
    arm, platform, motion = core_columns()
    z = np.array([0.0])
    initial = {"phi1": z, "phi2": z, "dphi1": z, "dphi2": z}
    return [
        ("n negative", lambda: _core.inverse_dynamics((-1, arm, platform, motion, T))),
        ("n huge", lambda: _core.inverse_dynamics((10**30, arm, platform, motion, T))),
        ("n float", lambda: _core.joint_states(1.5, motion, T)),
        ("n bool", lambda: _core.joint_states(True, motion, T)),
        ("n str", lambda: _core.reduce_inverse(("3", arm, platform, motion, T))),
        ("n None", lambda: _core.validate(None, arm=arm)),
        ("dict is list", lambda: _core.inverse_dynamics((1, [], platform, motion, T))),
        ("value is list", lambda: _core.joint_states(1, {"A1": [1.0], "A2": z,
                                                         "omega0": z + 1}, T)),
        ("missing key", lambda: _core.joint_states(1, {"A1": z}, T)),
        ("t list", lambda: _core.joint_states(1, motion, [0.0, 1.0])),
        ("t 2-D", lambda: _core.joint_states(1, motion, np.zeros((2, 2)))),
        ("t int", lambda: _core.joint_states(1, motion, np.arange(3))),
        ("t strided", lambda: _core.joint_states(1, motion, np.linspace(0, 1, 10)[::2])),
        ("frame", lambda: _core.inverse_dynamics((1, arm, platform, motion, T), frame="x")),
        ("frame type", lambda: _core.inverse_dynamics((1, arm, platform, motion, T), frame=3)),
        ("terms type", lambda: _core.inverse_dynamics((1, arm, platform, motion, T),
                                                      terms="no")),
        ("kind", lambda: _core.simulate(1, arm, platform, "x", {}, initial, T)),
        ("method", lambda: _core.simulate(1, arm, platform, "zero", {}, initial, T,
                                          method="euler")),
        ("rtol str", lambda: _core.simulate(1, arm, platform, "zero", {}, initial, T,
                                            rtol="a")),
        ("max_steps float", lambda: _core.simulate(1, arm, platform, "zero", {}, initial, T,
                                                   max_steps=2.5)),
        ("max_steps zero", lambda: _core.simulate(1, arm, platform, "zero", {}, initial, T,
                                                  max_steps=0)),
        ("feedforward str", lambda: _core.simulate(1, arm, platform, "zero", {}, initial, T,
                                                   feedforward="no")),
        ("sampled mismatch", lambda: _core.simulate(1, arm, platform, "sampled",
                                                    {"t": T, "M1": T[:3], "M2": T}, initial,
                                                    T)),
        ("sampled empty", lambda: _core.simulate(1, arm, platform, "sampled",
                                                 {"t": T[:0], "M1": T[:0], "M2": T[:0]},
                                                 initial, T)),
        ("states short", lambda: _core.joint_states(2, {"phi1": T[:3], "phi2": T, "dphi1": T,
                                                        "dphi2": T, "ddphi1": T,
                                                        "ddphi2": T}, T)),
    ]


@pytest.mark.parametrize(("name", "call"), bad_core_calls(), ids=[c[0] for c in bad_core_calls()])
def test_core_argument_errors_are_rrplane_exceptions(name: str, call: object) -> None:
    with pytest.raises(RrplaneError) as info:
        call()  # type: ignore[operator]
    assert isinstance(info.value, ParameterError), (name, type(info.value))


@settings(max_examples=60, deadline=None)
@given(
    n=st.one_of(st.integers(-3, 40), st.integers(2**61, 2**70), st.floats(), st.booleans(),
                st.text(max_size=3), st.none()),
    t=st.one_of(
        st.lists(st.floats(), max_size=6).map(lambda v: np.array(v, dtype=np.float64)),
        st.just(np.linspace(0, 1, 5)), st.just([0.0, 1.0]), st.just(np.arange(4)),
        st.none(),
    ),
    drop=st.sampled_from([None, "l1", "omega", "A1"]),
    scale=st.sampled_from([1.0, -1.0, 0.0, math.nan, math.inf, 1e300]),
)
def test_fuzzed_core_calls_give_a_finite_result_or_an_rrplane_error(
    n: object, t: object, drop: str | None, scale: float
) -> None:
    """Whatever the arguments, each core entry returns finite arrays of the right size or
    raises an rrplane exception or MemoryError: never a panic, a bare ValueError/TypeError or
    a non-finite number."""
    arm, platform, motion = core_columns()
    for d in (arm, platform, motion):
        d.pop(drop, None)
    if "m2" in arm:
        arm["m2"] = arm["m2"] * scale
    for name, call in {
        "inverse": lambda: _core.inverse_dynamics((n, arm, platform, motion, t)),
        "states": lambda: _core.joint_states(n, motion, t),
        "reduce": lambda: _core.reduce_inverse((n, arm, platform, motion, t)),
    }.items():
        try:
            out = call()
        except (RrplaneError, MemoryError):
            continue
        if out is None:  # n None: the small path's step, given no model objects, declines
            assert n is None and name == "inverse"
            continue
        arrays = list(out.values()) if isinstance(out, dict) else list(out)
        for a in arrays:
            if name == "reduce":
                assert a.size == n
            else:
                assert a.size == n * len(t)  # type: ignore[arg-type]
                assert np.all(np.isfinite(a)), name


def test_exceptions_are_exported_and_typed() -> None:
    assert issubclass(NonFiniteError, ParameterError)
    assert issubclass(rp.InternalError, RrplaneError)
    assert not issubclass(rp.InternalError, ValueError)


@pytest.mark.parametrize("method, options", [
    ("dopri5", {"max_step": 1e-15}), ("dopri5", {"max_step": 1e-9, "max_steps": 10**9}),
    ("rk4", {"step": 1e-15}), ("rk4", {"step": 1e-9, "max_steps": 10**9}),
])
def test_a_step_cap_beyond_the_budget_fails_at_once(method: str, options: dict) -> None:
    """Both integrators refuse, before stepping, a step cap needing more steps than the budget
    (10 s at 1e-9 is 1e10 steps, above the largest budget, MAX_STEPS = 1e9)."""
    with pytest.raises(IntegrationError, match="max_steps"):
        rp.simulate(Arm(1, 1, 1, 1), rp.Platform.rotating(1.0), None, np.array([0.0, 10.0]),
                    method=method, **options)


@pytest.mark.parametrize("max_steps", [0, _core.MAX_STEPS + 1, 10**18])
def test_the_step_budget_is_bounded(max_steps: int) -> None:
    with pytest.raises(ParameterError, match=f"max_steps = {max_steps}"):
        rp.simulate(Arm(1, 1, 1, 1), rp.Platform.fixed(), None, np.array([0.0, 1.0]),
                    max_steps=max_steps)

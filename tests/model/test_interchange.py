"""The arm in other tools: ``Arm.to_urdf``, ``Arm.to_mjcf`` and ``Arm.from_urdf``.

Checks:

* Pinocchio (``buildModelFromXML`` of ``to_urdf``, its gravity set to the platform's in-plane
  field, ``rnea``) gives rrplane's fixed-platform joint torques ``M1``, ``M2`` at 200 random
  states of each of 4 random arms per case (default and explicit centres and inertias, with
  and without payload), to ``1e-10`` of the case's largest ``|M|`` (PIN_REL_TOL);
* MuJoCo (``MjModel.from_xml_string`` of ``to_mjcf(platform=...)``, ``mj_inverse``,
  ``qfrc_inverse``) the same, and with drive trains whose rotors become armature and bar
  inertia (docs/theory.md §15, the mapping of rrplane.model.interchange); the model has no
  contact, no joint damping and the RK4 integrator, so ``qfrc_inverse`` is the rigid-body
  torque only;
* ``Arm.from_urdf(arm.to_urdf())`` gives every parameter back exactly (floats by repr), from
  text and from a file; URDF written by hand in the same structure reads;
* every refusal, by its message.

Measured: Pinocchio 4.2e-16, MuJoCo 6.2e-16 (with drives 5.2e-16) of the
largest torque; ``pytest -s`` prints them.

Reference: Pinocchio's RNEA and MuJoCo's inverse dynamics (independent rigid-body codes) on the
exported text; rrplane's inverse dynamics on explicit joint states.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import rrplane
from oracles.constants import PIN_REL_TOL
from oracles.samples import max_rel, random_states
from rrplane import Arm, Drive, ParameterError, Platform
from rrplane.model.arm import resolved

N_ARMS = 4
N_STATES = 200
REL_TOL = PIN_REL_TOL
NAMES = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
#: The arm kinds: (explicit centres and inertias, a payload).
KINDS = {"homogeneous": (False, False), "homogeneous+payload": (False, True),
         "general": (True, False), "general+payload": (True, True)}


def random_arm(rng: np.random.Generator, explicit: bool, payload: bool,
               drives: bool = False) -> Arm:
    """A random arm; with ``drives`` rotors whose share keeps OA's izz positive."""
    l1, l2 = rng.uniform(0.3, 2.0, 2)
    m1, m2 = rng.uniform(0.5, 5.0, 2)
    kw: dict[str, Any] = {}
    if explicit:
        kw = dict(c1=rng.uniform(0.1, 1.0) * l1, c2=rng.uniform(0.1, 1.0) * l2,
                  J1=rng.uniform(0.02, 0.3) * m1 * l1**2, J2=rng.uniform(0.02, 0.3) * m2 * l2**2)
    if payload:
        kw["payload"] = rng.uniform(0.1, 3.0)
    if drives:
        n1, n2 = rng.uniform(10.0, 120.0), rng.uniform(1.0, 60.0)
        j1 = kw.get("J1", m1 * l1**2 / 12)
        kw["drives"] = (Drive(gear=n1, rotor_inertia=rng.uniform(1e-6, 1e-4)),
                        Drive(gear=n2, rotor_inertia=rng.uniform(0.05, 0.5) * j1 / n2))
    return Arm(l1, l2, m1, m2, **kw)


def rrplane_torques(arm: Arm, gravity: tuple[float, float],
                    states: rrplane.JointStates) -> np.ndarray:
    t = np.arange(states.phi1.size, dtype=float)
    r = rrplane.inverse_dynamics(arm, Platform(gravity=gravity), states, t)
    return np.stack([r.M1, r.M2], axis=-1)


def joint_coordinates(s: rrplane.JointStates) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, q', q'') of shape (n, 2): q1 = phi1, q2 = phi2 - phi1."""
    def q(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.stack([a, b - a], axis=-1)
    return q(s.phi1, s.phi2), q(s.dphi1, s.dphi2), q(s.ddphi1, s.ddphi2)


def pinocchio_torques(urdf: str, gravity: tuple[float, float],
                      states: rrplane.JointStates) -> np.ndarray:
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromXML(urdf)
    assert (model.nq, model.nv) == (4, 2)  # continuous joints: (cos q, sin q) each
    model.gravity = pin.Motion(np.array([gravity[0], gravity[1], 0.0, 0.0, 0.0, 0.0]))
    data = model.createData()
    q, v, a = joint_coordinates(states)
    cs = np.stack([np.cos(q[:, 0]), np.sin(q[:, 0]), np.cos(q[:, 1]), np.sin(q[:, 1])], -1)
    return np.array([pin.rnea(model, data, cs[k], v[k], a[k]) for k in range(len(q))])


def mujoco_torques(mjcf: str, states: rrplane.JointStates) -> np.ndarray:
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_string(mjcf)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert not np.any(model.dof_damping) and not np.any(model.dof_frictionloss)
    assert not np.any(model.geom_contype) and not np.any(model.geom_conaffinity)
    data = mujoco.MjData(model)
    q, v, a = joint_coordinates(states)
    out = np.empty_like(q)
    for k in range(len(q)):
        data.qpos[:], data.qvel[:], data.qacc[:] = q[k], v[k], a[k]
        mujoco.mj_inverse(model, data)
        assert data.ncon == 0
        out[k] = data.qfrc_inverse
    return out


def case(seed: int, explicit: bool, payload: bool, drives: bool = False
         ) -> list[tuple[Arm, tuple[float, float], rrplane.JointStates]]:
    rng = np.random.default_rng(seed)
    return [(random_arm(rng, explicit, payload, drives), tuple(rng.uniform(-10.0, 10.0, 2)),
             random_states(rng, N_STATES)) for _ in range(N_ARMS)]


# ------------------------------------------------------------------------------------------------
# Pinocchio and MuJoCo give rrplane's torques.
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
def test_pinocchio_on_the_urdf_gives_rrplanes_torques(kind: str) -> None:
    worst = 0.0
    for arm, g, states in case(28, *KINDS[kind]):
        worst = max(worst, max_rel(pinocchio_torques(arm.to_urdf(), g, states),
                                   rrplane_torques(arm, g, states)))
    print(f"Pinocchio {kind}: {worst:.1e} of the largest |M|")
    assert worst <= REL_TOL


@pytest.mark.parametrize("drives", [False, True], ids=["no drives", "drives"])
@pytest.mark.parametrize("kind", KINDS)
def test_mujoco_on_the_mjcf_gives_rrplanes_torques(kind: str, drives: bool) -> None:
    worst = 0.0
    for arm, g, states in case(5, *KINDS[kind], drives=drives):
        mjcf = arm.to_mjcf(platform=Platform(gravity=g))
        worst = max(worst, max_rel(mujoco_torques(mjcf, states), rrplane_torques(arm, g, states)))
    print(f"MuJoCo {kind}, {'with' if drives else 'no'} drives: {worst:.1e} of the largest |M|")
    assert worst <= REL_TOL


def test_the_rotors_matter_in_the_mujoco_comparison() -> None:
    """The drives' case is not passing by the rotors being negligible: without the armature
    mapping (the same arm's MJCF without drives) MuJoCo misses them by far more."""
    arm, g, states = case(5, True, False, drives=True)[0]
    bare = dataclasses.replace(arm, drives=None).to_mjcf(platform=Platform(gravity=g))
    assert max_rel(mujoco_torques(bare, states), rrplane_torques(arm, g, states)) > 1e-3


def test_drives_with_gears_and_limits_only_change_nothing() -> None:
    ideal = Drive(gear=30.0, torque_max=5.0, speed_max=300.0)
    arm = Arm(1.0, 0.8, 2.0, 1.0, drives=(ideal, ideal))
    assert arm.to_mjcf() == Arm(1.0, 0.8, 2.0, 1.0).to_mjcf()


def test_the_armature_mapping_written() -> None:
    jr1, n1, jr2, n2, j1, j2 = 2e-5, 100.0, 1e-5, 50.0, 0.3, 0.08
    arm = Arm(1.2, 0.8, 2.0, 1.5, J1=j1, J2=j2, drives=(Drive(gear=n1, rotor_inertia=jr1),
                                                         Drive(gear=n2, rotor_inertia=jr2)))
    text = arm.to_mjcf()
    assert f'armature="{jr1 * n1 * n1 + jr2 * (1.0 - n2)!r}"' in text
    assert f'armature="{jr2 * n2 * (n2 - 1.0)!r}"' in text
    izz2 = j2 + jr2 * n2
    assert f'diaginertia="{j1 / 2!r} {j1 / 2!r} {j1!r}"' in text
    assert f'diaginertia="{izz2 / 2!r} {izz2 / 2!r} {izz2!r}"' in text
    # Rotor 2's share of joint O above rotor 1's: the shortfall comes off OA's izz.
    jr1 = 1e-9
    arm = dataclasses.replace(arm, drives=(Drive(gear=n1, rotor_inertia=jr1),
                                           Drive(gear=n2, rotor_inertia=jr2)))
    text = arm.to_mjcf()
    izz1 = j1 + jr1 * n1 * n1 + jr2 * (1.0 - n2)
    assert 'armature="0.0"' in text
    assert f'diaginertia="{izz1 / 2!r} {izz1 / 2!r} {izz1!r}"' in text


def test_gravity_of_a_platform_at_rest() -> None:
    arm = Arm(1.0, 1.0, 1.0, 1.0)
    assert '<option gravity="0.0 0.0 0.0"' in arm.to_mjcf()
    assert '<option gravity="0.0 0.0 0.0"' in arm.to_mjcf(platform=Platform.fixed())
    assert '<option gravity="0.25 -9.81 0.0"' in arm.to_mjcf(platform=Platform(gravity=(0.25,
                                                                                       -9.81)))
    assert '<option gravity="0.0 0.0 0.0"' in arm.to_mjcf(platform=Platform.rotating(0.0))


# ------------------------------------------------------------------------------------------------
# Round trips and files.
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
def test_from_urdf_gives_every_parameter_back(kind: str) -> None:
    rng = np.random.default_rng(7)
    for _ in range(20):
        arm = random_arm(rng, *KINDS[kind])
        back = Arm.from_urdf(arm.to_urdf())
        assert back.drives is None
        for k in NAMES:
            # exact: floats are written by repr (the brief's bound is 1e-15 relative)
            assert float(resolved(back)[k]) == float(resolved(arm)[k]), k


def test_files_are_written_and_read(tmp_path: Path) -> None:
    arm = Arm(1.1, 0.7, 1.5, 0.9, c1=0.4, J2=0.03, payload=0.2)
    urdf, mjcf = tmp_path / "arm.urdf", tmp_path / "arm.xml"
    text = arm.to_urdf(urdf, name="my_arm")
    assert urdf.read_text() == text and '<robot name="my_arm">' in text
    for source in (urdf, str(urdf)):
        back = resolved(Arm.from_urdf(source))
        assert all(float(back[k]) == float(v) for k, v in resolved(arm).items())
    assert arm.to_mjcf(mjcf) == mjcf.read_text()
    mujoco = pytest.importorskip("mujoco")
    assert mujoco.MjModel.from_xml_path(str(mjcf)).nv == 2
    assert not list(tmp_path.glob(".*"))  # no temporary file left beside them


def test_a_hand_written_urdf_of_the_same_structure_reads() -> None:
    """Other names, revolute joints with limits, no rpy, a tip link without inertial, a root
    link with a mass (fixed: not seen)."""
    text = """<robot name="two_link">
      <link name="base"><inertial><mass value="10"/><inertia izz="1"/></inertial></link>
      <link name="upper"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
        <inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0.01"/></inertial></link>
      <link name="fore"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
        <inertia izz="0.05"/></inertial></link>
      <link name="hand"/>
      <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
        <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
      <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
        <origin xyz="0.6 0 0"/><axis xyz="0 0 1"/></joint>
      <joint name="wrist" type="fixed"><parent link="fore"/><child link="hand"/>
        <origin xyz="0.5 0 0"/></joint>
    </robot>"""
    v = resolved(Arm.from_urdf(text))
    assert {k: float(x) for k, x in v.items()} == dict(
        l1=0.6, l2=0.5, m1=2.0, m2=1.0, c1=0.3, c2=0.2, J1=0.25, J2=0.05, payload=0.0)


def test_the_suggested_way_to_drop_the_drives() -> None:
    arm = Arm(1.0, 1.0, 1.0, 1.0, payload=0.5, drives=(Drive(gear=10.0), Drive()))
    assert Arm.from_urdf(dataclasses.replace(arm, drives=None).to_urdf()).payload == 0.5


# ------------------------------------------------------------------------------------------------
# Refusals.
# ------------------------------------------------------------------------------------------------

ARM = Arm(1.0, 0.8, 2.0, 1.0, c1=0.4, J1=0.1)


@pytest.mark.parametrize("export", ["to_urdf", "to_mjcf"])
def test_a_batch_is_refused_naming_its_shape(export: str) -> None:
    with pytest.raises(ParameterError, match=r"arm: .* one design.* batch of shape \(3,\)"):
        getattr(Arm([1.0, 1.1, 1.2], 1.0, 1.0, 1.0), export)()
    with pytest.raises(ParameterError, match=r"name = '': expected a non-empty string"):
        getattr(ARM, export)(name="")


def test_a_batch_of_one_is_one_design() -> None:
    assert Arm([1.0], 1.0, 1.0, 1.0).to_urdf() == Arm(1.0, 1.0, 1.0, 1.0).to_urdf()


def test_urdf_refuses_drives() -> None:
    arm = dataclasses.replace(ARM, drives=(Drive(gear=50.0, rotor_inertia=1e-5), Drive()))
    with pytest.raises(ParameterError, match=r"drives: URDF has no rotor inertia .*"
                       r"dataclasses.replace\(arm, drives=None\).* Arm.to_mjcf"):
        arm.to_urdf()


@pytest.mark.parametrize(("drive", "match"), [
    (dict(viscous=0.01), r"viscous1 = 0.01: rrplane's drive friction acts at the motor"),
    (dict(coulomb=0.2), r"coulomb1 = 0.2: .*no exact counterpart"),
    (dict(efficiency=0.9), r"efficiency1 = 0.9: a gearbox's efficiency acts on the motor-side"),
])
def test_mjcf_refuses_motor_side_friction_and_efficiency(drive: dict, match: str) -> None:
    arm = dataclasses.replace(ARM, drives=(Drive(gear=10.0, **drive), Drive()))
    with pytest.raises(ParameterError, match=match):
        arm.to_mjcf()


def test_mjcf_refuses_what_armature_cannot_hold() -> None:
    slow = dataclasses.replace(ARM, drives=(Drive(), Drive(gear=0.5, rotor_inertia=1e-3)))
    with pytest.raises(ParameterError, match=r"gear2 = 0.5: .*armature .* would be negative"):
        slow.to_mjcf()
    big = dataclasses.replace(ARM, drives=(Drive(), Drive(gear=100.0, rotor_inertia=0.01)))
    with pytest.raises(ParameterError, match=r"rotor_inertia2 = 0.01: the rotors' share of "
                       r"joint O, .* is negative, and bar OA's izz would be J1 plus it = -0.89"):
        big.to_mjcf()
    with pytest.raises(ParameterError, match=r"J1 = 0.0: MuJoCo refuses a moving body"):
        Arm(1.0, 1.0, 1.0, 1.0, J1=0.0).to_mjcf()
    batch = dataclasses.replace(ARM, drives=(Drive(gear=[10.0, 20.0]), Drive()))
    with pytest.raises(ParameterError, match=r"drives\[0\]: .*batch of shape \(2,\)"):
        batch.to_mjcf()


@pytest.mark.parametrize(("platform", "match"), [
    (Platform.rotating(1.0), r"platform omega = 1.0: to_mjcf writes a platform at rest"),
    (Platform(omega_dot=0.5), r"platform omega_dot = 0.5: .*does not turn"),
    (Platform(radius=7e6, central_mu=3.986e14), r"central_mu = .*gravity is uniform"),
    (Platform.free(2.0), r"platform kind 'free'"),
    (Platform(gravity=([0.0, 1.0], 0.0)), r"platform: .*batch of shape \(2,\)"),
    ("fixed", r"platform = 'fixed': expected an rrplane.Platform or None"),
])
def test_mjcf_refuses_a_platform_not_at_rest(platform: Any, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        ARM.to_mjcf(platform=platform)


URDF = ARM.to_urdf()


def edited(old: str, new: str, count: int = 1) -> str:
    assert URDF.count(old) >= count
    return URDF.replace(old, new, count)


JOINT_A = '<joint name="A" type="continuous">'
TIP = '<origin xyz="0.8 0.0 0.0" rpy="0 0 0" />'
THIRD = """<link name="C" /><joint name="C" type="continuous"><parent link="B" />
  <child link="C" /><axis xyz="0 0 1" /></joint></robot>"""


@pytest.mark.parametrize(("text", "match"), [
    (edited(JOINT_A, '<joint name="A" type="prismatic">'),
     r"URDF text: joint 'A' is of type 'prismatic'; rrplane reads a planar chain"),
    (edited("</robot>", THIRD),
     r"found 3 moving joint\(s\) \('O', 'A', 'C'\) and 1 fixed"),
    (edited('<origin xyz="1.0 0.0 0.0"', '<origin xyz="1.0 0.25 0.0"'),
     r"joint 'A' is at \(1, 0.25, 0\), off the x axis; the second joint is on bar 1's x axis"),
    (edited('<origin xyz="0.0 0.0 0.0" rpy="0 0 0" />\n    <axis',
            '<origin xyz="0.0 0.0 0.1" rpy="0 0 0" />\n    <axis'),
     r"joint 'O' is at \(0, 0, 0.1\); the first joint is at the origin"),
    (edited('<axis xyz="0 0 1" />', '<axis xyz="0 0.1 1" />', 2),
     r"joint 'O' has axis \(0, 0.1, 1\); rrplane's joints turn about \+z"),
    (edited('<axis xyz="0 0 1" />', '<axis xyz="0 0 -1" />'), r"joint 'O' has axis \(0, 0, -1\)"),
    (edited('<axis xyz="0 0 1" />', ""), r"axis \(1, 0, 0\) \(none given: URDF's default\)"),
    (edited('<origin xyz="1.0 0.0 0.0" rpy="0 0 0"', '<origin xyz="1.0 0.0 0.0" rpy="0 0 0.1"'),
     r"joint 'A' has origin rpy = \(0, 0, 0.1\); .*with no rotation"),
    (edited('<origin xyz="0.4 0.0 0.0"', '<origin xyz="0.4 0.05 0.0"'),
     r"link 'OA''s centre of mass is at \(0.4, 0.05, 0\), off the x axis"),
    (edited('<joint name="tip" type="fixed">', '<joint name="tip" type="continuous">'),
     r"found 3 moving joint"),
    (URDF[:URDF.index('  <joint name="tip"')] + "</robot>\n",
     r"found 2 moving joint\(s\) \('O', 'A'\) and 0 fixed"),
    (edited(TIP, '<origin xyz="0.8 0.1 0.0" rpy="0 0 0" />'),
     r"the tip joint 'tip' is at \(0.8, 0.1, 0\), off the x axis"),
    (edited('<mass value="0.0" />', '<mass value="0.5" />').replace(
        '<origin xyz="0.0 0.0 0.0" rpy="0 0 0" />\n      <mass value="0.5"',
        '<origin xyz="0.1 0.0 0.0" rpy="0 0 0" />\n      <mass value="0.5"'),
     r"link 'B', the tip, has its mass at x = 0.1"),
    (edited("</joint>", '<dynamics damping="0.1" /></joint>'),
     r"joint 'O' has damping = 0.1; rrplane's arm has no joint friction"),
    (edited('<link name="OA">', '<link name="OA_"></link><link name="OA">'),
     r"found 2 links that are no joint's child \('platform', 'OA_'\)"),
    (edited('<mass value="2.0" />', '<mass value="-2.0" />'),
     r"URDF text: m1 = -2: must be positive.* \(read from links 'OA', 'AB', 'B'\)"),
    (edited('<mass value="2.0" />', '<mass value="two" />'),
     r"link 'OA' mass: value = 'two' is not a finite number"),
    ("<robot><link", r"URDF text: not well-formed XML"),
    ("<sdf version='1.6'/>", r"the root element is <sdf>, not <robot>"),
])
def test_from_urdf_refuses_anything_else(text: str, match: str) -> None:
    with pytest.raises(ParameterError, match=match):
        Arm.from_urdf(text)


def test_from_urdf_refuses_a_link_without_inertial_and_names_the_file(tmp_path: Path) -> None:
    start = URDF.index('<link name="AB">')
    stop = URDF.index("</link>", start) + len("</link>")
    path = tmp_path / "bare.urdf"
    path.write_text(URDF[:start] + '<link name="AB" />' + URDF[stop:])
    with pytest.raises(ParameterError, match=r"URDF file '.*bare.urdf': link 'AB' has no "
                       r"<inertial>"):
        Arm.from_urdf(path)
    with pytest.raises(ParameterError, match=r"text_or_path = 3: expected URDF text"):
        Arm.from_urdf(3)  # type: ignore[arg-type]
    with pytest.raises(FileNotFoundError):
        Arm.from_urdf(tmp_path / "missing.urdf")
    assert math.isfinite(float(Arm.from_urdf(URDF).l1))

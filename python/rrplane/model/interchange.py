"""Interchange: the arm as URDF and MJCF text, and a URDF's planar two-revolute chain read back.

Both formats describe the same bodies (docs/theory.md §2-§3, §15): joint ``O`` revolute about
+z at the origin, joint ``A`` revolute about +z at ``(l1, 0, 0)`` in bar OA's frame, each bar's
centre of mass at ``(c, 0, 0)`` in its own frame with ``izz = J`` and ``ixx = iyy = J/2`` (the
inertia of a lamina in the xy plane, so a physically valid 3-D inertia; motion about z sees
``izz`` only), and a body ``B`` fixed at ``(l2, 0, 0)`` on bar AB carrying the payload as a
point mass (mass 0 without one). The joint coordinates are rrplane's ``q1 = phi1``,
``q2 = phi2 - phi1``, so the joint torques of either format are ``M1``, ``M2``.

Floats are written with ``repr``, so every parameter reads back exactly.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from .._io import write_text
from ..errors import ParameterError

__all__ = ["from_urdf", "to_mjcf", "to_urdf"]

#: What :func:`from_urdf` builds (an :class:`rrplane.Arm` or a subclass).
T = TypeVar("T")
#: An arm's parameters with the defaults filled in (``rrplane.model.arm.resolved``).
Values = Mapping[str, ArrayLike]

#: MuJoCo refuses a moving body whose mass or any principal inertia is not above its mjMINVAL.
MJ_MINVAL = 1e-15
#: The joints' names (their hinges), the bodies' (the bars and the tip), in both formats.
JOINTS = ("O", "A")
BODIES = ("OA", "AB", "B")
_BASE = "platform"
_TIP_JOINT = "tip"


def _f(x: float) -> str:
    """A float as text that reads back to the same float."""
    return repr(float(x))


def _vec(*xs: float) -> str:
    return " ".join(_f(x) for x in xs)


def _one(params: Values, what: str, owner: str) -> dict[str, float]:
    """One design's values as floats; ParameterError naming the batch shape otherwise."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    if math.prod(shape) != 1:
        raise ParameterError(f"{owner}: {what} describes one design, and this {owner} is a batch "
                             f"of shape {shape}; export one design at a time", name=owner,
                             value=shape)
    return {k: float(np.asarray(v, dtype=float).reshape(-1)[0]) for k, v in params.items()}


def _name(name: object) -> str:
    if not isinstance(name, str) or not name.strip():
        raise ParameterError(f"name = {name!r}: expected a non-empty string", name="name",
                             value=name)
    return name


def _text(root: ET.Element, path: str | os.PathLike[str] | None, declaration: bool) -> str:
    ET.indent(root)
    text = ET.tostring(root, encoding="unicode") + "\n"
    if declaration:
        text = '<?xml version="1.0"?>\n' + text
    if path is not None:
        write_text(path, text)
    return text


# ------------------------------------------------------------------------------------------------
# URDF
# ------------------------------------------------------------------------------------------------

_URDF_NOTE = (" rrplane arm. Joints O and A turn about +z; their coordinates are q1 = phi1 and "
              "q2 = phi2 - phi1, their torques M1 and M2. Each bar's inertial is its centre of "
              "mass with izz = J about it and ixx = iyy = J/2 (a lamina in the xy plane; planar "
              "motion sees izz only). Link B, fixed at the tip, is the payload. URDF has no "
              "gravity: set the platform's in-plane field (gx, gy, 0) in the tool. ")


def _urdf_link(robot: ET.Element, name: str, mass: float, c: float, izz: float) -> None:
    link = ET.SubElement(robot, "link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(c, 0.0, 0.0), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_f(mass))
    ET.SubElement(inertial, "inertia", ixx=_f(izz / 2), ixy="0", ixz="0", iyy=_f(izz / 2),
                  iyz="0", izz=_f(izz))


def _urdf_joint(robot: ET.Element, name: str, kind: str, parent: str, child: str,
                x: float) -> None:
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_vec(x, 0.0, 0.0), rpy="0 0 0")
    if kind != "fixed":
        ET.SubElement(joint, "axis", xyz="0 0 1")


def to_urdf(values: Values, drives: Any = None, path: str | os.PathLike[str] | None = None, *,
            name: str = "rrplane_arm") -> str:
    """The arm of ``values`` as URDF text (:meth:`rrplane.Arm.to_urdf`), also written to
    ``path``; ``drives`` (the arm's pair, or None) are refused."""
    v = _one(values, "a URDF", "arm")
    name = _name(name)
    if drives is not None:
        raise ParameterError(
            "drives: URDF has no rotor inertia (no armature) and no gearbox, so the arm's drive "
            "trains cannot be written and would be lost; export the arm without them "
            "(dataclasses.replace(arm, drives=None): joint torques without the rotors) or use "
            "Arm.to_mjcf, which writes the rotors as joint armature", name="drives",
            value=drives)
    robot = ET.Element("robot", name=name)
    robot.append(ET.Comment(_URDF_NOTE))
    ET.SubElement(robot, "link", name=_BASE)
    _urdf_link(robot, "OA", v["m1"], v["c1"], v["J1"])
    _urdf_link(robot, "AB", v["m2"], v["c2"], v["J2"])
    _urdf_link(robot, "B", v["payload"], 0.0, 0.0)
    _urdf_joint(robot, "O", "continuous", _BASE, "OA", 0.0)
    _urdf_joint(robot, "A", "continuous", "OA", "AB", v["l1"])
    _urdf_joint(robot, _TIP_JOINT, "fixed", "AB", "B", v["l2"])
    return _text(robot, path, declaration=True)


# ------------------------------------------------------------------------------------------------
# MJCF
# ------------------------------------------------------------------------------------------------

_MJCF_NOTE = (" rrplane arm. Hinges O and A turn about +z; their coordinates are q1 = phi1 and "
              "q2 = phi2 - phi1, their torques M1 and M2 (qfrc_inverse). Each bar's inertial is "
              "its centre of mass with izz = J (plus the rotors' share) and ixx = iyy = izz/2. "
              "The rotors of the drives are armature Jr1 n1^2 + Jr2 (1 - n2) on O and "
              "Jr2 n2 (n2 - 1) on A, with Jr2 n2 added to AB's izz (a negative armature of O is "
              "taken from OA's izz): exact on a platform at rest. Body B, fixed at the tip, is "
              "the payload. The geoms are for display only (no contact, no mass). ")


def _gravity(platform: Any) -> tuple[float, float]:
    """The in-plane gravity of a platform at rest (None: none)."""
    if platform is None:
        return 0.0, 0.0
    from .platform import Platform  # noqa: PLC0415

    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform or None",
                             name="platform", value=platform)
    p = _one(platform.params(), "an MJCF model", "platform")
    if platform.kind == "free":
        raise ParameterError("platform kind 'free': its rate is a state the arm drives, and an "
                             "MJCF world does not turn; give a platform at rest, "
                             "Platform.fixed() or Platform(gravity=(gx, gy))", name="platform",
                             value=platform.kind)
    why = {"omega": "an MJCF world does not turn", "omega_dot": "an MJCF world does not turn",
           "central_mu": "MJCF's gravity is uniform"}
    for key, reason in why.items():
        if p[key] != 0.0:
            raise ParameterError(
                f"platform {key} = {p[key]!r}: to_mjcf writes a platform at rest (its in-plane "
                f"gravity as <option gravity>), and {reason}; give Platform.fixed() or "
                "Platform(gravity=(gx, gy))", name=key, value=p[key])
    return p["gravity_x"], p["gravity_y"]


def _rotors(drives: Any, v: dict[str, float]) -> tuple[float, float, float, float]:
    """The armatures of joints O and A and the izz of bars OA and AB with the drives' rotors.

    The rotors' kinetic energy on a platform at rest (docs/theory.md §15.1),
    ``Jr1 (n1 q1')^2 / 2 + Jr2 (q1' + n2 q2')^2 / 2``, is term for term
    ``(Jr1 n1^2 + Jr2 (1 - n2)) q1'^2 / 2`` (armature of O)
    ``+ Jr2 n2 (n2 - 1) q2'^2 / 2`` (armature of A)
    ``+ Jr2 n2 (q1' + q2')^2 / 2`` (added to AB's izz, which turns at ``phi2' = q1' + q2'``).
    A term in ``q1'^2`` alone is the same on O's armature as on OA's izz (bar OA turns at
    ``q1'``): where O's armature would be negative (rotor 2's share ``Jr2 (n2 - 1)`` above rotor
    1's ``Jr1 n1^2``), the shortfall is taken from OA's izz instead, which must stay positive.
    """
    izz1, izz2 = v["J1"], v["J2"]
    if drives is None:
        return 0.0, 0.0, izz1, izz2
    d1, d2 = (_one(d.params(), "an MJCF model", f"drives[{i}]") for i, d in enumerate(drives))
    for i, d in ((1, d1), (2, d2)):
        for key in ("viscous", "coulomb"):
            if d[key] != 0.0:
                raise ParameterError(
                    f"{key}{i} = {d[key]!r}: rrplane's drive friction acts at the motor, through "
                    "the gear (docs/theory.md §15.3): it changes the motor-side torque, not the "
                    "joint torques; MJCF's damping and frictionloss act at the joint and enter "
                    "its dynamics, so it has no exact counterpart; export drives without "
                    "friction", name=f"{key}{i}", value=d[key])
        if d["efficiency"] != 1.0:
            raise ParameterError(
                f"efficiency{i} = {d['efficiency']!r}: a gearbox's efficiency acts on the "
                "motor-side torque only (docs/theory.md §15.3) and MJCF has no counterpart; "
                "export drives of efficiency 1", name=f"efficiency{i}", value=d["efficiency"])
    jr1, n1, jr2, n2 = d1["rotor_inertia"], d1["gear"], d2["rotor_inertia"], d2["gear"]
    armature2 = jr2 * n2 * (n2 - 1.0)
    if armature2 < 0.0:
        raise ParameterError(
            f"gear2 = {n2!r}: with rotor_inertia2 = {jr2!r}, joint A's armature "
            f"rotor_inertia2 gear2 (gear2 - 1) = {armature2!r} would be negative, and MuJoCo's "
            "armature is >= 0; a gear2 below 1 with a rotor cannot be written",
            name="gear2", value=n2)
    armature1 = jr1 * n1 * n1 + jr2 * (1.0 - n2)
    if armature1 < 0.0:
        izz1, armature1 = izz1 + armature1, 0.0
        if not izz1 / 2 > MJ_MINVAL:
            raise ParameterError(
                f"rotor_inertia2 = {jr2!r}: the rotors' share of joint O, rotor_inertia1 gear1^2 "
                f"+ rotor_inertia2 (1 - gear2), is negative, and bar OA's izz would be J1 plus "
                f"it = {izz1!r} (gear2 = {n2!r}, J1 = {v['J1']!r}); MuJoCo needs the principal "
                f"inertias ixx = iyy = izz/2 above mjMINVAL = {MJ_MINVAL}",
                name="rotor_inertia2", value=jr2)
    return armature1, armature2, izz1, izz2 + jr2 * n2


def _check_body(v: dict[str, float], bar: str, izz: float) -> None:
    """MuJoCo's floor on a moving body's mass and principal inertias (ixx = iyy = izz/2)."""
    for key, value, what in (("m" + bar, v["m" + bar], "mass is"),
                             ("J" + bar, izz / 2, f"inertias (ixx = iyy = J{bar}/2) are")):
        if not value > MJ_MINVAL:
            raise ParameterError(f"{key} = {v[key]!r}: MuJoCo refuses a moving body whose {what} "
                                 f"not above mjMINVAL = {MJ_MINVAL}", name=key, value=v[key])


def _mj_bar(parent: ET.Element, name: str, pos: float, joint: str, armature: float,
            mass: float, c: float, izz: float, length: float, radius: float) -> ET.Element:
    body = ET.SubElement(parent, "body", name=name, pos=_vec(pos, 0.0, 0.0))
    ET.SubElement(body, "joint", name=joint, type="hinge", pos="0 0 0", axis="0 0 1",
                  armature=_f(armature), damping="0", frictionloss="0")
    ET.SubElement(body, "inertial", pos=_vec(c, 0.0, 0.0), mass=_f(mass),
                  diaginertia=_vec(izz / 2, izz / 2, izz))
    ET.SubElement(body, "geom", type="capsule", fromto=_vec(0.0, 0.0, 0.0, length, 0.0, 0.0),
                  size=_f(radius), contype="0", conaffinity="0")
    return body


def to_mjcf(values: Values, drives: Any = None, path: str | os.PathLike[str] | None = None, *,
            name: str = "rrplane_arm", platform: Any = None) -> str:
    """The arm of ``values`` and ``drives`` (the arm's pair, or None) as MJCF text
    (:meth:`rrplane.Arm.to_mjcf`), also written to ``path``."""
    v = _one(values, "an MJCF model", "arm")
    name = _name(name)
    gx, gy = _gravity(platform)
    arm1, arm2, izz1, izz2 = _rotors(drives, v)
    _check_body(v, "1", izz1)
    _check_body(v, "2", izz2)
    root = ET.Element("mujoco", model=name)
    root.append(ET.Comment(_MJCF_NOTE))
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false")
    ET.SubElement(root, "option", gravity=_vec(gx, gy, 0.0), integrator="RK4")
    world = ET.SubElement(root, "worldbody")
    radius = (v["l1"] + v["l2"]) / 50
    oa = _mj_bar(world, "OA", 0.0, "O", arm1, v["m1"], v["c1"], izz1, v["l1"], radius)
    ab = _mj_bar(oa, "AB", v["l1"], "A", arm2, v["m2"], v["c2"], izz2, v["l2"], radius)
    tip = ET.SubElement(ab, "body", name="B", pos=_vec(v["l2"], 0.0, 0.0))
    ET.SubElement(tip, "inertial", pos="0 0 0", mass=_f(v["payload"]), diaginertia="0 0 0")
    ET.SubElement(tip, "site", name="B")
    return _text(root, path, declaration=False)


# ------------------------------------------------------------------------------------------------
# Reading a URDF back
# ------------------------------------------------------------------------------------------------

_MOVING = ("revolute", "continuous")
_EXPECTED = ("rrplane reads a planar chain: two revolute (or continuous) joints about +z and a "
             "fixed tip link, as Arm.to_urdf writes")


class _Reader:
    """A URDF's elements with messages that say where (the text or the file)."""

    def __init__(self, text_or_path: object) -> None:
        if isinstance(text_or_path, str) and text_or_path.lstrip().startswith("<"):
            text, self.where = text_or_path, "URDF text"
        elif isinstance(text_or_path, (str, os.PathLike)):
            path = Path(text_or_path)
            text, self.where = path.read_text(encoding="utf-8"), f"URDF file {str(path)!r}"
        else:
            raise ParameterError(f"text_or_path = {text_or_path!r}: expected URDF text (a str "
                                 "starting with '<') or a path", name="text_or_path",
                                 value=text_or_path)
        try:
            self.root = ET.fromstring(text)
        except ET.ParseError as e:
            self.fail(f"not well-formed XML ({e})")
        if self.root.tag != "robot":
            self.fail(f"the root element is <{self.root.tag}>, not <robot>")

    def fail(self, message: str) -> Any:
        raise ParameterError(f"{self.where}: {message}", name="text_or_path", value=self.where)

    def floats(self, el: ET.Element | None, attr: str, n: int, default: str, where: str
               ) -> tuple[float, ...]:
        text = default if el is None else el.get(attr, default)
        try:
            values = tuple(float(x) for x in text.split())
        except ValueError:
            values = ()
        if len(values) != n or not all(map(math.isfinite, values)):
            what = "a finite number" if n == 1 else f"{n} finite numbers"
            self.fail(f"{where}: {attr} = {text!r} is not {what}")
        return values

    def origin(self, el: ET.Element, where: str) -> tuple[float, ...]:
        """An element's <origin> xyz, refusing a rotation."""
        origin = el.find("origin")
        rpy = self.floats(origin, "rpy", 3, "0 0 0", f"{where} origin")
        if any(rpy):
            self.fail(f"{where} has origin rpy = {_fmt(rpy)}; {_EXPECTED}, with no rotation")
        return self.floats(origin, "xyz", 3, "0 0 0", f"{where} origin")

    def on_x(self, el: ET.Element, where: str, what: str) -> float:
        """The x of an origin that must lie on its parent's x axis."""
        x, y, z = self.origin(el, where)
        if y or z:
            self.fail(f"{where} is at {_fmt((x, y, z))}, off the x axis; {what}")
        return x

    def joint(self, joint: ET.Element, x_axis: bool) -> float:
        """A moving joint's checks; the x of its origin."""
        where = f"joint {joint.get('name')!r}"
        axis = self.floats(joint.find("axis"), "xyz", 3, "1 0 0", f"{where} axis")
        if axis[0] or axis[1] or not axis[2] > 0:
            given = "" if joint.find("axis") is not None else " (none given: URDF's default)"
            self.fail(f"{where} has axis {_fmt(axis)}{given}; rrplane's joints turn about +z")
        dynamics = joint.find("dynamics")
        for key in ("damping", "friction"):
            value = self.floats(dynamics, key, 1, "0", f"{where} dynamics")[0]
            if value:
                self.fail(f"{where} has {key} = {value!r}; rrplane's arm has no joint "
                          "friction (a Drive's acts at the motor)")
        if not x_axis:
            xyz = self.origin(joint, where)
            if any(xyz):
                self.fail(f"{where} is at {_fmt(xyz)}; the first joint is at the origin of "
                          "the fixed link")
            return 0.0
        return self.on_x(joint, where, "the second joint is on bar 1's x axis, at (l1, 0, 0)")

    def inertial(self, link: ET.Element, point: bool) -> tuple[float, float, float]:
        """(mass, c, izz) of a link; a point mass at the origin when ``point``."""
        where = f"link {link.get('name')!r}"
        inertial = link.find("inertial")
        if inertial is None:
            if point:
                return 0.0, 0.0, 0.0
            self.fail(f"{where} has no <inertial>; a bar has a mass, centre and inertia")
        assert inertial is not None
        c = self.on_x(inertial, f"{where}'s centre of mass",
                      "a bar's centre of mass is on its x axis")
        mass = self.floats(inertial.find("mass"), "value", 1, "0", f"{where} mass")[0]
        izz = self.floats(inertial.find("inertia"), "izz", 1, "0", f"{where} inertia")[0]
        if point and (c or izz):
            self.fail(f"{where}, the tip, has its mass at x = {c!r} with izz = {izz!r}; the "
                      "payload is a point mass at the tip")
        return mass, c, izz


def _fmt(xs: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{x:g}" for x in xs) + ")"


def from_urdf(text_or_path: str | os.PathLike[str], build: Callable[..., T]) -> T:
    """The arm of a URDF's planar two-revolute chain (:meth:`rrplane.Arm.from_urdf`): ``build``
    (the arm's class) called with ``l1, l2, m1, m2`` and the keywords ``c1 c2 J1 J2 payload``;
    its ParameterError is given the document's name."""
    r = _Reader(text_or_path)
    links = {el.get("name"): el for el in r.root.findall("link")}
    joints = r.root.findall("joint")
    for j in joints:
        if j.get("type") not in (*_MOVING, "fixed"):
            r.fail(f"joint {j.get('name')!r} is of type {j.get('type')!r}; {_EXPECTED}")
    moving = [j for j in joints if j.get("type") in _MOVING]
    if len(moving) != 2 or len(joints) != 3:
        r.fail(f"found {len(moving)} moving joint(s) "
               f"({', '.join(repr(j.get('name')) for j in moving) or 'none'}) and "
               f"{len(joints) - len(moving)} fixed one(s); {_EXPECTED}")

    def ends(j: ET.Element) -> tuple[str | None, str | None]:
        parent, child = j.find("parent"), j.find("child")
        return (None if parent is None else parent.get("link"),
                None if child is None else child.get("link"))

    children = {ends(j)[1] for j in joints}
    roots = [name for name in links if name not in children]
    if len(roots) != 1:
        r.fail(f"found {len(roots)} links that are no joint's child "
               f"({', '.join(map(repr, roots)) or 'none'}); a URDF tree has one root")
    chain: list[ET.Element] = []
    at: str | None = roots[0]
    while at is not None:
        out = [j for j in joints if ends(j)[0] == at]
        if len(out) > 1:
            r.fail(f"link {at!r} carries {len(out)} joints; {_EXPECTED}")
        chain += out
        at = ends(out[0])[1] if out else None
        if len(chain) > len(joints):
            break
    kinds = [("moving" if j.get("type") in _MOVING else "fixed") for j in chain]
    if kinds != ["moving", "moving", "fixed"] or any(ends(j)[1] not in links for j in chain):
        found = ", ".join(f"{j.get('name')!r} ({kind})" for j, kind in zip(chain, kinds))
        r.fail(f"the chain from the fixed link {roots[0]!r} is {found or 'empty'}, not two moving "
               f"joints and a fixed tip link; {_EXPECTED}")
    bar1, bar2, tip = (links[ends(j)[1]] for j in chain)
    r.joint(chain[0], x_axis=False)
    l1 = r.joint(chain[1], x_axis=True)
    l2 = r.on_x(chain[2], f"the tip joint {chain[2].get('name')!r}",
                "the tip link is on bar 2's x axis, at (l2, 0, 0)")
    m1, c1, j1 = r.inertial(bar1, point=False)
    m2, c2, j2 = r.inertial(bar2, point=False)
    payload = r.inertial(tip, point=True)[0]
    try:
        return build(l1, l2, m1, m2, c1=c1, c2=c2, J1=j1, J2=j2, payload=payload)
    except ParameterError as e:
        raise ParameterError(f"{r.where}: {e} (read from links {bar1.get('name')!r}, "
                             f"{bar2.get('name')!r}, {tip.get('name')!r})", name=e.name,
                             value=e.value, reason=e.reason) from None

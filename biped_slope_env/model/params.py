"""The robot's parameters for the analytic model, read from the MJCF (one source of truth).

Pure Python (``xml.etree``): no mujoco import, so :mod:`biped_slope_env.control` can use it on hardware
or in tests. Symbols follow the paper's Table 1 (Appendix A, Fig. A1):

    m_B, I_B   mass [kg] and frontal moment of inertia [kg m^2] of the body (hip structure)
    m_L, I_L   mass and frontal moment of inertia of one leg
    m_F        mass of one foot (fixed to the ground in double support; not a link of the model)
    L          leg length, hip axis to ankle axis [m]
    l          length from the ankle axis to the leg's CoM [m] (the paper's "from ground": its ankle
               axes lie on the ground)
    l_B        half the hip spacing [m]
    h_B        height of the body's CoM above the hip axes [m]
    x_f        half the ankle spacing [m] (equal to l_B: the legs are parallel)
    l_f        lateral distance from the ankle axis to a sole-edge load cell [m] (eq. (D.2))
    l_x        fore-aft distance from the ankle axis to a load cell [m]
    h_a        height of the ankle axis above the sole [m]
    d_F        depth of a foot's CoM below its ankle axis [m] (its weight acts on the load cells)

and the joints' motor terms as the simulator applies them (the MJCF's default classes, per joint, so
a hip motor's armature and damping appear halved, once on each of the two coupled joints; the damping
is the default drive's back-EMF, the velocity bias of each joint's actuator, ``-biasprm[2]``):

    armature_hip, damping_hip                  reflected rotor inertia [kg m^2], back-EMF damping
    armature_ankle_roll, damping_ankle_roll    [N m s/rad] of each hip-roll / ankle-roll / ankle-pitch
    armature_ankle_pitch, damping_ankle_pitch  joint
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace

import numpy as np

from biped_slope_env.model import constants as C


@dataclass(frozen=True)
class RobotParams:
    m_B: float
    I_B: float
    m_L: float
    I_L: float
    m_F: float
    L: float
    l: float
    l_B: float
    h_B: float
    x_f: float
    l_f: float
    l_x: float
    h_a: float
    g: float = C.GRAVITY
    # Load-cell positions relative to the ankle-axis midpoint, in the slope frame with the robot in its
    # home posture [m], shape (8, 2) as (x forward, y left), LOAD_CELLS order.
    load_cell_xy: np.ndarray = None  # type: ignore[assignment]
    d_F: float = 0.0
    armature_hip: float = 0.0
    damping_hip: float = 0.0
    armature_ankle_roll: float = 0.0
    damping_ankle_roll: float = 0.0
    armature_ankle_pitch: float = 0.0
    damping_ankle_pitch: float = 0.0

    @property
    def total_mass(self) -> float:
        return self.m_B + 2 * self.m_L + 2 * self.m_F

    def frontal(
        self, *, motor_inertia: bool = True, motor_damping: bool = True, leg_pitch: float = 0.0
    ) -> RobotParams:
        """The robot as the frontal plane sees it: ``leg_pitch`` [rad] is the legs' fore-aft swing (both
        legs by the same amount, as the hip differential makes it), which shortens the legs to
        ``L cos(leg_pitch)`` (and ``l`` likewise); ``motor_inertia``/``motor_damping`` False zero the
        joints' armature/damping."""
        if not (math.isfinite(leg_pitch) and abs(leg_pitch) < 0.5 * math.pi):
            raise ValueError(f"leg_pitch must be a finite angle within (-pi/2, pi/2) rad, got {leg_pitch!r}")
        c = math.cos(leg_pitch)
        no_inertia = {} if motor_inertia else dict.fromkeys(_ARMATURES, 0.0)
        no_damping = {} if motor_damping else dict.fromkeys(_DAMPINGS, 0.0)
        return replace(self, L=self.L * c, l=self.l * c, **no_inertia, **no_damping)


_ARMATURES = ("armature_hip", "armature_ankle_roll", "armature_ankle_pitch")
_DAMPINGS = ("damping_hip", "damping_ankle_roll", "damping_ankle_pitch")


def _vec(s: str | None, n: int = 3) -> np.ndarray:
    return np.zeros(n) if s is None else np.array([float(v) for v in s.split()])


def _class_attribute(root: ET.Element, cls: str, tag: str, attribute: str) -> str | None:
    """``attribute`` of the ``<tag>`` element of default class ``cls`` as MuJoCo resolves it: the
    class's own value, else its ancestors'; None when no class sets it."""
    parents: dict[str, str | None] = {}
    elements: dict[str, ET.Element | None] = {}

    def walk(el: ET.Element, parent: str | None) -> None:
        for d in el.findall("default"):
            name = d.get("class", "main")
            parents[name], elements[name] = parent, d.find(tag)
            walk(d, name)

    walk(root, None)
    if cls not in parents:
        raise ValueError(f"the MJCF has no default class {cls!r}")
    c: str | None = cls
    while c is not None:
        e = elements.get(c)
        if e is not None and e.get(attribute) is not None:
            return e.get(attribute)
        c = parents.get(c)
    return None


def _joint_attribute(root: ET.Element, joint_name: str, attribute: str) -> float:
    """A joint's ``attribute`` as MuJoCo resolves it: the joint's own value, else its default class
    (its ``class``, else the nearest enclosing body's ``childclass``), else that class's ancestors;
    0 when no class sets it (MuJoCo's default for armature and damping)."""
    body_of: dict[str, tuple[ET.Element, list[ET.Element]]] = {}

    def find(el: ET.Element, chain: list[ET.Element]) -> None:
        for child in el:
            if child.tag == "joint" and child.get("name") == joint_name:
                body_of[joint_name] = (child, chain)
            if child.tag == "body":
                find(child, [*chain, child])

    wb = root.find("worldbody")
    if wb is not None:
        find(wb, [])
    if joint_name not in body_of:
        raise ValueError(f"the MJCF has no joint named {joint_name!r}")
    joint, chain = body_of[joint_name]
    if joint.get(attribute) is not None:
        return float(joint.get(attribute))
    cls = joint.get("class") or next(
        (b.get("childclass") for b in reversed(chain) if b.get("childclass")), None
    )
    value = _class_attribute(root, cls or "main", "joint", attribute)
    return 0.0 if value is None else float(value)


def _actuator_damping(root: ET.Element, cls: str) -> float:
    """The velocity bias ``-biasprm[2]`` [N m s/rad] of the ``<general>`` actuator of default class ``cls``
    (its own value, else its ancestors'): the drive's back-EMF damping on its axis."""
    value = _class_attribute(root, cls, "general", "biasprm")
    return 0.0 if value is None else -float(value.split()[2])


@functools.cache
def robot_params(xml_path: str = C.ROBOT_XML) -> RobotParams:
    """Read :class:`RobotParams` from the robot MJCF."""
    root = ET.parse(xml_path).getroot()
    bodies = {b.get("name"): b for b in root.iter("body")}
    missing = [n for n in C.BODIES if n not in bodies]
    if missing:
        raise ValueError(f"{xml_path} lacks bodies {missing}; expected {C.BODIES}")

    def inertial(name: str) -> tuple[float, np.ndarray, np.ndarray]:
        el = bodies[name].find("inertial")
        if el is None:
            raise ValueError(f"body {name!r} in {xml_path} needs an explicit <inertial>")
        return float(el.get("mass")), _vec(el.get("pos")), _vec(el.get("diaginertia"))

    m_B, com_B, I_Bd = inertial(C.TORSO)
    m_L, com_L, I_Ld = inertial(C.LEG_L)
    m_F, com_F, _ = inertial(C.FOOT_L)
    hip_L = _vec(bodies[C.LEG_L].get("pos"))
    hip_R = _vec(bodies[C.LEG_R].get("pos"))
    ankle = _vec(bodies[C.FOOT_L].get("pos"))
    L = float(-ankle[2])
    sites = {s.get("name"): _vec(s.get("pos")) for s in root.iter("site")}
    sole = sites[C.SOLE_L]
    cells = np.array([sites[n] for n in C.LOAD_CELLS])
    # Each cell relative to the midpoint of the ankle axes: the feet sit under the hips.
    offsets = np.array([hip_L if n.startswith("load_L") else hip_R for n in C.LOAD_CELLS])
    load_cell_xy = (cells + offsets)[:, :2]
    l_B = float(hip_L[1])
    if not np.isclose(hip_L[1], -hip_R[1]):
        raise ValueError("the model assumes hips symmetric about the body's sagittal plane")
    return RobotParams(
        m_B=m_B,
        I_B=float(I_Bd[0]),
        m_L=m_L,
        I_L=float(I_Ld[0]),
        m_F=m_F,
        L=L,
        l=L + float(com_L[2]),
        l_B=l_B,
        h_B=float(com_B[2]),
        x_f=l_B,
        l_f=float(abs(cells[0, 1])),
        l_x=float(abs(cells[0, 0])),
        h_a=float(-sole[2]),
        load_cell_xy=load_cell_xy,
        d_F=float(-com_F[2]),
        armature_hip=_joint_attribute(root, C.HIP_ROLL_L, "armature"),
        damping_hip=0.5 * _actuator_damping(root, "hip_motor"),  # the motor axis moves two joints
        armature_ankle_roll=_joint_attribute(root, C.ANKLE_ROLL_L, "armature"),
        damping_ankle_roll=_actuator_damping(root, "ankle_roll"),
        armature_ankle_pitch=_joint_attribute(root, C.ANKLE_PITCH_L, "armature"),
        damping_ankle_pitch=_actuator_damping(root, "ankle_pitch"),
    )

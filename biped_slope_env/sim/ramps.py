"""The ramps scene: ``scene.xml`` with its floor plane replaced by a chain of boxes on mocap bodies.

:func:`ramps_model` compiles the scene with :data:`~biped_slope_env.sim.terrain.MAX_SEGMENTS` box geoms,
each on its own mocap body, with the floor's contact parameters (friction, solref, condim, contype;
``scene.xml`` stays their one source). Segment 0 keeps the floor's names (``floor``, ``floor_frame``),
the others are ``floor_<i>`` on ``floor_frame_<i>``. Every box gets conaffinity 1 and contype 0, so
the boxes never collide with each other where they overlap under a valley, while the robot's collision
geoms (contype 1) touch them all. Odd segments get a darker copy of the floor's material, so a render
shows the kinks.

:class:`RampFloor` writes one episode's :class:`~biped_slope_env.sim.terrain.RampTerrain` into a model and
its data: the boxes' poses (mocap), sizes and bounding volumes; the unused boxes are parked far below.
"""

from __future__ import annotations

import mujoco
import numpy as np

from biped_slope_env.model import constants as C
from biped_slope_env.sim.terrain import BOX_HALF_THICKNESS_M, MAX_SEGMENTS, RampTerrain

PARK_Z = -100.0  # [m]: where the unused boxes wait, far below the robot's reach
ALT_MATERIAL = "groundplane_alt"
ALT_SHADE = 0.7  # the odd segments' colour factor


def segment_names(n: int = MAX_SEGMENTS) -> tuple[tuple[str, str], ...]:
    """(geom, mocap body) names of the n floor segments."""
    return tuple(
        (C.FLOOR, C.FLOOR_FRAME) if i == 0 else (f"{C.FLOOR}_{i}", f"{C.FLOOR_FRAME}_{i}") for i in range(n)
    )


def ramps_simulation(xml_path: str, width: int, height: int) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """:func:`ramps_model` and its MjData, its offscreen buffer at least ``width`` x ``height`` (a
    MujocoEnv's ``_initialize_simulation`` on ramps)."""
    model = ramps_model(xml_path)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    return model, mujoco.MjData(model)


def ramps_model(xml_path: str = C.SCENE_XML) -> mujoco.MjModel:
    """Compile the scene with the floor plane turned into MAX_SEGMENTS boxes (module docstring)."""
    spec = mujoco.MjSpec.from_file(xml_path)
    floor = spec.geom(C.FLOOR)
    if floor is None or floor.type != mujoco.mjtGeom.mjGEOM_PLANE:
        raise ValueError(f"{xml_path} must have a plane geom named {C.FLOOR!r}")
    base = spec.material(floor.material)
    alt = spec.add_material(name=ALT_MATERIAL)
    alt.textures = list(base.textures)
    alt.texuniform, alt.texrepeat, alt.reflectance = base.texuniform, base.texrepeat, base.reflectance
    alt.rgba = [ALT_SHADE * c for c in base.rgba[:3]] + [base.rgba[3]]
    contact = {
        "friction": floor.friction.copy(),
        "solref": floor.solref.copy(),
        "solimp": floor.solimp.copy(),
        "condim": floor.condim,
        "contype": 0,
        "conaffinity": 1,
    }
    size = [1.0, 1.0, BOX_HALF_THICKNESS_M]
    floor.type, floor.size = mujoco.mjtGeom.mjGEOM_BOX, size
    floor.contype, floor.conaffinity = contact["contype"], contact["conaffinity"]
    for i, (geom, body) in enumerate(segment_names()[1:], start=1):
        b = spec.worldbody.add_body(name=body, mocap=True, pos=[0.0, 0.0, PARK_Z])
        b.add_geom(
            name=geom,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=size,
            material=ALT_MATERIAL if i % 2 else floor.material,
            group=floor.group,
            **contact,
        )
    return spec.compile()


class RampFloor:
    """The ids of the floor segments in a compiled :func:`ramps_model`, and writing a terrain into it."""

    def __init__(self, model: mujoco.MjModel):
        names = segment_names()
        self.geoms = np.array([model.geom(g).id for g, _ in names])
        bodies = np.array([model.body(b).id for _, b in names])
        self.mocap = model.body_mocapid[bodies].copy()
        if (self.mocap < 0).any():
            raise ValueError("every floor segment must be on a mocap body")
        if (model.body_bvhnum[bodies] != 1).any():
            raise ValueError("every floor segment must be the only geom of its body")
        self.bvh = model.body_bvhadr[bodies].copy()  # each body's one bounding-volume node

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData, terrain: RampTerrain) -> None:
        """Pose and size the boxes of ``terrain``; park the rest below. Call before mj_forward."""
        centres, rots, sizes = terrain.boxes()
        n = len(terrain)
        quat = np.empty(4)
        for i in range(MAX_SEGMENTS):
            g, m = self.geoms[i], self.mocap[i]
            if i < n:
                size = sizes[i]
                data.mocap_pos[m] = centres[i]
                mujoco.mju_mat2Quat(quat, rots[i].ravel())
                data.mocap_quat[m] = quat
            else:
                size = np.array([0.01, 0.01, 0.01])
                data.mocap_pos[m] = (0.0, 0.0, PARK_Z - i)
                data.mocap_quat[m] = (1.0, 0.0, 0.0, 0.0)
            # The box's size and the bounding volumes the collision phases read, all compiled from the
            # size: the geom's and its body's axis-aligned boxes (local frames) and bounding sphere.
            model.geom_size[g] = size
            model.geom_aabb[g] = (0.0, 0.0, 0.0, *size)
            model.bvh_aabb[self.bvh[i]] = (0.0, 0.0, 0.0, *size)
            model.geom_rbound[g] = float(np.linalg.norm(size))

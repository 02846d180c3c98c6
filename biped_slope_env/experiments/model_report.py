"""``biped-slope model-report``: the model's measured figures against the paper's (Section 2.3).

Prints and returns: total mass, height, width, foot length, the load-cell sum against the weight and
the CoP of the load cells against the CoP of MuJoCo's contact forces after 2 s of standing under a
joint hold, the worst coupling error under 1 s of random actions, raw mj_step/s standing and env
steps/s with a zero action.
"""

from __future__ import annotations

import json
import time
from typing import Annotated

import gymnasium as gym
import mujoco
import numpy as np
import tyro

from biped_slope_env.model import constants as C
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.sim.accessors import BipedIndex


def _contact_cop(model, data, idx) -> np.ndarray:
    force = np.zeros(6)
    num, den = np.zeros(2), 0.0
    mid = idx.ankle_midpoint(data)
    for i in range(data.ncon):
        mujoco.mj_contactForce(model, data, i, force)
        num += force[0] * (data.contact.pos[i][:2] - mid[:2])
        den += force[0]
    return num / den


def model_report(json_path: Annotated[str | None, tyro.conf.arg(name="json")] = None) -> dict:
    """Measure the model's figures, print them and return them.

    Args:
        json_path: also write them to this JSON file.
    """
    model = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    data = mujoco.MjData(model)
    idx = BipedIndex(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    g = model.geom
    top = data.geom_xpos[g("torso_visual").id][2] + g("torso_visual").size[2]
    sole = data.site_xpos[model.site(C.SOLE_L).id][2]
    fl, fr = g("foot_L_visual"), g("foot_R_visual")
    width = (data.geom_xpos[fl.id][1] + fl.size[1]) - (data.geom_xpos[fr.id][1] - fr.size[1])

    pi = make_policy("hold")
    for k in range(200):
        data.ctrl[:] = pi.predict(data.sensordata[: C.OBS_SENSOR_DIM].copy(), episode_start=[k == 0])[0]
        mujoco.mj_step(model, data, nstep=10)
    weight = C.TOTAL_MASS * -model.opt.gravity[2]
    cop_err = np.abs(idx.cop(data, np.eye(3)) - _contact_cop(model, data, idx)).max()
    load_sum = float(idx.load_cells(data).sum())

    mujoco.mj_resetDataKeyframe(model, data, 0)
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(100):
        data.ctrl[:] = rng.uniform(-1, 1, model.nu)
        mujoco.mj_step(model, data, nstep=10)
        worst = max(worst, *map(abs, idx.coupling_error(data)))

    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.ctrl[:] = 0
    n = 20000
    t0 = time.perf_counter()
    mujoco.mj_step(model, data, nstep=n)
    raw = n / (time.perf_counter() - t0)

    env = gym.make("BipedSlope-v0").unwrapped
    env.reset(seed=0, options={"slope_deg": 0.0})
    zero = np.zeros(6)
    n_env = 2000
    t0 = time.perf_counter()
    for _ in range(n_env):
        env.step(zero)
    env_rate = n_env / (time.perf_counter() - t0)
    env.close()

    report = {
        "total_mass_kg": float(model.body_subtreemass[1]),
        "height_m": float(top - sole),
        "width_m": float(width),
        "foot_length_m": float(2 * fl.size[0]),
        "load_cell_sum_N": load_sum,
        "weight_N": float(weight),
        "load_cell_sum_over_weight": load_sum / weight,
        "cop_error_vs_contact_forces_m": float(cop_err),
        "coupling_error_max_rad": float(worst),
        "raw_mj_step_per_s_standing": raw,
        "env_steps_per_s_zero_action": env_rate,
        "physics_steps_per_env_step": env.frame_skip,
    }
    for k, v in report.items():
        print(f"{k:32s} {v:.6g}")
    if json_path:
        with open(json_path, "w") as f:
            json.dump(report, f, indent=2)
    return report

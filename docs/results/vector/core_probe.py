"""A probe for the batched core (issue: one batched step): `BipedSlope-v0`'s after-physics phase as array
code over N rows, timed against the env's own after_physics on the same states, with every value checked.

    python docs/results/vector/core_probe.py            # writes core_probe.json and core_probe.md here

N envs (plane, nominal, slopes -5...5 deg) step a fixed random action sequence. After each step's physics
the rows are read out of their N MjData into stacked arrays (the gather), the phase's quantities are
computed as one NumPy expression each over the rows (the rows' math), and then each env runs its own
after_physics on the same state (the scalar path, what every env id runs today). Every value of the
array path (winding temperatures, distance, falls, reward, CoP, observation) is compared with the
scalar one: the largest deviation is reported. Two gathers are timed: six copies per row (sensordata,
xpos, site_xpos, subtree CoM, actuator force, qvel, as the env reads them) and one (sensordata alone:
what it costs once everything the step reads is a sensor). Times are per env step, medians of 5 repeats,
on whatever else runs on the machine: the ratios within one run are the figure.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import biped_slope_env  # noqa: F401  (registers the ids)
from biped_slope_env.envs.biped_slope_v0 import _clip
from biped_slope_env.model import constants as C
from biped_slope_env.provenance import cpu, versions
from biped_slope_env.sim.accessors import cop_of_sums, dot3, load_sums

HERE = Path(__file__).resolve().parent
STEPS = 200  # control steps per repeat
REPEATS = 5


class Rows:
    """The after-physics state of N BipedSlope-v0 envs (plane, nominal) as arrays, one row per env."""

    def __init__(self, envs):
        e0 = envs[0]
        self.envs, self.n = envs, len(envs)
        self.data = [e.data for e in envs]
        nu, ns = e0.model.nu, e0.data.sensordata.size
        idx = e0.index
        self.torso, self.feet, self.cells = idx.torso, idx.feet, idx.load_cell_sites
        self.sensors = np.zeros((self.n, ns))
        self.xpos = np.zeros((self.n, e0.model.nbody, 3))
        self.site_xpos = np.zeros((self.n, e0.model.nsite, 3))
        self.com = np.zeros((self.n, 3))
        self.force = np.zeros((self.n, nu))
        self.qvel = np.zeros((self.n, e0.model.nv))
        self.zz = np.zeros(self.n)  # the hip structure's R[2, 2] (its tilt)
        self.thermal = e0.thermal  # its advance(): the env's heat formula, on rows
        self.amps = np.array(e0.heat.amps_per_force)
        self.winding = np.array([e.thermal.winding for e in envs])
        self.housing = np.array([e.thermal.housing for e in envs])
        self.com0 = np.array([e._com0 for e in envs])
        self.walk = np.array([e._walk_dir for e in envs])
        self.r = np.array([e._r_slope for e in envs])
        self.normal = self.r[:, :, 2]
        self.r_flat = self.r.reshape(self.n, 9)
        self.distance = np.zeros(self.n)
        self.dt = e0._dt
        self.cos_tilt, self.min_height = e0._cos_max_tilt, e0._min_height
        w = e0.world
        self.w_fwd, self.w_alive, self.w_ctrl = w.forward_reward_weight, w.healthy_reward, w.ctrl_cost_weight
        self.obs_low, self.obs_high = e0._obs_low[: C.OBS_SENSOR_DIM], e0._obs_high[: C.OBS_SENSOR_DIM]

    def gather(self, full: bool = True) -> None:
        """The rows out of the N MjData: per row, a copy of each field the phase reads."""
        for i, d in enumerate(self.data):
            self.sensors[i] = d.sensordata
            if full:
                self.xpos[i] = d.xpos
                self.site_xpos[i] = d.site_xpos
                self.com[i] = d.subtree_com[self.torso]
                self.force[i] = d.actuator_force
                self.qvel[i] = d.qvel
                self.zz[i] = d.xmat[self.torso, 8]

    def after_physics(self, ctrl: np.ndarray, exact: bool = False) -> dict[str, np.ndarray]:
        """The phase's quantities over the rows, one expression each, in the scalar path's order of
        operations (bit for bit the same values) except the CoP's sums over the eight cells, which take
        NumPy's reductions unless ``exact``: then the env's own kernels (``sim.accessors.load_sums``,
        ``cop_of_sums``) on the rows' columns, the same bits."""
        s = self.sensors
        # Heat: the env's two-node model (motor.WindingThermalModel.advance) on N x 6 arrays.
        current = self.force * self.amps
        self.winding, self.housing = self.thermal.advance(self.winding, self.housing, current)
        # Distance along the walking direction, falls.
        d_prev = self.distance
        c = self.com - self.com0
        self.distance = dot3(self.walk.T, c.T)
        finite = np.isfinite(self.qvel).all(axis=1)
        height = dot3(self.normal.T, self.xpos[:, self.torso].T)
        tilt = self.zz < self.cos_tilt
        low = height < self.min_height
        contact = s[:, C.SENSOR_FALL_CONTACTS].any(axis=1)
        # Reward: progress, alive bonus, control cost (each a column).
        fwd = self.w_fwd * (self.distance - d_prev) / self.dt
        ctrl_cost = self.w_ctrl * (ctrl * ctrl).sum(axis=1)
        reward = fwd + self.w_alive - ctrl_cost
        # CoP, eq. (D.2)-(D.3) in 2-D in the slope frame at the ankle midpoint.
        f = s[:, C.OBS_LOAD_CELLS]
        pc = self.site_xpos[:, self.cells]
        if exact:  # the env's kernels on columns
            ankles = np.concatenate([self.xpos[:, self.feet[0]], self.xpos[:, self.feet[1]]], axis=1).T
            f_all, x, y, z = load_sums(f.T, pc.reshape(self.n, -1).T)
            loaded = f_all > 1e-9
            cop = np.stack(cop_of_sums(np.where(loaded, f_all, 1.0), x, y, z, ankles, self.r_flat.T), axis=1)
        else:
            mid = 0.5 * (self.xpos[:, self.feet[0]] + self.xpos[:, self.feet[1]])
            f_all = f.sum(axis=1)
            num = (f[:, :, None] * pc).sum(axis=1)
            loaded = f_all > 1e-9
            rel = num / np.where(loaded, f_all, 1.0)[:, None] - mid
            cop = (rel[:, None, :] @ self.r[:, :, :2])[:, 0]
        cop[~loaded] = 0.0
        obs = _clip(s[:, : C.OBS_SENSOR_DIM], self.obs_low, self.obs_high)  # the env's clip
        return {
            "winding": self.winding,
            "distance": self.distance,
            "terminated": tilt | low | contact,
            "finite": finite,
            "reward": reward,
            "cop": cop,
            "cop_valid": loaded,
            "obs": obs,
        }


def scalar_values(result, env) -> dict[str, np.ndarray]:
    obs, reward, terminated, _, info = result
    return {
        "winding": np.array(info["winding_temp_c"]),
        "distance": np.array(info["distance"]),
        "terminated": np.array(terminated),
        "reward": np.array(reward),
        "cop": np.array(info["cop"]),
        "cop_valid": np.array(info["cop_valid"]),
        "obs": obs,
    }


def run(n: int, seed: int = 0) -> dict:
    envs = [gym.make("BipedSlope-v0").unwrapped for _ in range(n)]
    slopes = np.linspace(-5.0, 5.0, n) if n > 1 else [2.0]
    for i, (e, sl) in enumerate(zip(envs, slopes, strict=True)):
        e.reset(seed=seed + i, options={"slope_deg": float(sl)})
    rows = Rows(envs)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-0.3, 0.3, size=(STEPS, n, C.N_ACTUATORS))
    times = {"gather_full": [], "gather_sensors": [], "rows": [], "rows_exact": [], "scalar": []}
    worst = {"rows": {}, "rows_exact": {}}
    for rep in range(REPEATS):
        t = dict.fromkeys(times, 0.0)
        for k in range(STEPS):
            for e, a in zip(envs, actions[k], strict=True):
                e.before_physics(a)
                e.physics()
            ctrl = np.clip(actions[k], -1.0, 1.0)
            t0 = time.perf_counter()
            rows.gather(full=False)
            t1 = time.perf_counter()
            rows.gather(full=True)
            t2 = time.perf_counter()
            state = rows.winding, rows.housing, rows.distance
            got = {"rows": rows.after_physics(ctrl)}
            t3 = time.perf_counter()
            rows.winding, rows.housing, rows.distance = state  # the same step again, the CoP exact
            got["rows_exact"] = rows.after_physics(ctrl, exact=True)
            t4 = time.perf_counter()
            results = [e.after_physics() for e in envs]
            t5 = time.perf_counter()
            t["gather_sensors"] += t1 - t0
            t["gather_full"] += t2 - t1  # every field, sensordata again included
            t["rows"] += t3 - t2
            t["rows_exact"] += t4 - t3
            t["scalar"] += t5 - t4
            if rep == 0:
                for i, (e, res) in enumerate(zip(envs, results, strict=True)):
                    for path, values in got.items():
                        for key, v in scalar_values(res, e).items():
                            row = np.asarray(values[key][i], dtype=float)
                            dev = float(np.max(np.abs(row - v.astype(float))))
                            worst[path][key] = max(worst[path].get(key, 0.0), dev)
        for key in times:
            times[key].append(t[key] / (STEPS * n) * 1e6)
        for i, e in enumerate(envs):  # the next repeat from a fresh reset (rows re-read)
            e.reset(seed=seed + i, options={"slope_deg": float(slopes[i])})
        rows = Rows(envs)
    med = {k: float(np.median(v)) for k, v in times.items()}
    return {
        "n": n,
        "us_per_env_step": med,
        "rows_with_full_gather_over_scalar": (med["gather_full"] + med["rows"]) / med["scalar"],
        "rows_with_sensor_gather_over_scalar": (med["gather_sensors"] + med["rows"]) / med["scalar"],
        "exact_rows_with_full_gather_over_scalar": (med["gather_full"] + med["rows_exact"]) / med["scalar"],
        "largest_deviation": worst,
    }


def main() -> None:
    load_start = [round(x, 2) for x in os.getloadavg()]
    runs = [run(n) for n in (1, 4, 16, 64)]
    meta = {
        "command": "python docs/results/vector/core_probe.py",
        "cpu": cpu(),
        "versions": versions(),
        "steps": STEPS,
        "repeats": REPEATS,
        "load_start": load_start,
        "load_end": [round(x, 2) for x in os.getloadavg()],
    }
    out = {"meta": meta, "runs": runs}
    (HERE / "core_probe.json").write_text(json.dumps(out, indent=1) + "\n")
    lines = [
        "Made by `python docs/results/vector/core_probe.py` (its docstring: what is timed and compared).",
        f"{out['meta']['cpu']}; the load average at the start {out['meta']['load_start']}, at the end "
        f"{out['meta']['load_end']}.",
        "",
        "| N | scalar after_physics [us/env step] | gather, 6 fields | gather, sensordata | rows' math "
        "| rows' math, CoP exact | array / scalar (6 fields) | array / scalar (sensordata) "
        "| array / scalar, exact (6 fields) | largest deviation: rows / exact |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in out["runs"]:
        u = r["us_per_env_step"]
        dev = {p: max(d.values()) for p, d in r["largest_deviation"].items()}
        lines.append(
            f"| {r['n']} | {u['scalar']:.1f} | {u['gather_full']:.1f} | {u['gather_sensors']:.1f} "
            f"| {u['rows']:.1f} | {u['rows_exact']:.1f} | {r['rows_with_full_gather_over_scalar']:.2f} "
            f"| {r['rows_with_sensor_gather_over_scalar']:.2f} "
            f"| {r['exact_rows_with_full_gather_over_scalar']:.2f} "
            f"| {dev['rows']:.1e} / {dev['rows_exact']:.1e} |"
        )
    (HERE / "core_probe.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(json.dumps({r["n"]: r["largest_deviation"] for r in out["runs"]}, indent=1), file=sys.stderr)


if __name__ == "__main__":
    main()

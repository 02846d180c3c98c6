"""Ramps: the profile geometry (closed forms), the ramps scene, and the env on it."""

import math
import warnings

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.sim.accessors import slope_rotation
from biped_slope_env.sim.terrain import (
    FLOOR_AHEAD_M,
    FLOOR_BEHIND_M,
    MAX_SEGMENTS,
    RampTerrain,
    check_profile,
    sample_profile,
)

PROFILE = [[0.4, 8.0], [0.5, -12.0], [0.3, 0.0], [1.0, 15.0]]


# --- geometry -------------------------------------------------------------------------------------
@pytest.mark.parametrize("cross_deg", [0.0, 9.0, -14.0])
def test_segments_meet_at_every_kink_and_first_is_the_plane(cross_deg):
    t = RampTerrain(PROFILE, math.radians(cross_deg), x0=0.013)
    # The first segment is the plane env's floor through the origin, with the same frame.
    np.testing.assert_allclose(t.frames[0], slope_rotation(math.radians(8.0), math.radians(cross_deg)))
    n0 = t.frames[0][:, 2]
    for x, y in [(-1.0, 0.3), (0.2, -0.2)]:
        p = np.array([x, y, t.height(x, y)])
        assert p @ n0 == pytest.approx(0.0, abs=1e-12)
    # Continuity: at each kink both neighbouring planes give the same height, at any y.
    for i in range(1, len(t)):
        xk = t.x[i]
        for y in (-2.0, 0.0, 1.5):
            prev = t.z[i - 1] + math.tan(t.slopes[i - 1]) * (xk - t.x[i - 1]) + t.g_y * y
            here = t.z[i] + math.tan(t.slopes[i]) * (xk - t.x[i]) + t.g_y * y
            assert prev == pytest.approx(here, abs=1e-12)
        # Each segment's frame: x along (cos s, 0, sin s), normal normal to the surface.
        np.testing.assert_allclose(t.frames[i][:, 0], [math.cos(t.slopes[i]), 0, math.sin(t.slopes[i])])
        a, b = (
            np.array([xk + 0.1, 0.5, t.height(xk + 0.1, 0.5)]),
            np.array([xk + 0.2, -1, t.height(xk + 0.2, -1)]),
        )
        assert (a - b) @ t.frames[i][:, 2] == pytest.approx(0.0, abs=1e-12)
    # Lengths along the surface: the arc length reaches each kink at the cumulative length.
    np.testing.assert_allclose([t.arc_length(x) for x in t.x[1:-1]], np.cumsum([p[0] for p in PROFILE])[:-1])
    assert t.arc_length(t.x[0]) == pytest.approx(0.0, abs=1e-15)
    assert t.arc_length(t.x[0] - 0.5) == pytest.approx(-0.5 / math.cos(t.slopes[0]))
    assert [t.segment_at(x) for x in (-5.0, t.x[1] - 1e-9, t.x[1] + 1e-9, 100.0)] == [0, 0, 1, len(t) - 1]


@pytest.mark.parametrize("cross_deg", [0.0, 12.0])
def test_boxes_top_faces_share_their_edges(cross_deg):
    """No step and no gap: the end edge of one box's top face is the start edge of the next one."""
    t = RampTerrain(PROFILE, math.radians(cross_deg), x0=0.0)
    centres, rots, sizes = t.boxes()

    def top_edge(i, end):
        r, h = rots[i], sizes[i]
        top = centres[i] + h[2] * r[:, 2]
        sign = 1.0 if end else -1.0
        return [top + sign * h[0] * r[:, 0] + w * r[:, 1] for w in (-h[1], 0.0, h[1])]

    for i in range(len(t) - 1):
        # Both edges lie on the kink line x = x_{i+1} of the surface (they may slide along it by the
        # boxes' different centres) and overlap over the floor's width.
        ends, starts = top_edge(i, True), top_edge(i + 1, False)
        for p in ends + starts:
            assert p[0] == pytest.approx(t.x[i + 1], abs=1e-12)
            assert p[2] == pytest.approx(t.z[i + 1] + t.g_y * p[1], abs=1e-12)
        assert max(ends[0][1], starts[0][1]) < -3.0 and min(ends[2][1], starts[2][1]) > 3.0
    # The start edges of the top faces on the surface: the first behind the start, each one after it
    # at its kink, and the last reaching the end of the floor.
    assert top_edge(0, False)[1][0] == pytest.approx(t.x[0] - FLOOR_BEHIND_M)
    assert top_edge(len(t) - 1, True)[1][0] == pytest.approx(t.x_end)


def test_sample_profile_covers_the_floor_within_its_ranges():
    rng = np.random.default_rng(3)
    prof = sample_profile(rng, (-10.0, 10.0), (0.3, 1.0))
    lengths, slopes = np.array(prof).T
    assert sum(lengths) == pytest.approx(FLOOR_AHEAD_M)
    assert (lengths[:-1] >= 0.3).all() and (lengths <= 1.0).all() and (np.abs(slopes) <= 10).all()
    short = sample_profile(rng, (0.0, 0.0), (0.05, 0.05))
    assert len(short) == MAX_SEGMENTS


@pytest.mark.parametrize(
    "profile, match",
    [
        ([], "at least one"),
        ([[0.5, 40.0]], r"\+-30"),
        ([[0.5, float("nan")]], r"\+-30"),
        ([[float("inf"), 1.0]], "finite number > 0"),
        ([[-0.3, 1.0]], "finite number > 0"),
        ([[0.0, 1.0]], "finite number > 0"),
        ([[0.001, 1.0]], "absurd"),
        ([[1e6, 1.0]], "absurd"),
        ([[0.5, 1.0]] * (MAX_SEGMENTS + 1), f"at most {MAX_SEGMENTS}"),
        ([[20.0, 1.0], [10.0, 1.0]], "floor holds"),
        ([[0.5]], "pair"),
        ("steep", "list"),
        (3.0, "list"),
    ],
)
def test_bad_profiles_raise(profile, match):
    with pytest.raises(ValueError, match=match):
        check_profile(profile)
    env = BipedSlopeEnv(terrain="ramps")
    with pytest.raises(ValueError, match=match):
        env.reset(seed=0, options={"profile": profile})


# --- env ------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, options, match",
    [
        ({"terrain": "stairs"}, None, "terrain must be one of"),
        ({"terrain": "ramps", "ramp_length_m": (0.5, 0.2)}, None, "low <= high"),
        ({"terrain": "ramps", "ramp_length_m": (0.0, 0.2)}, None, "ramp_length_m must lie"),
        ({"terrain": "ramps", "ramp_length_m": 0.5}, None, "pair"),
        ({}, {"profile": [[1.0, 2.0]]}, "needs terrain='ramps'"),
        ({"terrain": "ramps"}, {"profile": [[1.0, 2.0]], "slope_deg": 2.0}, "exclude each other"),
    ],
)
def test_bad_terrain_kwargs_and_options_raise(kwargs, options, match):
    with pytest.raises(ValueError, match=match):
        BipedSlopeEnv(**kwargs).reset(seed=0, options=options)


def test_check_env_on_ramps_no_warnings():
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(BipedSlopeEnv(terrain="ramps"), skip_render_check=True)


def test_profile_option_sets_the_floor_and_the_start_is_flat_footed():
    env = BipedSlopeEnv(terrain="ramps")
    _, info = env.reset(seed=0, options={"profile": PROFILE, "cross_slope_deg": 6.0})
    assert info["profile"] == PROFILE
    assert info["slope_deg"] == pytest.approx(8.0) and info["cross_slope_deg"] == pytest.approx(6.0)
    assert info["segment"] == 0
    t = env.terrain
    # The profile starts at the ankles' midpoint, and the boxes are where the terrain says.
    assert t.x[0] == pytest.approx(env.index.ankle_midpoint(env.data)[0])
    seg = env.data.geom_xpos[env.floor.ramp_floor.geoms[: len(PROFILE)]]
    np.testing.assert_allclose(seg, t.boxes()[0], atol=1e-12)
    # All eight pads touch the first segment, as on the plane of the same slope.
    n = env.slope_frame[:, 2]
    heights = env.data.geom_xpos[env.index.pads] @ n
    np.testing.assert_allclose(heights, env.model.geom_size[env.index.pads, 0], atol=1e-9)
    np.testing.assert_allclose(env.slope_frame, slope_rotation(math.radians(8.0), math.radians(6.0)))
    # The same start pose and observation as the plane env on the first segment's slope.
    plane = BipedSlopeEnv()
    obs_p, _ = plane.reset(seed=0, options={"slope_deg": 8.0, "cross_slope_deg": 6.0})
    np.testing.assert_allclose(env.data.qpos, plane.data.qpos, atol=1e-12)


def test_random_profiles_from_the_kwargs_and_seeded():
    env = BipedSlopeEnv(terrain="ramps", slope_range_deg=(-10, 10), ramp_length_m=(0.3, 0.6))
    _, a = env.reset(seed=5)
    _, b = env.reset(seed=6)
    _, c = env.reset(seed=5)
    assert a["profile"] == c["profile"] != b["profile"]
    lengths, slopes = np.array(a["profile"]).T
    assert (lengths[:-1] >= 0.3).all() and (lengths <= 0.6).all() and (np.abs(slopes) <= 10).all()
    assert len(set(slopes)) == len(slopes)
    # slope_deg alone: one segment of that gradient to the end of the floor.
    _, d = env.reset(seed=0, options={"slope_deg": 4.0})
    assert d["profile"] == [[FLOOR_AHEAD_M, 4.0]]


def _walk(env, policy, obs, steps):
    infos = []
    for k in range(steps):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        obs, _, term, trunc, info = env.step(action)
        infos.append(info)
        assert not (term or trunc), info
    return infos


def test_walking_over_kinks_reports_each_segment_and_clean_contacts():
    """The analytic gait crosses a crest and a valley: info follows the segment under the ankles, the
    distance is along the surface, and every contact at the kinks is shallow with an upward normal."""
    from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

    env = gym.make("BipedSlope-v0", terrain="ramps", max_episode_steps=10**6)
    profile = [[0.15, 8.0], [0.15, -8.0], [0.2, 6.0]]
    obs, _ = env.reset(seed=1, options={"profile": profile})
    base = env.unwrapped
    policy = CoPWalkingPolicy(env)
    segments, worst_depth, min_nz = [], 0.0, 1.0
    floor = set(base.floor.ramp_floor.geoms.tolist())
    for k in range(1800):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        obs, _, term, trunc, info = env.step(action)
        assert not (term or trunc), info
        if not segments or segments[-1] != info["segment"]:
            segments.append(info["segment"])
        assert info["slope_deg"] == profile[info["segment"]][1]
        mid = base.index.ankle_midpoint(base.data)[0]
        assert info["segment"] == base.terrain.segment_at(mid)
        for c in base.data.contact[: base.data.ncon]:
            assert c.geom1 in floor or c.geom2 in floor
            worst_depth = min(worst_depth, c.dist)
            min_nz = min(min_nz, abs(c.frame[2]))
    assert segments == [0, 1, 2]
    assert worst_depth > -0.002  # [m]
    assert min_nz > math.cos(math.radians(20.0))  # within the segments' own 8 deg and a margin
    com_x = base.data.subtree_com[base.index.torso][0]
    assert info["distance"] == pytest.approx(base.terrain.arc_length(com_x) - base.floor.s0)
    assert info["distance"] > 0.3


def test_ramps_friction_randomisation_reaches_every_segment():
    env = BipedSlopeEnv(terrain="ramps", randomization={"friction": (0.5, 0.6)})
    _, info = env.reset(seed=0)
    mu = info["randomization"]["friction"]
    np.testing.assert_array_equal(env.model.geom_friction[env.floor.ramp_floor.geoms, 0], mu)


def test_ramps_scene_keeps_the_robot_and_the_floor_contact_parameters():
    plane, ramps = BipedSlopeEnv(), BipedSlopeEnv(terrain="ramps")
    pm, rm = plane.model, ramps.model
    assert rm.ngeom == pm.ngeom + MAX_SEGMENTS - 1
    floor = mujoco.mj_name2id(pm, mujoco.mjtObj.mjOBJ_GEOM, C.FLOOR)
    for g in ramps.floor.ramp_floor.geoms:
        np.testing.assert_array_equal(rm.geom_friction[g], pm.geom_friction[floor])
        np.testing.assert_array_equal(rm.geom_solref[g], pm.geom_solref[floor])
        assert rm.geom_contype[g] == 0 and rm.geom_conaffinity[g] == 1
    # Odd segments are drawn in a second shade, so a render shows the kinks.
    mats = rm.geom_matid[ramps.floor.ramp_floor.geoms[:4]]
    assert mats[0] == mats[2] != mats[1] == mats[3]


def test_render_shows_the_segments():
    env = gym.make("BipedSlope-v0", terrain="ramps", render_mode="rgb_array", width=160, height=120)
    env.reset(seed=0, options={"profile": [[0.3, 10.0], [0.3, -10.0], [2.0, 5.0]]})
    frame = env.render()
    env.close()
    assert frame.shape[:2] == (120, 160) and np.ptp(frame) > 0


def test_slope_curriculum_widens_the_ramps_gradients():
    from biped_slope_env.wrappers.curriculum import SlopeCurriculum

    env = SlopeCurriculum(BipedSlopeEnv(terrain="ramps"), (-3.0, 3.0), (-2.0, 2.0))
    _, info = env.reset(seed=0)
    slopes = [g for _, g in info["profile"]]
    assert len(slopes) > 5 and max(map(abs, slopes)) <= 3.0 and abs(info["cross_slope_deg"]) <= 2.0
    env.set_slope_ranges((-12.0, 12.0), (0.0, 0.0))
    _, info = env.reset(seed=1)
    slopes = [g for _, g in info["profile"]]
    assert max(map(abs, slopes)) <= 12.0 and max(map(abs, slopes)) > 3.0 and info["cross_slope_deg"] == 0.0
    # An explicit profile still wins.
    _, info = env.reset(seed=2, options={"profile": [[1.0, 20.0]]})
    assert info["profile"] == [[1.0, 20.0]]

"""Model layer: the MJCF compiles, matches the paper's figures and the motor derivation, stands."""

import mujoco
import numpy as np
import pytest

from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.model.params import robot_params
from biped_slope_env.policies import HoldPolicy
from biped_slope_env.sim.accessors import BipedIndex


@pytest.fixture(scope="module")
def model():
    return mujoco.MjModel.from_xml_path(C.SCENE_XML)


def test_robot_file_has_no_floor():
    m = mujoco.MjModel.from_xml_path(C.ROBOT_XML)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, C.FLOOR) == -1


def test_counts(model):
    assert model.nu == 6
    assert [model.actuator(i).name for i in range(model.nu)] == list(C.ACTUATORS)
    assert model.njnt == 9  # free root + 8 hinges
    hinges = [
        model.joint(i).name for i in range(model.njnt) if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE
    ]
    assert sorted(hinges) == sorted(C.JOINTS)
    touch = [i for i in range(model.nsensor) if model.sensor_type[i] == mujoco.mjtSensor.mjSENS_TOUCH]
    assert [model.sensor(i).name for i in touch] == list(C.LOAD_CELLS)
    assert model.neq == 2
    BipedIndex(model)  # every name of constants resolves


def test_mass_and_dimensions(model):
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    mujoco.mj_forward(model, d)
    assert model.body_subtreemass[1] == pytest.approx(C.TOTAL_MASS, rel=0.01)
    # Height: top of the hip structure above the sole plane.
    torso_geom = model.geom("torso_visual")
    top = d.geom_xpos[torso_geom.id][2] + torso_geom.size[2]
    sole = d.site_xpos[model.site(C.SOLE_L).id][2]
    assert top - sole == pytest.approx(C.HEIGHT, rel=0.05)
    # Width: outer edges of the feet.
    fl, fr = model.geom("foot_L_visual"), model.geom("foot_R_visual")
    width = (d.geom_xpos[fl.id][1] + fl.size[1]) - (d.geom_xpos[fr.id][1] - fr.size[1])
    assert width == pytest.approx(C.WIDTH, rel=0.02)
    assert 2 * fl.size[0] == pytest.approx(C.FOOT_LENGTH)


def test_model_params_match_compiled_model(model):
    p = robot_params()
    assert p.total_mass == pytest.approx(model.body_subtreemass[1])
    assert p.m_B == pytest.approx(model.body("torso").mass[0])
    assert p.L == pytest.approx(-model.body("foot_L").pos[2])
    assert p.l_B == pytest.approx(model.body("leg_L").pos[1])


@pytest.mark.parametrize(
    "drive, joints, actuator, share",
    [
        (motor.HIP, ("hip_roll_L", "hip_roll_R"), "hip_sway", 0.5),
        (motor.HIP, ("hip_pitch_L", "hip_pitch_R"), "hip_differential", 0.5),
        (motor.ANKLE_PITCH, ("ankle_pitch_L", "ankle_pitch_R"), "ankle_pitch_L", 1.0),
        (motor.ANKLE_ROLL, ("ankle_roll_L", "ankle_roll_R"), "ankle_roll_R", 1.0),
    ],
)
def test_motor_model_matches_datasheet_derivation(model, drive, joints, actuator, share):
    """The MJCF is the default drive (24 V, voltage mode) of model/motor.py: armature on the joints,
    the envelope clip(G u - b omega, +-tau_peak) in the actuator, no joint damping."""
    for j in joints:
        dof = model.joint(j).dofadr[0]
        assert model.dof_armature[dof] == pytest.approx(share * drive.armature, rel=1e-4)
        assert model.dof_damping[dof] == 0.0
        assert model.dof_frictionloss[dof] == 0.0
    a = model.actuator(actuator)
    assert a.gear[0] == 1.0  # the actuator force is the joint-side torque [N m]
    assert a.gainprm[0] == pytest.approx(drive.stall_torque(24.0), rel=1e-6)
    assert a.biastype == mujoco.mjtBias.mjBIAS_AFFINE
    assert tuple(a.biasprm[:3]) == pytest.approx((0.0, 0.0, -drive.damping), rel=1e-6)
    assert a.forcelimited and tuple(a.forcerange) == pytest.approx((-drive.torque_limit, drive.torque_limit))
    assert tuple(a.ctrlrange) == (-1.0, 1.0)
    g_default = motor.Drive().stall_torque[C.ACTUATORS.index(actuator)]
    np.testing.assert_allclose(g_default, a.gainprm[0], rtol=1e-6)


def test_drive_parameters_rejects_unknown_gear():
    with pytest.raises(ValueError, match="gear ratio"):
        motor.drive_parameters(50.0)


def _random_run(model, seconds, rng, slope_quat=None):
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    idx = BipedIndex(model)
    worst = 0.0
    for _ in range(int(seconds / model.opt.timestep / 10)):
        d.ctrl[:] = rng.uniform(-1, 1, model.nu)
        mujoco.mj_step(model, d, nstep=10)
        worst = max(worst, *map(abs, idx.coupling_error(d)))
    return d, worst


def test_couplings_hold_under_random_actions(model):
    d, worst = _random_run(model, 1.0, np.random.default_rng(0))
    assert worst < 1e-3, f"coupling violated by {worst:.2e} rad"


def test_home_keyframe_stands_under_joint_hold(model):
    """2 s of joint hold: load cells sum to the weight, CoP of load cells = CoP of contact forces."""
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    mujoco.mj_forward(model, d)
    idx = BipedIndex(model)
    pi = HoldPolicy()
    for k in range(200):
        obs = d.sensordata[: C.OBS_SENSOR_DIM].copy()
        d.ctrl[:] = pi.predict(obs, episode_start=[k == 0])[0]
        mujoco.mj_step(model, d, nstep=10)
    weight = C.TOTAL_MASS * -model.opt.gravity[2]
    f = idx.load_cells(d)
    assert f.sum() == pytest.approx(weight, rel=0.02)
    cop_cells = idx.cop(d, np.eye(3))
    # CoP from MuJoCo's contact forces at the contact points.
    mid = idx.ankle_midpoint(d)
    force = np.zeros(6)
    num, den = np.zeros(2), 0.0
    for i in range(d.ncon):
        mujoco.mj_contactForce(model, d, i, force)
        fn = force[0]
        num += fn * (d.contact.pos[i][:2] - mid[:2])
        den += fn
    cop_contacts = num / den
    assert np.abs(cop_cells - cop_contacts).max() < 2e-3
    assert d.qpos[2] > 0.235  # still standing

"""Control layer against the simulator: the five-link model (Appendices B-D) and the stationary state
(Section 3.2.2) cross-checked with MuJoCo. The model under test never imports mujoco; these tests do."""

import math

import mujoco
import numpy as np
import pytest

from biped_slope_env import BipedSlopeEnv
from biped_slope_env.control.balance import ACTION_SCALE, CoPBalanceController, load_cell_sides
from biped_slope_env.control.five_link import FiveLinkModel
from biped_slope_env.control.law import CoPGains, cop_lateral, theta_from_encoders
from biped_slope_env.control.stability import stationary_state
from biped_slope_env.model import constants as C
from biped_slope_env.model.params import robot_params
from biped_slope_env.sim.accessors import slope_rotation


@pytest.fixture(scope="module")
def model5():
    return FiveLinkModel()


def _frontal_pose(m: mujoco.MjModel, phi: float) -> np.ndarray:
    """qpos with sway ``phi`` on flat ground, feet flat and where they stand at home (the closed chain)."""
    d = mujoco.MjData(m)
    key = m.key(C.KEYFRAME_HOME).id
    mujoco.mj_resetDataKeyframe(m, d, key)
    mujoco.mj_kinematics(m, d)
    foot_home = d.body(C.FOOT_L).xpos.copy()
    q = d.qpos.copy()
    for side in ("L", "R"):
        q[m.joint(f"hip_roll_{side}").qposadr[0]] = phi
        q[m.joint(f"ankle_roll_{side}").qposadr[0]] = -phi
    d.qpos[:] = q
    mujoco.mj_kinematics(m, d)
    q[0:3] += foot_home - d.body(C.FOOT_L).xpos
    return q


def _contact_cop(m: mujoco.MjModel, d: mujoco.MjData, r_slope: np.ndarray) -> float:
    """The lateral CoP [m] of the contact normal forces, right positive, at the ankle midpoint."""
    mid = 0.5 * (d.body(C.FOOT_L).xpos + d.body(C.FOOT_R).xpos)
    f6 = np.zeros(6)
    num = den = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        mujoco.mj_contactForce(m, d, i, f6)
        y = (r_slope.T @ (c.pos - mid))[1]
        num += f6[0] * y
        den += f6[0]
    return -num / den


def test_motor_terms_of_the_model_are_the_simulators():
    """One source of truth: armature and damping of the analytic model are the compiled MJCF's."""
    m = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    p = robot_params()
    for joint, arm in [
        ("hip_roll_L", p.armature_hip),
        ("hip_roll_R", p.armature_hip),
        ("ankle_roll_L", p.armature_ankle_roll),
        ("ankle_pitch_R", p.armature_ankle_pitch),
    ]:
        dof = m.joint(joint).dofadr[0]
        assert m.dof_armature[dof] == pytest.approx(arm) and m.dof_damping[dof] == 0.0
    # The damping is the actuators' velocity bias; a hip motor's axis moves two joints, each sees half.
    for actuator, damp, share in [
        ("hip_sway", p.damping_hip, 0.5),
        ("hip_differential", p.damping_hip, 0.5),
        ("ankle_roll_L", p.damping_ankle_roll, 1.0),
        ("ankle_pitch_R", p.damping_ankle_pitch, 1.0),
    ]:
        assert -share * m.actuator(actuator).biasprm[2] == pytest.approx(damp)
    assert p.d_F == pytest.approx(-m.body(C.FOOT_L).ipos[2])


def test_jacobian_matches_the_simulated_closed_chain(model5):
    """(B.11): impose a sway with the sway motor, feet on the floor and the ankle rolls free, and read the
    joint changes from the encoders."""
    env = BipedSlopeEnv(reset_noise_scale=0.0)
    thetas, bodies = [], []
    for s_target in (-0.04, 0.04):
        obs, _ = env.reset(options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
        q0 = obs[C.OBS_ENCODER_POS].copy()
        for _ in range(80):
            q, dq = obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL]
            tau = 20.0 * (q0 - q) - 0.2 * dq  # sagittal hold
            tau[1] = 40.0 * (s_target - q[1]) - 0.5 * dq[1]
            tau[3] = tau[5] = 0.0  # ankle rolls limp: the chain closes through the feet
            obs, *_ = env.step(np.clip(tau / ACTION_SCALE, -1, 1))
        q = obs[C.OBS_ENCODER_POS]
        thetas.append(theta_from_encoders(q[1], q[3], q[5]))
        mid = 0.5 * (env.data.body(C.FOOT_L).xpos + env.data.body(C.FOOT_R).xpos)
        bodies.append(env.data.body(C.TORSO).xipos - mid)
    env.close()
    d_theta = thetas[1] - thetas[0]
    d_phi = model5.phi(thetas[1]) - model5.phi(thetas[0])
    assert abs(d_phi) > 0.05  # the sway moved
    np.testing.assert_allclose(d_theta / d_phi, model5.J(thetas[0]), atol=0.01)
    # X(theta) of Appendix C: the body's CoM in the frontal frame (x towards the right foot = -y world).
    for th, b in zip(thetas, bodies, strict=True):
        X = model5.X(th)
        np.testing.assert_allclose([X[0], X[1]], [-b[1], b[2]], atol=5e-4)  # origin: the ankle axes


@pytest.mark.parametrize("phi", [-0.25, -0.05, 0.1, 0.3])
def test_gravity_term_matches_mujoco_bias_force(model5, phi):
    """(C.24): MuJoCo's gravity force (qfrc_bias at zero velocity) along the closed chain's tangent."""
    m = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    d = mujoco.MjData(m)
    h = 1e-6
    qp, qm = _frontal_pose(m, phi + h), _frontal_pose(m, phi - h)
    tangent = np.zeros(m.nv)
    mujoco.mj_differentiatePos(m, tangent, 2 * h, qm, qp)  # dq/dphi, root included
    d.qpos[:] = _frontal_pose(m, phi)
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    # Both feet stay put along the tangent: it is the closed chain's.
    for q_ in (qp, qm):
        d2 = mujoco.MjData(m)
        d2.qpos[:] = q_
        mujoco.mj_kinematics(m, d2)
        np.testing.assert_allclose(d2.body(C.FOOT_R).xpos, d.body(C.FOOT_R).xpos, atol=1e-5)
    G_mujoco = float(tangent @ d.qfrc_bias)
    th = model5.theta_of_phi(phi)
    p = model5.p
    assert G_mujoco == pytest.approx(model5.G(th), rel=1e-6, abs=1e-9)
    assert model5.G(th) == pytest.approx(-p.m_links * p.g * 2 * p.rho * math.sin(phi), rel=1e-9)


@pytest.mark.parametrize(("slope", "cross"), [(0.0, 0.0), (0.0, 3.0), (4.0, -2.0)])
def test_cop_from_load_cells_matches_contact_forces(slope, cross):
    """(D.2)-(D.3) on the eight load cells equals the CoP of MuJoCo's contact normal forces."""
    env = BipedSlopeEnv(reset_noise_scale=0.0)
    obs, _ = env.reset(options={"slope_deg": slope, "cross_slope_deg": cross})
    ctrl = CoPBalanceController(env.dt)
    for k in range(150):
        obs, _, term, trunc, info = env.step(ctrl.act(obs, 0.012 * math.sin(0.05 * k)))
        assert not (term or trunc)
    P_cells = cop_lateral(*load_cell_sides(obs[C.OBS_LOAD_CELLS]), robot_params())
    P_contacts = _contact_cop(env.model, env.data, env.slope_frame)
    env.close()
    assert abs(P_cells) > 2e-3
    assert P_cells == pytest.approx(P_contacts, abs=2e-4)
    assert P_cells == pytest.approx(-info["cop"][1], abs=2e-4)


@pytest.mark.parametrize("tau_phi", [-0.6, 0.4])
def test_cop_response_to_a_torque_matches_the_model(model5, tau_phi):
    """(D.1): apply tau_phi by eq. (4) to the standing robot; 30 ms later the simulated CoP equals
    P(theta) tau_phi + Q(theta, dtheta) + R(theta) at the simulated state (the CoP moves against the
    torque first: P < 0)."""
    m = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key(C.KEYFRAME_HOME).id)
    for _ in range(300):  # settle on the pads
        mujoco.mj_step(m, d)
    # Frontal motor torques of eq. (4) for the parallelogram J = [-1, -1, 1, 1]: sway tau/2, rolls -tau/4.
    ctrl = np.zeros(6)
    ctrl[1], ctrl[3], ctrl[5] = 0.5 * tau_phi, -0.25 * tau_phi, -0.25 * tau_phi
    d.ctrl[:] = ctrl / ACTION_SCALE  # the torque as the default drive's action
    P0 = _contact_cop(m, d, np.eye(3))
    for _ in range(30):
        mujoco.mj_step(m, d)
    mujoco.mj_forward(m, d)
    P_sim = _contact_cop(m, d, np.eye(3))
    q = d.sensordata[C.OBS_ENCODER_POS]
    dq = d.sensordata[C.OBS_ENCODER_VEL]
    th = theta_from_encoders(q[1], q[3], q[5])
    dth = np.array([dq[5], -dq[1], dq[1], -dq[3]])
    J = model5.J(th)
    P_model = model5.dynamics(th, dth, J * tau_phi / (J @ J)).P_cop
    assert abs(P0) < 1e-3
    assert np.sign(P_sim) == -np.sign(tau_phi)
    assert P_sim == pytest.approx(P_model, rel=0.05, abs=3e-4)


@pytest.mark.parametrize(("slope", "cross", "P_d"), [(0.0, 3.0, 0.0), (0.0, -2.0, 0.01), (5.0, 0.0, -0.015)])
def test_stationary_sway_matches_simulation(slope, cross, P_d):
    """Section 3.2.2: the sway the analysis predicts for a floor and a desired CoP is the one the
    simulated robot reaches under the paper's controller (which knows neither the slope nor phi)."""
    env = BipedSlopeEnv(reset_noise_scale=0.0)
    obs, _ = env.reset(options={"slope_deg": slope, "cross_slope_deg": cross})
    ctrl = CoPBalanceController(env.dt, gains=CoPGains())
    for _ in range(600):
        obs, _, term, trunc, info = env.step(ctrl.act(obs, P_d))
        assert not (term or trunc)
    q = obs[C.OBS_ENCODER_POS]
    phi_sim = FiveLinkModel.phi(theta_from_encoders(q[1], q[3], q[5]))
    env.close()
    st = stationary_state(P_d, CoPGains(), slope_deg=slope, cross_slope_deg=cross)
    assert -info["cop"][1] == pytest.approx(P_d, abs=3e-4)
    assert math.degrees(phi_sim) == pytest.approx(math.degrees(st.phi), abs=0.1)
    if cross:
        assert abs(st.phi - math.asin(P_d / 0.1311)) > 0.02  # the slope matters: the posture adjusts


def test_slope_frame_gravity_matches_the_env():
    from biped_slope_env.control.five_link import gravity_in_slope_frame

    for s, c in [(3.0, -4.0), (0.0, 7.0)]:
        g_slope = slope_rotation(math.radians(s), math.radians(c)).T @ np.array([0.0, 0.0, -9.81])
        gx, gy = gravity_in_slope_frame(s, c, 9.81)
        assert gx == pytest.approx(-g_slope[1]) and gy == pytest.approx(g_slope[2])

"""RobotParams.frontal: the robot as the frontal five-link model sees it."""

import math

import pytest

from biped_slope_env.model.params import robot_params


def test_frontal_shortens_the_legs_and_switches_the_motor_terms():
    p = robot_params()
    assert (p.frontal().L, p.frontal().l, p.frontal().armature_hip) == (p.L, p.l, p.armature_hip)
    f = p.frontal(leg_pitch=0.2)
    assert f.L == p.L * math.cos(0.2) and f.l == p.l * math.cos(0.2) and f.m_B == p.m_B and f.l_B == p.l_B
    f = p.frontal(motor_inertia=False)
    assert (f.armature_hip, f.armature_ankle_roll, f.damping_hip) == (0.0, 0.0, p.damping_hip)
    f = p.frontal(motor_damping=False)
    assert (f.damping_hip, f.damping_ankle_roll, f.armature_hip) == (0.0, 0.0, p.armature_hip)


def test_frontal_rejects_a_leg_pitch_past_the_horizontal():
    with pytest.raises(ValueError, match="leg_pitch"):
        robot_params().frontal(leg_pitch=2.0)

"""Every name in the MJCF, the observation layout, and the paper's overall figures.

The robot's geometry and masses live in ``assets/biped.xml`` only; :mod:`biped_slope_env.model.params`
reads them from there for the analytic model, so the simulator and the controller share one source.
"""

from __future__ import annotations

from importlib import resources

ASSETS = resources.files("biped_slope_env.model") / "assets"
ROBOT_XML = str(ASSETS / "biped.xml")
SCENE_XML = str(ASSETS / "scene.xml")

# --- Paper, Section 2.3: overall figures the model must match -------------------------------------
TOTAL_MASS = 4.12  # [kg]
HEIGHT = 0.290  # [m]
WIDTH = 0.270  # [m]
FOOT_LENGTH = 0.160  # [m]
GRAVITY = 9.81  # [m/s^2], as in the MJCF default

# --- Bodies ----------------------------------------------------------------------------------------
TORSO = "torso"
LEG_L, LEG_R = "leg_L", "leg_R"
FOOT_L, FOOT_R = "foot_L", "foot_R"
BODIES = (TORSO, LEG_L, LEG_R, FOOT_L, FOOT_R)

# --- Joints (qpos order after the free root) -------------------------------------------------------
ROOT = "root"
HIP_ROLL_L, HIP_PITCH_L, ANKLE_PITCH_L, ANKLE_ROLL_L = (
    "hip_roll_L",
    "hip_pitch_L",
    "ankle_pitch_L",
    "ankle_roll_L",
)
HIP_ROLL_R, HIP_PITCH_R, ANKLE_PITCH_R, ANKLE_ROLL_R = (
    "hip_roll_R",
    "hip_pitch_R",
    "ankle_pitch_R",
    "ankle_roll_R",
)
JOINTS = (
    HIP_ROLL_L,
    HIP_PITCH_L,
    ANKLE_PITCH_L,
    ANKLE_ROLL_L,
    HIP_ROLL_R,
    HIP_PITCH_R,
    ANKLE_PITCH_R,
    ANKLE_ROLL_R,
)

# --- Hip couplings (Section 2.2): equality constraints and the tendons the hip motors drive -------
EQ_DIFFERENTIAL = "differential"  # hip_pitch_L = -hip_pitch_R
EQ_PARALLEL_SWAY = "parallel_sway"  # hip_roll_L = hip_roll_R
TENDON_DIFFERENTIAL = "hip_differential"  # length = -hip_pitch_L = hip_pitch_R
TENDON_SWAY = "hip_sway"  # length = hip_roll_L = hip_roll_R

# --- Actuators (action order) ----------------------------------------------------------------------
ACT_HIP_DIFFERENTIAL = "hip_differential"
ACT_HIP_SWAY = "hip_sway"
ACT_ANKLE_PITCH_L, ACT_ANKLE_ROLL_L = "ankle_pitch_L", "ankle_roll_L"
ACT_ANKLE_PITCH_R, ACT_ANKLE_ROLL_R = "ankle_pitch_R", "ankle_roll_R"
ACTUATORS = (
    ACT_HIP_DIFFERENTIAL,
    ACT_HIP_SWAY,
    ACT_ANKLE_PITCH_L,
    ACT_ANKLE_ROLL_L,
    ACT_ANKLE_PITCH_R,
    ACT_ANKLE_ROLL_R,
)
N_ACTUATORS = len(ACTUATORS)

# --- Contact pads, load cells and sites ------------------------------------------------------------
CORNERS = ("front_outer", "front_inner", "rear_outer", "rear_inner")
PADS_L = tuple(f"pad_L_{c}" for c in CORNERS)
PADS_R = tuple(f"pad_R_{c}" for c in CORNERS)
PADS = PADS_L + PADS_R
LOAD_CELLS_L = tuple(f"load_L_{c}" for c in CORNERS)
LOAD_CELLS_R = tuple(f"load_R_{c}" for c in CORNERS)
LOAD_CELLS = LOAD_CELLS_L + LOAD_CELLS_R  # site and sensor names alike
N_LOAD_CELLS = len(LOAD_CELLS)
SOLE_L, SOLE_R = "sole_L", "sole_R"
IMU_SITE = "imu"
FLOOR = "floor"
FLOOR_FRAME = "floor_frame"  # mocap body carrying the floor
KEYFRAME_HOME = "home"

# --- Sensors, in the MJCF's order: the observation is sensordata[: OBS_SENSOR_DIM] ---------------
ENCODERS = tuple(f"enc_{a}" for a in ACTUATORS)
ENCODER_VELOCITIES = tuple(f"encvel_{a}" for a in ACTUATORS)
IMU_GYRO, IMU_ACCEL, IMU_QUAT = "imu_gyro", "imu_accel", "imu_quat"

# Slices of the observation vector (and of MjData.sensordata, which it copies).
OBS_ENCODER_POS = slice(0, 6)  # motor-axis angles [rad], ACTUATORS order
OBS_ENCODER_VEL = slice(6, 12)  # motor-axis velocities [rad/s]
OBS_LOAD_CELLS = slice(12, 20)  # normal forces [N], LOAD_CELLS order
OBS_GYRO = slice(20, 23)  # angular velocity, IMU frame [rad/s]
OBS_ACCEL = slice(23, 26)  # specific force, IMU frame [m/s^2]
OBS_QUAT = slice(26, 30)  # orientation of the IMU in the world frame (w, x, y, z)
OBS_SENSOR_DIM = 30
# After the observation, not observed: contact counts of the parts that must not touch the floor.
FALL_CONTACT_SENSORS = ("contact_torso", "contact_leg_L", "contact_leg_R")
SENSOR_FALL_CONTACTS = slice(30, 33)
OBS_SLOPE = slice(30, 32)  # only with observe_slope=True: (slope, cross slope) [rad]

OBSERVATION_NAMES = (
    tuple(f"{a}_angle" for a in ACTUATORS)
    + tuple(f"{a}_velocity" for a in ACTUATORS)
    + LOAD_CELLS
    + ("gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z")
    + ("quat_w", "quat_x", "quat_y", "quat_z")
)

"""Motor model of the paper's drives (Section 2.3): maxon RE25 DC motors behind planetary gearheads.

The paper names the motor (maxon RE25) and the reduction ratios (hip 111:1, ankle pitch 28:1, ankle
roll 66:1) but no winding. We take the 24 V, 20 W graphite-brush winding (maxon order no. 118752),
the common choice for a 24 V robot supply. Figures from the maxon catalogue data sheet of that motor:

    torque constant         k_t  = 23.5 mN m / A
    terminal resistance     R    = 2.32 ohm
    rotor inertia           J_m  = 10.7 g cm^2   = 1.07e-6 kg m^2
    max. continuous torque  T_c  = 28.8 mN m
    no-load current         I_0  = 0.0319 A  at no-load speed n_0 = 9660 rpm

and for the gearheads (maxon GP 32 A planetary, catalogue "max. efficiency"):

    2 stages (28:1)         eta = 0.75
    3 stages (66:1, 111:1)  eta = 0.70

Joint-side (output) quantities for a gear ratio N:

    torque limit     tau_max = T_c * peak_factor * N * eta     (peak_factor = 2: the drivers allow a
                                                              short overload; continuous = 1)
    armature         I_a = J_m * N^2                          (reflected rotor inertia)
    damping          b = (k_t^2 / R + k_t I_0 / omega_0) * N^2 (back-EMF of a voltage-driven winding,
                                                              plus the no-load friction as viscous)

Limitation: the actuator's torque is capped at ``tau_max`` before the damping acts, so under a full
command the joint's top speed is ``tau_max / b`` (about 1.5 rad/s at the hip), below the RE25's no-load
speed behind the gear (9660 rpm / 111 = 9.1 rad/s); a voltage-limited motor model (``tau = k_t (V -
k_e omega) / R``, capped by the current limit) would lift it.

The MJCF (``assets/biped.xml``) carries these values in its default classes; ``tests/test_model.py``
checks that the compiled model matches :func:`drive_parameters`, so this module is the derivation and
the XML the single place the simulator reads them from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# maxon RE25, 20 W, 24 V winding (order no. 118752), catalogue data sheet.
K_T = 23.5e-3  # torque constant [N m / A]
R_TERMINAL = 2.32  # terminal resistance [ohm]
J_ROTOR = 10.7e-7  # rotor inertia [kg m^2]
T_CONTINUOUS = 28.8e-3  # max. continuous torque [N m]
I_NO_LOAD = 0.0319  # no-load current [A]
OMEGA_NO_LOAD = 9660.0 * 2.0 * math.pi / 60.0  # no-load speed [rad/s]
PEAK_FACTOR = 2.0  # short-term overload the drivers allow, relative to T_CONTINUOUS

# Reduction ratios, Section 2.3, and the gearhead efficiency of their stage count.
GEAR_HIP = 111.0
GEAR_ANKLE_PITCH = 28.0
GEAR_ANKLE_ROLL = 66.0
EFFICIENCY = {GEAR_HIP: 0.70, GEAR_ANKLE_ROLL: 0.70, GEAR_ANKLE_PITCH: 0.75}


@dataclass(frozen=True)
class DriveParameters:
    """Output-side parameters of one geared RE25 drive."""

    gear: float
    efficiency: float
    torque_limit: float  # [N m], peak
    torque_continuous: float  # [N m]
    armature: float  # [kg m^2]
    damping: float  # [N m s / rad]


def drive_parameters(gear: float, peak_factor: float = PEAK_FACTOR) -> DriveParameters:
    """Joint-side torque limit, armature and damping of an RE25 behind a gear of ratio ``gear``."""
    if gear not in EFFICIENCY:
        raise ValueError(f"unknown gear ratio {gear}; the robot has {sorted(EFFICIENCY)}")
    if peak_factor <= 0:
        raise ValueError(f"peak_factor must be positive, got {peak_factor}")
    eta = EFFICIENCY[gear]
    b_motor = K_T**2 / R_TERMINAL + K_T * I_NO_LOAD / OMEGA_NO_LOAD
    return DriveParameters(
        gear=gear,
        efficiency=eta,
        torque_limit=T_CONTINUOUS * peak_factor * gear * eta,
        torque_continuous=T_CONTINUOUS * gear * eta,
        armature=J_ROTOR * gear**2,
        damping=b_motor * gear**2,
    )


HIP = drive_parameters(GEAR_HIP)
ANKLE_PITCH = drive_parameters(GEAR_ANKLE_PITCH)
ANKLE_ROLL = drive_parameters(GEAR_ANKLE_ROLL)

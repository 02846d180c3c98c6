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

Joint-side (output) quantities for a gear ratio N, with the gearhead's efficiency eta taken on the
torque that the winding's current makes (tau = eta N k_t i, the data sheet's forward efficiency; the
same eta then divides the current of a joint torque, so the heat and the torque come from one current):

    peak torque      tau_peak = eta N k_t i_peak = T_c * peak_factor * N * eta
                                                  (i_peak = peak_factor T_c / k_t: the drivers' current
                                                  limit, a short overload of 2x; continuous = 1)
    armature         I_a = J_m * N^2              (reflected rotor inertia)

The drive (:class:`Drive`, the env's ``drive`` and ``supply_voltage`` arguments) turns the normalised
action u in [-1, 1] into joint torque:

``drive="voltage"`` (default): a voltage-mode driver, terminal voltage u V_s, with the current limit
i_peak. The winding's current is i = (u V_s - k_e N omega) / R (k_e = k_t in SI units), so

    tau = clip(G u - b omega, -tau_peak, tau_peak)                                  (the envelope)
    G = eta N k_t V_s / R                     stall torque at full command
    b = eta N^2 (k_t k_e / R + k_t I_0 / omega_0)
                                              back-EMF damping, plus the no-load friction as viscous
                                              (0.3 % of it)

i.e. the data sheet's torque-speed line of the supply, cut by the current limit: at 24 V the hip keeps
its peak torque up to (G - tau_peak) / b = 7.0 rad/s and stops at G / b = 9.2 rad/s. The small-signal
plant is a torque command G u minus the back-EMF damping b omega, which is what the paper's low K_d
relies on (``../control/stability.py``); a controller that wants the torque tau sends u = tau / G
(:attr:`Drive.action_scale`), with no compensation of the back-EMF. The MJCF carries it natively: a
``<general>`` actuator with gain G, an affine velocity bias -b and ``forcerange`` +-tau_peak (MuJoCo
clamps the force after the bias, so the clamp is the current limit), gear 1 (the actuator force is the
joint-side torque [N m]); the joints carry no damping of their own.

``drive="current"``: the paper's wording ("motor drivers ... supplied the electric current required",
Section 4.1): a current loop, tau = u tau_peak, with no back-EMF damping inside the loop, as long as the
supply can drive that current, |i| <= (V_s -+ k_e N omega) / R, i.e. the torque stays within
[-G - b omega, G - b omega] (applied at every physics step). The only damping left is mechanical: the
motor's no-load friction k_t I_0 (the data sheet's no-load current) behind the gear, eta N k_t I_0, as
Coulomb friction (MuJoCo ``frictionloss`` on the motor axes; about 11 % more time per ``mj_step``,
which is why the voltage drive keeps its viscous equivalent instead).

Where a figure is missing from the data sheet (the gearhead's friction), the motor's own is used and
the gearhead's losses are the efficiency on the torque.

The MJCF (``assets/biped.xml``) carries these values in its default classes; ``tests/model/test_model.py``
checks that the compiled model matches :func:`drive_parameters`, so this module is the derivation and
the XML the single place the simulator reads them from.

Thermal load (:class:`WindingThermalModel`): the data sheet's two-node model of the motor, winding
(w) and housing (h), from the same catalogue page (thermal data of the RE25, 118752):

    thermal resistance housing-ambient                          R_th1 = 14.0 K/W
    thermal resistance winding-housing                          R_th2 = 3.1 K/W
    thermal time constant winding        tau_w = C_w R_th2     = 12.5 s
    thermal time constant motor          tau_m = C_h R_th1     = 612 s
    max. winding temperature             T_max = 125 deg C (graphite brushes)

    C_w dT_w/dt = P - (T_w - T_h) / R_th2                         (winding node)
    C_h dT_h/dt = (T_w - T_h) / R_th2 - (T_h - T_a) / R_th1       (housing node)
    P = I^2 R_25 (1 + alpha_Cu (T_w - 25 deg C))                  (Joule losses, copper alpha = 0.0039/K)
    I = tau / (N eta k_t)                                         (tau the joint-side torque)

so that the steady state of a constant loss P is T_w = T_a + P (R_th1 + R_th2). The winding's
continuous rating is its thermal limit: T_c is the torque at which a winding at 25 deg C ambient
settles near T_max.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from biped_slope_env.validation import check_int

# maxon RE25, 20 W, 24 V winding (order no. 118752), catalogue data sheet.
K_T = 23.5e-3  # torque constant [N m / A]
R_TERMINAL = 2.32  # terminal resistance [ohm]
J_ROTOR = 10.7e-7  # rotor inertia [kg m^2]
T_CONTINUOUS = 28.8e-3  # max. continuous torque [N m]
I_NO_LOAD = 0.0319  # no-load current [A]
OMEGA_NO_LOAD = 9660.0 * 2.0 * math.pi / 60.0  # no-load speed [rad/s]
PEAK_FACTOR = 2.0  # short-term overload the drivers allow, relative to T_CONTINUOUS
SUPPLY_VOLTAGE = 24.0  # [V], the winding's nominal voltage: the drivers' supply by default
MAX_SUPPLY_VOLTAGE = 48.0  # [V], the largest supply_voltage accepted
DRIVE_MODES = ("voltage", "current")
DEFAULT_DRIVE = "voltage"
# Thermal data, same data sheet.
R_TH_HOUSING_AMBIENT = 14.0  # R_th1 [K/W]
R_TH_WINDING_HOUSING = 3.1  # R_th2 [K/W]
TAU_WINDING = 12.5  # thermal time constant of the winding, C_w R_th2 [s]
TAU_MOTOR = 612.0  # thermal time constant of the motor, C_h R_th1 [s]
T_WINDING_MAX = 125.0  # max. winding temperature [deg C]
ALPHA_CU = 0.0039  # temperature coefficient of copper's resistance [1/K]
T_REFERENCE = 25.0  # temperature of the data sheet's terminal resistance [deg C]
T_AMBIENT = 25.0  # [deg C], the data sheet's rating conditions

# Reduction ratios, Section 2.3, and the gearhead efficiency of their stage count.
GEAR_HIP = 111.0
GEAR_ANKLE_PITCH = 28.0
GEAR_ANKLE_ROLL = 66.0
EFFICIENCY = {GEAR_HIP: 0.70, GEAR_ANKLE_ROLL: 0.70, GEAR_ANKLE_PITCH: 0.75}


@dataclass(frozen=True)
class DriveParameters:
    """Output-side parameters of one geared RE25 drive (module docstring)."""

    gear: float
    efficiency: float
    torque_limit: float  # [N m], peak: eta N k_t i_peak, the drivers' current limit
    torque_continuous: float  # [N m]
    armature: float  # [kg m^2]
    damping: float  # [N m s / rad], eta N^2 (k_t k_e / R + k_t I_0 / omega_0): back-EMF + friction
    friction: float  # [N m], eta N k_t I_0: the no-load friction as Coulomb friction

    def stall_torque(self, supply_voltage: float = SUPPLY_VOLTAGE) -> float:
        """G = eta N k_t V_s / R [N m]: the voltage drive's torque at full command and standstill."""
        return self.efficiency * self.gear * K_T * supply_voltage / R_TERMINAL


def drive_parameters(gear: float, peak_factor: float = PEAK_FACTOR) -> DriveParameters:
    """Joint-side torque limit, armature, damping and friction of an RE25 behind a gear of ratio ``gear``."""
    if gear not in EFFICIENCY:
        raise ValueError(f"unknown gear ratio {gear}; the robot has {sorted(EFFICIENCY)}")
    if peak_factor <= 0:
        raise ValueError(f"peak_factor must be positive, got {peak_factor}")
    eta = EFFICIENCY[gear]
    b_motor = K_T * K_T / R_TERMINAL + K_T * I_NO_LOAD / OMEGA_NO_LOAD
    return DriveParameters(
        gear=gear,
        efficiency=eta,
        torque_limit=T_CONTINUOUS * peak_factor * gear * eta,
        torque_continuous=T_CONTINUOUS * gear * eta,
        armature=J_ROTOR * gear**2,
        damping=eta * b_motor * gear**2,
        friction=eta * gear * K_T * I_NO_LOAD,
    )


HIP = drive_parameters(GEAR_HIP)
ANKLE_PITCH = drive_parameters(GEAR_ANKLE_PITCH)
ANKLE_ROLL = drive_parameters(GEAR_ANKLE_ROLL)
# The six drives in the action order (constants.ACTUATORS).
DRIVES = (HIP, HIP, ANKLE_PITCH, ANKLE_ROLL, ANKLE_PITCH, ANKLE_ROLL)
# Peak torque of each actuator [N m], action order: the drivers' current limit.
TORQUE_LIMITS = np.array([d.torque_limit for d in DRIVES])
# The supply below which the drivers cannot drive the peak current even at standstill: R i_peak [V].
MIN_SUPPLY_VOLTAGE = R_TERMINAL * PEAK_FACTOR * T_CONTINUOUS / K_T


class Drive:
    """The six drives of one env: how the normalised action becomes joint torque (module docstring).

    ``Drive(mode="voltage", supply_voltage=24.0)``. ``mode``: "voltage" (the default: a voltage-mode
    driver with the current limit, tau = clip(G u - b omega, +-tau_peak)) or "current" (a current loop,
    tau = u tau_peak within the supply's voltage limit, no back-EMF damping). Per actuator, action
    order: :attr:`action_scale` [N m per unit action: what a controller divides its torque by],
    :attr:`torque_limits`, :attr:`stall_torque` G, :attr:`damping` (the actuator's velocity bias, 0 in
    current mode) and :attr:`friction` (the Coulomb friction the current drive adds).
    """

    def __init__(self, mode: str = DEFAULT_DRIVE, supply_voltage: float = SUPPLY_VOLTAGE):
        if mode not in DRIVE_MODES:
            raise ValueError(f"drive must be one of {list(DRIVE_MODES)}, got {mode!r}")
        if isinstance(supply_voltage, bool | str | bytes):
            raise ValueError(f"supply_voltage must be a number of volts, got {supply_voltage!r}")
        try:
            v = float(supply_voltage)
        except (TypeError, ValueError):
            raise ValueError(f"supply_voltage must be a number of volts, got {supply_voltage!r}") from None
        if not (math.isfinite(v) and MIN_SUPPLY_VOLTAGE <= v <= MAX_SUPPLY_VOLTAGE):
            raise ValueError(
                f"supply_voltage must lie in [{MIN_SUPPLY_VOLTAGE:.2f}, {MAX_SUPPLY_VOLTAGE}] V (from R "
                f"i_peak, below which the peak current cannot flow, to twice the winding's 24 V), got {v}"
            )
        self.mode, self.supply_voltage = mode, v
        n = len(DRIVES)
        self.torque_limits = np.array([d.torque_limit for d in DRIVES])
        self.stall_torque = np.array([d.stall_torque(v) for d in DRIVES])
        self.back_emf_damping = np.array([d.damping for d in DRIVES])
        current = mode == "current"
        self.action_scale = self.torque_limits.copy() if current else self.stall_torque.copy()
        self.damping = np.zeros(n) if current else self.back_emf_damping.copy()
        self.friction = np.array([d.friction for d in DRIVES]) if current else np.zeros(n)
        # Winding current per unit of joint torque: 1 / (N eta k_t).
        self.amps_per_torque = np.array([1.0 / (d.gear * d.efficiency * K_T) for d in DRIVES])
        self._limits = (
            self.stall_torque.tolist(),
            self.back_emf_damping.tolist(),
            self.torque_limits.tolist(),
        )

    def __repr__(self) -> str:
        return f"Drive(mode={self.mode!r}, supply_voltage={self.supply_voltage})"

    def torque(self, u, omega) -> np.ndarray:
        """Joint-side torque [N m] of the normalised action ``u`` at the motor-axis speed ``omega``
        [rad/s]: the closed form of what the simulator applies (friction left out)."""
        u = np.clip(np.asarray(u, dtype=float), -1.0, 1.0)
        omega = np.asarray(omega, dtype=float)
        g, b, t = self.stall_torque, self.back_emf_damping, self.torque_limits
        if self.mode == "current":
            return np.clip(u * t, np.maximum(-t, -g - b * omega), np.minimum(t, g - b * omega))
        return np.clip(g * u - self.damping * omega, -t, t)

    def no_load_speed(self) -> np.ndarray:
        """Each axis's speed [rad/s] under full command with no load: G / b (the supply's back-EMF
        limit, both modes; friction left out)."""
        return self.stall_torque / self.back_emf_damping

    def command_limits(self, omega: list[float]) -> tuple[list[float], list[float]]:
        """Current mode: the bounds of the normalised command at these axis speeds [rad/s], from the
        supply's voltage limit |i| <= (V_s -+ k_e N omega) / R, within [-1, 1]."""
        lo, hi = [], []
        for w, g, b, t in zip(omega, *self._limits, strict=True):
            lo.append(max(-1.0, (-g - b * w) / t))
            hi.append(min(1.0, (g - b * w) / t))
        return lo, hi


def winding_current(torque: float, drive: DriveParameters) -> float:
    """Motor current I = tau / (N eta k_t) [A] of the joint-side torque ``tau`` [N m]."""
    return torque / (drive.gear * drive.efficiency * K_T)


@dataclass(frozen=True)
class ThermalParameters:
    """The two-node thermal model's figures (module docstring; data sheet values by default)."""

    r_th1: float = R_TH_HOUSING_AMBIENT  # housing-ambient [K/W]
    r_th2: float = R_TH_WINDING_HOUSING  # winding-housing [K/W]
    tau_winding: float = TAU_WINDING  # [s]
    tau_motor: float = TAU_MOTOR  # [s]
    resistance: float = R_TERMINAL  # at t_reference [ohm]
    alpha: float = ALPHA_CU  # [1/K]
    t_reference: float = T_REFERENCE  # [deg C]
    ambient: float = T_AMBIENT  # [deg C]
    t_max: float = T_WINDING_MAX  # [deg C]

    def __post_init__(self):
        for name in ("r_th1", "r_th2", "tau_winding", "tau_motor", "resistance"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"ThermalParameters.{name} must be a finite number > 0, got {v!r}")
        for name in ("alpha", "t_reference", "ambient", "t_max"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"ThermalParameters.{name} must be finite, got {getattr(self, name)!r}")
        if self.ambient >= self.t_max:
            raise ValueError(f"ambient ({self.ambient}) must be below t_max ({self.t_max}) deg C")

    @property
    def c_winding(self) -> float:
        """Heat capacity of the winding C_w = tau_w / R_th2 [J/K]."""
        return self.tau_winding / self.r_th2

    @property
    def c_housing(self) -> float:
        """Heat capacity of the housing C_h = tau_m / R_th1 [J/K]."""
        return self.tau_motor / self.r_th1

    def system(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) of dx/dt = A x + b P, x = (T_w - T_a, T_h - T_a) [K], P the winding's loss [W]."""
        cw, ch, r1, r2 = self.c_winding, self.c_housing, self.r_th1, self.r_th2
        a = np.array([[-1 / (r2 * cw), 1 / (r2 * cw)], [1 / (r2 * ch), -1 / (r2 * ch) - 1 / (r1 * ch)]])
        return a, np.array([1 / cw, 0.0])

    def loss(self, current: float, t_winding: float) -> float:
        """Joule loss P = I^2 R_25 (1 + alpha (T_w - 25)) [W]."""
        return current * current * self.resistance * (1.0 + self.alpha * (t_winding - self.t_reference))

    def steady_state(self, current: float) -> tuple[float, float]:
        """(T_w, T_h) [deg C] at a constant current [A]: T_w = T_a + P(T_w) (R_th1 + R_th2), solved for T_w
        with the resistance's rise (inf where the losses outgrow the cooling: thermal runaway)."""
        k = current * current * self.resistance * (self.r_th1 + self.r_th2)
        denom = 1.0 - k * self.alpha
        if denom <= 0:
            return math.inf, math.inf
        t_w = (self.ambient + k * (1.0 - self.alpha * (self.t_reference))) / denom
        p = self.loss(current, t_w)
        return t_w, self.ambient + p * self.r_th1

    def continuous_current(self) -> float:
        """The current [A] whose steady state is T_w = t_max."""
        p = (self.t_max - self.ambient) / (self.r_th1 + self.r_th2)
        return math.sqrt(p / (self.resistance * (1.0 + self.alpha * (self.t_max - self.t_reference))))


def discretize_2x2(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[tuple[float, ...], tuple[float, float]]:
    """Zero-order-hold discretisation of dx/dt = A x + b P for a 2 x 2 ``a`` with real, distinct
    eigenvalues (an RC network's): ``A_d = exp(A dt)`` row-major and ``B_d = int_0^dt exp(A s) ds b``.

    In closed form on Python floats, so that the constants are the same bits on every CPU
    (``scipy.linalg.expm`` and ``numpy.linalg.solve`` run on BLAS/LAPACK kernels chosen by the
    processor, whose last bits differ from one CPU model to another). Sylvester's formula for a
    function f of A with eigenvalues l1 != l2, ``f(A) = (f(l1) (A - l2 I) - f(l2) (A - l1 I)) / (l1 - l2)``,
    with ``f(l) = expm1(l dt)`` for ``A_d - I`` and ``f(l) = expm1(l dt) / l`` for the integral.
    """
    (a11, a12), (a21, a22) = np.asarray(a, dtype=float).tolist()
    b1, b2 = np.asarray(b, dtype=float).tolist()
    half_trace, det = 0.5 * (a11 + a22), a11 * a22 - a12 * a21
    disc = half_trace * half_trace - det
    if not disc > 0.0 or det == 0.0:
        raise ValueError(f"the thermal system needs real, distinct, non-zero eigenvalues; got A = {a!r}")
    root = math.sqrt(disc)
    l1, l2 = half_trace + root, half_trace - root

    def sylvester(f1: float, f2: float) -> tuple[float, float, float, float]:
        c1, c2 = f1 / (l1 - l2), f2 / (l1 - l2)
        off = c1 - c2
        return c1 * (a11 - l2) - c2 * (a11 - l1), off * a12, off * a21, c1 * (a22 - l2) - c2 * (a22 - l1)

    e1, e2 = math.expm1(l1 * dt), math.expm1(l2 * dt)
    m11, m12, m21, m22 = sylvester(e1, e2)  # A_d - I
    f11, f12, f21, f22 = sylvester(e1 / l1, e2 / l2)  # int_0^dt exp(A s) ds
    return (1.0 + m11, m12, m21, 1.0 + m22), (f11 * b1 + f12 * b2, f21 * b1 + f22 * b2)


class WindingThermalModel:
    """Winding and housing temperatures of ``n`` motors, stepped at ``dt`` [s] (module docstring).

    Exact for a loss held over each step (zero-order hold: x' = A_d x + B_d P with A_d = exp(A dt)), the
    loss taken at the step's start temperature. :meth:`step` works on Python floats: it runs in the
    env's step, where NumPy's per-call overhead would dwarf these 2 x 6 states. Its one formula,
    :meth:`advance`, takes arrays as well (N rows x 6 motors of a batched step, the same bits per row).
    """

    def __init__(self, n: int, dt: float, params: ThermalParameters | None = None):
        check_int("n", n, 1)
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0 s, got {dt!r}")
        self.params = p = params or ThermalParameters()
        self.n, self.dt = n, float(dt)
        (self._a11, self._a12, self._a21, self._a22), (self._b1, self._b2) = discretize_2x2(*p.system(), dt)
        self._k = p.resistance
        self._alpha, self._t_ref, self._ambient = p.alpha, p.t_reference, p.ambient
        self.reset()

    def reset(self, winding: Sequence[float] | None = None, housing: Sequence[float] | None = None) -> None:
        """Temperatures [deg C] at the start (ambient by default)."""
        self.winding = [self._ambient] * self.n if winding is None else [float(t) for t in winding]
        self.housing = [self._ambient] * self.n if housing is None else [float(t) for t in housing]
        if len(self.winding) != self.n or len(self.housing) != self.n:
            raise ValueError(f"winding and housing temperatures must be {self.n} values each")

    def step(self, currents: Sequence[float]) -> list[float]:
        """Advance one ``dt`` with these motor currents [A] (held over the step); the winding temperatures."""
        w, h, advance = self.winding, self.housing, self.advance
        for i, current in enumerate(currents):
            w[i], h[i] = advance(w[i], h[i], current)
        return w

    def advance(self, t_winding, t_housing, current) -> tuple:
        """One ``dt`` of one motor from (T_w, T_h) [deg C] at ``current`` [A]: the new (T_w, T_h). Only + - *
        on its arguments, so each may also be an array (one entry per motor and row of a batched step),
        and every entry gets the bits of the float call."""
        ta = self._ambient
        p = current * current * self._k * (1.0 + self._alpha * (t_winding - self._t_ref))  # Joule loss at T_w
        xw, xh = t_winding - ta, t_housing - ta
        return (
            ta + self._a11 * xw + self._a12 * xh + self._b1 * p,
            ta + self._a21 * xw + self._a22 * xh + self._b2 * p,
        )

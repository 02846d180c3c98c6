"""The drives' heat over an episode: one env's six winding temperatures.

:class:`Windings` steps the maxon RE25's two-node thermal model (:class:`biped_slope_env.model.motor
.WindingThermalModel`) with each drive's winding current, joint torque / (gear x efficiency x k_t): the
actuator force (the joint-side torque) times the drive's amperes per unit of force. A randomised motor
strength s scales the gear as it scales k_t, so the current of a force is the same. The env reports the
windings in ``info["winding_temp_c"]`` and, with ``truncate_on_overheat``, truncates past the data sheet's
maximum (:meth:`Windings.overheated`).
"""

from __future__ import annotations

from collections.abc import Sequence

from biped_slope_env.model import motor


class Windings:
    """The six windings' temperatures [deg C] (``thermal.winding``; ``thermal.housing`` the housings'),
    from the ambient of ``params`` at every :meth:`reset`."""

    def __init__(self, drive: motor.Drive, n: int, dt: float, params: motor.ThermalParameters):
        self.thermal = motor.WindingThermalModel(n, dt, params)
        self.amps_per_force = drive.amps_per_torque.tolist()
        self.t_max = params.t_max  # [deg C] the winding's maximum

    def reset(self) -> None:
        self.thermal.reset()

    def step(self, forces: Sequence[float]) -> list[float]:
        """One control step at these actuator forces (held over it); the winding temperatures."""
        return self.thermal.step([f * c for f, c in zip(forces, self.amps_per_force, strict=True)])

    def overheated(self, windings: Sequence[float]) -> bool:
        """Whether a winding is past its maximum."""
        return max(windings) > self.t_max


__all__ = ["Windings"]

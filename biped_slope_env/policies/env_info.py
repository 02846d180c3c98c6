"""What a policy reads of the env it runs on: the control period and the drive (nothing else)."""

from __future__ import annotations

from biped_slope_env.model import motor


def env_dt(env) -> float:
    """Control period of a (wrapped) Gymnasium env or of a VecEnv of BipedSlope envs [s]."""
    if hasattr(env, "get_attr") and hasattr(env, "num_envs"):  # an SB3 VecEnv
        dts = [float(d) for d in env.get_attr("dt")]
        if len(set(dts)) != 1:
            raise ValueError(f"the VecEnv's envs must share one control period, got dt = {sorted(set(dts))}")
        return dts[0]
    base = getattr(env, "unwrapped", env)
    if not hasattr(base, "dt"):
        raise ValueError(
            f"env must be a BipedSlope env (or a wrapper or VecEnv of one) with a dt, got {env!r}"
        )
    return float(base.dt)


def env_drive(env) -> motor.Drive:
    """The :class:`~biped_slope_env.model.motor.Drive` of a (wrapped) BipedSlope env or a VecEnv of them
    (the default drive for ``None`` or an env without one): what turns a torque into an action."""
    if env is None:
        return motor.Drive()
    if hasattr(env, "get_attr") and hasattr(env, "num_envs"):  # an SB3 VecEnv
        drives = env.get_attr("drive")
        kinds = {(d.mode, d.supply_voltage) for d in drives}
        if len(kinds) != 1:
            raise ValueError(f"the VecEnv's envs must share one drive, got {sorted(kinds)}")
        return drives[0]
    drive = getattr(getattr(env, "unwrapped", env), "drive", None)
    return drive if isinstance(drive, motor.Drive) else motor.Drive()

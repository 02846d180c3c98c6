"""``biped-slope video``: a clip of a policy walking on a slope, filmed from the side (headless).

    biped-slope video --policy cop --slope 5 [--cross-slope 0] --seconds 20 --out walk.mp4 [--gif]
                      [--terrain ramps] [--versus cop]

A tracking camera follows the hip structure from the robot's right side, nearly level, so the walk goes
left to right and the tilted floor shows the gradient. Rendering is off-screen (``mujoco.Renderer``,
``MUJOCO_GL=egl`` unless set otherwise); MP4 is written with imageio-ffmpeg (H.264), GIF with pillow.
``--speed`` plays the walk faster than real time (the gait is slow), which also keeps files small.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

# Side view from the robot's right side (the walk goes to the right), nearly level so that the tilted
# floor shows the gradient; a tracking camera that follows the hip structure's subtree CoM.
SIDE_CAMERA = {"distance": 0.75, "azimuth": 90.0, "elevation": -6.0}


def _check(name: str, value: Any, low: float, high: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and low <= v <= high):
        raise ValueError(f"{name} must lie in [{low}, {high}], got {value!r}")
    return v


def _make(policy: str, env_kwargs: dict[str, Any] | None = None):
    """(env, policy): a policy spec of ``make_policy`` (a name or the folder of a saved model, and the env
    it was trained on, in the world of ``env_kwargs``: the evaluation's rule, every policy meets the same
    floor); UsageError naming the allowed specs otherwise."""
    import biped_slope_env  # noqa: F401  (registers the env ids)
    from biped_slope_env.eval.runner import build_policy

    return build_policy(policy, env_kwargs)


def record_video(
    out: str | Path,
    policy: str = "cop",
    slope_deg: float = 5.0,
    cross_slope_deg: float = 0.0,
    seconds: float = 20.0,
    gif: bool | None = None,
    fps: float = 20.0,
    speed: float = 1.0,
    width: int = 480,
    height: int = 300,
    seed: int = 0,
    terrain: str = "plane",
    versus: str | None = None,
) -> dict[str, Any]:
    """Run one episode and write it to ``out``; returns what was recorded (distance, end, frames, size).

    ``gif`` defaults to the file's suffix (``.gif``). A frame is rendered every ``speed / fps`` seconds
    of simulated time and the clip plays at ``fps``, so it lasts ``seconds / speed``. The episode stops
    early on a fall (the clip then ends there). ``terrain="ramps"`` films a ramps profile drawn from
    ``seed`` with its gradients within +-|slope|; ``versus`` (a second policy) films the same episode
    seed with it and puts the two clips side by side, the first on the left.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    out = Path(out)
    gif = out.suffix.lower() == ".gif" if gif is None else bool(gif)
    if gif and out.suffix.lower() != ".gif":
        out = out.with_suffix(".gif")
    if not gif and out.suffix.lower() not in (".mp4", ".m4v", ".mov"):
        raise ValueError(f"out must end in .mp4 (or .gif with --gif), got {str(out)!r}")
    slope_deg = _check("slope", slope_deg, -30.0, 30.0)
    cross_slope_deg = _check("cross slope", cross_slope_deg, -30.0, 30.0)
    seconds = _check("seconds", seconds, 0.1, 600.0)
    fps = _check("fps", fps, 1.0, 60.0)
    speed = _check("speed", speed, 0.1, 20.0)
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, int) or not 64 <= v <= 1280:
            raise ValueError(f"{name} must be an integer in [64, 1280] pixels, got {v!r}")
    if not gif and (width % 2 or height % 2):
        raise ValueError(f"MP4 needs an even width and height, got {width} x {height}")

    import imageio.v3 as iio

    if terrain not in ("plane", "ramps"):
        raise ValueError(f"terrain must be 'plane' or 'ramps', got {terrain!r}")
    if terrain == "ramps":  # a profile drawn from the seed, its gradients within +-|slope|
        env_kwargs = {"terrain": "ramps", "slope_range_deg": (-abs(slope_deg), abs(slope_deg))}
        options = {"cross_slope_deg": cross_slope_deg}
    else:
        env_kwargs, options = {}, {"slope_deg": slope_deg, "cross_slope_deg": cross_slope_deg}
    where = (
        f"ramps within +-{abs(slope_deg):g} deg" if terrain == "ramps" else f"slope {slope_deg:+g} deg"
    ) + (f", cross slope {cross_slope_deg:+g} deg" if cross_slope_deg else "")
    clips = [
        _episode(name, env_kwargs, options, where, seconds, fps, speed, width, height, seed)
        for name in ([policy] if versus is None else [policy, versus])
    ]
    n = max(len(c["frames"]) for c in clips)  # the shorter clip (a fall) holds its last frame
    frames = [
        np.concatenate([c["frames"][min(i, len(c["frames"]) - 1)] for c in clips], axis=1) for i in range(n)
    ]
    out.parent.mkdir(parents=True, exist_ok=True)
    if gif:  # pillow: frame duration in milliseconds
        iio.imwrite(out, np.stack(frames), extension=".gif", duration=1000.0 / fps, loop=0)
    else:
        iio.imwrite(
            out,
            np.stack(frames),
            extension=out.suffix,
            plugin="FFMPEG",
            fps=fps,
            codec="libx264",
            quality=6,
            macro_block_size=2,
        )
    result = {
        "out": str(out),
        "policy": policy,
        "versus": versus,
        "terrain": terrain,
        "slope_deg": slope_deg,
        "cross_slope_deg": cross_slope_deg,
        "simulated_s": clips[0]["simulated_s"],
        "distance_m": clips[0]["distance_m"],
        "end_reason": clips[0]["end_reason"],
        "frames": len(frames),
        "bytes": out.stat().st_size,
    }
    if versus is not None:
        result["versus_distance_m"] = clips[1]["distance_m"]
        result["versus_end_reason"] = clips[1]["end_reason"]
    return result


def _episode(policy, env_kwargs, options, where, seconds, fps, speed, width, height, seed) -> dict[str, Any]:
    """One episode of ``policy``, filmed from the side: frames, distance, end."""
    import mujoco
    from gymnasium.envs.mujoco.mujoco_rendering import OffScreenViewer  # picks the GL backend from MUJOCO_GL
    from PIL import Image, ImageDraw

    env, pi = _make(policy, env_kwargs)
    base = env.unwrapped
    viewer = OffScreenViewer(base.model, base.data, width, height)
    cam = viewer.cam
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = base.index.torso
    cam.distance, cam.azimuth, cam.elevation = (SIDE_CAMERA[k] for k in ("distance", "azimuth", "elevation"))
    label = f"{Path(policy).name}, {where}"

    def frame() -> np.ndarray:
        img = Image.fromarray(viewer.render("rgb_array"))
        ImageDraw.Draw(img).text((6, 4), f"{label}   t = {base.data.time:4.1f} s", fill=(235, 235, 235))
        return np.asarray(img)

    try:
        dt = base.dt
        steps = int(round(seconds / dt))
        every = max(1, int(round(speed / (fps * dt))))
        obs, info = env.reset(seed=seed, options=options)
        frames = [frame()]
        end = "time_limit"
        for t in range(steps):
            action, _ = pi.predict(obs, episode_start=np.array([t == 0]), deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            if (t + 1) % every == 0:
                frames.append(frame())
            if terminated or truncated:
                end = info.get("termination_reason") or info.get("truncation_reason") or "time_limit"
                frames.append(frame())
                break
    finally:
        viewer.free()
        env.close()
    return {
        "frames": frames,
        "simulated_s": (t + 1) * dt,
        "distance_m": float(info["distance"]),
        "end_reason": str(end),
    }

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
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.runner import Episode, EpisodeHooks, build_policy, run_episode
from biped_slope_env.validation import check_int

# Side view from the robot's right side (the walk goes to the right), nearly level so that the tilted
# floor shows the gradient; a tracking camera that follows the hip structure's subtree CoM.
SIDE_CAMERA = {"distance": 0.75, "azimuth": 90.0, "elevation": -6.0}


def _check(name: str, value: Any, low: float, high: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(v) and low <= v <= high):
        raise UsageError(f"{name} must lie in [{low}, {high}], got {value!r}")
    return v


def _make(policy: str, env_kwargs: dict[str, Any] | None = None):
    """(env, policy): a policy spec of ``make_policy`` (a name or the folder of a saved model, and the env
    it was trained on, in the world of ``env_kwargs``: the evaluation's rule, every policy meets the same
    floor); UsageError naming the allowed specs otherwise."""
    return build_policy(policy, env_kwargs)


def _video_path(out: str | Path | None, gif: bool) -> tuple[Path, bool]:
    """(the file, whether it is a GIF): ``out`` (default a fresh run folder's walk.mp4 or .gif), a GIF
    with ``gif`` or a .gif suffix; UsageError for another suffix than .mp4/.m4v/.mov."""
    if out is None:
        out = output_folder(None, "video") / ("walk.gif" if gif else "walk.mp4")
    out = Path(out)
    gif = bool(gif) or out.suffix.lower() == ".gif"
    if gif and out.suffix.lower() != ".gif":
        out = out.with_suffix(".gif")
    if not gif and out.suffix.lower() not in (".mp4", ".m4v", ".mov"):
        raise UsageError(f"out must end in .mp4 (or .gif with --gif), got {str(out)!r}")
    return out, gif


def _check_frame(width: Any, height: Any, colors: Any, gif: bool) -> None:
    for name, v in (("width", width), ("height", height)):
        check_int(name, v, 64, 1280)
    check_int("colors", colors, 2, 256)
    if not gif and (width % 2 or height % 2):
        raise UsageError(f"MP4 needs an even width and height, got {width} x {height}")


def _write_clip(out: Path, frames: list[np.ndarray], fps: float, gif: bool, colors: int) -> None:
    """The frames as a GIF (one palette of ``colors``) or an H.264 MP4 at ``fps``."""
    out.parent.mkdir(parents=True, exist_ok=True)
    if gif:
        write_gif(out, frames, fps, colors)
        return
    import imageio.v3 as iio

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


def record_video(
    out: str | Path | None = None,
    policy: str = "cop",
    slope_deg: opt.SlopeDeg = 5.0,
    cross_slope_deg: opt.CrossSlopeDeg = 0.0,
    seconds: float = 20.0,
    gif: bool = False,
    fps: float = 20.0,
    speed: float = 1.0,
    width: int = 480,
    height: int = 300,
    seed: int = 0,
    terrain: Literal["plane", "ramps"] = "plane",
    versus: str | None = None,
    colors: int = 64,
) -> dict[str, Any]:
    """The ``video`` job: run one episode and write it to ``out``; prints and returns what was recorded
    (distance, end, frames, size).

    A GIF is written with ``gif`` or for an ``out`` ending in ``.gif``. A frame is rendered every
    ``speed / fps`` seconds of simulated time and the clip plays at ``fps``, so it lasts
    ``seconds / speed``. The episode stops early on a fall (the clip then ends there). ``terrain="ramps"``
    films a ramps profile drawn from ``seed`` with its gradients within +-|slope|; ``versus`` (a second
    policy) films the same episode seed with it and puts the two clips side by side, the first on the
    left.

    Args:
        out: output file, .mp4 or .gif (default: a fresh runs/video/<time>/walk.mp4)
        policy: a policy of the registry: cop (the CoP-feedback gait), cop_fast, hold, zero, random, a
            shipped model's name or a saved model folder
        slope_deg: slope along the walk [deg] (positive uphill)
        cross_slope_deg: slope across it [deg] (positive: left higher)
        seconds: simulated time [s]
        gif: write a GIF (the suffix becomes .gif)
        colors: colours of a GIF's palette, 2-256 (one palette for every frame)
        fps: frames per second of the clip
        speed: playback speed relative to real time
        width: frame width [px]
        height: frame height [px]
        seed: episode seed
        terrain: plane (the slope), or ramps: a profile drawn from the seed, gradients within +-|slope|
        versus: a second policy, filmed on the same episode beside the first

    Returns:
        ``out``, ``policy``, ``versus``, ``terrain``, the slopes, ``simulated_s``, ``distance_m``,
        ``end_reason`` (and the second policy's), ``frames``, ``bytes``.

    Raises:
        UsageError: a bad argument (the message names what is allowed).
    """
    out, gif = _video_path(out, gif)
    os.environ.setdefault("MUJOCO_GL", "egl")
    slope_deg = _check("slope", slope_deg, -30.0, 30.0)
    cross_slope_deg = _check("cross slope", cross_slope_deg, -30.0, 30.0)
    seconds = _check("seconds", seconds, 0.1, 600.0)
    fps = _check("fps", fps, 1.0, 60.0)
    speed = _check("speed", speed, 0.1, 20.0)
    _check_frame(width, height, colors, gif)
    if terrain not in ("plane", "ramps"):
        raise UsageError(f"terrain must be 'plane' or 'ramps', got {terrain!r}")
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
    _write_clip(out, frames, fps, gif, colors)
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
    r = result
    print(
        f"{r['out']}: {r['frames']} frames, {r['bytes'] / 1e6:.2f} MB; {r['policy']} on "
        f"{r['terrain']} {r['slope_deg']:+g} deg (cross {r['cross_slope_deg']:+g}): "
        f"{r['distance_m']:.3f} m in {r['simulated_s']:.1f} s, {r['end_reason']}"
        + (
            f"; {r['versus']}: {r['versus_distance_m']:.3f} m, {r['versus_end_reason']}"
            if r["versus"]
            else ""
        )
    )
    return result


def write_gif(out: Path, frames: list[np.ndarray], fps: float, colors: int) -> None:
    """A looping GIF of RGB frames with one palette of ``colors`` colours for all of them (the middle
    frame's median cut, no dithering): the floor's checks do not flicker from frame to frame, and the file
    is about half of pillow's per-frame palettes with dithering."""
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    palette = images[len(images) // 2].quantize(colors=colors, method=Image.Quantize.MEDIANCUT)
    q = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    q[0].save(out, save_all=True, append_images=q[1:], duration=1000.0 / fps, loop=0, optimize=True)


class Film(EpisodeHooks):
    """The frames of an episode: ``frame()`` after the reset, after every ``every``-th step, and after
    the step that ends it in a fall or a truncation."""

    def __init__(self, frame: Callable[[], np.ndarray], every: int):
        self.frame, self.every = frame, every
        self.frames: list[np.ndarray] = []

    def on_reset(self, ep: Episode, obs: np.ndarray, info: dict[str, Any]) -> None:
        self.frames.append(self.frame())

    def on_step(self, ep: Episode, obs, action, reward, terminated, truncated, info) -> None:
        if ep.t % self.every == 0:
            self.frames.append(self.frame())
        if terminated or truncated:
            self.frames.append(self.frame())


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
    cross = options.get("cross_slope_deg", 0.0)

    def frame() -> np.ndarray:
        img = Image.fromarray(viewer.render("rgb_array"))
        ImageDraw.Draw(img).text((6, 4), f"{label}   t = {base.data.time:4.1f} s", fill=(235, 235, 235))
        return np.asarray(img)

    try:
        dt = base.dt
        steps = int(round(seconds / dt))
        film = Film(frame, max(1, int(round(speed / (fps * dt)))))
        rec = run_episode(env, pi, options.get("slope_deg"), cross, seed, steps, 0.0, options, hooks=film)
    finally:
        viewer.free()
        env.close()
    return {
        "frames": film.frames,
        "simulated_s": rec["steps"] * dt,
        "distance_m": rec["distance_m"],
        "end_reason": rec["end_reason"],
    }

"""The ``biped-slope`` command line: one sub-command per job."""

from __future__ import annotations

import argparse
import importlib
import inspect
import sys

from biped_slope_env.errors import UsageError
from biped_slope_env.outputs import output_folder


def job(target: str):
    """The sub-command that calls the job ``"module:function"`` with the parsed arguments that are its
    parameters (all of them for a job that takes ``**options``): each option's ``dest`` is the job's
    parameter name, so the job's signature is the one list of what the sub-command passes."""

    def run(args: argparse.Namespace) -> int:
        module, name = target.split(":")
        fn = getattr(importlib.import_module(module), name)
        params = inspect.signature(fn).parameters
        given = {k: v for k, v in vars(args).items() if k not in ("command", "func")}
        if any(p.kind is p.VAR_KEYWORD for p in params.values()):  # job(**options): every option
            fn(**given)
        else:
            fn(**{p: given[p] for p in params if p in given})
        return 0

    run.__name__ = run.__qualname__ = f"job({target})"
    return run


def _demo(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.demo import run_demo

    run_demo(policy=args.policy, episodes=args.episodes, seconds=args.seconds, seed=args.seed)
    return 0


def _render(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.render import render_still

    out = args.out or output_folder(None, "render") / "standing_on_slope.png"
    print(f"wrote {render_still(str(out), slope_deg=args.slope, cross_slope_deg=args.cross_slope)}")
    return 0


def _model_report(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.model_report import model_report

    model_report(args.json)
    return 0


def _soak(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.soak import soak

    res = soak(
        steps=args.steps,
        policy=args.policy,
        report_every=args.report_every,
        seed=args.seed,
        randomization=args.randomization,
        json_path=args.json,
    )
    return 0 if res["ok"] else 1


def _sweep(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.sweep import sweep

    try:
        sweep(args.config, address=args.address, workers=args.workers)
    except ImportError as e:  # Ray missing: the message says how to install it
        print(f"biped-slope sweep: error: {e}", file=sys.stderr)
        return 2
    return 0


def _add_drive(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--drive",
        default="voltage",
        choices=["voltage", "current"],
        help="the drive model (model/motor.py): voltage-mode drivers with a current limit (default), or "
        "current-mode drivers (the paper's wording)",
    )


def _add_sharding(p: argparse.ArgumentParser, workers: int) -> None:
    p.add_argument(
        "--workers",
        type=int,
        default=workers,
        help=f"parallel workers (default {workers}; episodes are independent)",
    )
    p.add_argument(
        "--backend",
        default="auto",
        choices=["auto", "serial", "process", "ray"],
        help="where the episodes run: auto = local processes, or Ray when an address is given",
    )
    p.add_argument(
        "--address", default=None, help="Ray cluster address (default: RAY_ADDRESS; none: this machine)"
    )


def _add_policies(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--policies",
        default=None,
        help="comma-separated: cop, residual, residual_rand, scratch, fast, hold, zero, or model folders "
        "(default: cop,residual,residual_rand,scratch,fast; a model that is not there is left out)",
    )
    p.add_argument("--residual", default="models/residual", help="folder of the shipped residual model")
    p.add_argument("--scratch", default="models/scratch", help="folder of the shipped from-scratch model")


def _bench_speed(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.bench_speed import bench_speed

    bench_speed(
        json_path=args.json,
        md_path=args.md,
        seconds=args.seconds,
        config=args.config,
        ppo_overrides=args.ppo_override,
        ppo_rollouts=args.ppo_rollouts,
        start_method=args.start_method,
        argv=["biped-slope", *sys.argv[1:]],
    )
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.reproduce import reproduce

    kwargs = {}
    if args.slopes is not None:
        kwargs["slopes"] = args.slopes
    if args.cross_slopes is not None:
        kwargs["cross_slopes"] = args.cross_slopes
    kwargs["drive"] = args.drive
    try:
        res = reproduce(args.figure, out=args.out, gains=args.gains, **kwargs)
    except ValueError as e:  # bad arguments: the message names the problem
        print(f"biped-slope reproduce: error: {e}", file=sys.stderr)
        return 2
    for f in res["findings"]:
        print(f"[{'shown' if f['shown'] else 'not shown'}] {f['finding']}: {f['measure']}")
    return 0


def _video(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.video import record_video

    try:
        r = record_video(
            args.out or output_folder(None, "video") / ("walk.gif" if args.gif else "walk.mp4"),
            policy=args.policy,
            slope_deg=args.slope,
            cross_slope_deg=args.cross_slope,
            seconds=args.seconds,
            gif=True if args.gif else None,
            fps=args.fps,
            speed=args.speed,
            width=args.width,
            height=args.height,
            seed=args.seed,
            terrain=args.terrain,
            versus=args.versus,
        )
    except ValueError as e:  # a bad argument: the message names it
        print(f"biped-slope video: error: {e}", file=sys.stderr)
        return 2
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
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="biped-slope", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("demo", help="run a few episodes on random slopes and print per-episode figures")
    p.add_argument(
        "--policy",
        default="cop",
        choices=["cop", "hold", "zero"],
        help="cop walks (the paper's CoP feedback)",
    )
    p.add_argument("--episodes", type=int, default=3, help="number of episodes")
    p.add_argument("--seconds", type=float, default=5.0, help="episode length [s]")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode")
    p.set_defaults(func=_demo)

    p = sub.add_parser("render", help="save a still frame of the robot standing on a slope (PNG)")
    p.add_argument(
        "--out", default=None, help="output PNG (default: a fresh runs/render/<time>/standing_on_slope.png)"
    )
    p.add_argument("--slope", type=float, default=10.0, help="slope along the walking direction [deg]")
    p.add_argument("--cross-slope", type=float, default=0.0, help="slope across it [deg]")
    p.set_defaults(func=_render)

    p = sub.add_parser(
        "model-report", help="print the model's measured figures (mass, size, load cells, speed)"
    )
    p.add_argument("--json", default=None, help="also write them to this JSON file")
    p.set_defaults(func=_model_report)

    p = sub.add_parser(
        "evaluate", help="run a policy on a grid of slopes; per-episode figures and a summary with 95 % CIs"
    )
    p.add_argument(
        "--policy",
        required=True,
        help="cop (the CoP-feedback walking gait), cop_fast (it with the fastest hand-tuned GaitConfig), "
        "hold, zero, or the folder of a model saved by train",
    )
    p.add_argument("--slopes", type=float, nargs="+", default=[0.0], help="slopes along the walk [deg]")
    p.add_argument("--cross-slopes", type=float, nargs="+", default=[0.0], help="slopes across it [deg]")
    p.add_argument("--episodes", type=int, default=10, help="episodes (seeds) per (slope, cross slope)")
    p.add_argument("--seconds", type=float, default=60.0, help="episode length [s]")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode of each cell")
    p.add_argument(
        "--success-distance",
        type=float,
        default=None,
        help="distance [m] a successful episode covers (default 0.6 m per 60 s, scaled with --seconds)",
    )
    p.add_argument(
        "--randomization",
        nargs="+",
        default=None,
        metavar="TERM",
        help="domain randomisation: default (every term) or term names, each at its default range",
    )
    p.add_argument(
        "--ramps",
        type=float,
        nargs=2,
        default=None,
        metavar=("LOW", "HIGH"),
        help="random ramps (segments 0.3-1.0 m) of gradients in [LOW, HIGH] deg instead of the slopes",
    )
    _add_sharding(p, workers=1)
    p.add_argument(
        "--json", dest="json_path", default=None, help="write episodes and summary to this JSON file"
    )
    p.add_argument("--md", dest="md_path", default=None, help="write the summary table to this markdown file")
    _add_drive(p)
    p.add_argument(
        "--supply-voltage",
        type=float,
        default=24.0,
        help="the drivers' supply [V] (default 24, the winding's)",
    )
    p.add_argument(
        "--command-speed",
        type=float,
        default=None,
        metavar="V",
        help="commanded speed [m/s] of a model trained at one (default: the top of its training range)",
    )
    p.set_defaults(func=job("biped_slope_env.experiments.evaluate:evaluate"))

    p = sub.add_parser("train", help="train PPO (residual or from scratch) from a YAML config")
    p.add_argument("--config", default=None, help="YAML config, e.g. configs/ppo_residual.yaml")
    p.add_argument("overrides", nargs="*", metavar="key=value", help="dotted config overrides")
    p.add_argument("--resume", default=None, metavar="RUN", help="run folder (or name under --runs-dir)")
    p.add_argument("--runs-dir", default="runs", help="parent folder of the run folders")
    p.add_argument("--run-name", default=None, help="run folder name (default: env, config, seed, time)")
    p.add_argument("--export", default=None, metavar="DIR", help="copy the final model here, with a README")
    p.set_defaults(func=job("biped_slope_env.experiments.train:train"))

    p = sub.add_parser(
        "benchmark", help="analytic controller vs shipped residual vs PPO from scratch on one grid of slopes"
    )
    size = p.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="the small grid and sections (the default)")
    size.add_argument("--full", action="store_true", help="the full grid and sections (many times longer)")
    p.add_argument(
        "--out",
        default=None,
        help="folder for JSON, markdown and PNG (default: a fresh runs/benchmark/<time>)",
    )
    _add_policies(p)
    p.add_argument("--slopes", type=float, nargs="+", default=None, help="override the slope sweep [deg]")
    p.add_argument(
        "--cross-slopes", type=float, nargs="+", default=None, help="override the cross-slope sweep [deg]"
    )
    p.add_argument("--seeds", type=int, default=None, help="seeds per cell (default 3, full 5)")
    p.add_argument("--seconds", type=float, default=None, help="episode length [s] (default 20, full 60)")
    p.add_argument("--seed", type=int, default=0, help="first seed")
    p.add_argument("--success-distance", type=float, default=None, help="as for evaluate")
    p.add_argument("--no-push", dest="push", action="store_false", help="leave out the push-recovery section")
    p.add_argument(
        "--no-robustness", dest="robustness", action="store_false", help="leave out the randomisation section"
    )
    p.add_argument(
        "--no-hard",
        dest="hard",
        action="store_false",
        help="leave out the hard cells past the gait's envelope",
    )
    _add_sharding(p, workers=2)
    p.set_defaults(func=job("biped_slope_env.experiments.benchmark:benchmark"))

    p = sub.add_parser(
        "push-recovery", help="largest lateral and fore-aft push each policy survives at three gait phases"
    )
    p.add_argument("--full", action="store_true", help="slopes -5, 0, 5 and 8 halvings (default: flat, 5)")
    p.add_argument(
        "--out",
        default=None,
        help="folder for JSON and markdown (default: a fresh runs/push_recovery/<time>)",
    )
    _add_policies(p)
    p.add_argument("--slopes", type=float, nargs="+", default=None, help="slopes along the walk [deg]")
    p.add_argument(
        "--phases",
        nargs="+",
        default=None,
        choices=["double_support", "early_single", "late_single"],
        help="gait phases to push at (default: all three)",
    )
    p.add_argument(
        "--directions",
        nargs="+",
        default=None,
        choices=["left", "right", "forward", "backward"],
        help="push directions in the slope frame (default: all four)",
    )
    p.add_argument("--iterations", type=int, default=None, help="halvings of the bisection (5, full 8)")
    p.add_argument("--max-impulse", type=float, default=None, help="top of the search [N s] (default 3)")
    p.add_argument(
        "--window",
        dest="window_s",
        type=float,
        default=None,
        help="survive = no fall this long after [s] (5)",
    )
    p.add_argument("--seed", type=int, default=None, help="episode seed (default 0)")
    _add_sharding(p, workers=2)
    p.set_defaults(func=job("biped_slope_env.experiments.push_recovery:push_recovery"))

    p = sub.add_parser(
        "robustness", help="success with each randomisation term alone and all together, per policy"
    )
    p.add_argument("--full", action="store_true", help="5 slopes x 8 seeds x 20 s (default 3 x 2 x 12 s)")
    p.add_argument(
        "--out", default=None, help="folder for JSON and markdown (default: a fresh runs/robustness/<time>)"
    )
    _add_policies(p)
    p.add_argument("--terms", nargs="+", default=None, help="randomisation terms (default: every one)")
    p.add_argument("--slopes", type=float, nargs="+", default=None, help="slopes along the walk [deg]")
    p.add_argument("--seeds", type=int, default=None, help="seeds per slope and row")
    p.add_argument("--seconds", type=float, default=None, help="episode length [s]")
    p.add_argument("--seed", type=int, default=None, help="first seed (default 0)")
    _add_sharding(p, workers=2)
    p.set_defaults(func=job("biped_slope_env.experiments.robustness:robustness"))

    p = sub.add_parser(
        "envelope", help="the analytic gait's 50 % success point along each axis (bisection, Wilson CIs)"
    )
    p.add_argument("--axes", default=None, help="comma-separated axes (default: all; see envelope.AXES)")
    p.add_argument("--episodes", type=int, default=10, help="episodes (seeds) per point, >= 10")
    p.add_argument("--seconds", type=float, default=20.0, help="episode length [s]")
    p.add_argument("--halvings", type=int, default=5, help="bisection steps after both ends")
    p.add_argument("--seed", type=int, default=0, help="first seed")
    p.add_argument(
        "--out", default=None, help="folder for envelope.json and .md (default: a fresh runs/envelope/<time>)"
    )
    _add_sharding(p, workers=2)
    p.set_defaults(func=job("biped_slope_env.experiments.envelope:envelope"))

    p = sub.add_parser(
        "drives", help="the drives' torque-speed envelope, top speeds and walking on each drive"
    )
    p.add_argument("--seconds", type=float, default=20.0, help="length of each walk [s]")
    p.add_argument("--out", default=None, help="folder (default: a fresh runs/drives/<time>)")
    p.set_defaults(func=job("biped_slope_env.experiments.drives:drives"))

    p = sub.add_parser(
        "tracking", help="how well a model trained at a commanded speed tracks 1x, 2x and its top command"
    )
    p.add_argument("--policy", required=True, help="folder of a model trained with a command_speed_range")
    p.add_argument("--slopes", type=float, nargs="+", default=[-10.0, -5.0, 0.0, 5.0, 10.0], metavar="DEG")
    p.add_argument(
        "--multiples", type=float, nargs="+", default=[1.0, 2.0], help="commands as multiples of cop's speed"
    )
    p.add_argument("--episodes", type=int, default=3, help="episodes per command and slope")
    p.add_argument("--seconds", type=float, default=30.0, help="length of each episode [s]")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", default=None, help="folder (default: a fresh runs/tracking/<time>)")
    p.set_defaults(func=job("biped_slope_env.experiments.tracking:tracking"))

    p = sub.add_parser(
        "gait-search", help="the fastest GaitConfig that never falls on the grid and keeps its motors cool"
    )
    p.add_argument("--candidates", dest="candidates_n", type=int, default=40, help="random GaitConfigs")
    p.add_argument("--seeds", type=int, default=2, help="screening episodes per grid cell")
    p.add_argument("--finalists", type=int, default=3, help="the best screened, checked in order")
    p.add_argument("--seed", type=int, default=0, help="seed of the candidates' draw")
    p.add_argument("--workers", type=int, default=2, help="local worker processes")
    p.add_argument("--out", default=None, help="folder (default: a fresh runs/gait_search/<time>)")
    p.set_defaults(func=job("biped_slope_env.experiments.gait_search:gait_search"))

    p = sub.add_parser("hard", help="every policy in the cells just past the analytic gait's envelope")
    p.add_argument("--full", action="store_true", help="30 episodes x 60 s per cell (default 10 x 20 s)")
    p.add_argument(
        "--out", default=None, help="folder for hard.json, .md and .png (default: a fresh runs/hard/<time>)"
    )
    p.add_argument(
        "--policies",
        default=None,
        help="comma-separated: cop, residual, residual_rand, scratch, fast, hold, zero, or model folders "
        "(default: cop,residual,residual_rand,fast; a model that is not there is left out)",
    )
    p.add_argument("--residual", default="models/residual", help="folder of the shipped residual model")
    p.add_argument("--scratch", default="models/scratch", help="folder of the shipped from-scratch model")
    p.add_argument("--episodes", type=int, default=None, help="episodes (seeds) per cell, >= 10")
    p.add_argument("--seconds", type=float, default=None, help="episode length [s]")
    p.add_argument("--seed", type=int, default=None, help="first seed (default 0)")
    _add_sharding(p, workers=2)
    p.set_defaults(func=job("biped_slope_env.experiments.hard:hard"))

    p = sub.add_parser(
        "soak", help="long run with random resets and randomisation: steps/s and memory over time (not CI)"
    )
    p.add_argument("--steps", type=int, default=1_000_000, help="env steps in all")
    p.add_argument("--policy", default="random", choices=["random", "cop"], help="random actions or the gait")
    p.add_argument("--report-every", type=int, default=50_000, help="steps per measurement block")
    p.add_argument("--seed", type=int, default=0, help="seed of the run's generator (resets, actions)")
    p.add_argument(
        "--randomization",
        nargs="+",
        default=["default"],
        metavar="TERM",
        help="default (every term), none, or term names",
    )
    p.add_argument("--json", default=None, help="write the blocks and the verdict to this JSON file")
    p.set_defaults(func=_soak)

    p = sub.add_parser("sweep", help="seeds x hyperparameters of a training config, as Ray tasks; one table")
    p.add_argument("--config", required=True, help="sweep config, e.g. configs/sweep_residual.yaml")
    p.add_argument("--address", default=None, help="Ray cluster address (default: RAY_ADDRESS; none: local)")
    p.add_argument(
        "--workers", type=int, default=None, help="trials at once on a local Ray (default: config)"
    )
    p.set_defaults(func=_sweep)

    p = sub.add_parser(
        "bench-speed",
        help="env.step against raw mj_step, 1 vs 2 workers, PPO throughput, memory, Walker2d-v5 as the peer",
    )
    p.add_argument("--json", default=None, help="write the result to this JSON file")
    p.add_argument("--md", default=None, help="write the markdown tables to this file")
    p.add_argument("--seconds", type=float, default=3.0, help="time per measurement [s]")
    p.add_argument("--config", default="configs/ppo_residual.yaml", help="PPO config of the residual runs")
    p.add_argument(
        "--ppo-override", action="append", default=[], metavar="KEY=VALUE", help="override of the PPO config"
    )
    p.add_argument("--ppo-rollouts", type=int, default=2, help="PPO rollouts to time")
    p.add_argument(
        "--start-method",
        default=None,
        choices=["fork", "forkserver", "spawn"],
        help="start method of the worker processes (default: each vec env's own)",
    )
    p.set_defaults(func=_bench_speed)

    p = sub.add_parser(
        "reproduce", help="the paper's Fig. 5 (CoP sway on slopes) or Fig. 6 (with/without gravity term)"
    )
    p.add_argument("figure", choices=["fig5", "fig6"], help="which figure")
    p.add_argument("--out", default=None, help="output folder (default: a fresh runs/<figure>/<time>)")
    p.add_argument(
        "--slopes",
        type=float,
        nargs="+",
        default=None,
        help="slopes along the walk [deg] (default fig5: 0 2 -2, fig6: 0)",
    )
    p.add_argument(
        "--cross-slopes",
        type=float,
        nargs="+",
        default=None,
        help="slopes across it [deg] (default fig5: 0 2 -2, fig6: 0)",
    )
    p.add_argument(
        "--gains",
        default="paper",
        choices=["paper", "lqr"],
        help="fig5: the paper's gains, or LQR-designed gains with the sway feedforward",
    )
    _add_drive(p)
    p.set_defaults(func=_reproduce)

    p = sub.add_parser("video", help="film a policy walking on a slope from the side (MP4 or GIF, headless)")
    p.add_argument(
        "--policy",
        default="cop",
        help="cop (the CoP-feedback gait), cop_fast, hold, zero, or a saved model folder",
    )
    p.add_argument("--slope", type=float, default=5.0, help="slope along the walk [deg] (positive uphill)")
    p.add_argument(
        "--cross-slope", type=float, default=0.0, help="slope across it [deg] (positive: left higher)"
    )
    p.add_argument("--seconds", type=float, default=20.0, help="simulated time [s]")
    p.add_argument(
        "--out", default=None, help="output file, .mp4 or .gif (default: a fresh runs/video/<time>/walk.mp4)"
    )
    p.add_argument("--gif", action="store_true", help="write a GIF (the suffix becomes .gif)")
    p.add_argument(
        "--terrain",
        choices=("plane", "ramps"),
        default="plane",
        help="plane (the slope), or ramps: a profile drawn from --seed, gradients within +-|slope|",
    )
    p.add_argument(
        "--versus", default=None, help="a second policy, filmed on the same episode beside the first"
    )
    p.add_argument("--fps", type=float, default=20.0, help="frames per second of the clip")
    p.add_argument("--speed", type=float, default=1.0, help="playback speed relative to real time")
    p.add_argument("--width", type=int, default=480, help="frame width [px]")
    p.add_argument("--height", type=int, default=300, help="frame height [px]")
    p.add_argument("--seed", type=int, default=0, help="episode seed")
    p.set_defaults(func=_video)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UsageError as e:  # a bad argument, config or model file a user can fix: one line, exit 2
        print(f"biped-slope {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

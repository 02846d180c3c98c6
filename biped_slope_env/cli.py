"""The ``biped-slope`` command line: one sub-command per job."""

from __future__ import annotations

import argparse
import sys


def _demo(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.demo import run_demo

    run_demo(policy=args.policy, episodes=args.episodes, seconds=args.seconds, seed=args.seed)
    return 0


def _render(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.render import render_still

    print(render_still(args.out, slope_deg=args.slope, cross_slope_deg=args.cross_slope))
    return 0


def _model_report(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.model_report import model_report

    model_report(args.json)
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.evaluate import evaluate

    try:
        evaluate(
            policy=args.policy,
            slopes=args.slopes,
            cross_slopes=args.cross_slopes,
            episodes=args.episodes,
            seconds=args.seconds,
            seed=args.seed,
            json_path=args.json,
            md_path=args.md,
            success_distance=args.success_distance,
            workers=args.workers,
        )
    except ValueError as e:  # bad arguments or config: the message names the problem
        print(f"biped-slope evaluate: error: {e}", file=sys.stderr)
        return 2
    return 0


def _train(args: argparse.Namespace) -> int:
    from biped_slope_env.config import ConfigError
    from biped_slope_env.experiments.train import train

    try:
        train(
            config=args.config,
            overrides=args.overrides,
            resume=args.resume,
            runs_dir=args.runs_dir,
            run_name=args.run_name,
            export=args.export,
        )
    except ConfigError as e:  # a bad config, override or run folder: the message names it
        print(f"biped-slope train: error: {e}", file=sys.stderr)
        return 2
    return 0


def _benchmark(args: argparse.Namespace) -> int:
    from biped_slope_env.experiments.benchmark import benchmark

    try:
        benchmark(
            quick=args.quick,
            out=args.out,
            policies=args.policies,
            residual=args.residual,
            scratch=args.scratch,
            slopes=args.slopes,
            cross_slopes=args.cross_slopes,
            seeds=args.seeds,
            seconds=args.seconds,
            seed=args.seed,
            success_distance=args.success_distance,
            workers=args.workers,
        )
    except ValueError as e:  # bad arguments or config: the message names the problem
        print(f"biped-slope benchmark: error: {e}", file=sys.stderr)
        return 2
    return 0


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
    try:
        res = reproduce(args.figure, out=args.out, gains=args.gains, **kwargs)
    except ValueError as e:  # bad arguments: the message names the problem
        print(f"biped-slope reproduce: error: {e}", file=sys.stderr)
        return 2
    for f in res["findings"]:
        print(f"[{'shown' if f['shown'] else 'not shown'}] {f['finding']}: {f['measure']}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="biped-slope", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("demo", help="run a few episodes on random slopes and print per-episode figures")
    p.add_argument("--policy", default="hold", choices=["hold", "zero"], help="policy to run")
    p.add_argument("--episodes", type=int, default=3, help="number of episodes")
    p.add_argument("--seconds", type=float, default=5.0, help="episode length [s]")
    p.add_argument("--seed", type=int, default=0, help="seed of the first episode")
    p.set_defaults(func=_demo)

    p = sub.add_parser("render", help="save a still frame of the robot standing on a slope (PNG)")
    p.add_argument("--out", default="docs/img/standing_on_slope.png", help="output PNG")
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
        help="cop (the CoP-feedback walking gait), hold, zero, or the folder of a model saved by train",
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
    p.add_argument("--workers", type=int, default=1, help="parallel processes (episodes are independent)")
    p.add_argument("--json", default=None, help="write episodes and summary to this JSON file")
    p.add_argument("--md", default=None, help="write the summary table to this markdown file")
    p.set_defaults(func=_evaluate)

    p = sub.add_parser("train", help="train PPO (residual or from scratch) from a YAML config")
    p.add_argument("--config", default=None, help="YAML config, e.g. configs/ppo_residual.yaml")
    p.add_argument("overrides", nargs="*", metavar="key=value", help="dotted config overrides")
    p.add_argument("--resume", default=None, metavar="RUN", help="run folder (or name under --runs-dir)")
    p.add_argument("--runs-dir", default="runs", help="parent folder of the run folders")
    p.add_argument("--run-name", default=None, help="run folder name (default: env, config, seed, time)")
    p.add_argument("--export", default=None, metavar="DIR", help="copy the final model here, with a README")
    p.set_defaults(func=_train)

    p = sub.add_parser(
        "benchmark", help="analytic controller vs shipped residual vs PPO from scratch on one grid of slopes"
    )
    p.add_argument("--quick", action="store_true", help="small grid, short episodes (a few minutes)")
    p.add_argument("--out", default="docs/results/benchmark", help="folder for JSON, markdown and PNG")
    p.add_argument(
        "--policies",
        default="cop,residual,scratch",
        help="comma-separated: cop, residual, scratch, hold, zero, or model folders",
    )
    p.add_argument("--residual", default="models/residual", help="folder of the shipped residual model")
    p.add_argument("--scratch", default="models/scratch", help="folder of the shipped from-scratch model")
    p.add_argument("--slopes", type=float, nargs="+", default=None, help="override the slope sweep [deg]")
    p.add_argument(
        "--cross-slopes", type=float, nargs="+", default=None, help="override the cross-slope sweep [deg]"
    )
    p.add_argument("--seeds", type=int, default=None, help="seeds per cell (default 5, quick 2)")
    p.add_argument("--seconds", type=float, default=None, help="episode length [s] (default 60, quick 20)")
    p.add_argument("--seed", type=int, default=0, help="first seed")
    p.add_argument("--success-distance", type=float, default=None, help="as for evaluate")
    p.add_argument("--workers", type=int, default=2, help="parallel processes")
    p.set_defaults(func=_benchmark)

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
    p.add_argument("--out", default=None, help="output folder (default docs/results/<figure>)")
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
    p.set_defaults(func=_reproduce)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())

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
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())

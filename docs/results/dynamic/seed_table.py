"""One row per fine-tuned model of the candidates' protocol, every figure from the default physics: the
grid's falls and speed against cop (per cell, the sum of the mean speeds over cop's on the same episodes
where neither fell; the committed benchmark's cop records), every randomisation term on at 0.25 m/s,
tracking within 10 % at 0.03/0.12/0.25 m/s on -10/0/+10 deg, the hard cells, and the training's wall time
and steps (the model's meta.json).

    python docs/results/dynamic/seed_table.py LABEL=GRID_DIR[,REST_DIR[,PHYSICS]] ...

GRID_DIR holds model/ and grid*.json; REST_DIR (GRID_DIR where left out) rand_0.25.json, track_*.json and
hard/. A row whose grid is not made yet is left out. Prints the markdown table. Used by
docs/results/training_physics/table.py and docs/results/dynamic/gamma25/make.sh."""

import json
import math
import sys
from pathlib import Path

from biped_slope_env.eval.stats import cell_speed_ratios

ROOT = Path(__file__).resolve().parents[3]
KEY = ("slope_deg", "cross_slope_deg", "seed")


def load(folder: Path, name: str):
    f = folder / name
    return json.loads(f.read_text())["episodes"] if f.is_file() else None


def table(runs: dict[str, tuple[Path, Path, str]]) -> str:
    """The markdown table of ``runs``: label -> (grid folder, folder of the rest, the training physics)."""
    bench = json.loads((ROOT / "docs/results/benchmark/benchmark.json").read_text())
    cop = {tuple(r[k] for k in KEY): r for r in bench["episodes"] if r["policy"] == "cop"}
    lines = [
        "| run | trained on | training wall s (steps/s) | grid falls (of 63) | speed / cop, geometric mean "
        "(worst cell) | randomised, 0.25 m/s (of 40) | tracking within 10 % (of 9) | hard cells (of 160) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, (folder, other, physics) in runs.items():
        if load(folder, "grid.json") is None:
            continue  # not made yet
        meta = json.loads((folder / "model" / "meta.json").read_text())
        grid = load(folder, "grid.json") + load(folder, "grid_cross.json")
        ratios = cell_speed_ratios([(r, cop[tuple(r[k] for k in KEY)]) for r in grid])
        if ratios:
            geo = math.exp(sum(map(math.log, ratios.values())) / len(ratios))
            worst = min(ratios, key=ratios.get)
            speed_s = f"{geo:.2f}x ({worst[0]:+g}°/{worst[1]:+g}° {ratios[worst]:.2f}x)"
        else:
            speed_s = "- (no cell without a fall)"
        rand = load(other, "rand_0.25.json")
        rand_s = f"{sum(r['success'] for r in rand)}" if rand else "-"
        track = [load(other, f"track_{v}.json") for v in ("0.03", "0.12", "0.25")]
        if all(track):
            within = sum(
                abs(r["mean_speed_mps"] - r["command_speed_mps"]) <= 0.1 * r["command_speed_mps"]
                for t in track
                for r in t
            )
            track_s = str(within)
        else:
            track_s = "-"
        hard = load(other / "hard", "hard.json")
        hard_s = str(sum(r["success"] for r in hard if r["policy"] != "cop")) if hard else "-"
        lines.append(
            f"| {label} | {physics} | {meta['wall_s']:.0f} ({meta['steps_per_s']:.0f}) | "
            f"{sum(r['fell'] for r in grid)} | {speed_s} | "
            f"{rand_s} | {track_s} | {hard_s} |"
        )
    return "\n".join(lines)


def main(argv: list[str]) -> None:
    runs = {}
    for arg in argv:
        label, sep, spec = arg.partition("=")
        parts = spec.split(",")
        if not sep or not label or not parts[0] or len(parts) > 3:
            raise SystemExit(f"each argument is LABEL=GRID_DIR[,REST_DIR[,PHYSICS]], got {arg!r}")
        grid = ROOT / parts[0]
        rest = ROOT / parts[1] if len(parts) > 1 and parts[1] else grid
        runs[label] = (grid, rest, parts[2] if len(parts) > 2 else "1 ms x 10")
    print(table(runs))


if __name__ == "__main__":
    main(sys.argv[1:])

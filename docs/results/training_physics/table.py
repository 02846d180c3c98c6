"""The fine-tune on the cheaper training physics against the same fine-tune on the default physics
(docs/results/dynamic/governor25/: s1 is models/dynamic; s2, s3 its other PPO seeds, grid only), every
figure from the default physics: the grid's falls and speed against cop (per cell, the sum of the mean
speeds over cop's on the same episodes where neither fell; the committed benchmark's cop records), every
randomisation term on at 0.25 m/s, tracking within 10 % at 0.03/0.12/0.25 m/s on -10/0/+10 deg, the hard
cells, and the training's wall time and steps. Run by make.sh; prints table.md."""

import json
import math
from pathlib import Path

from biped_slope_env.eval.stats import cell_speed_ratios

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
G25 = ROOT / "docs/results/dynamic/governor25"
RUNS = {  # label: (folder of the grid's evaluations, folder of the rest, physics)
    "governor25 s1 (`models/dynamic`)": (G25 / "s1", G25 / "s1", "1 ms x 10"),
    "governor25 s2": (G25 / "s2", HERE / "governor25_s2", "1 ms x 10"),
    "governor25 s3": (G25 / "s3", HERE / "governor25_s3", "1 ms x 10"),
    "governor25_2ms s1": (HERE / "s1", HERE / "s1", "2 ms x 5"),
    "governor25_2ms s2": (HERE / "s2", HERE / "s2", "2 ms x 5"),
    "governor25_2ms s3": (HERE / "s3", HERE / "s3", "2 ms x 5"),
}
KEY = ("slope_deg", "cross_slope_deg", "seed")
bench = json.loads((ROOT / "docs/results/benchmark/benchmark.json").read_text())
cop = {tuple(r[k] for k in KEY): r for r in bench["episodes"] if r["policy"] == "cop"}


def load(folder: Path | None, name: str):
    f = None if folder is None else folder / name
    return json.loads(f.read_text())["episodes"] if f is not None and f.is_file() else None


lines = [
    "| run | trained on | training wall s (steps/s) | grid falls (of 63) | speed / cop, geometric mean "
    "(worst cell) | randomised, 0.25 m/s (of 40) | tracking within 10 % (of 9) | hard cells (of 160) |",
    "|---|---|---|---|---|---|---|---|",
]
for label, (folder, other, physics) in RUNS.items():
    if load(folder, "grid.json") is None:
        continue  # not made yet
    meta = json.loads((folder / "model" / "meta.json").read_text())
    grid = load(folder, "grid.json") + load(folder, "grid_cross.json")
    ratios = cell_speed_ratios([(r, cop[tuple(r[k] for k in KEY)]) for r in grid])
    geo = math.exp(sum(map(math.log, ratios.values())) / len(ratios))
    worst = min(ratios, key=ratios.get)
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
    hard_f = None if other is None else other / "hard" / "hard.json"
    hard = json.loads(hard_f.read_text())["episodes"] if hard_f is not None and hard_f.is_file() else None
    hard_s = str(sum(r["success"] for r in hard if r["policy"] != "cop")) if hard else "-"
    lines.append(
        f"| {label} | {physics} | {meta['wall_s']:.0f} ({meta['steps_per_s']:.0f}) | "
        f"{sum(r['fell'] for r in grid)} | {geo:.2f}x ({worst[0]:+g}°/{worst[1]:+g}° {ratios[worst]:.2f}x) | "
        f"{rand_s} | {track_s} | {hard_s} |"
    )
print("Made by `python docs/results/training_physics/table.py` (`make.sh`).\n")
print("\n".join(lines))

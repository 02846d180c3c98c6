"""Speed against `cop` per grid cell for each folder of protocol.sh's tables (grid.json, grid_cross.json):
per cell, the sum of the policy's mean speeds over the sum of cop's on the same episodes (the committed
benchmark's cop records, the same cells and seeds) where neither fell; and the geometric mean over the
cells walked. Writes DIR/ratios.md.

    python docs/results/dynamic/ratios.py DIR FOLDER [FOLDER ...]   (FOLDERs under DIR; from the root)
"""

import json
import math
import sys
from pathlib import Path

from biped_slope_env.eval.stats import cell_speed_ratios

ROOT = Path(__file__).resolve().parents[3]
if len(sys.argv) < 3:
    sys.exit("usage: python docs/results/dynamic/ratios.py DIR FOLDER [FOLDER ...]")
HERE, FOLDERS = Path(sys.argv[1]), sys.argv[2:]
KEY = ("slope_deg", "cross_slope_deg", "seed")
bench = json.loads((ROOT / "docs/results/benchmark/benchmark.json").read_text())
cop = {tuple(r[k] for k in KEY): r for r in bench["episodes"] if r["policy"] == "cop"}
lines = []
for name in FOLDERS:
    episodes = []
    for f in ("grid.json", "grid_cross.json"):
        episodes += json.loads((HERE / name / f).read_text())["episodes"]
    pairs = [(r, cop[tuple(r[k] for k in KEY)]) for r in episodes]
    cells = sorted({(r["slope_deg"], r["cross_slope_deg"]) for r in episodes})
    ratios = cell_speed_ratios(pairs)
    if not lines:
        lines += [
            "| folder | falls | geometric mean (cells walked) | "
            + " | ".join(f"{s:+g}° / {c:+g}°" for s, c in sorted(cells))
            + " |"
        ]
        lines += ["|---" * (len(cells) + 3) + "|"]
    geo = math.exp(sum(map(math.log, ratios.values())) / len(ratios)) if ratios else float("nan")
    falls = sum(r["fell"] for r in episodes)
    per = " | ".join(f"{ratios[c]:.2f}x" if c in ratios else "falls" for c in sorted(cells))
    lines.append(f"| `{name}/` | {falls} | {geo:.2f}x ({len(ratios)}) | {per} |")
(HERE / "ratios.md").write_text(
    f"Made by `python docs/results/dynamic/ratios.py {' '.join(sys.argv[1:])}`.\n\n" + "\n".join(lines) + "\n"
)
print("\n".join(lines))

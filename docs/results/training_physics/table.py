"""The fine-tune on the cheaper training physics against the same fine-tune on the default physics
(docs/results/dynamic/governor25/: s1 is models/dynamic; s2, s3 its other PPO seeds, grid only), every
figure from the default physics (the columns: docs/results/dynamic/seed_table.py). Run by make.sh; prints
table.md."""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "dynamic"))
from seed_table import table  # noqa: E402

G25 = HERE.parents[2] / "docs/results/dynamic/governor25"
RUNS = {  # label: (folder of the grid's evaluations, folder of the rest, physics)
    "governor25 s1 (`models/dynamic`)": (G25 / "s1", G25 / "s1", "1 ms x 10"),
    "governor25 s2": (G25 / "s2", HERE / "governor25_s2", "1 ms x 10"),
    "governor25 s3": (G25 / "s3", HERE / "governor25_s3", "1 ms x 10"),
    "governor25_2ms s1": (HERE / "s1", HERE / "s1", "2 ms x 5"),
    "governor25_2ms s2": (HERE / "s2", HERE / "s2", "2 ms x 5"),
    "governor25_2ms s3": (HERE / "s3", HERE / "s3", "2 ms x 5"),
}
print("Made by `python docs/results/training_physics/table.py` (`make.sh`).\n")
print(table(RUNS))

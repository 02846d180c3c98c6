"""Export a run's checkpoint as a model folder (model.zip, vecnormalize.pkl, meta.json with the
checkpoint's step and wall time, config.yaml, command.txt): the 1.0 M-step checkpoint of models/dynamic's
seed-2 run (biped-slope train --config configs/ppo_loco.yaml seed=2 --run-name loco_s2), kept by copying
its files out of the run's checkpoints/ before the run pruned them.
    python docs/results/dynamic/equal_steps/export.py RUN_DIR CHECKPOINT_FOLDER OUT
"""

import json
import shutil
import sys
from pathlib import Path

run, ckpts, out = (Path(a) for a in sys.argv[1:4])
state = json.loads(next(ckpts.glob("ckpt_*[0-9].json")).read_text())
out.mkdir(parents=True, exist_ok=True)
shutil.copyfile(ckpts / state["model"], out / "model.zip")
shutil.copyfile(ckpts / state["vecnormalize"], out / "vecnormalize.pkl")
for name in ("config.yaml", "command.txt"):
    shutil.copyfile(run / name, out / name)
meta = json.loads((run / "meta.json").read_text())
meta.update(steps=state["step"], wall_s=round(state["wall_s"], 1), checkpoint_of=str(run.name))
(out / "meta.json").write_text(json.dumps(meta, indent=1))
print(f"{out}: step {state['step']}, {state['wall_s']:.0f} s")

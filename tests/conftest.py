import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
# The test helpers at the top of tests/ (golden.py) import by name from every layer's folder.
sys.path.insert(0, str(Path(__file__).parent))

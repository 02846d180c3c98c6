"""python agents/demo.py [--episodes N ...]  ==  biped-slope demo ..."""

import sys

from biped_slope_env.cli import main

if __name__ == "__main__":
    sys.exit(main(["demo", *sys.argv[1:]]))

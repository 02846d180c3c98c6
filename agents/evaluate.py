"""python agents/evaluate.py [...]  ==  biped-slope evaluate ..."""

import sys

from biped_slope_env.cli import main

if __name__ == "__main__":
    sys.exit(main(["evaluate", *sys.argv[1:]]))

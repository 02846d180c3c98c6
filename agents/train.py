"""python agents/train.py [...]  ==  biped-slope train ..."""

import sys

from biped_slope_env.cli import main

if __name__ == "__main__":
    sys.exit(main(["train", *sys.argv[1:]]))

"""python agents/benchmark.py [...]  ==  biped-slope benchmark ..."""

import sys

from biped_slope_env.cli import main

if __name__ == "__main__":
    sys.exit(main(["benchmark", *sys.argv[1:]]))

"""python agents/reproduce.py {fig5,fig6} [--out DIR ...]  ==  biped-slope reproduce ..."""

import sys

from biped_slope_env.cli import main

if __name__ == "__main__":
    sys.exit(main(["reproduce", *sys.argv[1:]]))

"""Moved to :mod:`biped_slope_env.eval.distributed`; this alias (the same module) stays for one release."""

import sys

from biped_slope_env.eval import distributed

sys.modules[__name__] = distributed

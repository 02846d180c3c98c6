"""Moved to :mod:`biped_slope_env.eval.stats`; this alias (the same module) stays for one release."""

import sys

from biped_slope_env.eval import stats

sys.modules[__name__] = stats

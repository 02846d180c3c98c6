"""Moved to :mod:`biped_slope_env.model.params`; this alias (the same module) stays for one release."""

import sys

from biped_slope_env.model import params

sys.modules[__name__] = params

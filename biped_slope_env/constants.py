"""Moved to :mod:`biped_slope_env.model.constants`; this alias (the same module) stays for one release."""

import sys

from biped_slope_env.model import constants

sys.modules[__name__] = constants

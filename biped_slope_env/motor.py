"""Moved to :mod:`biped_slope_env.model.motor`; this alias (the same module) stays for one release."""

import sys

from biped_slope_env.model import motor

sys.modules[__name__] = motor

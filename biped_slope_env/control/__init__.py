"""The analytic side: the paper's frontal model and CoP-feedback law. Pure numpy, no simulator."""

from biped_slope_env.control.balance import TORQUE_LIMITS, CoPBalanceController, HoldGains
from biped_slope_env.control.law import CoPGains, FrontalCoPLaw

__all__ = ["TORQUE_LIMITS", "CoPBalanceController", "CoPGains", "FrontalCoPLaw", "HoldGains"]

"""The analytic side: the paper's frontal model and CoP-feedback law. Pure numpy/scipy, no simulator.

- :mod:`~biped_slope_env.control.law`: the control law (2)-(4) with its integrator (7)-(8);
- :mod:`~biped_slope_env.control.balance`: the double-support controller that runs from observations;
- :mod:`~biped_slope_env.control.five_link`: the frontal five-link model of Appendices A-D;
- :mod:`~biped_slope_env.control.stability`: stationary state, linearisation (12)-(16), closed-loop
  eigenvalues and LQR gain design (imported on its own: it pulls in scipy).
"""

from biped_slope_env.control.balance import ACTION_SCALE, TORQUE_LIMITS, CoPBalanceController, HoldGains
from biped_slope_env.control.five_link import FiveLinkModel, FrontalParams
from biped_slope_env.control.law import CoPGains, FrontalCoPLaw

__all__ = [
    "ACTION_SCALE",
    "TORQUE_LIMITS",
    "CoPBalanceController",
    "CoPGains",
    "FiveLinkModel",
    "FrontalCoPLaw",
    "FrontalParams",
    "HoldGains",
]

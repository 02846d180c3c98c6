"""The robot model: the MJCF (``assets/``), every name and the observation layout (``constants``), the
analytic model's parameters read from the MJCF (``params``) and the RE25 drives (``motor``: torque
limits, reflected inertia, back-EMF damping, the two-node thermal model)."""

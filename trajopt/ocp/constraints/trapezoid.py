"""The trapezoidal rule, written once for every integrated quantity of the problems."""

from __future__ import annotations


def trapezoidal_defect(y0, y1, rate0, rate1, dt):
    """``y_{k+1} − y_k − dt (ẏ_k + ẏ_{k+1}) / 2``: zero when ``y`` integrates its rate.

    Used for the coordinates (:class:`~trajopt.ocp.constraints.integration.Integration`),
    the centroidal momentum
    (:class:`~trajopt.ocp.constraints.centroidal_dynamics.CentroidalDynamics`) and the
    single rigid body's momenta
    (:class:`~trajopt.ocp.constraints.rigid_body_dynamics.RigidBodyDynamics`).
    """
    return y1 - y0 - dt * (rate0 + rate1) / 2

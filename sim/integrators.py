"""Time integrators on the configuration manifold (Pinocchio ``integrate``).

``f(q, v, commit) -> a`` evaluates the acceleration; ``commit=True`` marks the one
evaluation per step at the state at the start of the step (it records contact forces and
updates the tangential contact state).

* Semi-implicit (symplectic) Euler: ``v+ = v + dt a(q, v)``, ``q+ = q (+) dt v+``.
* Classical RK4 in the tangent space at ``q``: stages at ``q (+) c dt v_k`` and
  ``v + c dt a_k`` (c = 1/2, 1/2, 1), ``q+ = q (+) dt/6 (v1 + 2 v2 + 2 v3 + v4)``,
  ``v+ = v + dt/6 (a1 + 2 a2 + 2 a3 + a4)``.
"""

from __future__ import annotations

import pinocchio as pin

INTEGRATORS: tuple[str, ...] = ("euler", "rk4")


def euler_step(model, f, q, v, dt):
    """One semi-implicit Euler step; returns ``(q+, v+)``."""
    a = f(q, v, True)
    v_new = v + dt * a
    return pin.integrate(model, q, dt * v_new), v_new


def rk4_step(model, f, q, v, dt):
    """One RK4 step; returns ``(q+, v+)``."""
    h = 0.5 * dt
    a1 = f(q, v, True).copy()
    v2 = v + h * a1
    a2 = f(pin.integrate(model, q, h * v), v2, False).copy()
    v3 = v + h * a2
    a3 = f(pin.integrate(model, q, h * v2), v3, False).copy()
    v4 = v + dt * a3
    a4 = f(pin.integrate(model, q, dt * v3), v4, False)
    q_new = pin.integrate(model, q, (dt / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4))
    v_new = v + (dt / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_new, v_new

"""Time steppers on the configuration manifold (Pinocchio ``integrate``), one per integrator.

A stepper advances the state buffers ``(q, v)`` in place by one physics step with an
evaluation ``f(q, v, mode) -> a`` (``dv/dt``); ``mode`` is one of ``sim.contact_law``'s
``STAGE`` / ``COMMIT`` / ``COMMIT_IN_PLACE``: the one committed evaluation per step, at
the state at the start of the step, records the contact forces and the next tangential
contact state; intermediate stages leave it untouched.

* :class:`EulerStepper`, semi-implicit (symplectic) Euler: ``v+ = v + dt a(q, v)``,
  ``q+ = q (+) dt v+`` (one evaluation, contact state updated in place).
* :class:`RK4Stepper`, classical RK4 in the tangent space at ``q``: stages at
  ``q (+) c dt v_k`` and ``v + c dt a_k`` (c = 1/2, 1/2, 1),
  ``q+ = q (+) dt/6 (v1 + 2 v2 + 2 v3 + v4)``, ``v+ = v + dt/6 (a1 + 2 a2 + 2 a3 + a4)``;
  the contact's tangential state is frozen over the stages and adopted after the step
  (fourth order in the smooth dynamics, first order in the stick/slip bookkeeping).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

from quadwbc.sim.contact_law import COMMIT, COMMIT_IN_PLACE, STAGE

Evaluation = Callable[[np.ndarray, np.ndarray, int], np.ndarray]


class EulerStepper:
    """Semi-implicit Euler (see the module docstring).

    Args:
        model: The Pinocchio model (``integrate``).
        dt: Physics step [s].
        evaluate: ``f(q, v, mode) -> a``.
        adopt: Unused (Euler's one evaluation commits the contact state itself); the
            signature is RK4Stepper's, so a stepper is built from its name alone.
    """

    def __init__(self, model: pin.Model, dt: float, evaluate: Evaluation,
                 adopt: Callable[[], None] | None = None):
        self.model = model
        self.dt = float(dt)
        self.evaluate = evaluate
        self._dv = np.zeros(model.nv)

    def step(self, q: np.ndarray, v: np.ndarray) -> None:
        """``v += dt a(q, v)``, then ``q <- q (+) dt v`` (in place)."""
        a = self.evaluate(q, v, COMMIT_IN_PLACE)
        v += np.multiply(a, self.dt, out=self._dv)
        q[:] = pin.integrate(self.model, q, self.dt * v)


class RK4Stepper:
    """Classical RK4 (see the module docstring).

    Args:
        model: The Pinocchio model (``integrate``).
        dt: Physics step [s].
        evaluate: ``f(q, v, mode) -> a``.
        adopt: Called after the step to adopt the committed tangential contact state
            (``ContactModel.advance``).
    """

    def __init__(self, model: pin.Model, dt: float, evaluate: Evaluation,
                 adopt: Callable[[], None]):
        self.model = model
        self.dt = float(dt)
        self.evaluate = evaluate
        self.adopt = adopt

    def step(self, q: np.ndarray, v: np.ndarray) -> None:
        """One RK4 step of ``(q, v)`` in place."""
        f, model, dt = self.evaluate, self.model, self.dt
        h = 0.5 * dt
        a1 = f(q, v, COMMIT).copy()
        v2 = v + h * a1
        a2 = f(pin.integrate(model, q, h * v), v2, STAGE).copy()
        v3 = v + h * a2
        a3 = f(pin.integrate(model, q, h * v2), v3, STAGE).copy()
        v4 = v + dt * a3
        a4 = f(pin.integrate(model, q, dt * v3), v4, STAGE)
        q_new = pin.integrate(model, q, (dt / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4))
        v_new = v + (dt / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        q[:] = q_new
        v[:] = v_new
        self.adopt()


#: Integrator name (``Simulator(integrator=...)``) -> stepper class.
STEPPERS: dict[str, type[EulerStepper] | type[RK4Stepper]] = {
    "euler": EulerStepper,
    "rk4": RK4Stepper,
}
#: The integrator names, from :data:`STEPPERS`.
INTEGRATORS: tuple[str, ...] = tuple(STEPPERS)

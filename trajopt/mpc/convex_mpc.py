"""The convex model-predictive controller of Di Carlo et al. 2018 (single rigid body)."""

from __future__ import annotations

import time

import numpy as np

from quadwbc.trajopt.errors import InvalidMPCInput, InvalidMPCSettings
from quadwbc.trajopt.mpc.backends import QPResult, make_backend
from quadwbc.trajopt.mpc.condensed import condensed_cost, force_columns, rollout
from quadwbc.trajopt.mpc.friction import foot_rows, force_constraints
from quadwbc.trajopt.mpc.mpc_input import MPCInput
from quadwbc.trajopt.mpc.plan import MPCPlan
from quadwbc.trajopt.mpc.rigid_body import RigidBodyModel
from quadwbc.trajopt.mpc.settings import MPCSettings
from quadwbc.trajopt.mpc.sparse import SparseQPBuilder
from quadwbc.trajopt.mpc.srbd_dynamics import continuous_kernel, discretize_kernel
from quadwbc.trajopt.mpc.warm_start import shifted_guess


class ConvexMPC:
    """Replans the stance feet's forces over a horizon by one convex QP (Di Carlo et al. 2018).

    Each :meth:`solve` linearizes the single-rigid-body dynamics about the reference yaw
    of each interval (:mod:`.srbd_dynamics`), discretizes them (``settings.discretization``),
    and minimizes ``Σ_k ‖x_k − x_ref,k‖²_Q + α ‖u_k‖²`` under the friction pyramid and
    normal-force bounds (:mod:`.friction`), condensed (:mod:`.condensed`) or sparse
    (:mod:`.sparse`) depending on ``settings.solver``. Forces are scaled by the weight
    ``W = m‖g‖`` inside the QP (unknowns of order 1 whatever the robot's size).

    Warm start (``settings.warm_start``): from the last plan moved one knot earlier, its
    primal forces and, row by row for the feet in stance in both, its multipliers.
    A failed solve (not solved, non-finite, or the iteration cap) returns the last plan
    shifted by one knot with ``fallback=True`` and counts it in :attr:`fallback_count`.

    Example (one replan; ``contact``, ``r_feet`` from the gait and the footholds)::

        body = rigid_body_model(robot)
        mpc = ConvexMPC(body, MPCSettings(solver="daqp"), robot.gravity)
        x0 = srbd_state(q, v, body, yaw_near=x_ref[0, 2])
        plan = mpc.solve(MPCInput(x0, x_ref, contact, r_feet, normals, mu=0.6))
        f_feet_world = plan.forces_world[0]  # the forces to track now [N]

    Args:
        model: The rigid body (:func:`trajopt.mpc.rigid_body_model`).
        settings: The settings (``MPCSettings()`` by default).
        gravity_world: ``g`` [m/s²].

    Raises:
        InvalidMPCSettings: ``f_normal_min`` is not below the upper bound
            ``f_normal_max × m‖g‖``.
    """

    def __init__(self, model: RigidBodyModel, settings: MPCSettings | None = None,
                 gravity_world=(0.0, 0.0, -9.81)):
        self.model = model
        self.settings = settings = MPCSettings() if settings is None else settings
        self.gravity_world = np.array(gravity_world, dtype=float).reshape(3)
        self.weight_n = model.mass_kg * float(np.linalg.norm(self.gravity_world))
        self.f_max_n = settings.f_normal_max * self.weight_n
        if settings.f_normal_min >= self.f_max_n:
            raise InvalidMPCSettings("f_normal_min", f"{settings.f_normal_min!r} N is not below "
                                     f"f_normal_max × weight = {self.f_max_n:.4g} N; "
                                     "a lower bound below the upper one is allowed")
        self._weights = np.array(settings.weights_state)
        # B_c with forces in weights: I⁻¹ and 1/m times W
        self._inertia_inv_w = np.linalg.inv(model.inertia_com_in_base) * self.weight_n
        self._rows_key, self._rows = None, None
        self.backend = make_backend(settings.solver, settings.eps_abs, settings.max_iter)
        self._sparse = settings.solver == "proxsuite-sparse"
        self._sparse_builder = SparseQPBuilder()
        self.fallback_count = 0
        self.reset()

    def reset(self) -> None:
        """Forget the last plan (no warm start, no fallback plan) and the solver."""
        self.last_plan: MPCPlan | None = None
        self._last_z = None
        self._last_pairs = None
        self.backend.reset()

    def solve(self, inp: MPCInput) -> MPCPlan:
        """One replan.

        Raises:
            InvalidMPCInput: ``inp``'s horizon is not ``settings.horizon``.
        """
        t0 = time.perf_counter()
        s, N, W = self.settings, self.settings.horizon, self.weight_n
        if inp.horizon != N:
            raise InvalidMPCInput("x_ref", f"{inp.horizon} knots; settings.horizon = {N} "
                                  "is allowed")
        contact = inp.contact
        variables = contact if s.drop_swing else np.ones_like(contact)
        A_c, B_c, g_c = continuous_kernel(inp.yaw_ref, np.ascontiguousarray(inp.r_feet_world),
                                          self._inertia_inv_w, W / self.model.mass_kg,
                                          self.gravity_world)
        A_d, B_d, g_d = discretize_kernel(A_c, B_c, g_c, s.dt, s.discretization == "exact")
        rows = self._foot_rows(inp)
        C, lo, up = force_constraints(variables, contact, rows, s.f_normal_min / W,
                                      self.f_max_n / W)
        cols = force_columns(variables)
        x_guess, z_guess = self._guess(inp, variables)
        n_u = len(cols)
        if n_u == 0:  # no foot in stance over the horizon: nothing to choose, ballistic
            res = QPResult(x=np.zeros(0), z=np.zeros(0), found=True,
                           status="no stance foot in the horizon", iterations=0, time_s=0.0)
        elif self._sparse:
            H, h, A, b, Cs, lo, up = self._sparse_builder.build(
                A_d, B_d, g_d, variables, inp.x0, inp.x_ref, self._weights,
                s.weight_force * W * W, C, lo, up)
            res = self.backend.solve(H, h, Cs, lo, up, A=A, b=b, x0=x_guess, z0=z_guess)
        else:
            H, h = condensed_cost(A_d, B_d, g_d, variables, inp.x0, inp.x_ref,
                                  self._weights, s.weight_force * W * W)
            res = self.backend.solve(H, h, C, lo, up, x0=x_guess, z0=z_guess)
        if not res.found:
            return self._fallback(inp, A_d, B_d, g_d, res, t0)
        forces = np.zeros(12 * N)
        forces[cols] = res.x[:n_u] * W
        forces = forces.reshape(N, 4, 3)
        forces[~contact] = 0.0  # exact zeros (fixed-size QP: zero only to tolerance)
        if self._sparse and n_u:
            states = np.vstack([inp.x0, res.x[n_u:].reshape(N, 12)])
        else:
            states = rollout(A_d, B_d, g_d, inp.x0, forces / W)
        self._last_z = res.z
        self._last_pairs = variables.copy()
        plan = MPCPlan(forces_world=forces, states=states, solved=True, fallback=False,
                       iterations=res.iterations, solve_time_s=time.perf_counter() - t0,
                       status=res.status, qp_time_s=res.time_s)
        self.last_plan = plan
        return plan

    def _foot_rows(self, inp: MPCInput) -> np.ndarray:
        """The feet's constraint rows, rebuilt only when the normals or μ change."""
        key = (inp.normals_world.tobytes(), float(inp.mu))
        if key != self._rows_key:
            self._rows = foot_rows(inp.normals_world, inp.mu,
                                   self.settings.friction_pyramid == "inscribed")
            self._rows_key = key
        return self._rows

    def _guess(self, inp: MPCInput, variables: np.ndarray):
        """Primal and dual guesses from the last plan shifted one knot (:mod:`.warm_start`)."""
        if not self.settings.warm_start or self.last_plan is None:
            return None, None
        plan = self.last_plan
        last_z = self._last_z if self._last_z is not None else np.zeros(0)
        last_variables = self._last_pairs if self._last_pairs is not None else variables
        x, z = shifted_guess(plan.forces_world / self.weight_n, variables, inp.contact,
                             inp.normals_world, last_variables, last_z)
        if self._sparse:
            x = np.concatenate([x, plan.states[2:].reshape(-1), plan.states[-1]])
        return x, (z if self._last_z is not None else None)

    def _fallback(self, inp, A_d, B_d, g_d, res: QPResult, t0: float) -> MPCPlan:
        """The last plan shifted one knot (swing feet zeroed), or the weight shared."""
        self.fallback_count += 1
        N, W = self.settings.horizon, self.weight_n
        if self.last_plan is not None:
            forces, _ = self.last_plan.shifted()
        else:
            n_st = np.maximum(inp.contact.sum(axis=1), 1)
            forces = np.broadcast_to(-self.gravity_world / np.linalg.norm(self.gravity_world)
                                     * W, (N, 4, 3)) / n_st[:, None, None]
        forces = np.where(inp.contact[..., None], forces, 0.0)
        states = rollout(A_d, B_d, g_d, inp.x0, forces / W)
        self._last_z = None
        plan = MPCPlan(forces_world=forces, states=states, solved=False,
                       fallback=True, iterations=res.iterations,
                       solve_time_s=time.perf_counter() - t0, status=res.status,
                       qp_time_s=res.time_s)
        self.last_plan = plan
        return plan

"""The rigid-contact step's arithmetic around Pinocchio's calls, as ``@njit`` kernels.

* :func:`free_velocity_rhs`: ``v_f = v + dt a_f`` and the problem's drift
  ``g = J v_f + b`` with ``b_n = phi / dt`` for a gap ``phi = -delta > 0`` (speculative
  contact) and ``b_n = -erp delta / dt`` for a penetration ``delta > 0`` (Baumgarte),
  ``b_t = 0``;
* :func:`cone_violation`: how far impulses lie outside their exact Coulomb cones [N s];
* :func:`impulse_force`: the generalized force ``tau + J^T lambda / dt`` that turns ABA's
  free acceleration into the post-impulse one, ``(v+ - v) / dt``;
* :func:`impulse_step`: the solve's impulses adopted (the next warm start), their cone
  violation and ``J^T lambda``, in one call;
* :func:`add_impulse_acceleration`: ``a = a_f + M^-1 J^T lambda / dt`` from the
  velocity change ``M^-1 J^T lambda`` (Pinocchio's sparse Cholesky of ``M``);
* :func:`contact_outputs`: the step's mean forces on the robot ``F = R_c lambda / dt`` [N]
  (world), the contact flags (``lambda_n > 0``) and the tick accumulators.

``sim.rigid.contact.RigidContact`` calls them; the tests compare each with a numpy twin.
"""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True, nogil=True)
def free_velocity_rhs(J, v, a_free, delta, erp, dt, v_free, g):  # pragma: no cover - compiled
    """``v_free = v + dt a_free``; ``g = J v_free + b`` (module docstring), in place."""
    nv = v.shape[0]
    for j in range(nv):
        v_free[j] = v[j] + dt * a_free[j]
    for r in range(J.shape[0]):
        acc = 0.0
        for j in range(nv):
            acc += J[r, j] * v_free[j]
        g[r] = acc
    for i in range(delta.shape[0]):
        d = delta[i]
        g[3 * i + 2] += (-d if d < 0.0 else -erp * d) / dt


@njit(cache=True, nogil=True)
def cone_violation(impulses, mu):  # pragma: no cover - compiled
    """``max_i max(0, |lambda_t,i| - mu_i lambda_n,i, -lambda_n,i)`` [N s].

    Args:
        impulses: Contact-frame impulses ``(k, 3)`` (tangential, tangential, normal).
        mu: Friction coefficients ``(k,)``.

    Returns:
        0 when every impulse lies in its exact (second-order) Coulomb cone, else the
        largest distance outside it along the tangent or the normal.
    """
    worst = 0.0
    for i in range(impulses.shape[0]):
        t = math.sqrt(impulses[i, 0] ** 2 + impulses[i, 1] ** 2)
        worst = max(worst, t - mu[i] * impulses[i, 2], -impulses[i, 2])
    return worst


@njit(cache=True, nogil=True)
def impulse_force(J, lam, tau, dt, out):  # pragma: no cover - compiled
    """``out = tau + J^T lambda / dt`` [N or N·m per joint], in place."""
    for j in range(tau.shape[0]):
        acc = 0.0
        for r in range(J.shape[0]):
            acc += J[r, j] * lam[r]
        out[j] = tau[j] + acc / dt


@njit(cache=True, nogil=True)
def contact_outputs(R, lam, dt, force, force_sum, active, any_contact):  # pragma: no cover
    """``force_i = R_i lambda_i / dt``, ``active_i = lambda_n,i > 0``; add to the sums."""
    for i in range(R.shape[0]):
        for a in range(3):
            f = (R[i, a, 0] * lam[i, 0] + R[i, a, 1] * lam[i, 1] + R[i, a, 2] * lam[i, 2]) / dt
            force[i, a] = f
            force_sum[i, a] += f
        active[i] = lam[i, 2] > 0.0
        any_contact[i] = any_contact[i] or active[i]


@njit(cache=True, nogil=True)
def impulse_step(lam, J, flat, mu, jtl):  # pragma: no cover - compiled
    """``flat = lambda``; ``jtl = J^T lambda`` [N s]; return the feet's cone violation.

    ``flat`` holds the feet's impulses first (``(k, 3)`` rows t1, t2, n, ``k = mu.size``),
    then any closure rows.
    """
    for r in range(flat.shape[0]):
        flat[r] = lam[r]
    for j in range(jtl.shape[0]):
        acc = 0.0
        for r in range(J.shape[0]):
            acc += J[r, j] * flat[r]
        jtl[j] = acc
    k = mu.shape[0]
    return cone_violation(flat[:3 * k].reshape(k, 3), mu)


@njit(cache=True, nogil=True)
def add_impulse_acceleration(a, dv, dt):  # pragma: no cover - compiled
    """``a <- a + dv / dt``: the free acceleration plus the impulses' ``M^-1 J^T lambda / dt``."""
    for j in range(a.shape[0]):
        a[j] += dv[j] / dt

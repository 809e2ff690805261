"""The default stack's whole QP build in one compiled call, over the per-task kernels.

:func:`default_build` runs, in one call from Python, exactly the kernel calls that the
default stack's ``update`` methods make one by one (``BasePoseTask``, ``SwingFootTask``,
``PostureTask``, ``ForceTask``, ``RegularizationTask``, ``FloatingBaseDynamics``,
``StanceFootConstraint``, ``FrictionPyramid``'s bounds, ``NormalForceBounds``,
``TorqueLimits``) and then :func:`hessian`. Each term writes only its own rows, so the
order of the calls does not change a bit; the arithmetic is that of the same kernels, so
the problem is identical to the readable build's (``tests/wbc/test_fused_build.py``
compares the two to the bit along a closed-loop trot). :class:`wbc.builder.ProblemBuilder`
uses it when the stack holds exactly those terms (:mod:`wbc.fused_build`).
"""

from __future__ import annotations

import numba

from quadwbc.wbc.kernels.base_pose import base_pose_targets, line_weights
from quadwbc.wbc.kernels.contact import contact_rows, facet_bounds, normal_bounds
from quadwbc.wbc.kernels.dynamics import eom_rows, torque_rows
from quadwbc.wbc.kernels.force import force_rows
from quadwbc.wbc.kernels.hessian import hessian
from quadwbc.wbc.kernels.options import NJIT
from quadwbc.wbc.kernels.posture import posture_rows
from quadwbc.wbc.kernels.swing_foot import foot_rows, foothold_targets, swing_weights


@numba.njit(**NJIT)
def default_build(
        # robot state
        R, v, p_base, q, J, p_feet, v_feet, dJv, M, h, J_c,
        # reference sample and contacts
        q_ref, v_ref, a_ref, p_feet_ref, v_feet_ref, a_feet_ref, f_feet_ref,
        stance, activation, progress, duration,
        # the stacked arrays and where each term's rows start
        T, t, w, s, A, b, C, l, u, rows,
        # base pose task
        base_gains, base_err, line_weight, use_line_weights,
        # swing-foot task
        swing_kp, swing_kd, swing_params, was_stance, d_lo, offset, p_des, v_des, swing_err,
        # posture task
        posture_kp, posture_kd, posture_err,
        # force task
        force_scale,
        # constraints
        eom_idx, swing_forces_zero, facets, facets_free, f_min, f_max, normal_free,
        torque_idx, tau_max,
        # Hessian
        m_dense, diag_cols, diag_coef, H, g) -> None:
    """The default stack's rows, bounds, ``H`` and ``g`` of one tick (see module doc).

    ``rows`` holds the first row of each term: ``[base, swing, posture, force]`` in the
    task matrix ``T``, ``[floating_base, stance_feet]`` in ``A``, ``[friction,
    normal_force, torque_limits]`` in ``C`` (entries 0-3, 4-5, 6-8). The remaining
    arguments are what each term's ``update`` passes to its kernel.
    """
    nj = q.shape[0] - 7
    # base pose (6 rows)
    r = rows[0]
    base_pose_targets(R, v, p_base, q_ref, v_ref, a_ref, base_gains, t[r:r + 6], base_err)
    if use_line_weights:
        line_weights(R, p_feet, p_feet_ref, activation, line_weight, w[r:r + 6])
    # swing feet (12 rows)
    r = rows[1]
    w_sw = w[r:r + 12]
    if not swing_weights(stance, w_sw):
        for i in range(4):
            was_stance[i] = True
        swing_err[0] = 0.0
    else:
        if swing_params[0] != 0.0 or swing_params[1] != 0.0:
            foothold_targets(R, v, p_base, q_ref, v_ref, p_feet_ref, v_feet_ref, stance,
                             was_stance, p_feet, d_lo, progress, duration, swing_params,
                             offset, p_des, v_des)
            swing_err[0] = foot_rows(J, p_des, v_des, a_feet_ref, p_feet, v_feet, dJv,
                                     stance, swing_kp, swing_kd, T[r:r + 12], t[r:r + 12])
        else:
            swing_err[0] = foot_rows(J, p_feet_ref, v_feet_ref, a_feet_ref, p_feet, v_feet,
                                     dJv, stance, swing_kp, swing_kd, T[r:r + 12],
                                     t[r:r + 12])
    # posture (nj rows)
    r = rows[2]
    posture_err[0] = posture_rows(q, v, q_ref, v_ref, a_ref, posture_kp, posture_kd,
                                  t[r:r + nj])
    # forces (12 rows)
    r = rows[3]
    force_rows(f_feet_ref, activation, force_scale, t[r:r + 12], w[r:r + 12])
    # equalities: floating base (6), stance feet (12)
    r = rows[4]
    ne = eom_idx.shape[0]
    eom_rows(M, J, J_c, h, eom_idx, A[r:r + ne], b[r:r + ne])
    r = rows[5]
    contact_rows(J, dJv, stance, M.shape[0], swing_forces_zero, A[r:r + 12], b[r:r + 12])
    # inequalities: friction facets, normal forces, torque limits
    if facets_free:
        r = rows[6]
        facet_bounds(stance, facets, True, u[r:r + 4 * facets])
    r = rows[7]
    normal_bounds(activation, stance, f_min, f_max, normal_free, l[r:r + 4], u[r:r + 4])
    r = rows[8]
    nt_rows = torque_idx.shape[0]
    torque_rows(M, J, J_c, h, torque_idx, tau_max, C[r:r + nt_rows], l[r:r + nt_rows],
                u[r:r + nt_rows])
    hessian(T, t, w, s, m_dense, diag_cols, diag_coef, H, g)


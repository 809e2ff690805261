"""The fused evaluation: contact law, Jacobian mapping and ideal drive in one compiled call.

``evaluate(p0, p1, p2, p3, J, q, v, sup, fa, ba, sc, tg, ta, gen, tau_ff, q_des, v_des, kp,
kd, mode)`` computes, for the foot centres ``p0..p3`` (views of ``data.oMf[foot]``), the world
joint Jacobian ``J = data.J`` and the support indices ``sup`` (see ``sim.dynamics``):

* each foot's geometry and contact force (``sim.contact_law``: :func:`sphere_geometry` on
  the terrain geometry ``tg`` (the terrain's ``contact_geometry``),
  :func:`contact_force_at`, with the material-point velocity from
  ``sim.dynamics.point_velocity``), written into the arenas ``fa`` / ``ba`` of
  ``ContactModel``;
* the generalized force ``gen = sum_i J_c,i^T F_i`` (``sim.dynamics.add_point_force``);
* if ``sc[2]`` (the ideal drive) the joint torques of ``sim.actuators.drive_torque`` into
  ``ta[0]`` (committed) or ``ta[1]`` (stage), summed into ``ta[3]`` when committed, and
  added to ``gen[6:]``.

``sc = [radius, dt, do_pd, saturate]``, ``ta = [tau_j (committed), tau_j (stage), tau_max,
sum of committed tau_j]`` ``(4, nj)``, ``mode`` one of ``sim.contact_law.STAGE / COMMIT /
COMMIT_IN_PLACE``. Each equation is the one ``@njit`` function the readable path
(``ContactModel``, ``TreeDynamics``, ``Actuator``) calls too; fusing them saves the
Python calls between them.
"""

from __future__ import annotations

from numba import njit

from quadwbc.sim.actuators import drive_torque
from quadwbc.sim.contact_law import STAGE, contact_force_at, sphere_geometry
from quadwbc.sim.dynamics import add_point_force, point_velocity


@njit(cache=True, nogil=True)
def evaluate(p0, p1, p2, p3, J, q, v, sup, fa, ba, sc, tg, ta, gen, tau_ff, q_des, v_des, kp,
             kd, mode):  # pragma: no cover - compiled
    """See the module docstring."""
    radius = sc[0]
    dt = sc[1]
    for j in range(v.shape[0]):
        gen[j] = 0.0
    for i in range(4):
        if i == 0:
            p = p0
        elif i == 1:
            p = p1
        elif i == 2:
            p = p2
        else:
            p = p3
        d, cx, cy, cz = sphere_geometry(fa, i, p[0], p[1], p[2], radius, tg)
        if d > 0.0:
            vx, vy, vz = point_velocity(J, sup, i, v, cx, cy, cz)
        else:
            vx = vy = vz = 0.0
        Fx, Fy, Fz = contact_force_at(fa, ba, i, vx, vy, vz, mode, dt)
        if d > 0.0:
            add_point_force(J, sup, i, cx, cy, cz, Fx, Fy, Fz, gen)
    if sc[2] != 0.0:
        add_drive_torques(q, v, ta, gen, tau_ff, q_des, v_des, kp, kd, sc[3] != 0.0,
                          mode != STAGE)


@njit(cache=True, nogil=True)
def add_drive_torques(q, v, ta, gen, tau_ff, q_des, v_des, kp, kd, saturate, commit
                      ):  # pragma: no cover - compiled
    """``sim.actuators.drive_torque`` of every joint, added to ``gen[6:]``.

    Written into ``ta[0]`` and summed into ``ta[3]`` when ``commit``, else into ``ta[1]``.
    """
    row = 0 if commit else 1
    for j in range(ta.shape[1]):
        t = drive_torque(tau_ff[j], kp[j], q_des[j], q[7 + j], kd[j], v_des[j], v[6 + j],
                         ta[2, j], saturate)
        ta[row, j] = t
        if commit:
            ta[3, j] += t
        gen[6 + j] += t

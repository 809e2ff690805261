"""The semi-implicit Euler step of the fused evaluation, with one-argument compiled calls.

The step's arrays never move (the state buffers, ``ContactModel``'s arenas, Pinocchio's
``data.J``, ``data.oMf[foot].translation``, ``data.ddq``), so they are passed by address
(``sim.address_table``: one ``int64`` table instead of twenty dispatched arguments):

* :func:`euler_forces`: ``gen = sum_i J_c,i^T F_i + tau_drive + tau_friction`` at the
  step's state, i.e. ``sim.fused.evaluate`` (the contact law, the Jacobian mapping, the
  ideal drive) then ``sim.joint_friction.joint_friction_torques``, both committed in
  place;
* :func:`rigid_forces`: for rigid contact (``sim.rigid``), the foot geometry
  (``sim.contact_law.sphere_geometry``) and ``gen = tau_drive + tau_friction`` without
  contact forces, which the contact solve adds;
* :func:`euler_velocity`: after Pinocchio's ABA wrote ``a`` into ``data.ddq``,
  ``v <- v + dt a`` and the increment ``dq = dt v`` that ``pin.integrate`` applies,
  ``q <- q (+) dq`` (semi-implicit Euler, ``sim.integrators.EulerStepper``).

Where Pinocchio's compiled algorithms can be called from the kernels
(``sim.pinocchio_calls``: checked bit-identical to the bindings at construction), they are:
a flat-terrain penalty step is then one call from Python, :func:`native_step`
(``computeJointJacobians``, the forces, ``aba``, the velocity update, ``integrate``);
on other terrain :func:`native_kinematics`, the query, :func:`native_dynamics`; a rigid
step :func:`native_rigid_forces`, the solve, :func:`native_finish`. Otherwise the five
calls below go through the Python bindings.

The same ``@njit`` equations as the readable path, in the same order: the state after a
step is bit-identical to ``EulerStepper`` over ``Simulator._evaluate_fused``.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pinocchio as pin
from numba import njit

from quadwbc.sim.address_table import (
    ArrayTable,
    entry_point,
    mat,
    mat_bool,
    mat_f,
    mat_int,
    vec,
)
from quadwbc.sim.contact_law import BA_GEO, COMMIT_IN_PLACE, sphere_geometry
from quadwbc.sim.fused import add_drive_torques, evaluate
from quadwbc.sim.joint_friction import joint_friction_torques
from quadwbc.sim.pinocchio_calls import NativeCalls, aba, frame_placements, integrate, jacobians
from quadwbc.sim.pinocchio_calls import native_calls as find_native_calls

#: The table's rows, one per array: foot centres 0-3, then these.
(ROW_J, ROW_Q, ROW_V, ROW_SUP, ROW_FA, ROW_BA, ROW_SC, ROW_TG, ROW_TA, ROW_GEN, ROW_TAU_FF,
 ROW_Q_DES, ROW_V_DES, ROW_KP, ROW_KD, ROW_JF, ROW_DDQ, ROW_DQ, ROW_FLAGS) = range(4, 23)
#: The feet's parent-joint rotations (4 rows), positions (4 rows), the foot offsets (4, 3),
#: the integrated configuration, the step [s] (1,), the table of ``sim.pinocchio_calls``.
ROW_JR, ROW_JP, ROW_OFF, ROW_Q_OUT, ROW_DT, ROW_CALLS = 23, 27, 31, 32, 33, 34
N_ROWS = 35


@njit(cache=True, nogil=True, inline="always")
def _foot_centres(tab):  # pragma: no cover - compiled
    """``p_i = R_j p_off,i + p_j`` (Pinocchio's ``oMf = oMi * placement``) into rows 0-3.

    Only when the flag row says so (flat terrain: no query needs the centres before);
    otherwise rows 0-3 are the views of ``data.oMf`` that ``updateFramePlacements`` wrote.
    """
    if tab[ROW_FLAGS, 1] == 0:
        return
    off = mat(tab, ROW_OFF)
    for i in range(4):
        R = mat_f(tab, ROW_JR + i)
        pj = vec(tab, ROW_JP + i)
        p = vec(tab, i)
        for a in range(3):
            p[a] = pj[a] + (R[a, 0] * off[i, 0] + R[a, 1] * off[i, 1] + R[a, 2] * off[i, 2])


@njit(cache=True, nogil=True, inline="always")
def _euler_forces(tab):  # pragma: no cover - compiled
    """``gen`` of the step's committed evaluation (module docstring), in place."""
    _foot_centres(tab)
    J = mat_f(tab, ROW_J)
    q = vec(tab, ROW_Q)
    v = vec(tab, ROW_V)
    gen = vec(tab, ROW_GEN)
    evaluate(vec(tab, 0), vec(tab, 1), vec(tab, 2), vec(tab, 3), J, q, v,
             mat_int(tab, ROW_SUP), mat(tab, ROW_FA),
             mat_bool(tab, ROW_BA), vec(tab, ROW_SC), vec(tab, ROW_TG),
             mat(tab, ROW_TA), gen, vec(tab, ROW_TAU_FF), vec(tab, ROW_Q_DES),
             vec(tab, ROW_V_DES), vec(tab, ROW_KP), vec(tab, ROW_KD), COMMIT_IN_PLACE)
    if tab[ROW_FLAGS, 0] != 0:
        joint_friction_torques(q, v, mat(tab, ROW_JF), COMMIT_IN_PLACE, gen)


@njit(cache=True, nogil=True)
def euler_forces(tab):  # pragma: no cover - compiled
    """``gen`` of the step's committed evaluation (module docstring), in place."""
    _euler_forces(tab)


@njit(cache=True, nogil=True)
def rigid_forces(tab):  # pragma: no cover - compiled
    """The foot geometry and ``gen`` without contact forces (module docstring), in place."""
    _foot_centres(tab)
    q = vec(tab, ROW_Q)
    v = vec(tab, ROW_V)
    gen = vec(tab, ROW_GEN)
    fa = mat(tab, ROW_FA)
    ba = mat_bool(tab, ROW_BA)
    sc = vec(tab, ROW_SC)
    tg = vec(tab, ROW_TG)
    for i in range(4):
        p = vec(tab, i)
        d, _, _, _ = sphere_geometry(fa, i, p[0], p[1], p[2], sc[0], tg)
        ba[i, BA_GEO] = d > 0.0
    for j in range(gen.shape[0]):
        gen[j] = 0.0
    add_drive_torques(q, v, mat(tab, ROW_TA), gen, vec(tab, ROW_TAU_FF), vec(tab, ROW_Q_DES),
                      vec(tab, ROW_V_DES), vec(tab, ROW_KP), vec(tab, ROW_KD), sc[3] != 0.0,
                      True)
    if tab[ROW_FLAGS, 0] != 0:
        joint_friction_torques(q, v, mat(tab, ROW_JF), COMMIT_IN_PLACE, gen)


@njit(cache=True, nogil=True, inline="always")
def _euler_velocity(tab, dt):  # pragma: no cover - compiled
    v = vec(tab, ROW_V)
    a = vec(tab, ROW_DDQ)
    dq = vec(tab, ROW_DQ)
    for j in range(v.shape[0]):
        v[j] += a[j] * dt
        dq[j] = dt * v[j]


@njit(cache=True, nogil=True)
def euler_velocity(tab, dt):  # pragma: no cover - compiled
    """``v <- v + dt a`` with ``a = data.ddq``, and ``dq = dt v`` (in place)."""
    _euler_velocity(tab, dt)


@njit(cache=True, nogil=True, inline="always")
def _finish(tab, calls):  # pragma: no cover - compiled
    """:func:`euler_velocity`, then ``q <- integrate(q, dq)`` (Pinocchio's, by address)."""
    _euler_velocity(tab, vec(tab, ROW_DT)[0])
    integrate(calls)
    q = vec(tab, ROW_Q)
    q_out = vec(tab, ROW_Q_OUT)
    for j in range(q.shape[0]):
        q[j] = q_out[j]


@njit(cache=True, nogil=True)
def native_step(tab):  # pragma: no cover - compiled
    """A whole flat-terrain penalty step in one call (``a`` left in ``data.ddq``).

    ``computeJointJacobians``, :func:`euler_forces`, ``aba``, :func:`euler_velocity`,
    ``integrate``: ``FusedEulerStep``'s five calls, Pinocchio's by address.
    """
    calls = mat_int(tab, ROW_CALLS)
    jacobians(calls)
    _euler_forces(tab)
    aba(calls)
    _finish(tab, calls)


@njit(cache=True, nogil=True)
def native_kinematics(tab):  # pragma: no cover - compiled
    """``computeJointJacobians`` and ``updateFramePlacements`` (before a terrain query)."""
    calls = mat_int(tab, ROW_CALLS)
    jacobians(calls)
    frame_placements(calls)


@njit(cache=True, nogil=True)
def native_dynamics(tab):  # pragma: no cover - compiled
    """The rest of a penalty step after the terrain query: forces, ABA, Euler."""
    calls = mat_int(tab, ROW_CALLS)
    _euler_forces(tab)
    aba(calls)
    _finish(tab, calls)


@njit(cache=True, nogil=True)
def native_rigid_forces(tab):  # pragma: no cover - compiled
    """``computeJointJacobians``, then :func:`rigid_forces` (flat terrain)."""
    jacobians(mat_int(tab, ROW_CALLS))
    rigid_forces(tab)


@njit(cache=True, nogil=True)
def native_finish(tab):  # pragma: no cover - compiled
    """:func:`euler_velocity` and Pinocchio's ``integrate`` after the rigid solve."""
    _finish(tab, mat_int(tab, ROW_CALLS))


class FusedEulerStep:
    """One semi-implicit Euler step of the fused evaluation: one to five calls from Python.

    ``computeJointJacobians`` (Pinocchio; then ``updateFramePlacements`` and the terrain
    query unless the terrain is flat, else the foot centres come from the joint
    placements in the kernel), :func:`euler_forces`, ``aba`` (Pinocchio),
    :func:`euler_velocity`, ``integrate`` (Pinocchio).

    Args:
        model: The Pinocchio model.
        data: Its ``Data`` (``TreeDynamics.data``: ``J``, ``oMf``, ``ddq`` are read).
        foot_views: The four ``data.oMf[foot].translation`` views.
        foot_frame_ids: The four foot frames (their parent joints and offsets).
        arrays: ``(q, v, support, fa, ba, sc, tg, ta, gen, jf)`` of the simulator
            (``sim.fused.evaluate``'s arguments, the joint-friction arena).
        friction: Whether the joint friction applies.
        dt: Physics step [s].
        query: Called between the kinematics and the forces (the terrain under the feet),
            or None (flat).
        rigid: A ``sim.rigid.RigidContact`` (its step instead of the penalty law, on
            ``contact``, the ``ContactModel``), or None.
        contact: The ``ContactModel`` (with ``rigid``).
        native: Call Pinocchio from the kernels when its direct calls are bit-identical to
            the bindings (``sim.pinocchio_calls``; :attr:`native` says whether they are):
            a flat-terrain penalty step is then one call from Python, a rigid one three.
    """

    def __init__(self, model, data, foot_views, foot_frame_ids, arrays, friction: bool,
                 dt: float, query=None, rigid=None, contact=None, native: bool = True):
        self.model, self.data = model, data
        self.q, self.v, *_ = arrays
        self.dt = float(dt)
        self.query = query
        self.rigid, self.contact = rigid, contact
        self.dq = np.zeros(model.nv)
        t = ArrayTable(N_ROWS)
        self.centres = np.zeros((4, 3))  # the foot centres, when computed in the kernels
        frames = [model.frames[int(f)] for f in foot_frame_ids]
        for i, (p, f) in enumerate(zip(foot_views, frames)):
            t.set(i, p if query is not None else self.centres[i])
            t.set(ROW_JR + i, data.oMi[f.parentJoint].rotation, "F")
            t.set(ROW_JP + i, data.oMi[f.parentJoint].translation)
        t.set(ROW_OFF, np.array([f.placement.translation for f in frames]))
        t.set(ROW_J, data.J, "F")
        kinds = {ROW_SUP: np.int64, ROW_BA: np.bool_}
        for row, a in zip((ROW_Q, ROW_V, ROW_SUP, ROW_FA, ROW_BA, ROW_SC, ROW_TG, ROW_TA,
                           ROW_GEN, ROW_JF), arrays):
            t.set(row, a, dtype=kinds.get(row, np.float64))
        t.set(ROW_DDQ, data.ddq)
        t.set(ROW_DQ, self.dq)
        t.set_ints(ROW_FLAGS, int(friction), int(query is None))
        self._table = t
        self.gen = arrays[8]
        tab = t.table  # the kernels' compiled functions for the table (sim.address_table)
        self._forces = entry_point(euler_forces if rigid is None else rigid_forces, tab)
        self._velocity = entry_point(euler_velocity, tab, self.dt)
        addresses = find_native_calls(model) if native else None
        #: Whether Pinocchio is called from the kernels (``sim.pinocchio_calls``).
        self.native = addresses is not None
        if self.native:
            self._ddq = data.ddq
            self.q_out = np.zeros(model.nq)
            t.set(ROW_Q_OUT, self.q_out)
            t.set(ROW_DT, np.array([self.dt]))
            self._calls = NativeCalls(model, data, addresses, self.q, self.v, self.gen,
                                      self.dq, self.q_out)
            t.set(ROW_CALLS, self._calls.table, dtype=np.int64)
            if rigid is not None:
                self._native = (entry_point(native_rigid_forces, tab),
                                entry_point(native_finish, tab))
                self.step = self._step_native_rigid
            elif query is None:  # one call: the compiled function on the table
                self._native = (partial(entry_point(native_step, tab), tab),)
                self.step = self._step_native
            else:
                self._native = (entry_point(native_kinematics, tab),
                                entry_point(native_dynamics, tab))
                self.step = self._step_native_query

    def set_command(self, cmd: tuple) -> None:
        """Hold the command ``(tau_ff, q_des, v_des, kp, kd)`` (float arrays ``(nj,)``)."""
        for row, a in zip((ROW_TAU_FF, ROW_Q_DES, ROW_V_DES, ROW_KP, ROW_KD), cmd):
            self._table.set(row, a)

    def step(self) -> np.ndarray:
        """Advance ``q``, ``v`` in place; return the step's acceleration (a new array)."""
        m, d, q = self.model, self.data, self.q
        pin.computeJointJacobians(m, d, q)
        if self.query is not None:
            pin.updateFramePlacements(m, d)
            self.query()
        tab = self._table.table
        self._forces(tab)  # euler_forces or rigid_forces
        if self.rigid is None:
            a = pin.aba(m, d, q, self.v, self.gen)
        else:
            a = self.rigid.step(q, self.v, self.gen, self.contact)  # its last ABA: data.ddq
        self._velocity(tab, self.dt)  # euler_velocity
        q[:] = pin.integrate(m, q, self.dq)
        return a

    def _step_native(self) -> np.ndarray:
        """:meth:`step` in one kernel call (flat terrain, penalty, ``native``)."""
        self._native[0]()
        return self._ddq.copy()

    def _step_native_query(self) -> np.ndarray:
        """:meth:`step` around the terrain query (penalty, ``native``)."""
        tab = self._table.table
        self._native[0](tab)
        self.query()
        self._native[1](tab)
        return self._ddq.copy()

    def _step_native_rigid(self) -> np.ndarray:
        """:meth:`step` with the rigid solve between two kernel calls (``native``)."""
        tab = self._table.table
        if self.query is None:
            self._native[0](tab)
        else:
            pin.computeJointJacobians(self.model, self.data, self.q)
            pin.updateFramePlacements(self.model, self.data)
            self.query()
            self._forces(tab)
        a = self.rigid.step(self.q, self.v, self.gen, self.contact)
        self._native[1](tab)
        return a

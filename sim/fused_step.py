"""The semi-implicit Euler step of the fused evaluation, with one-argument compiled calls.

A numba call costs about 0.2-0.6 µs per argument to dispatch (each argument's type is
checked and unboxed), more than the arithmetic of the contact law for four feet. The
step's arrays never move (the state buffers, ``ContactModel``'s arenas, Pinocchio's
``data.J``, ``data.oMf[foot].translation``, ``data.ddq``), so :class:`ArrayTable` records
each one's address and shape once in an ``int64`` table, and the two kernels below take
only that table, rebuilding the arrays inside the compiled code (``numba.carray``):

* :func:`euler_forces`: ``gen = sum_i J_c,i^T F_i + tau_drive + tau_friction`` at the
  step's state, i.e. ``sim.fused.evaluate`` (the contact law, the Jacobian mapping, the
  ideal drive) then ``sim.joint_friction.joint_friction_torques``, both committed in
  place;
* :func:`euler_velocity`: after Pinocchio's ABA wrote ``a`` into ``data.ddq``,
  ``v <- v + dt a`` and the increment ``dq = dt v`` that ``pin.integrate`` applies,
  ``q <- q (+) dq`` (semi-implicit Euler, ``sim.integrators.EulerStepper``).

The same ``@njit`` equations as the readable path, in the same order: the state after a
step is bit-identical to ``EulerStepper`` over ``Simulator._evaluate_fused``.

A table holds raw addresses: it is valid while the arrays it names are alive and not
reallocated; :class:`ArrayTable` keeps a reference to each.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numba import carray, farray, njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from quadwbc.sim.contact_law import COMMIT_IN_PLACE
from quadwbc.sim.fused import evaluate
from quadwbc.sim.joint_friction import joint_friction_torques

#: The table's rows, one per array: foot centres 0-3, then these.
(ROW_J, ROW_Q, ROW_V, ROW_SUP, ROW_FA, ROW_BA, ROW_SC, ROW_TG, ROW_TA, ROW_GEN, ROW_TAU_FF,
 ROW_Q_DES, ROW_V_DES, ROW_KP, ROW_KD, ROW_JF, ROW_DDQ, ROW_DQ, ROW_FLAGS) = range(4, 23)
N_ROWS = 23


@intrinsic
def _voidptr(typingctx, address):  # pragma: no cover - compiled
    """The ``int64`` ``address`` as a ``void *`` (for ``carray`` / ``farray``)."""
    sig = types.voidptr(address)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


class ArrayTable:
    """Addresses and shapes ``(N_ROWS, 3)`` of the arrays of one Euler step (module docstring).

    Row ``r`` is ``[address, shape[0], shape[1]]`` (``shape[1] = 0`` for vectors); the
    last row carries flags (``[joint friction on, 0, 0]``).
    """

    def __init__(self):
        self.table = np.zeros((N_ROWS, 3), dtype=np.int64)
        self._keep: list = [None] * N_ROWS

    def set(self, row: int, array: np.ndarray, order: str = "C") -> None:
        """Record ``array`` (float64, bool or int64; contiguous in ``order``) at ``row``."""
        ok = array.flags.c_contiguous if order == "C" else array.flags.f_contiguous
        if not ok or array.ndim > 2:
            raise ValueError(f"row {row}: a contiguous ({order}) 1-D or 2-D array is needed")
        shape = array.shape + (0,) * (2 - array.ndim)
        self.table[row] = (array.ctypes.data, shape[0], shape[1])
        self._keep[row] = array

    def set_flags(self, friction: bool) -> None:
        """The flag row."""
        self.table[ROW_FLAGS] = (int(friction), 0, 0)


@njit(cache=True, nogil=True, inline="always")
def _vec(tab, row):  # pragma: no cover - compiled
    return carray(_voidptr(tab[row, 0]), (tab[row, 1],), np.float64)


@njit(cache=True, nogil=True, inline="always")
def _mat(tab, row):  # pragma: no cover - compiled
    return carray(_voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.float64)


@njit(cache=True, nogil=True, inline="always")
def _mat_int(tab, row):  # pragma: no cover - compiled
    return carray(_voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.int64)


@njit(cache=True, nogil=True, inline="always")
def _mat_bool(tab, row):  # pragma: no cover - compiled
    return carray(_voidptr(tab[row, 0]), (tab[row, 1], tab[row, 2]), np.bool_)


@njit(cache=True, nogil=True)
def euler_forces(tab):  # pragma: no cover - compiled
    """``gen`` of the step's committed evaluation (module docstring), in place."""
    J = farray(_voidptr(tab[ROW_J, 0]), (tab[ROW_J, 1], tab[ROW_J, 2]), np.float64)
    q = _vec(tab, ROW_Q)
    v = _vec(tab, ROW_V)
    gen = _vec(tab, ROW_GEN)
    evaluate(_vec(tab, 0), _vec(tab, 1), _vec(tab, 2), _vec(tab, 3), J, q, v,
             _mat_int(tab, ROW_SUP), _mat(tab, ROW_FA),
             _mat_bool(tab, ROW_BA), _vec(tab, ROW_SC), _vec(tab, ROW_TG),
             _mat(tab, ROW_TA), gen, _vec(tab, ROW_TAU_FF), _vec(tab, ROW_Q_DES),
             _vec(tab, ROW_V_DES), _vec(tab, ROW_KP), _vec(tab, ROW_KD), COMMIT_IN_PLACE)
    if tab[ROW_FLAGS, 0] != 0:
        joint_friction_torques(q, v, _mat(tab, ROW_JF), COMMIT_IN_PLACE, gen)


@njit(cache=True, nogil=True)
def euler_velocity(tab, dt):  # pragma: no cover - compiled
    """``v <- v + dt a`` with ``a = data.ddq``, and ``dq = dt v`` (in place)."""
    v = _vec(tab, ROW_V)
    a = _vec(tab, ROW_DDQ)
    dq = _vec(tab, ROW_DQ)
    for j in range(v.shape[0]):
        v[j] += a[j] * dt
        dq[j] = dt * v[j]


class FusedEulerStep:
    """One semi-implicit Euler step of the fused evaluation: six calls from Python.

    ``computeJointJacobians`` and ``updateFramePlacements`` (Pinocchio), the terrain query
    (unless flat), :func:`euler_forces`, ``aba`` (Pinocchio), :func:`euler_velocity`,
    ``integrate`` (Pinocchio).

    Args:
        model: The Pinocchio model.
        data: Its ``Data`` (``TreeDynamics.data``: ``J``, ``oMf``, ``ddq`` are read).
        foot_views: The four ``data.oMf[foot].translation`` views.
        arrays: ``(q, v, support, fa, ba, sc, tg, ta, gen, jf)`` of the simulator
            (``sim.fused.evaluate``'s arguments, the joint-friction arena).
        friction: Whether the joint friction applies.
        dt: Physics step [s].
        query: Called between the kinematics and the forces (the terrain under the feet),
            or None (flat).
    """

    def __init__(self, model, data, foot_views, arrays, friction: bool, dt: float,
                 query=None):
        self.model, self.data = model, data
        self.q, self.v, *_ = arrays
        self.dt = float(dt)
        self.query = query
        self.dq = np.zeros(model.nv)
        t = ArrayTable()
        for i, p in enumerate(foot_views):
            t.set(i, p)
        t.set(ROW_J, data.J, "F")
        for row, a in zip((ROW_Q, ROW_V, ROW_SUP, ROW_FA, ROW_BA, ROW_SC, ROW_TG, ROW_TA,
                           ROW_GEN, ROW_JF), arrays):
            t.set(row, a)
        t.set(ROW_DDQ, data.ddq)
        t.set(ROW_DQ, self.dq)
        t.set_flags(friction)
        self._table = t
        self.gen = arrays[8]

    def set_command(self, cmd: tuple) -> None:
        """Hold the command ``(tau_ff, q_des, v_des, kp, kd)`` (float arrays ``(nj,)``)."""
        for row, a in zip((ROW_TAU_FF, ROW_Q_DES, ROW_V_DES, ROW_KP, ROW_KD), cmd):
            self._table.set(row, a)

    def __call__(self) -> np.ndarray:
        """Advance ``q``, ``v`` in place; return the step's acceleration (a new array)."""
        m, d, q = self.model, self.data, self.q
        pin.computeJointJacobians(m, d, q)
        pin.updateFramePlacements(m, d)
        if self.query is not None:
            self.query()
        tab = self._table.table
        euler_forces(tab)
        a = pin.aba(m, d, q, self.v, self.gen)
        euler_velocity(tab, self.dt)
        q[:] = pin.integrate(m, q, self.dq)
        return a

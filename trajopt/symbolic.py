"""CasADi kinematics and dynamics generated from a ``pin.Model`` tree.

Pinocchio's own CasADi bindings are not in the PyPI wheel, so this module walks the
model's joints, joint placements, frames and inertias and writes the recursive
algorithms with CasADi ``SX`` symbols. Every function follows Pinocchio's
conventions (free-flyer ``q = [p, quat xyzw, joints]``, ``v = [linear, angular in
the base frame, joints]``, spatial vectors ordered linear then angular) and is
checked against Pinocchio at random states (``tests/trajopt/test_symbolic.py``).

Supported joints: free-flyer, revolute about x/y/z (``RX``, ``RY``, ``RZ``), revolute
about any axis (``RevoluteUnaligned``), unbounded revolute (``RUBX``/``RUBY``/``RUBZ``,
``q = (cos, sin)``), prismatic along x/y/z or any axis. Fixed links are frames
(their inertia is already merged into the parent joint by Pinocchio's parser).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from quadwbc.trajopt.errors import UnknownFrame, UnsupportedJoint

_AXES = {"X": np.array([1.0, 0.0, 0.0]), "Y": np.array([0.0, 1.0, 0.0]),
         "Z": np.array([0.0, 0.0, 1.0])}
SUPPORTED_JOINTS = (
    "JointModelFreeFlyer", "JointModelRX", "JointModelRY", "JointModelRZ",
    "JointModelRevoluteUnaligned", "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
    "JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned",
)


def skew(w) -> ca.SX:
    """The cross-product matrix ``[w]x`` with ``[w]x u = w x u``."""
    return ca.vertcat(
        ca.horzcat(0, -w[2], w[1]),
        ca.horzcat(w[2], 0, -w[0]),
        ca.horzcat(-w[1], w[0], 0),
    )


def quat_to_rotation(quat_xyzw) -> ca.SX:
    """Rotation matrix of a unit quaternion ``(x, y, z, w)`` (Pinocchio's order)."""
    x, y, z, w = quat_xyzw[0], quat_xyzw[1], quat_xyzw[2], quat_xyzw[3]
    return ca.vertcat(
        ca.horzcat(1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        ca.horzcat(2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        ca.horzcat(2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )


def axis_rotation(axis: np.ndarray, c, s) -> ca.SX:
    """Rodrigues' rotation ``R = I + s [a]x + (1 - c) [a]x^2`` about unit ``axis``."""
    K = skew(ca.DM(axis))
    return ca.DM.eye(3) + s * K + (1 - c) * (K @ K)


@dataclass(frozen=True)
class _Joint:
    """One joint of the tree, reduced to what the recursions need."""

    index: int
    parent: int
    kind: str  # "free", "revolute", "revolute_unbounded", "prismatic"
    axis: np.ndarray  # unit axis in the joint frame (unused for "free")
    idx_q: int
    idx_v: int
    nq: int
    nv: int
    R_placement: np.ndarray  # rotation of the joint frame in the parent joint frame
    p_placement: np.ndarray
    mass: float
    lever: np.ndarray  # centre of mass in the joint frame
    inertia_com: np.ndarray  # rotational inertia about the centre of mass, joint axes


def _parse_joint(model: pin.Model, i: int) -> _Joint:
    jm = model.joints[i]
    name = jm.shortname()
    if name not in SUPPORTED_JOINTS:
        raise UnsupportedJoint(
            f"joint {model.names[i]!r} is a {name}; trajopt.symbolic supports "
            f"{', '.join(s.removeprefix('JointModel') for s in SUPPORTED_JOINTS)}"
        )
    short = name.removeprefix("JointModel")
    if short == "FreeFlyer":
        kind, axis = "free", np.zeros(3)
    elif short in ("RX", "RY", "RZ"):
        kind, axis = "revolute", _AXES[short[1]]
    elif short in ("RUBX", "RUBY", "RUBZ"):
        kind, axis = "revolute_unbounded", _AXES[short[3]]
    elif short in ("PX", "PY", "PZ"):
        kind, axis = "prismatic", _AXES[short[1]]
    elif short == "RevoluteUnaligned":
        kind, axis = "revolute", np.asarray(jm.extract().axis, dtype=float).copy()
    else:  # PrismaticUnaligned
        kind, axis = "prismatic", np.asarray(jm.extract().axis, dtype=float).copy()
    M = model.jointPlacements[i]
    Y = model.inertias[i]
    return _Joint(
        index=i, parent=int(model.parents[i]), kind=kind, axis=axis,
        idx_q=jm.idx_q, idx_v=jm.idx_v, nq=jm.nq, nv=jm.nv,
        R_placement=M.rotation.copy(), p_placement=M.translation.copy(),
        mass=float(Y.mass), lever=Y.lever.copy(), inertia_com=Y.inertia.copy(),
    )


class SymbolicModel:
    """Symbolic (CasADi ``SX``) kinematics and dynamics of one ``pin.Model`` tree.

    The model is read once; the methods build ``casadi.Function`` objects that can be
    evaluated numerically or called on symbols inside a larger expression graph.

    Args:
        model: A Pinocchio model whose joints are all in :data:`SUPPORTED_JOINTS`.
    """

    def __init__(self, model: pin.Model):
        self.nq = model.nq
        self.nv = model.nv
        self.gravity = np.asarray(model.gravity.linear, dtype=float).copy()
        self.joints = tuple(_parse_joint(model, i) for i in range(1, model.njoints))
        self.mass = float(sum(j.mass for j in self.joints))
        self._frames = {
            f.name: (int(f.parentJoint), f.placement.rotation.copy(),
                     f.placement.translation.copy())
            for f in model.frames
        }
        self._frame_names = tuple(f.name for f in model.frames)

    # ------------------------------------------------------------------ helpers
    def frame_index(self, frame: str | int) -> tuple[int, np.ndarray, np.ndarray]:
        """``(parent joint, R, p)`` of a frame given by name or Pinocchio id."""
        if isinstance(frame, (int, np.integer)):
            if not 0 <= int(frame) < len(self._frame_names):
                raise UnknownFrame(
                    f"frame id {frame} out of range 0..{len(self._frame_names) - 1}"
                )
            frame = self._frame_names[int(frame)]
        if frame not in self._frames:
            raise UnknownFrame(
                f"unknown frame {frame!r}; the model has {', '.join(self._frame_names)}"
            )
        return self._frames[frame]

    def _joint_motion(self, j: _Joint, q) -> tuple[ca.SX, ca.SX]:
        """``(R_J, p_J)`` of the joint's own motion at configuration ``q``."""
        qj = q[j.idx_q:j.idx_q + j.nq]
        if j.kind == "free":
            return quat_to_rotation(qj[3:7]), qj[0:3]
        if j.kind == "revolute":
            return axis_rotation(j.axis, ca.cos(qj[0]), ca.sin(qj[0])), ca.SX.zeros(3)
        if j.kind == "revolute_unbounded":
            return axis_rotation(j.axis, qj[0], qj[1]), ca.SX.zeros(3)
        return ca.SX.eye(3), ca.DM(j.axis) * qj[0]

    def _subspace(self, j: _Joint) -> ca.DM:
        """Motion subspace ``S`` (6 x nv) in the joint frame, linear rows first."""
        if j.kind == "free":
            return ca.DM.eye(6)
        S = np.zeros((6, 1))
        if j.kind == "prismatic":
            S[:3, 0] = j.axis
        else:
            S[3:, 0] = j.axis
        return ca.DM(S)

    def _kinematics(self, q):
        """Parent-to-joint transforms and world placements of every joint.

        Returns:
            ``(local, world)`` lists indexed by Pinocchio joint id, each entry ``(R, p)``
            with ``x_parent = R x_child + p`` (``local``) and ``x_world = R x + p``.
        """
        local: list = [None] * (len(self.joints) + 1)
        world: list = [None] * (len(self.joints) + 1)
        world[0] = (ca.SX.eye(3), ca.SX.zeros(3))
        for j in self.joints:
            RJ, pJ = self._joint_motion(j, q)
            R = ca.DM(j.R_placement) @ RJ
            p = ca.DM(j.R_placement) @ pJ + ca.DM(j.p_placement)
            local[j.index] = (R, p)
            Rp, pp = world[j.parent]
            world[j.index] = (Rp @ R, Rp @ p + pp)
        return local, world

    def _frame_world(self, world, frame):
        parent, Rf, pf = self.frame_index(frame)
        Rj, pj = world[parent]
        return Rj @ ca.DM(Rf), Rj @ ca.DM(pf) + pj, parent

    def _support(self, joint: int) -> list[int]:
        """Joint ids from the root to ``joint`` (inclusive)."""
        parents = {j.index: j.parent for j in self.joints}
        chain = []
        while joint > 0:
            chain.append(joint)
            joint = parents[joint]
        return chain[::-1]

    # -------------------------------------------------------------- functions
    def frame_placement(self, frames) -> ca.Function:
        """``q -> (p_1, R_1, p_2, R_2, ...)``: world placement of each frame.

        ``p`` is the frame origin in the world [m] (3,), ``R`` its orientation (3, 3),
        i.e. Pinocchio's ``data.oMf[frame]`` after ``framesForwardKinematics``.
        """
        frames = [frames] if isinstance(frames, (str, int, np.integer)) else list(frames)
        q = ca.SX.sym("q", self.nq)
        _, world = self._kinematics(q)
        outs = []
        for f in frames:
            R, p, _ = self._frame_world(world, f)
            outs += [p, R]
        return ca.Function("frame_placement", [q], outs)

    def frame_positions(self, frames) -> ca.Function:
        """``q -> P`` with ``P[:, i]`` the world position of frame ``i`` [m], (3, n)."""
        q = ca.SX.sym("q", self.nq)
        _, world = self._kinematics(q)
        cols = [self._frame_world(world, f)[1] for f in frames]
        return ca.Function("frame_positions", [q], [ca.horzcat(*cols)])

    def _frame_jacobian_expr(self, world, frame) -> ca.SX:
        """``J`` (6, nv) of a frame, ``LOCAL_WORLD_ALIGNED``, at the frame origin.

        Column of joint ``j``: ``w = R_j S_ang``, ``v = R_j S_lin + w x (p_f - p_j)``.
        """
        _, pf, parent = self._frame_world(world, frame)
        J = ca.SX.zeros(6, self.nv)
        by_id = {j.index: j for j in self.joints}
        for jid in self._support(parent):
            j = by_id[jid]
            Rj, pj = world[jid]
            S = self._subspace(j)
            w = Rj @ S[3:, :]
            v = Rj @ S[:3, :] + skew(pf - pj).T @ w  # w x r = -[r]x w = [r]x^T w
            J[:3, j.idx_v:j.idx_v + j.nv] = v
            J[3:, j.idx_v:j.idx_v + j.nv] = w
        return J

    def frame_jacobian(self, frames) -> ca.Function:
        """``q -> (J_1, J_2, ...)``: 6 x nv ``LOCAL_WORLD_ALIGNED`` frame Jacobians.

        ``[v_frame_world; w_frame_world] = J(q) v`` (Pinocchio's ``getFrameJacobian``
        with ``LOCAL_WORLD_ALIGNED``).
        """
        frames = [frames] if isinstance(frames, (str, int, np.integer)) else list(frames)
        q = ca.SX.sym("q", self.nq)
        _, world = self._kinematics(q)
        return ca.Function(
            "frame_jacobian", [q], [self._frame_jacobian_expr(world, f) for f in frames]
        )

    def _com_expr(self, world) -> ca.SX:
        c = ca.SX.zeros(3)
        for j in self.joints:
            R, p = world[j.index]
            c += j.mass * (R @ ca.DM(j.lever) + p)
        return c / self.mass

    def com(self) -> ca.Function:
        """``q -> c``: centre of mass in the world [m], ``c = sum m_i c_i / m``."""
        q = ca.SX.sym("q", self.nq)
        _, world = self._kinematics(q)
        return ca.Function("com", [q], [self._com_expr(world)])

    def _velocities(self, q, v, a=None, gravity=None):
        """Forward sweep: spatial velocity (and acceleration) of every joint, local frame.

        ``v_i = X_i v_parent + S_i qd_i``,
        ``a_i = X_i a_parent + S_i qdd_i + v_i x (S_i qd_i)``, ``a_0 = -g``.
        """
        local, world = self._kinematics(q)
        n = len(self.joints) + 1
        vel: list = [None] * n
        acc: list = [None] * n
        vel[0] = (ca.SX.zeros(3), ca.SX.zeros(3))
        g = self.gravity if gravity is None else gravity
        acc[0] = (ca.SX(-ca.DM(g)), ca.SX.zeros(3))
        for j in self.joints:
            R, p = local[j.index]
            S = self._subspace(j)
            vj = S @ v[j.idx_v:j.idx_v + j.nv]
            vp_lin, vp_ang = vel[j.parent]
            # X_i v_parent = actInv of (R, p) on the parent motion.
            w = R.T @ vp_ang
            lin = R.T @ (vp_lin - ca.cross(p, vp_ang))
            vel[j.index] = (lin + vj[:3], w + vj[3:])
            if a is not None:
                ap_lin, ap_ang = acc[j.parent]
                aj = S @ a[j.idx_v:j.idx_v + j.nv]
                vi_lin, vi_ang = vel[j.index]
                # v_i x vj (spatial motion cross product).
                c_lin = ca.cross(vi_ang, vj[:3]) + ca.cross(vi_lin, vj[3:])
                c_ang = ca.cross(vi_ang, vj[3:])
                acc[j.index] = (
                    R.T @ (ap_lin - ca.cross(p, ap_ang)) + aj[:3] + c_lin,
                    R.T @ ap_ang + aj[3:] + c_ang,
                )
        return local, world, vel, acc

    @staticmethod
    def _inertia_times(j: _Joint, lin, ang):
        """Spatial inertia times a motion: ``(m (v - c x w), I_c w + c x f)``."""
        c = ca.DM(j.lever)
        f = j.mass * (lin - ca.cross(c, ang))
        n = ca.DM(j.inertia_com) @ ang + ca.cross(c, f)
        return f, n

    def centroidal_momentum(self) -> ca.Function:
        """``(q, v) -> h_G`` (6,): linear then angular momentum about the CoM, world axes.

        ``h_G = sum_i X_{G,i}^* I_i v_i`` (Pinocchio's ``data.hg`` after
        ``computeCentroidalMomentum``), so ``h_G[:3] = m c_dot``.
        """
        q = ca.SX.sym("q", self.nq)
        v = ca.SX.sym("v", self.nv)
        _, world, vel, _ = self._velocities(q, v)
        lin_o = ca.SX.zeros(3)
        ang_o = ca.SX.zeros(3)
        for j in self.joints:
            f, n = self._inertia_times(j, *vel[j.index])
            R, p = world[j.index]
            fw = R @ f
            lin_o += fw
            ang_o += R @ n + ca.cross(p, fw)
        c = self._com_expr(world)
        return ca.Function("centroidal_momentum", [q, v],
                           [ca.vertcat(lin_o, ang_o - ca.cross(c, lin_o))])

    def rnea(self, frames=()) -> ca.Function:
        """``(q, v, a, F) -> tau`` (nv,): inverse dynamics with forces at frames.

        ``tau = M(q) a + C(q, v) v + g(q) - sum_k J_k(q)^T F_k`` where ``F`` is
        ``(3, len(frames))``, column ``k`` the force [N] on the robot at the origin of
        ``frames[k]`` in world axes (a point contact; ``J_k`` its linear
        ``LOCAL_WORLD_ALIGNED`` Jacobian). With no frames the signature is
        ``(q, v, a) -> tau``. Pinocchio: ``rnea(model, data, q, v, a, fext)``.
        """
        frames = list(frames)
        q = ca.SX.sym("q", self.nq)
        v = ca.SX.sym("v", self.nv)
        a = ca.SX.sym("a", self.nv)
        F = ca.SX.sym("F", 3, len(frames))
        local, world, vel, acc = self._velocities(q, v, a)
        n = len(self.joints) + 1
        f_lin: list = [ca.SX.zeros(3) for _ in range(n)]
        f_ang: list = [ca.SX.zeros(3) for _ in range(n)]
        for j in self.joints:
            vl, va = vel[j.index]
            al, aa = acc[j.index]
            Ia_l, Ia_a = self._inertia_times(j, al, aa)
            Iv_l, Iv_a = self._inertia_times(j, vl, va)
            # f_i = I a_i + v_i x* I v_i
            f_lin[j.index] = Ia_l + ca.cross(va, Iv_l)
            f_ang[j.index] = Ia_a + ca.cross(va, Iv_a) + ca.cross(vl, Iv_l)
        for k, fr in enumerate(frames):
            parent, _, pf = self.frame_index(fr)
            Rj, _ = world[parent]
            fl = Rj.T @ F[:, k]
            f_lin[parent] -= fl
            f_ang[parent] -= ca.cross(ca.DM(pf), fl)
        tau = ca.SX.zeros(self.nv)
        for j in reversed(self.joints):
            S = self._subspace(j)
            tau[j.idx_v:j.idx_v + j.nv] = S.T @ ca.vertcat(f_lin[j.index], f_ang[j.index])
            if j.parent > 0:
                R, p = local[j.index]
                fl = R @ f_lin[j.index]
                f_lin[j.parent] += fl
                f_ang[j.parent] += R @ f_ang[j.index] + ca.cross(p, fl)
        inputs = [q, v, a] + ([F] if frames else [])
        return ca.Function("rnea", inputs, [tau])

"""Per-knot kinematics and dynamics as one CasADi function, evaluated at every knot.

Every knot of the kinodynamic problem evaluates the same heavy expressions of the
symbolic model (foot positions and velocities, centre of mass, centroidal momentum,
RNEA). Written straight into one ``SX`` graph they are inlined ``N + 1`` times, and so
are their Jacobian and Hessian (millions of SX instructions, a 15–20 s build). Here
they are one function per knot type of the knot inputs ``z``,

    ``stage(z_k, dt) = (P_k, Ṗ_k, c_k, h_k / m, τ_k)``,
    ``z_k = (x_k, u_k, x_{k+1}, u_{k+1}, f_k)`` for ``k < N``,
    ``last(z_N) = (P_N, Ṗ_N, c_N, h_N / m)``, ``z_N = (x_N, u_N)``,

(``P`` the (3, 4) foot-centre positions, ``Ṗ = ∂P/∂x · u``, ``c`` the CoM, ``h`` the
centroidal momentum, ``τ = RNEA(q_k, v_k, (v_{k+1} − v_k)/dt, m g f_k)`` with the
stance forces at the feet), with their Jacobians ``∂y/∂z`` and Lagrangian Hessians
``∇²_z (μᵀ y)`` generated once, on one knot (:mod:`trajopt.ocp.derivatives` composes
them into the NLP's derivatives).

The costs and constraints do not change: they read *placeholder* symbols ``y_k`` for
these outputs (``ctx.feet[k]`` etc. are slices of them).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import casadi as ca

from quadwbc.trajopt import codegen
from quadwbc.trajopt.symbolic import SymbolicModel

#: The functions evaluated at every knot k < N (compiled by KnotFunctions.compile).
_PER_KNOT = ("stage", "stage_vjp", "stage_jac", "stage_hess")


#: Part of the cache key of the compiled derivatives: this module's source.
_SOURCE_KEY = hashlib.sha256(Path(__file__).read_bytes()).hexdigest()


def _cse(fn: ca.Function) -> ca.Function:
    """``fn`` with common subexpressions shared (``casadi.cse``), same name and I/O."""
    ins = fn.sx_in()
    return ca.Function(fn.name(), ins, [ca.cse(e) for e in fn.call(ins)],
                       fn.name_in(), fn.name_out())


class KnotFunctions:
    """The per-knot functions of one robot and their placeholders over ``N`` intervals.

    Args:
        symbolic: Symbolic model of the robot.
        foot_frames: The four foot frames (LF, RF, LH, RH).
        weight: ``m g`` [N] (the force inputs are scaled by it).
        n_intervals: ``N``.
        pinocchio_state: ``(x, u) -> (q, v)`` of the problem's coordinates.

    Attributes:
        stage, last: ``(z, dt) -> y`` and ``z -> y`` (vectors; common subexpressions
            shared); ``stage_vjp``/``last_vjp`` give ``(∂y/∂z)ᵀ v``,
            ``stage_jac``/``last_jac`` ``∂y/∂z``, ``stage_hess``/``last_hess``
            ``∇²_z (μᵀ y)`` of ``(z, dt, μ)`` / ``(z, μ)`` (the ``stage_*`` ones through
            :meth:`function` or :meth:`native`).
        compile_report: What :meth:`compile` did (None before).
        nz, ny: Sizes of ``z_k`` and ``y_k`` for ``k < N``; ``nz_last``, ``ny_last`` at N.
        placeholders: ``N + 1`` SX vectors ``y_0 .. y_N``.
    """

    def __init__(self, symbolic: SymbolicModel, foot_frames, weight: float,
                 n_intervals: int, pinocchio_state):
        nv = symbolic.nv
        self.nv = nv
        N = int(n_intervals)
        self.n_intervals = N
        x, u, x1, u1 = (ca.SX.sym(n, nv) for n in ("x", "u", "x1", "u1"))
        f = ca.SX.sym("f", 3, 4)
        dt = ca.SX.sym("dt")
        q, v = pinocchio_state(x, u)
        _, v1 = pinocchio_state(x1, u1)
        feet = symbolic.frame_positions(foot_frames)(q)
        kin = ca.vertcat(ca.vec(feet), ca.vec(ca.jtimes(feet, x, u)), symbolic.com()(q),
                         symbolic.centroidal_momentum()(q, v) / symbolic.mass)
        tau = symbolic.rnea(foot_frames)(q, v, (v1 - v) / dt, weight * f)
        z = ca.vertcat(x, u, x1, u1, ca.vec(f))
        zl = ca.vertcat(x, u)
        y = ca.cse(ca.vertcat(kin, tau))
        yl = ca.cse(kin)
        self.nz, self.ny = z.numel(), y.numel()
        self.nz_last, self.ny_last = zl.numel(), yl.numel()
        mu, mul = ca.SX.sym("mu", self.ny), ca.SX.sym("mu", self.ny_last)
        self.stage = ca.Function("knot_stage", [z, dt], [y], ["z", "dt"], ["y"])
        self.last = ca.Function("knot_last", [zl], [yl], ["z"], ["y"])
        vy, vyl = ca.SX.sym("v", self.ny), ca.SX.sym("v", self.ny_last)
        # The derivatives of the knot-N function (evaluated once per NLP evaluation, in
        # the virtual machine); those of the stage function are made on demand
        # (function()), so a build whose compiled stage derivatives are cached never
        # generates them. No common-subexpression elimination yet (it takes ~2 s):
        # simplify() applies it for the virtual machine, compile() before generating C.
        self.last_vjp = ca.Function("knot_last_vjp", [zl, vyl], [ca.jtimes(yl, zl, vyl, True)])
        self.last_jac = ca.Function("knot_last_jac", [zl], [ca.jacobian(yl, zl)])
        self.last_hess = ca.Function("knot_last_hess", [zl, mul],
                                     [ca.hessian(ca.dot(mul, yl), zl)[0]])
        self._makers = {
            "stage_vjp": lambda: ca.Function("knot_stage_vjp", [z, dt, vy],
                                             [ca.jtimes(y, z, vy, True)]),
            "stage_jac": lambda: ca.Function("knot_stage_jac", [z, dt], [ca.jacobian(y, z)]),
            "stage_hess": lambda: ca.Function("knot_stage_hess", [z, dt, mu],
                                              [ca.hessian(ca.dot(mu, y), z)[0]]),
        }
        self._made: dict[str, ca.Function] = {"stage": self.stage}
        self._simplified = False
        self.compile_report = None
        self._native: dict[str, ca.Function] = {}
        self.placeholders = [ca.SX.sym(f"y{k}", self.ny) for k in range(N)]
        self.placeholders.append(ca.SX.sym(f"y{N}", self.ny_last))

    def function(self, name: str) -> ca.Function:
        """The SX function ``name`` (``stage``, ``stage_vjp``, ``stage_jac``, ``stage_hess``).

        Generated on first use.
        """
        if name not in self._made:
            fn = self._makers[name]()
            self._made[name] = _cse(fn) if self._simplified else fn
        return self._made[name]

    def compile(self, flags=None) -> None:
        """Replace the functions evaluated at every knot ``k < N`` by native code.

        (:func:`trajopt.codegen.compile_functions`; the knot-N functions run once per
        evaluation and stay in the virtual machine.) The cache key of each is the
        serialized stage function, the function's name and this module's source
        (which fixes how the derivatives are generated from the stage function).
        """
        base = self.stage.serialize() + _SOURCE_KEY
        # The stage with its reverse derivative: the NLP itself (whose gradient CasADi
        # takes once per solve, for IPOPT's final multipliers) runs native too.
        items = [codegen.Lazy("knot_stage", base, lambda: self.stage, reverse=True)] + [
            codegen.Lazy(f"knot_{n}", base + n, lambda n=n: self.function(n))
            for n in _PER_KNOT[1:]]
        fns, self.compile_report = codegen.compile_functions(
            items, codegen.DEFAULT_FLAGS if flags is None else flags, prepare=_cse)
        self._native = dict(zip(_PER_KNOT, fns, strict=True))

    def simplify(self) -> None:
        """Common-subexpression elimination on the derivative functions (for the VM)."""
        self._simplified = True
        for n in ("last_vjp", "last_jac", "last_hess"):
            setattr(self, n, _cse(getattr(self, n)))
        self._made = {n: (_cse(f) if n != "stage" else f) for n, f in self._made.items()}

    def native(self, name: str) -> ca.Function:
        """The compiled function ``name`` (e.g. ``"stage_hess"``) if any, else the SX one.

        Compiled functions have no derivatives, except the stage function's first
        reverse one (CasADi's gradient of the NLP for IPOPT's final multipliers).
        """
        return self._native[name] if name in self._native else self.function(name)

    # Layout of y_k: vec(P) (12), vec(Ṗ) (12), c (3), h/m (6), τ (nv, k < N only).
    def feet(self, k: int) -> ca.SX:
        """Foot-centre positions at knot ``k``, (3, 4)."""
        return ca.reshape(self.placeholders[k][0:12], 3, 4)

    def feet_velocity(self, k: int) -> ca.SX:
        """Foot-centre velocities at knot ``k``, (3, 4)."""
        return ca.reshape(self.placeholders[k][12:24], 3, 4)

    def com(self, k: int) -> ca.SX:
        """Centre of mass at knot ``k``."""
        return self.placeholders[k][24:27]

    def hg(self, k: int) -> ca.SX:
        """Centroidal momentum over mass at knot ``k``."""
        return self.placeholders[k][27:33]

    def tau(self, k: int) -> ca.SX:
        """RNEA generalized forces (nv) at knot ``k < N``."""
        return self.placeholders[k][33:33 + self.nv]

    @staticmethod
    def inputs(x, u, f) -> ca.SX:
        """``Z = (z_0, .., z_N)`` from knot lists ``x, u`` (0..N) and forces ``f`` (0..N−1)."""
        N = len(f)
        zs = [ca.vertcat(x[k], u[k], x[k + 1], u[k + 1], ca.vec(f[k])) for k in range(N)]
        return ca.vertcat(*zs, x[N], u[N])

"""The NLP and its derivatives composed from per-knot functions (exact chain rule).

The costs and constraints are an ``SX`` function ``O(w, p, y)`` of the decision vector,
the parameters and the per-knot placeholders ``y = (y_0, .., y_N)``; the placeholders
are ``y_k = s(z_k)`` (:class:`trajopt.ocp.knots.KnotFunctions`) of knot inputs
``Z = A(p) w + b(p)`` that are linear in ``w``. So, with ``S = blockdiag(∂s/∂z_k)``,
``J_y = S A``, the Lagrangian ``ℒ = σ f + λᵀ g`` and ``μ = ∂ℒ/∂y``:

    ``∇f   = ∂f/∂w + Aᵀ (∂s/∂z_k)ᵀ ∂f/∂y_k``   (per-knot vector-Jacobian products)
    ``J_g  = ∂g/∂w + ∂g/∂y J_y``
    ``∇²ℒ = ℒ_ww + ℒ_wy J_y + J_yᵀ ℒ_yw + J_yᵀ ℒ_yy J_y + Aᵀ blockdiag(∇²_z (μ_kᵀ s)) A``

(``s`` has no second derivative through ``Z``, which is linear). CasADi generates
``O``'s derivatives symbolically (cheap: nothing heavy in it) and the per-knot
``∂s/∂z``, ``∇²(μᵀ s)`` on one knot; the sparse products are ``MX`` nodes. Letting
CasADi differentiate the ``MX`` composition itself would colour the whole Hessian
(~100 directions through every knot: 0.6 s per evaluation); inlining the knots into one
``SX`` graph costs a 15–20 s build. The functions carry IPOPT's names and signatures
(``nlp_f``, ``nlp_g``, ``nlp_grad_f``, ``nlp_jac_g``, ``nlp_hess_l``).
"""

from __future__ import annotations

import casadi as ca

from quadwbc.trajopt.ocp.knots import KnotFunctions


class ComposedNLP:
    """``f``, ``g`` and their derivatives as ``MX`` functions of ``(x, p)``.

    Args:
        w, p: Decision and parameter symbols (SX).
        f, g: Objective and constraint expressions of ``(w, p, y)``.
        knots: The per-knot functions whose placeholders ``f`` and ``g`` read.
        z: The knot inputs ``Z`` as an expression of ``(w, p)`` (linear in ``w``).
        dt: The knot interval (an expression of ``p``).
        extra: Further outputs of ``(w, p, y)`` to compose (e.g. cost terms).

    Attributes:
        functions: ``{name: Function}`` for ``nlp_f``, ``nlp_g``, ``nlp_grad_f``,
            ``nlp_jac_g``, ``nlp_hess_l`` (IPOPT's signatures) and ``extra``.
        x, p, f, g: The ``MX`` symbols and expressions of the NLP.
    """

    def __init__(self, w: ca.SX, p: ca.SX, f: ca.SX, g: ca.SX, knots: KnotFunctions,
                 z: ca.SX, dt: ca.SX, extra: ca.SX | None = None):
        N = knots.n_intervals
        y = ca.vertcat(*knots.placeholders)
        n, m = w.numel(), g.numel()
        # The outer function and its derivatives (SX, no heavy expressions in it).
        sig, lam = ca.SX.sym("lam_f"), ca.SX.sym("lam_g", m)
        lag = sig * f + ca.dot(lam, g)
        wy = ca.vertcat(w, y)
        hess = ca.hessian(lag, wy)[0]
        outer = ca.Function("nlp_outer", [w, p, y], [f, g])
        outer_d = ca.Function(
            "nlp_outer_derivatives", [w, p, y],
            [ca.gradient(f, w), ca.gradient(f, y), ca.jacobian(g, w), ca.jacobian(g, y)])
        outer_h = ca.Function(
            "nlp_outer_hessian", [w, p, y, sig, lam],
            [hess[:n, :n], hess[:n, n:], hess[n:, n:], ca.gradient(lag, y)])
        inputs = ca.Function("knot_inputs", [w, p], [z, dt])
        a_matrix = ca.Function("knot_inputs_jac", [p], [ca.jacobian(z, w)])
        # The composition.
        X, P = ca.MX.sym("x", n), ca.MX.sym("p", p.numel())
        LF, LG = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", m)
        Z, DT = inputs(X, P)
        nz, ny = knots.nz, knots.ny
        Zs, zN = ca.reshape(Z[:N * nz], nz, N), Z[N * nz:]
        # Through the compiled knot functions when there are (the compiled stage keeps
        # its reverse derivative: CasADi takes the NLP's gradient once per solve).
        Y = ca.vertcat(ca.vec(knots.native("stage").map(N)(Zs, DT)), knots.last(zN))
        F, G = outer(X, P, Y)
        A = a_matrix(P)

        def blockdiag(mapped, lastb, width):
            return ca.diagcat(*[mapped[:, k * width:(k + 1) * width] for k in range(N)], lastb)

        S1 = blockdiag(knots.native("stage_jac").map(N)(Zs, DT), knots.last_jac(zN), nz)
        JY = ca.mtimes(S1, A)
        dfw, dfy, dgw, dgy = outer_d(X, P, Y)
        vjp = ca.vertcat(
            ca.vec(knots.native("stage_vjp").map(N)(Zs, DT, ca.reshape(dfy[:N * ny], ny, N))),
            knots.last_vjp(zN, dfy[N * ny:]))
        grad = dfw + ca.mtimes(A.T, vjp)
        jac = dgw + ca.mtimes(dgy, JY)
        hww, hwy, hyy, mu = outer_h(X, P, Y, LF, LG)
        mus = ca.reshape(mu[:N * ny], ny, N)
        S2 = blockdiag(knots.native("stage_hess").map(N)(Zs, DT, mus),
                       knots.last_hess(zN, mu[N * ny:]), nz)
        cross = ca.mtimes(hwy, JY)
        H = (hww + cross + cross.T + ca.mtimes(JY.T, ca.mtimes(hyy, JY))
             + ca.mtimes(A.T, ca.mtimes(S2, A)))
        H = ca.triu(H)
        xp = [X, P]
        self.x, self.p, self.f, self.g = X, P, F, G
        #: The SX pieces (for inspection): outer function, its derivatives, inputs.
        self.parts = {"outer": outer, "outer_derivatives": outer_d, "outer_hessian": outer_h,
                      "knot_inputs": inputs, "knot_inputs_jac": a_matrix}
        self.functions = {
            "nlp_f": ca.Function("nlp_f", xp, [F], ["x", "p"], ["f"]),
            "nlp_g": ca.Function("nlp_g", xp, [G], ["x", "p"], ["g"]),
            "nlp_grad_f": ca.Function("nlp_grad_f", xp, [F, grad], ["x", "p"],
                                      ["f", "grad_f_x"]),
            "nlp_jac_g": ca.Function("nlp_jac_g", xp, [G, jac], ["x", "p"], ["g", "jac_g_x"]),
            "nlp_hess_l": ca.Function("nlp_hess_l", [X, P, LF, LG], [H],
                                      ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"]),
        }
        if extra is not None:
            ex = ca.Function("nlp_extra_outer", [w, p, y], [extra])
            self.functions["nlp_extra"] = ca.Function("nlp_extra", xp, [ex(X, P, Y)])

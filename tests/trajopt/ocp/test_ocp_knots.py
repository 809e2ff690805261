"""Per-knot functions + chain rule (trajopt.ocp.knots/derivatives) = the inlined NLP.

The kinodynamic NLP built from one function per knot type, with its gradient, Jacobian
and Hessian composed by the chain rule (in CasADi's virtual machine and compiled), must
be the same function of (w, p) as the NLP with every knot's kinematics and RNEA inlined
into one SX graph, whose derivatives CasADi generates itself.
"""

from __future__ import annotations

import numpy as np
import pytest

from quadwbc import models
from quadwbc.trajopt.gait import GaitSchedule
from quadwbc.trajopt.ocp import KinodynamicSettings, build_kinodynamic

NAMES = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")


def _functions(problem):
    return {n: problem.solver.get_function(n) for n in NAMES}


def _dense(value):
    out = value if isinstance(value, (list, tuple)) else [value]
    return [np.asarray(v.full()) for v in out]


@pytest.fixture(scope="module", params=[("solo12", "trot"), ("fivebar12", "trot"),
                                        ("solo12", "bound")], ids=lambda p: "-".join(p))
def problems(request):
    name, gait = request.param
    robot = models.load(name)
    pattern = GaitSchedule.named(gait, 1.0)
    s = KinodynamicSettings(knots_per_cycle=4)
    inline = build_kinodynamic(robot, pattern, 1, s, per_knot=False)
    vm = build_kinodynamic(robot, pattern, 1, KinodynamicSettings(knots_per_cycle=4,
                                                                  codegen=False))
    native = build_kinodynamic(robot, pattern, 1, s) if name == "solo12" else None
    return inline, vm, native


def test_same_nlp_and_derivatives(problems):
    inline, vm, native = problems
    assert vm.n_variables == inline.n_variables and vm.n_constraints == inline.n_constraints
    assert vm.row_names == inline.row_names
    ref = _functions(inline)
    others = [_functions(vm)] + ([_functions(native)] if native is not None else [])
    rng = np.random.default_rng(5)
    for _ in range(3):
        w = 0.3 * rng.normal(size=inline.n_variables)
        p = np.array([0.0333, 0.3, 0.05, 0.1, 0.4, 0.03, 0.05, 0.04, 0.4, 0.22])
        p *= 1.0 + 0.1 * rng.normal(size=p.size)
        lam = rng.normal(size=inline.n_constraints)
        for name in NAMES:
            args = [w, p] + ([0.7, lam] if name == "nlp_hess_l" else [])
            expect = _dense(ref[name](*args))
            for fns in others:
                got = _dense(fns[name](*args))
                for e, g in zip(expect, got, strict=True):  # (Hessians: upper triangles)
                    scale = max(1.0, float(np.max(np.abs(e))))
                    assert np.max(np.abs(e - g)) <= 1e-12 * scale, name
        np.testing.assert_allclose(vm.cost_terms(w, p).full(), inline.cost_terms(w, p).full(),
                                   rtol=1e-13, atol=1e-13)


def test_failed_compile_falls_back_to_the_vm(monkeypatch, tmp_path):
    """A compiler failure warns, names the functions, and leaves the same NLP (VM)."""
    from quadwbc.trajopt import codegen

    monkeypatch.setenv("QUADWBC_CACHE", str(tmp_path))
    monkeypatch.setattr(codegen, "DEFAULT_FLAGS", ("-fno-such-flag-xyz",))
    robot, pattern = models.load("solo12"), GaitSchedule.named("trot", 1.0)
    s = KinodynamicSettings(knots_per_cycle=4)
    with pytest.warns(RuntimeWarning, match=r"could not compile knot_stage, .*virtual machine"):
        problem = build_kinodynamic(robot, pattern, 1, s)
    assert set(problem.compile_report.failed) == {
        "knot_stage", "knot_stage_vjp", "knot_stage_jac", "knot_stage_hess"}
    inline = build_kinodynamic(robot, pattern, 1, s, per_knot=False)
    rng = np.random.default_rng(2)
    w = 0.3 * rng.normal(size=inline.n_variables)
    p = np.array([0.0333, 0.3, 0.05, 0.1, 0.4, 0.03, 0.05, 0.04, 0.4, 0.22])
    lam = rng.normal(size=inline.n_constraints)
    for name in NAMES:
        args = [w, p] + ([0.7, lam] if name == "nlp_hess_l" else [])
        for e, g in zip(_dense(_functions(inline)[name](*args)),
                        _dense(_functions(problem)[name](*args)), strict=True):
            assert np.max(np.abs(e - g)) <= 1e-12 * max(1.0, float(np.max(np.abs(e)))), name

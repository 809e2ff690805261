"""Pinocchio's algorithms called from kernels (sim.pinocchio_calls) against its bindings."""

import numpy as np
import pinocchio as pin
import pytest

from quadwbc import sim
from quadwbc.sim import pinocchio_calls as pc
from quadwbc.sim.errors import InvalidParameter


def test_symbols_resolve_and_the_layouts_are_recognised(solo):
    assert pc.symbol_addresses() is not None
    assert pc._model_layout_ok(solo.model)
    assert pc._data_layout_ok(solo.model.createData(), solo.model.nv)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_direct_calls_are_bit_identical_to_the_bindings(go1, seed):
    assert pc.NativeCalls.check(go1.model, pc.symbol_addresses(), seed=seed)


def test_direct_calls_write_what_the_bindings_compute(solo):
    """An independent run: ABA's ddq and the integrated q of the calls table, by hand."""
    m = solo.model
    rng = np.random.default_rng(7)
    q = pin.randomConfiguration(m, -np.ones(m.nq), np.ones(m.nq))
    v, tau, dq = (rng.normal(size=m.nv) for _ in range(3))
    q_out = np.zeros(m.nq)
    d = m.createData()
    calls = pc.NativeCalls(m, d, pc.symbol_addresses(), q, v, tau, dq, q_out)
    pc._run_all(calls.table)
    np.testing.assert_array_equal(d.ddq, pin.aba(m, m.createData(), q, v, tau))
    np.testing.assert_array_equal(q_out, pin.integrate(m, q, dq))
    M = pin.crba(m, m.createData(), q)
    M = np.triu(M) + np.triu(M, 1).T
    nle = pin.rnea(m, m.createData(), q, v, np.zeros(m.nv))
    np.testing.assert_allclose(M @ d.ddq + nle, tau, atol=1e-9)  # M a + h = tau


def test_a_missing_symbol_or_layout_turns_the_direct_calls_off(solo, monkeypatch):
    monkeypatch.setitem(pc.SYMBOLS, "aba", "_ZN9pinocchio_no_such_symbol")
    assert pc.symbol_addresses() is None
    assert pc.native_calls(solo.model) is None
    monkeypatch.undo()
    monkeypatch.setattr(pc, "_model_layout_ok", lambda model: False)
    assert pc.native_calls(solo.model) is None
    s = sim.Simulator(solo)
    assert s._fused_step is not None and not s._fused_step.native  # the Python calls


def test_the_simulators_step_uses_them(solo, go1):
    for robot in (solo, go1):
        for kw in ({}, {"contact": "rigid"}, {"terrain": "slope"}):
            assert sim.Simulator(robot, **kw)._fused_step.native


def test_vector_header_rejects_arrays_the_calls_would_misread():
    with pytest.raises(InvalidParameter, match="contiguous 1-D float64"):
        pc.vector_header(np.zeros(6)[::2])
    with pytest.raises(InvalidParameter, match="contiguous 1-D float64"):
        pc.vector_header(np.zeros(3, dtype=np.int64))
    h = pc.vector_header(np.zeros(5))
    assert h[1] == 5 and h.size == pc.HEADER_WORDS

"""Same seed, same run: the WBC closed loop reproduces bit for bit.

The source of the drift that this guards against was ProxSuite's vectorized (AVX2 /
AVX-512) builds, whose answers depend on heap alignment; wbc loads the SSE2 build.
"""

import dataclasses

import numpy as np
import pytest
from wbc_helpers import physics_dt_for

from quadwbc import sim, wbc
from quadwbc.wbc.solvers import proxsuite_backend

#: Wall-clock columns (the only ones allowed to differ between two runs).
TIMING = ("qp_solve_time_us", "tick_time_us")
DURATION = 1.0  # the drift showed from t = 0.07 s; 1 s has three touchdowns per foot


def _run(robot, controller, reference):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sim.SimWarning)
        s = sim.Simulator(robot, surface="hard", physics_dt=physics_dt_for(robot))
    s.reset(reference.q[0], reference.v[0])
    return sim.run(s, controller, DURATION, 1e-3, progress=False)


def _assert_identical(a, b):
    for f in dataclasses.fields(a):
        if f.name in ("diagnostics", "metadata", "path"):
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y), f"Log.{f.name} differs"
    assert a.diagnostic_names == b.diagnostic_names
    keep = [i for i, n in enumerate(a.diagnostic_names) if n not in TIMING]
    assert np.array_equal(a.diagnostics[:, keep], b.diagnostics[:, keep])


def test_loaded_proxsuite_build_is_the_deterministic_one():
    assert proxsuite_backend.PROXSUITE_BUILD == "proxsuite.proxsuite_pywrap"


@pytest.mark.parametrize("solver", ["proxsuite", "daqp-reduced"])
def test_two_runs_and_a_reset_rerun_are_bit_identical(solo12, solo12_trot_reference, solver):
    ref = solo12_trot_reference
    cfg = wbc.WBCConfig(solver=solver)
    first = wbc.WholeBodyController(solo12, cfg, reference=ref)
    log1 = _run(solo12, first, ref)
    log2 = _run(solo12, wbc.WholeBodyController(solo12, cfg, reference=ref), ref)
    if solver == "proxsuite":  # its warm starts and re-solves exercised
        assert log1.diagnostic("qp_cold_retries")[-1] > 0
    _assert_identical(log1, log2)
    # sim.run calls reset(): the used controller must behave like a fresh one
    log3 = _run(solo12, first, ref)
    _assert_identical(log1, log3)


class _MappingOnly:
    """The controller seen through the plain protocol (no diagnostics_into)."""

    def __init__(self, inner):
        self.inner = inner

    def reset(self):
        self.inner.reset()

    def __call__(self, t, readings):
        return self.inner(t, readings)

    def diagnostics(self):
        return self.inner.diagnostics()


class _SampleOnly:
    """A reference without sample_into (the controller then calls sample(t))."""

    def __init__(self, ref):
        self.ref = ref
        self.t, self.contact, self.period = ref.t, ref.contact, ref.period
        self.robot_name = ref.robot_name

    def sample(self, t):
        return self.ref.sample(t)


def test_fast_paths_log_what_the_plain_protocol_logs(solo12, solo12_trot_reference):
    """diagnostics_into (sim.run's row write) and sample_into change nothing."""
    ref = solo12_trot_reference
    fast = _run(solo12, wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=ref), ref)
    plain = wbc.WholeBodyController(solo12, wbc.WBCConfig(), reference=_SampleOnly(ref))
    assert plain._ref_buffer is None
    slow = _run(solo12, _MappingOnly(plain), ref)
    _assert_identical(fast, slow)
    assert fast.diagnostic_names == wbc.DIAGNOSTIC_KEYS

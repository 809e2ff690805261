"""trajopt.codegen: compiled CasADi functions equal the originals; cache; fallbacks."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from quadwbc.trajopt import codegen


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("QUADWBC_CACHE", str(tmp_path))
    return tmp_path / "casadi"


def _function(name="cg_test"):
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y")
    return ca.Function(name, [x, y], [ca.sin(x) * y + ca.sumsqr(x), ca.jacobian(ca.cos(x) * y, x)])


def test_compiled_function_matches_and_is_cached(cache):
    f = _function()
    (g,), rep = codegen.compile_functions([f])
    assert rep.compiled == ("cg_test",) and rep.cached == () and rep.failed == ()
    assert g.class_name() == "External" and len(list(cache.glob("cg_test-*.so"))) == 1
    rng = np.random.default_rng(0)
    for _ in range(5):
        x, y = rng.normal(size=3), float(rng.normal())
        for a, b in zip(f(x, y), g(x, y), strict=True):
            np.testing.assert_allclose(a.full(), b.full(), rtol=1e-14, atol=1e-14)
        assert g.sparsity_out(1) == f.sparsity_out(1)
    (_,), rep2 = codegen.compile_functions([f])
    assert rep2.cached == ("cg_test",)
    (_,), rep3 = codegen.compile_functions([f], flags=("-O0",))  # other flags: new library
    assert rep3.cached == () and len(list(cache.glob("cg_test-*.so"))) == 2


def test_prepare_is_applied_before_generating(cache):
    f = _function("cg_prep")
    seen = []

    def prepare(fn):
        seen.append(fn.name())
        return fn

    codegen.compile_functions([f], prepare=prepare)
    codegen.compile_functions([f], prepare=prepare)  # cached: not prepared again
    assert seen == ["cg_prep"]


def test_missing_compiler_falls_back_with_a_warning(cache):
    f = _function("cg_nocc")
    with pytest.warns(RuntimeWarning, match=r"could not compile cg_nocc \(no-such-cc not found\)"):
        (g,), rep = codegen.compile_functions([f], compiler="no-such-cc")
    assert g is f and rep.failed == ("cg_nocc",) and rep.compiled == ()


def test_compiler_error_falls_back_with_its_message(cache):
    f = _function("cg_badflag")
    with pytest.warns(RuntimeWarning, match=r"cg_badflag \(gcc exit 1: .*virtual machine"):
        (g,), rep = codegen.compile_functions([f], flags=("-fno-such-flag-xyz",))
    assert g is f and rep.failed == ("cg_badflag",)
    assert not list(cache.glob("*.part")) and not list(cache.glob("cg_badflag-*.so"))


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.delenv("QUADWBC_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert codegen.cache_dir() == tmp_path / "quadwbc" / "casadi"
    monkeypatch.setenv("QUADWBC_CACHE", str(tmp_path / "q"))
    assert codegen.cache_dir() == tmp_path / "q" / "casadi"


def test_damaged_cache_file_falls_back_with_a_warning(cache):
    f = _function("cg_damaged")
    codegen.compile_functions([f])
    (so,) = cache.glob("cg_damaged-*.so")
    so.write_bytes(b"not a shared library")
    with pytest.warns(RuntimeWarning, match=r"cg_damaged \(cannot load cg_damaged-.*\.so"):
        (g,), rep = codegen.compile_functions([f])
    assert g is f and rep.failed == ("cg_damaged",) and rep.cached == ()

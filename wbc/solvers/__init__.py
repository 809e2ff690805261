"""QP backends behind one small interface, chosen by name."""

from __future__ import annotations

from quadwbc.wbc.errors import UnknownSolver
from quadwbc.wbc.solvers.backend import QPBackend, QPSolution
from quadwbc.wbc.solvers.daqp_backend import DaqpReducedBackend
from quadwbc.wbc.solvers.proxsuite_backend import ProxSuiteBackend
from quadwbc.wbc.solvers.qpsolvers_backend import QpsolversBackend, available_names, to_qpsolvers


def make_backend(name: str, eps_abs: float = 1e-7, max_iter: int = 200) -> QPBackend:
    """The backend called ``name``.

    Args:
        name: ``"proxsuite"`` (persistent warm-started dense ProxQP), ``"daqp-reduced"``
            (DAQP called directly on the QP without its fixed variables, warm-started
            from the last working set) or a qpsolvers backend name (``"proxqp"``,
            ``"osqp"``, ``"daqp"``, ``"quadprog"``...).
        eps_abs: Tolerance for ``proxsuite`` (and for qpsolvers' proxqp/osqp).
        max_iter: Iteration cap for ``proxsuite`` and ``daqp-reduced``.

    Raises:
        UnknownSolver: ``name`` is not available.
    """
    if name == "proxsuite":
        return ProxSuiteBackend(eps_abs=eps_abs, max_iter=max_iter)
    if name == DaqpReducedBackend.name:
        return DaqpReducedBackend(max_iter=max_iter, eps_abs=eps_abs)
    if name not in available_names():
        raise UnknownSolver(name, available_names())
    options: dict = {}
    if name == "proxqp":
        options = {"eps_abs": eps_abs, "eps_rel": 0.0}
    elif name == "osqp":
        # ADMM: tolerances below ~1e-5 are out of reach on these ill-conditioned
        # problems within 20000 iterations; polishing then refines the active set.
        options = {"eps_abs": max(eps_abs, 1e-5), "eps_rel": 1e-5, "max_iter": 20000,
                   "polishing": True}
    return QpsolversBackend(name, **options)


__all__ = [
    "DaqpReducedBackend",
    "ProxSuiteBackend",
    "QPBackend",
    "QPSolution",
    "QpsolversBackend",
    "UnknownSolver",
    "available_names",
    "make_backend",
    "to_qpsolvers",
]

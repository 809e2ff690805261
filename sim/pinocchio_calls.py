"""Pinocchio's own compiled algorithms called from compiled kernels, without Python between.

A Pinocchio call from Python crosses boost.python twice: each argument is checked and
converted (``eigenpy``: a numpy array to an ``Eigen::Ref``), and a returned vector is copied
into a new numpy array — about 2-4k instructions per call, as much as
``computeJointJacobians`` itself. ``libpinocchio_default`` exports the explicit
instantiations of its algorithms for ``Eigen::Ref<const VectorXd>`` arguments; a kernel that
holds their addresses (in an ``sim.address_table.ArrayTable``) calls them directly:

* ``computeJointJacobians(model, data, q)`` (``pinocchio::impl``),
* ``updateFramePlacements(model, data)``,
* ``aba(model, data, q, v, tau, Convention::LOCAL)`` (Featherstone's articulated-body
  algorithm, into ``data.ddq``),
* ``integrate(model, q, v, q_out)`` (``q_out = q (+) v`` on the configuration space).

Arguments are C++ objects by reference: the ``Model`` / ``Data`` held inside their Python
wrappers (:func:`held_address`, boost.python's ``value_holder``) and small "vector headers"
``[data pointer, size, 0...]`` standing in for ``Eigen::Ref`` / ``Eigen::VectorXd`` (whose
layout starts with the pointer and the size; nothing else is read for a contiguous
vector). This is the same machine code the Python bindings run (the same templates, the
same library build): :func:`NativeCalls.check` runs each call next to its Python binding on
a scratch ``Data`` and the caller falls back to the Python calls unless the results are
bit-identical.

When anything does not match — another Pinocchio (the symbols' names or the objects'
layout), a missing symbol — :func:`native_calls` returns None and nothing is called.
"""

from __future__ import annotations

import ctypes
import glob
import os

import numpy as np
import pinocchio as pin
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from quadwbc.sim.errors import InvalidParameter

#: The exported symbols (Itanium mangling), by what they compute.
SYMBOLS = {
    "jacobians": "_ZN9pinocchio4impl21computeJointJacobiansIdLi0ENS_25JointCollectionDefaultTpl"
                 "EN5Eigen3RefIKNS3_6MatrixIdLin1ELi1ELi0ELin1ELi1EEELi0ENS3_11InnerStrideILi1"
                 "EEEEEEERKNS_7DataTplIT_XT0_ET1_E8Matrix6xERKNS_8ModelTplISC_XT0_ESD_EERSE_R"
                 "KNS3_10MatrixBaseIT2_EE",
    "frames": "_ZN9pinocchio21updateFramePlacementsIdLi0ENS_25JointCollectionDefaultTplEEEvRKNS_"
              "8ModelTplIT_XT0_ET1_EERNS_7DataTplIS3_XT0_ES4_EE",
    "aba": "_ZN9pinocchio3abaIdLi0ENS_25JointCollectionDefaultTplEN5Eigen3RefIKNS2_6MatrixIdLin1"
           "ELi1ELi0ELin1ELi1EEELi0ENS2_11InnerStrideILi1EEEEES9_S9_EERKNS_7DataTplIT_XT0_ET1_"
           "E17TangentVectorTypeERKNS_8ModelTplISB_XT0_ESC_EERSD_RKNS2_10MatrixBaseIT2_EERKNSM"
           "_IT3_EERKNSM_IT4_EENS_10ConventionE",
    "integrate": "_ZN9pinocchio9integrateIdLi0ENS_25JointCollectionDefaultTplEN5Eigen6MatrixIdLin1"
                 "ELi1ELi0ELin1ELi1EEES4_S4_EEvRKNS_8ModelTplIT_XT0_ET1_EERKNS2_10MatrixBaseIT2_"
                 "EERKNSB_IT3_EERKNSB_IT4_EE",
}
#: ``pinocchio::Convention::LOCAL`` (ABA's default in the bindings).
LOCAL = int(pin.Convention.LOCAL)
#: Words of a vector header (pointer, size, then zeros: room for an ``Eigen::Ref``'s rest).
HEADER_WORDS = 8
#: Words of a ``DataTpl`` searched for ``ddq`` (:func:`_data_layout_ok`).
DATA_SCAN_WORDS = 512


def _library():
    """``libpinocchio_default`` (already loaded by ``import pinocchio``), or None."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(pin.__file__))))
    for path in sorted(glob.glob(os.path.join(root, "libpinocchio_default.so*"))):
        try:
            return ctypes.CDLL(path)
        except OSError:
            continue
    return None


def symbol_addresses() -> dict | None:
    """The addresses of :data:`SYMBOLS` in this process, or None if any is missing."""
    lib = _library()
    if lib is None:
        return None
    out = {}
    for key, name in SYMBOLS.items():
        try:
            out[key] = ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
        except AttributeError:
            return None
    return out


def held_address(obj) -> int:
    """The address of the C++ object a boost.python wrapper holds by value.

    boost.python's ``instance`` is ``PyObject_VAR_HEAD, dict, weakrefs, objects`` (the
    holder chain, at byte 40); a ``value_holder`` is ``vtable, next`` then the object.
    """
    holder = ctypes.c_void_p.from_address(id(obj) + 40).value
    return 0 if holder is None else holder + 16


def _model_layout_ok(model) -> bool:
    """``ModelTpl`` starts ``int nq, nv, nvExtended, njoints, nbodies, nframes`` (Pinocchio 4)."""
    ints = (ctypes.c_int32 * 6).from_address(held_address(model))
    return list(ints) == [model.nq, model.nv, model.nv, model.njoints, model.nbodies,
                          model.nframes]


def _data_layout_ok(data, nv: int) -> bool:
    """``data.ddq`` (a ``VectorXd``: pointer, then size ``nv``) lies inside the held ``DataTpl``.

    Only the first :data:`DATA_SCAN_WORDS` words are read (``ddq`` sits at about word 260 in
    Pinocchio 4.1); another array pointing at the same buffer is not followed by ``nv``.
    """
    words = np.ctypeslib.as_array((ctypes.c_int64 * DATA_SCAN_WORDS).from_address(
        held_address(data)))
    hits = np.nonzero(words[:-1] == data.ddq.ctypes.data)[0]
    return bool(np.any(words[hits + 1] == nv))


def vector_header(a: np.ndarray) -> np.ndarray:
    """An ``int64`` header ``[a's data pointer, a.size, 0, ...]`` (``Eigen::Ref`` stand-in).

    Raises:
        InvalidParameter: Not a contiguous 1-D float64 array.
    """
    if a.dtype != np.float64 or a.ndim != 1 or not a.flags.c_contiguous:
        raise InvalidParameter("vector header", f"a {a.dtype} array of shape {a.shape}",
                               "a contiguous 1-D float64 array")
    h = np.zeros(HEADER_WORDS, dtype=np.int64)
    h[0], h[1] = a.ctypes.data, a.size
    return h


def _fn(builder, address, n_args, with_int=False):
    args = [cgutils.voidptr_t] * n_args + ([ir.IntType(32)] if with_int else [])
    fnty = ir.FunctionType(cgutils.voidptr_t, args)
    return builder.inttoptr(address, fnty.as_pointer())


@intrinsic
def call2(typingctx, fn, a, b):  # pragma: no cover - compiled
    """``fn(a, b)`` for the ``int64`` address ``fn`` and pointer arguments (``int64``)."""
    sig = types.int64(fn, a, b)

    def codegen(context, builder, signature, args):
        f = _fn(builder, args[0], 2)
        ptrs = [builder.inttoptr(x, cgutils.voidptr_t) for x in args[1:]]
        return builder.ptrtoint(builder.call(f, ptrs), ir.IntType(64))

    return sig, codegen


@intrinsic
def call3(typingctx, fn, a, b, c):  # pragma: no cover - compiled
    """``fn(a, b, c)`` (:func:`call2`)."""
    sig = types.int64(fn, a, b, c)

    def codegen(context, builder, signature, args):
        f = _fn(builder, args[0], 3)
        ptrs = [builder.inttoptr(x, cgutils.voidptr_t) for x in args[1:]]
        return builder.ptrtoint(builder.call(f, ptrs), ir.IntType(64))

    return sig, codegen


@intrinsic
def call4(typingctx, fn, a, b, c, d):  # pragma: no cover - compiled
    """``fn(a, b, c, d)`` (:func:`call2`)."""
    sig = types.int64(fn, a, b, c, d)

    def codegen(context, builder, signature, args):
        f = _fn(builder, args[0], 4)
        ptrs = [builder.inttoptr(x, cgutils.voidptr_t) for x in args[1:]]
        return builder.ptrtoint(builder.call(f, ptrs), ir.IntType(64))

    return sig, codegen


@intrinsic
def call5i(typingctx, fn, a, b, c, d, e, k):  # pragma: no cover - compiled
    """``fn(a, b, c, d, e, int32 k)`` (:func:`call2`; ``k`` an enum such as a convention)."""
    sig = types.int64(fn, a, b, c, d, e, k)

    def codegen(context, builder, signature, args):
        f = _fn(builder, args[0], 5, with_int=True)
        ptrs = [builder.inttoptr(x, cgutils.voidptr_t) for x in args[1:6]]
        kk = builder.trunc(args[6], ir.IntType(32))
        return builder.ptrtoint(builder.call(f, ptrs + [kk]), ir.IntType(64))

    return sig, codegen


#: Rows of a calls table (``int64 (N_CALL_ROWS, 3)``): the four functions, the model and
#: data, and the headers of q, v, tau, dq, q_out.
(C_JAC, C_FRAMES, C_ABA, C_INT, C_MODEL, C_DATA, C_Q, C_V, C_TAU, C_DQ, C_QOUT) = range(11)
N_CALL_ROWS = 11


@njit(cache=True, nogil=True, inline="always")
def jacobians(c):  # pragma: no cover - compiled
    """``computeJointJacobians(model, data, q)`` (also ``data.oMi``, ``data.liMi``)."""
    call3(c[C_JAC, 0], c[C_MODEL, 0], c[C_DATA, 0], c[C_Q, 0])


@njit(cache=True, nogil=True, inline="always")
def frame_placements(c):  # pragma: no cover - compiled
    """``updateFramePlacements(model, data)``."""
    call2(c[C_FRAMES, 0], c[C_MODEL, 0], c[C_DATA, 0])


@njit(cache=True, nogil=True, inline="always")
def aba(c):  # pragma: no cover - compiled
    """``aba(model, data, q, v, tau)`` (LOCAL convention) into ``data.ddq``."""
    call5i(c[C_ABA, 0], c[C_MODEL, 0], c[C_DATA, 0], c[C_Q, 0], c[C_V, 0], c[C_TAU, 0], LOCAL)


@njit(cache=True, nogil=True, inline="always")
def integrate(c):  # pragma: no cover - compiled
    """Pinocchio's ``integrate``: ``q_out = q (+) dq``."""
    call4(c[C_INT, 0], c[C_MODEL, 0], c[C_Q, 0], c[C_DQ, 0], c[C_QOUT, 0])


@njit(cache=True, nogil=True)
def _run_all(c):  # pragma: no cover - compiled
    jacobians(c)
    frame_placements(c)
    aba(c)
    integrate(c)


class NativeCalls:
    """The calls table of one model / data pair and its vectors (module docstring).

    Args:
        model: The Pinocchio model.
        data: Its ``Data``.
        addresses: :func:`symbol_addresses`.
        q, v, tau, dq, q_out: The contiguous float vectors the calls read (``q``, ``v``,
            ``tau``, ``dq``) and write (``q_out``); held alive here.
    """

    def __init__(self, model, data, addresses: dict, q, v, tau, dq, q_out):
        self._keep = (model, data, q, v, tau, dq, q_out)
        self._headers = [vector_header(a) for a in (q, v, tau, dq, q_out)]
        t = np.zeros((N_CALL_ROWS, 3), dtype=np.int64)
        for row, key in ((C_JAC, "jacobians"), (C_FRAMES, "frames"), (C_ABA, "aba"),
                         (C_INT, "integrate")):
            t[row, 0] = addresses[key]
        t[C_MODEL, 0], t[C_DATA, 0] = held_address(model), held_address(data)
        for row, h in zip((C_Q, C_V, C_TAU, C_DQ, C_QOUT), self._headers):
            t[row, 0] = h.ctypes.data
        self.table = t

    @staticmethod
    def check(model, addresses: dict, seed: int = 0) -> bool:
        """Whether the four calls match the Python bindings bit for bit on ``model``.

        Both run on scratch ``Data`` at a seeded random state (nothing of the caller's is
        touched): ``data.J``, ``data.oMi``, ``data.oMf``, ``data.ddq`` and the integrated
        configuration must be identical.
        """
        if not (_model_layout_ok(model) and _data_layout_ok(model.createData(), model.nv)):
            return False
        rng = np.random.default_rng(seed)
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        v, tau, dq = (rng.normal(size=model.nv) for _ in range(3))
        q_out = np.zeros(model.nq)
        d_py, d_nat = model.createData(), model.createData()
        nat = NativeCalls(model, d_nat, addresses, q, v, tau, dq, q_out)
        _run_all(nat.table)
        pin.computeJointJacobians(model, d_py, q)
        pin.updateFramePlacements(model, d_py)
        pin.aba(model, d_py, q, v, tau)
        same = (np.array_equal(d_py.J, d_nat.J) and np.array_equal(d_py.ddq, d_nat.ddq)
                and np.array_equal(pin.integrate(model, q, dq), q_out))
        for a, b in zip(list(d_py.oMi) + list(d_py.oMf), list(d_nat.oMi) + list(d_nat.oMf)):
            same = same and np.array_equal(a.homogeneous, b.homogeneous)
        return bool(same)


def native_calls(model) -> dict | None:
    """The symbol addresses if the direct calls are bit-identical on ``model``, else None."""
    addresses = symbol_addresses()
    if addresses is None or not NativeCalls.check(model, addresses):
        return None
    return addresses

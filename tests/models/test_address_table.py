"""``models.address_table``: rows a kernel reads back as the arrays recorded, one scheme for
the simulator's and the WBC's tables, each raising its package's error for a bad array."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from quadwbc.models.address_table import AddressRows, i32vec, ivec, mat, mat_f, vec
from quadwbc.sim.address_table import ArrayTable
from quadwbc.sim.errors import InvalidParameter
from quadwbc.wbc.errors import WBCError
from quadwbc.wbc.kernels.addresses import AddressTable


@njit(cache=True)
def _read(tab):
    return vec(tab, 0).sum(), mat(tab, 1)[1, 2], mat_f(tab, 2)[1, 2], ivec(tab, 3)[2], \
        i32vec(tab, 4)[1]


def test_a_kernel_reads_the_recorded_arrays():
    rng = np.random.default_rng(0)
    v, m = rng.normal(size=5), rng.normal(size=(3, 4))
    f = np.asfortranarray(rng.normal(size=(3, 4)))
    t = AddressRows(5)
    t.set(0, v)
    t.set(1, m)
    t.set(2, f, order="F")
    t.set(3, np.arange(4, dtype=np.int64), dtype=np.int64)
    t.set(4, np.array([7, 9], dtype=np.int32), dtype=np.int32)
    assert _read(t.table) == (v.sum(), m[1, 2], f[1, 2], 2, 9)


@pytest.mark.parametrize("table, error, message", [
    (ArrayTable, InvalidParameter, "C-contiguous 1-D or 2-D float64"),
    (AddressTable, WBCError, "wbc: address table row 0 needs a C-contiguous 1-D or 2-D "
                             "float64 array, got int64"),
])
def test_each_package_raises_its_own_error(table, error, message):
    with pytest.raises(error, match=message):
        table(1).set(0, np.arange(3))
    with pytest.raises(error, match="F-contiguous"):
        table(1).set(0, np.zeros((3, 4)), order="F")

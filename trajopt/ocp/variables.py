"""Decision variables of the kinodynamic trot problem and their layout in one vector.

Per knot ``k = 0..N−1`` (``N`` intervals of length ``dt``; knot ``N`` is not a
variable: periodicity makes it knot 0 advanced by the stride, see
:class:`trajopt.ocp.context.OCPContext`):

- ``x_k`` (nv): generalized coordinates ``[p_base_world (3), rpy (3), joints]`` with
  ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (pinocchio.rpy's convention),
- ``u_k`` (nv): their time derivative ``[p_dot_world, rpy_dot, joints_dot]``,
- ``h_k`` (6): centroidal momentum divided by the mass, ``h_G / m`` (linear part is
  the CoM velocity [m/s], angular part [m²/s]), world axes,
- ``f_{k,i}`` (3): ground reaction force on stance foot ``i`` divided by the weight,
  ``F / (m g)`` (only for feet in stance).

Scaling forces by the weight and momentum by the mass keeps every variable O(1) on
robots from 2.5 kg (solo12) to 90 kg (hyq).
"""

from __future__ import annotations

import casadi as ca
import numpy as np


class OCPVariables:
    """The symbols of every knot, stacked knot by knot into one vector ``w``.

    Args:
        nv: Velocity dimension of the robot (also the size of ``x_k``).
        force_mask: ``(N, 4)`` bool, which feet carry a force variable at each knot.
        momentum: Whether each knot has the momentum variable ``h_k``.
        extra: Sizes of further named variables appended after the knots (e.g. the
            footholds of the single-rigid-body problem), ``{name: size}``.
    """

    def __init__(self, nv: int, force_mask: np.ndarray, momentum: bool = True,
                 extra: dict[str, int] | None = None):
        self.nv = nv
        self.n_knots = force_mask.shape[0]
        self.force_mask = np.asarray(force_mask, dtype=bool)
        self.x: list[ca.SX] = []
        self.u: list[ca.SX] = []
        self.h: list[ca.SX] = []
        self.f: list[list[ca.SX | None]] = []
        self._slices: dict[tuple[str, int, int], slice] = {}
        blocks = []
        offset = 0

        def add(kind, k, i, size):
            nonlocal offset
            sym = ca.SX.sym(f"{kind}{k}_{i}" if i >= 0 else f"{kind}{k}", size)
            self._slices[(kind, k, i)] = slice(offset, offset + size)
            offset += size
            blocks.append(sym)
            return sym

        for k in range(self.n_knots):
            self.x.append(add("x", k, -1, nv))
            self.u.append(add("u", k, -1, nv))
            self.h.append(add("h", k, -1, 6) if momentum else None)
            self.f.append([add("f", k, i, 3) if self.force_mask[k, i] else None
                           for i in range(4)])
        self.momentum = momentum
        self.extra = {name: add(name, 0, -1, size) for name, size in (extra or {}).items()}
        self.w = ca.vertcat(*blocks)
        self.size = offset

    def index(self, kind: str, k: int, i: int = -1) -> slice:
        """Slice of ``w`` holding variable ``kind`` (``"x"``, ``"u"``, ``"h"``, ``"f"``)."""
        return self._slices[(kind, k, i)]

    def force(self, k: int) -> ca.SX:
        """Scaled forces at knot ``k`` as a (3, 4) matrix, zero columns for swing feet."""
        cols = [fk if fk is not None else ca.SX.zeros(3) for fk in self.f[k]]
        return ca.horzcat(*cols)

    def unpack(self, w: np.ndarray) -> dict[str, np.ndarray]:
        """Numerical arrays ``x (K, nv)``, ``u (K, nv)``, ``h (K, 6)``, ``f (K, 4, 3)``."""
        w = np.asarray(w, dtype=float).ravel()
        K = self.n_knots
        out = {
            "x": np.array([w[self.index("x", k)] for k in range(K)]),
            "u": np.array([w[self.index("u", k)] for k in range(K)]),
            "h": np.array([w[self.index("h", k)] if self.momentum else np.zeros(6)
                           for k in range(K)]),
            "f": np.zeros((K, 4, 3)),
        }
        for name in self.extra:
            out[name] = w[self.index(name, 0)]
        for k in range(K):
            for i in range(4):
                if self.force_mask[k, i]:
                    out["f"][k, i] = w[self.index("f", k, i)]
        return out

    def pack(self, x, u, h, f, **extra) -> np.ndarray:
        """Inverse of :meth:`unpack` (``f`` entries of feet without variables ignored)."""
        w = np.zeros(self.size)
        for name, value in extra.items():
            w[self.index(name, 0)] = value
        for k in range(self.n_knots):
            w[self.index("x", k)] = x[k]
            w[self.index("u", k)] = u[k]
            if self.momentum:
                w[self.index("h", k)] = h[k]
            for i in range(4):
                if self.force_mask[k, i]:
                    w[self.index("f", k, i)] = f[k][i]
        return w

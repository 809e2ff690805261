"""The fixed layout of the QP decision vector ``x = [v̇ (nv), f_LF, f_RF, f_LH, f_RH, λ]``.

``λ`` (closure forces) is present only for robots with loop closures.
"""

from __future__ import annotations

from dataclasses import dataclass

N_FEET = 4


@dataclass(frozen=True)
class VariableLayout:
    """Where each quantity sits in the decision vector.

    The layout never changes with the contact state: a swing foot keeps its three
    force variables, bounded to zero, so the QP dimension is constant and the
    solver can be warm-started across contact switches.

    Attributes:
        nv: Size of ``v̇`` (6 base + joints).
        n_feet: Number of feet (always 4, leg order LF, RF, LH, RH).
        n_closure: Number of loop-closure rows, i.e. closure forces ``λ`` after the
            foot forces (0 for tree robots: the layout is then unchanged).
    """

    nv: int
    n_feet: int = N_FEET
    n_closure: int = 0

    @property
    def n(self) -> int:
        """Number of decision variables, ``nv + 3 n_feet + n_closure``."""
        return self.nv + 3 * self.n_feet + self.n_closure

    @property
    def dv(self) -> slice:
        """Slice of ``v̇`` in ``x``."""
        return slice(0, self.nv)

    @property
    def forces(self) -> slice:
        """Slice of all foot forces in ``x`` (world frame, on the robot) [N]."""
        return slice(self.nv, self.nv + 3 * self.n_feet)

    @property
    def closure(self) -> slice:
        """Slice of the closure forces ``λ`` in ``x`` (empty for tree robots)."""
        return slice(self.nv + 3 * self.n_feet, self.n)

    def force(self, foot: int) -> slice:
        """Slice of the force of one foot in ``x``."""
        start = self.nv + 3 * foot
        return slice(start, start + 3)

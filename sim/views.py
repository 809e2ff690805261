"""Read-only views of the simulator's buffers (for the run loop and the sensors)."""

from __future__ import annotations

import numpy as np


def readonly_view(x: np.ndarray) -> np.ndarray:
    """A view of ``x`` that cannot be written through (no copy).

    ``as_strided(..., writeable=False)`` makes a view whose flag cannot be set back to
    writeable (``x.view()`` with ``flags.writeable = False`` can be).
    """
    return np.lib.stride_tricks.as_strided(x, writeable=False)

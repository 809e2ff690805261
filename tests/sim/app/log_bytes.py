"""Two saved logs compared byte for byte (the sweep tests: every way of running a case)."""

import json

import numpy as np


def same_log_bytes(a, b) -> bool:
    """Every array of two saved logs byte for byte; the metadata but the wall time."""
    with np.load(a) as x, np.load(b) as y:
        if sorted(x.files) != sorted(y.files):
            return False
        for k in x.files:
            if k == "metadata_json":
                mx, my = json.loads(str(x[k])), json.loads(str(y[k]))
                mx.pop("wall_time_s"), my.pop("wall_time_s")
                if mx != my:
                    return False
            elif x[k].dtype != y[k].dtype or x[k].tobytes() != y[k].tobytes():
                return False
    return True

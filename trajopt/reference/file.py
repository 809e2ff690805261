"""Reference files: ``.npz`` arrays plus JSON metadata, read and written without pickle."""

from __future__ import annotations

import json
import math
import os

import numpy as np

from quadwbc.trajopt.errors import ReferenceFileError
from quadwbc.trajopt.reference.validation import ARRAYS

#: Version of the ``.npz`` layout written by :func:`save`.
FILE_FORMAT_VERSION = 1


def metadata(ref) -> dict:
    """The scalar fields of ``ref`` as a JSON-serializable dict (floats round-trip exactly)."""
    return {
        "format": "quadwbc.Reference",
        "version": FILE_FORMAT_VERSION,
        "robot_name": ref.robot_name,
        "gait": ref.gait,
        "frequency": ref.frequency,
        "period": ref.period,
        "stride": list(ref.stride),
        "duty_factor": None if math.isnan(ref.duty_factor) else ref.duty_factor,
        "phase_offsets": list(ref.phase_offsets),
        "speed": list(ref.speed),
        "source": ref.source,
    }


def save(ref, path: str | os.PathLike) -> None:
    """Write an ``.npz`` (no pickle): the arrays plus JSON metadata.

    Raises:
        ReferenceFileError: The file cannot be written.
    """
    arrays = {name: getattr(ref, name) for name in ARRAYS}
    arrays["metadata"] = np.array(json.dumps(metadata(ref)))
    try:
        with open(path, "wb") as fh:
            np.savez(fh, **arrays)
    except OSError as exc:
        raise ReferenceFileError(str(path), f"cannot write: {exc.strerror or exc}") from exc


def read(path: str | os.PathLike) -> tuple[dict, dict]:
    """The scalar fields and arrays of a file written by :func:`save` (no pickle).

    Raises:
        ReferenceFileError: Missing, unreadable or not a reference file.
    """
    path = str(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            if "metadata" not in z.files:
                raise ReferenceFileError(path, "not a quadwbc reference (no metadata)")
            meta = json.loads(str(z["metadata"]))
            missing = [k for k in ARRAYS if k not in z.files]
            if missing:
                raise ReferenceFileError(path, f"missing arrays: {', '.join(missing)}")
            arrays = {k: z[k] for k in ARRAYS}
    except FileNotFoundError as exc:
        raise ReferenceFileError(path, "no such file") from exc
    except (OSError, ValueError) as exc:
        raise ReferenceFileError(path, f"cannot read as .npz: {exc}") from exc
    if meta.get("format") != "quadwbc.Reference":
        raise ReferenceFileError(path, "not a quadwbc reference (wrong format tag)")
    if meta.get("version") != FILE_FORMAT_VERSION:
        raise ReferenceFileError(
            path, f"file format version {meta.get('version')} is not supported "
            f"(this code reads {FILE_FORMAT_VERSION})"
        )
    try:
        duty = meta["duty_factor"]
        kwargs = dict(
            robot_name=meta["robot_name"], gait=meta["gait"], frequency=meta["frequency"],
            period=meta["period"], stride=tuple(meta["stride"]),
            duty_factor=float("nan") if duty is None else duty,
            phase_offsets=tuple(meta["phase_offsets"]), speed=tuple(meta["speed"]),
            source=meta["source"],
        )
    except KeyError as exc:
        raise ReferenceFileError(path, f"metadata lacks the key {exc}") from exc
    return kwargs, arrays

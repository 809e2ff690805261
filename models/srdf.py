"""Read a standing pose (``group_state``) from an SRDF file."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from quadwbc.models.errors import DescriptionFileError


def read_group_state(path: str | Path, state: str) -> dict[str, list[float]]:
    """Return the joint values of one SRDF ``group_state``.

    Args:
        path: SRDF file.
        state: Name of the ``group_state`` element.

    Returns:
        Joint name → list of values (one for a revolute joint, seven for the root).

    Raises:
        DescriptionFileError: The file is missing, is not XML, or lacks the state.
    """
    path = Path(path)
    if not path.is_file():
        raise DescriptionFileError(str(path), "SRDF file not found")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise DescriptionFileError(str(path), f"malformed SRDF: {exc}") from exc
    names = []
    for node in root.iter("group_state"):
        names.append(node.get("name"))
        if node.get("name") == state:
            out = {}
            for j in node.iter("joint"):
                try:
                    out[j.get("name")] = [float(x) for x in j.get("value", "").split()]
                except ValueError as exc:
                    raise DescriptionFileError(
                        str(path), f"joint {j.get('name')!r} has a non-numeric value"
                    ) from exc
            return out
    raise DescriptionFileError(
        str(path), f"no group_state {state!r}; found: {', '.join(map(str, names)) or 'none'}"
    )

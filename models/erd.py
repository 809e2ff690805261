"""Locate example-robot-data's files through the installed distribution.

The PyPI wheel ``example-robot-data`` ships URDFs, SRDFs and meshes under
``cmeel.prefix/share/example-robot-data/robots`` but no Python loader. We find
that folder from the distribution's own file list (``importlib.metadata``), so
no site-packages path is hard-coded and no network is used.
"""

from __future__ import annotations

import functools
from importlib import metadata
from pathlib import Path

from quadwbc.models.errors import DescriptionFileError, ModelError


@functools.lru_cache(maxsize=1)
def robots_dir() -> Path:
    """Return the ``robots`` folder of the installed example-robot-data.

    Raises:
        ModelError: example-robot-data is not installed or ships no robots folder.
    """
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError as exc:
        raise ModelError(
            "example-robot-data is not installed; `pip install example-robot-data`"
        ) from exc
    for f in dist.files or ():
        parts = Path(f).parts
        if "robots" in parts and parts[-1].endswith(".urdf"):
            i = parts.index("robots")
            root = Path(dist.locate_file(Path(*parts[: i + 1])))
            if root.is_dir():
                return root
    raise ModelError("example-robot-data is installed but has no robots/ folder with URDFs")


def package_dirs() -> list[str]:
    """Folders that resolve ``package://example-robot-data/...`` mesh URIs."""
    share = robots_dir().parent  # .../share/example-robot-data
    return [str(share.parent), str(share)]


def data_file(relative: str) -> Path:
    """Return an existing file under the robots folder.

    Args:
        relative: Path relative to ``robots/``, e.g. ``"go1_description/urdf/go1.urdf"``.

    Raises:
        DescriptionFileError: The file does not exist.
    """
    path = robots_dir() / relative
    if not path.is_file():
        raise DescriptionFileError(str(path), "file not found in example-robot-data")
    return path

"""Install the four top-level folders under one import namespace, ``quadwbc``.

``models/``, ``trajopt/``, ``wbc/`` and ``sim/`` become ``quadwbc.models``, ``quadwbc.trajopt``,
``quadwbc.wbc`` and ``quadwbc.sim`` (why: ARCHITECTURE.md, "Import names"). Everything
else about the package is in ``pyproject.toml``; this file only maps folders to names, so a
new sub-package needs no edit here.
"""

from setuptools import find_packages, setup

TOP_LEVEL = ("models", "trajopt", "wbc", "sim")

setup(
    package_dir={f"quadwbc.{top}": top for top in TOP_LEVEL},
    packages=[
        f"quadwbc.{name}"
        for top in TOP_LEVEL
        for name in (top, *(f"{top}.{sub}" for sub in find_packages(top)))
    ],
)

"""Regenerate the committed URDFs of the generated robots from their parameter tables.

Run as ``python -m quadwbc.models.generate_urdfs``; the tests check that the committed files
equal what the tables generate (``bionic16``: the bionic-robot paper's quadruped;
``fivebar12``: the five-bar paper's).
"""

from __future__ import annotations

from quadwbc.models import bionic16, fivebar12


def main() -> None:
    """Write ``models/urdf/bionic16.urdf`` and ``models/urdf/fivebar12.urdf``; print the paths."""
    for module in (bionic16, fivebar12):
        print(module.write_urdf())


if __name__ == "__main__":
    main()

"""Install Unitree SDK2 for Python (``unitree_sdk2py``) beside quadwbc, on its cyclonedds.

``python -m quadwbc.sim.bridge.unitree_sdk [TARGET]`` (default ``.unitree-sdk``) puts the
registry's ``unitree-sdk2`` 1.0.1 into ``TARGET`` without its pinned dependencies
(``cyclonedds==0.10.2``, ``opencv-python``): a client runs with quadwbc's cyclonedds
11.x, ``PYTHONPATH=TARGET python my_unitree_script.py``. Why not the pinned 0.10.2 in a
venv of its own (built against Debian's ``cyclonedds-dev`` 0.10.2 in ~40 s): it does not
discover a cyclonedds 11.x peer on loopback (and crashed once on its type information),
while ``unitree_sdk2py`` on 11.x publishes and subscribes as it does on 0.10.2.

The 1.0.1 wheel needs two repairs to import and to compute a CRC, both known upstream:
its package root imports a ``b2`` sub-package the wheel lacks (an empty one is added, as
Unitree's own fix does), and its ``CRC`` loads ``utils/lib/crc_<arch>.so``, not shipped
(built here with ``cc`` from ``CRC_SOURCE``: the CRC-32 of ``sim.bridge.unitree_crc``,
the update the wheel's own pure-Python fallback ``CRC._crc_py`` implements). Nothing
else of the package is changed. Needs ``pip`` (network to the registry) and a C compiler.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

PACKAGE = "unitree-sdk2==1.0.1"
#: The marker of a finished install (its absence: install again).
MARKER = ".quadwbc-installed"
CRC_SOURCE = r"""
#include <stdint.h>
/* CRC-32, generator 0x04C11DB7, start 0xFFFFFFFF, over 32-bit words, MSB first. */
uint32_t crc32_core(const uint32_t *words, uint32_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t bit = 0x80000000u; bit != 0u; bit >>= 1) {
            c = (c & 0x80000000u) ? (c << 1) ^ 0x04C11DB7u : (c << 1);
            if (words[i] & bit) c ^= 0x04C11DB7u;
        }
    }
    return c;
}
"""


def crc_library_name() -> str:
    """``crc_amd64.so`` or ``crc_aarch64.so``: the name the wheel's ``CRC`` loads."""
    return "crc_aarch64.so" if platform.machine() == "aarch64" else "crc_amd64.so"


def install(target: Path) -> Path:
    """Install and repair ``unitree-sdk2`` in ``target`` (module docstring); ``target``.

    Raises:
        RuntimeError: pip or the C compiler failed (one line with the command's last
            output line).
    """
    target = Path(target).resolve()
    if (target / MARKER).exists():
        return target
    _run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--upgrade",
          "--target", str(target), PACKAGE])
    pkg = target / "unitree_sdk2py"
    b2 = pkg / "b2" / "__init__.py"
    if not b2.exists():
        b2.parent.mkdir(parents=True, exist_ok=True)
        b2.write_text("")
    lib = pkg / "utils" / "lib" / crc_library_name()
    if not lib.exists():
        lib.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory() as tmp:
            src = Path(tmp) / "crc32.c"
            src.write_text(CRC_SOURCE)
            _run([os.environ.get("CC", "cc"), "-O2", "-shared", "-fPIC", "-o", str(lib),
                  str(src)])
    (target / MARKER).write_text(PACKAGE + "\n")
    return target


def _run(cmd: list[str]) -> None:
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        last = (res.stderr.strip() or res.stdout.strip() or "no output").splitlines()[-1]
        raise RuntimeError(f"{' '.join(cmd[:4])} ... failed ({res.returncode}): {last}")


def main(argv: list[str] | None = None) -> int:
    """Install into ``argv[0]`` (default ``.unitree-sdk``); 0 on success."""
    args = sys.argv[1:] if argv is None else argv
    try:
        where = install(Path(args[0] if args else ".unitree-sdk"))
    except (RuntimeError, OSError) as exc:
        print(f"unitree_sdk: {exc}", file=sys.stderr)
        return 1
    print(f"unitree_sdk2py in {where}: run a client with PYTHONPATH={where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

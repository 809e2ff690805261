"""Every test file that trajopt's docstrings and tests cite by path exists."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CITED = re.compile(r"tests/trajopt/[\w/]+\.py")


def test_cited_test_files_exist():
    sources = [*(ROOT / "trajopt").rglob("*.py"), *(ROOT / "tests" / "trajopt").rglob("*.py"),
               ROOT / "benchmarks" / "trajopt.py"]
    cited = {(src.relative_to(ROOT), m) for src in sources
             for m in CITED.findall(src.read_text(encoding="utf-8"))}
    assert cited, "no citation found: the pattern is stale"
    missing = sorted(f"{src}: {path}" for src, path in cited if not (ROOT / path).is_file())
    assert not missing, missing

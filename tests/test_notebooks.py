"""Every notebook in notebooks/ runs top to bottom without an error (nbclient).

The notebooks are executed in a temporary copy (the committed files keep their
outputs as they are); any cell that raises fails the test with its traceback.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def test_there_are_the_four_notebooks():
    names = [p.stem for p in NOTEBOOKS]
    assert names == ["01_models_and_kinematics", "02_trot_trajectory_optimization",
                     "03_whole_body_control_in_the_simulator", "04_hard_vs_soft_ground"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path):
    import nbformat
    from nbclient import NotebookClient

    copy = tmp_path / path.name
    shutil.copy(path, copy)
    nb = nbformat.read(copy, as_version=4)
    client = NotebookClient(nb, timeout=120, kernel_name="python3",
                            resources={"metadata": {"path": str(ROOT)}})
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    # Each notebook shows at least one figure.
    assert any("image/png" in o.get("data", {}) for o in outputs), "no figure in the notebook"

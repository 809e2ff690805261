import subprocess
import sys

from quadwbc.sim.app.cli import main


def test_quad_robots_table(capsys):
    assert main(["robots"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:2] == ["name", "joints"]
    rows = {line.split()[0]: line.split() for line in out[2:]}
    assert set(rows) >= {"solo12", "go1", "anymal_c", "bionic16"}
    assert rows["bionic16"][1] == "16" and rows["solo12"][1] == "12"
    assert float(rows["go1"][2]) > 10


def test_quad_robots_selected(capsys):
    assert main(["robots", "go1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 3 and out[2].startswith("go1")


def test_unknown_robot_is_one_line_and_nonzero_exit():
    proc = subprocess.run(
        [sys.executable, "-m", "quadwbc.sim.app.cli", "robots", "spot"], capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "unknown robot 'spot'" in lines[0] and "solo12" in lines[0]
    assert proc.stdout == ""

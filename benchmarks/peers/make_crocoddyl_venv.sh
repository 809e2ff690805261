#!/usr/bin/env bash
# A separate venv with Crocoddyl 3.2.1 (PyPI wheel) and the Pinocchio 4.0.0 it is built
# against: they cannot share the project's venv (Pinocchio 4.1).
# Usage: benchmarks/peers/make_crocoddyl_venv.sh [VENV_DIR]   (default: .venv-crocoddyl)
set -euo pipefail
VENV="${1:-.venv-crocoddyl}"
python3 -m venv "$VENV"
"$VENV/bin/pip" install --quiet --upgrade pip
"$VENV/bin/pip" install --quiet --only-binary :all: crocoddyl==3.2.1 pin==4.0.0 \
    example-robot-data numpy
"$VENV/bin/python" -c "import crocoddyl, pinocchio, example_robot_data; print('crocoddyl', crocoddyl.__version__, 'pinocchio', pinocchio.__version__)"

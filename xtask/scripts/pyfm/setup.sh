#!/usr/bin/env bash
# Create a virtualenv with pyFM (pip package `pyfmaps`) and its dependencies, pinned to the
# versions the side-by-side in issue #4 was run with.
#   usage: xtask/scripts/pyfm/setup.sh [VENV_DIR]
#   default VENV_DIR: ${CARGO_TARGET_DIR:-<repo>/target}/pyfm-venv   (not committed)
# Prints the venv's python path on stdout (last line). Needs python3 >= 3.10 with venv.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
venv="${1:-${CARGO_TARGET_DIR:-$repo/target}/pyfm-venv}"
py="${PYTHON:-python3}"
"$py" -c 'import sys; assert sys.version_info >= (3, 10), sys.version' \
  || { echo "setup.sh: need python >= 3.10 (pyfmaps 1.3.1 requires it)" >&2; exit 1; }
if [ ! -x "$venv/bin/python" ]; then
  "$py" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
  pyfmaps==1.3.1 \
  numpy==2.4.6 scipy==1.17.1 potpourri3d==1.4.0 robust_laplacian==1.1.0 \
  scikit-learn==1.9.1 tqdm==4.70.1 threadpoolctl==3.8.0 joblib==1.6.0
"$venv/bin/python" -c 'import pyFM, numpy, scipy, importlib.metadata as m; print("pyfmaps", m.version("pyfmaps"), "numpy", numpy.__version__, "scipy", scipy.__version__)' >&2
echo "$venv/bin/python"

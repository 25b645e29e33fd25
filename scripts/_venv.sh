# Sourced by scripts/example.sh and scripts/test.sh: creates .venv if missing, installs the
# Python build and test tools from PyPI, and builds the native module into it (release mode).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
    echo "==> creating .venv"
    "$PYTHON" -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
echo "==> installing Python tools into .venv"
python -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.9.4,<2" "numpy>=1.24" "scipy>=1.10" "matplotlib>=3.7" "pytest>=7" "jsonschema>=4" "mypy>=1.18" "dask[distributed]>=2024.1" "pyarrow>=14" "pandas>=2" "scikit-image>=0.21" "tqdm>=4.60" "hypothesis>=6.80"
echo "==> building the native module (maturin develop --release)"
maturin develop --release --quiet

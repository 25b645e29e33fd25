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
    "maturin>=1.9.4,<2" "numpy>=1.24" "scipy>=1.10" "matplotlib>=3.7" "pytest>=7" "jsonschema>=4" "mypy>=1.18" "dask[distributed]>=2024.1" "pyarrow>=14" "pandas>=2" "scikit-image>=0.21" "plotly>=5.18" "trimesh>=4" "pybullet>=3.2.5" "tqdm>=4.60" "hypothesis>=6.80"
# the HTML report's test loads it in a real headless browser: Debian's chromium (we are root in CI)
if ! command -v chromium >/dev/null 2>&1 && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    echo "==> installing chromium (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get install -y -qq --no-install-recommends chromium >/dev/null 2>&1 \
        || { apt-get update -qq && apt-get install -y -qq --no-install-recommends chromium >/dev/null; }
fi
echo "==> building the native module (maturin develop --release)"
maturin develop --release --quiet

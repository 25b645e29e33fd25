# Builds the release wheel with a plain `maturin build` (pyproject's [tool.maturin] sets the
# manylinux_2_35 policy, and maturin checks the native library's glibc symbol versions against
# it) and checks that the wheel is tagged manylinux, not plain linux: its file name and the Tag
# lines of its WHEEL metadata. Usage: bash scripts/wheel.sh [OUT_DIR]   (default target/wheels)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT="${1:-target/wheels}"
MATURIN="${MATURIN:-maturin}"
if ! command -v "$MATURIN" >/dev/null 2>&1 && [ -x .venv/bin/maturin ]; then
    MATURIN=.venv/bin/maturin
fi
PY="${PYTHON:-python3}"
if [ -x .venv/bin/python ]; then
    PY=.venv/bin/python
fi
mkdir -p "$OUT"
rm -f "$OUT"/antipodal-*.whl
echo "==> $MATURIN build --release --out $OUT"
"$MATURIN" build --release --out "$OUT" --interpreter "$PY"
"$PY" - "$OUT" <<'EOF'
import sys, zipfile
from pathlib import Path

wheels = sorted(Path(sys.argv[1]).glob("antipodal-*.whl"))
if len(wheels) != 1:
    sys.exit(f"expected one antipodal wheel in {sys.argv[1]}, found {[w.name for w in wheels]}")
wheel = wheels[0]
platform = wheel.stem.split("-")[-1]  # name-version-python-abi-platform
tags = []
with zipfile.ZipFile(wheel) as z:
    meta = next(n for n in z.namelist() if n.endswith(".dist-info/WHEEL"))
    tags = [line.split(":", 1)[1].strip() for line in z.read(meta).decode().splitlines() if line.startswith("Tag:")]
bad = [t for t in tags if "manylinux_2_35" not in t.split("-")[-1]]
if "manylinux_2_35" not in platform or not tags or bad:
    sys.exit(f"{wheel.name}: not a manylinux_2_35 wheel (platform tag {platform!r}, WHEEL tags {tags})")
print(f"ok: {wheel.name} (WHEEL tags: {', '.join(tags)})")
EOF

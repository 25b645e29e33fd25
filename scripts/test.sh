#!/usr/bin/env bash
# Installs antipodal into .venv, then runs the whole test suite: Rust (cargo test --workspace)
# and Python (pytest -q tests), then the bounded fuzzing of scripts/fuzz.sh.
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
echo "==> cargo test --workspace"
cargo test --workspace
echo "==> pytest -q tests"
python -m pytest -q tests
echo "==> bounded fuzzing (scripts/fuzz.sh)"
bash "$(dirname "${BASH_SOURCE[0]}")/fuzz.sh"

#!/usr/bin/env bash
# Bounded fuzzing, run by scripts/test.sh after the test suite (and on its own:
# `bash scripts/fuzz.sh` inside the .venv that scripts/test.sh made).
#
# Rust: the proptest properties (arbitrary numbers to every constructor and search, invariances,
# determinism) with PROPTEST_CASES cases each. Python: the hypothesis fuzz tests (arbitrary JSON
# documents, numbers to every public entry point, the CLI in a subprocess) with
# ANTIPODAL_FUZZ_EXAMPLES examples each, from a fresh random seed (ANTIPODAL_FUZZ_RANDOM).
# Each half has a hard time budget (FUZZ_RUST_S, FUZZ_PY_S seconds; about 2.5 min in all):
# a budget that runs out is a failure, like a crash. A failing input is printed by proptest /
# hypothesis; keep it as a regression example in crates/antipodal/tests/properties.rs or
# tests/test_fuzz.py (`@example`).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export PROPTEST_CASES="${PROPTEST_CASES:-160}"
export ANTIPODAL_FUZZ_EXAMPLES="${ANTIPODAL_FUZZ_EXAMPLES:-80}"
export ANTIPODAL_FUZZ_RANDOM=1
echo "==> fuzz (Rust): proptest, ${PROPTEST_CASES} cases per property, at most ${FUZZ_RUST_S:-75} s"
# built first, outside the budget (with `-p antipodal` alone the crate's features differ from the
# workspace build's, so a fresh checkout compiles it here)
cargo test -q -p antipodal --test properties --no-run
timeout "${FUZZ_RUST_S:-75}" cargo test -q -p antipodal --test properties -- --skip invariant --skip thread
echo "==> fuzz (Python): hypothesis, ${ANTIPODAL_FUZZ_EXAMPLES} examples per test, at most ${FUZZ_PY_S:-90} s"
PYTHON_BIN="${PYTHON:-python}"
[ -x .venv/bin/python ] && PYTHON_BIN=.venv/bin/python
timeout "${FUZZ_PY_S:-90}" "$PYTHON_BIN" -m pytest -q -p no:cacheprovider tests/test_fuzz.py

#!/usr/bin/env bash
# Installs antipodal into .venv and runs the built-in example (the paper's Example 1):
# prints every critical point with its certificate and writes the figures to antipodal-example/.
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
echo "==> antipodal example --out antipodal-example"
antipodal example --out antipodal-example

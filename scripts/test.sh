#!/usr/bin/env bash
# The test suite on a fresh machine: bootstrap, then pytest.
#   scripts/test.sh [pytest options]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$top/log"
"$top/scripts/bootstrap.sh"
cd "$top"
. .venv/bin/activate
. scripts/env.sh
set +u; . install/setup.bash; set -u   # colcon scripts read unset variables
exec python -m pytest -q test "$@"

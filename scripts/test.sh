#!/usr/bin/env bash
# The test suite on a fresh machine: bootstrap, then pytest.
#   scripts/test.sh [pytest options]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
exec python -m pytest -q test "$@"

#!/usr/bin/env bash
# The fuzz targets with a long budget (3000 examples each instead of the suite's 40).
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
HYPOTHESIS_PROFILE=long exec python -m pytest -q test/test_fuzz.py "$@"

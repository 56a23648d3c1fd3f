#!/usr/bin/env bash
# Benchmarks: bootstrap, the benchmark-only pins, then write BENCHMARKS.md from what is
# measured now.   scripts/bench.sh [--steps N]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
python -m pip install --quiet --disable-pip-version-check -r requirements-bench.txt \
  > log/pip-bench.txt 2>&1 || { tail -20 log/pip-bench.txt >&2; exit 1; }
exec python -m adrc_attitude.tools.benchmarks "$@"

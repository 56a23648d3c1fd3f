#!/usr/bin/env bash
# Robustness campaign: bootstrap, then Monte Carlo on the batch simulator for every
# comparator and phase; writes ROBUSTNESS.md, robustness/*.png and robustness/runs.json.gz.
#   scripts/robustness.sh [--seeds N] [--joint N] [--controller K] [--phase FILE]
#   scripts/robustness.sh --replay PHASE/CONTROLLER/N   (one run, alone, in the scalar simulator)
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
exec python -m adrc_attitude.tools.robustness "$@"

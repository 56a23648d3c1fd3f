#!/usr/bin/env bash
# Gains for one controller on one phase, by Optuna (NSGA-II) on the batch simulator.
#   scripts/tune.sh PHASE_FILE --controller C [--trials N] [--seed S] [--storage URL]
#                   [--study NAME] [--workers N] [--out FILE] [--timing FILE.json]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
exec python -m adrc_attitude.tools.tune "$@"

#!/usr/bin/env bash
# The main job: one test phase end to end over DDS (plant, controller, sequencer as
# processes) on the built-in simulated plant, scored from what crossed the wire.
#   scripts/run.sh [PHASE_FILE] [options of the runner]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mkdir -p "$top/log"
"$top/scripts/bootstrap.sh"
cd "$top"
. .venv/bin/activate
. scripts/env.sh
set +u; . install/setup.bash; set -u   # colcon scripts read unset variables
phase="${1:-config/phase3_docking_initial.yaml}"
shift || true
exec install/adrc_attitude/lib/adrc_attitude/bench "$phase" "$@"

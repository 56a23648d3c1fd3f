#!/usr/bin/env bash
# The main job: one test phase end to end over DDS (recorder, mirror, plant, controller
# as processes, the sequencer in bench's own) on the built-in simulated plant, scored from
# what crossed the wire.
#   scripts/run.sh [PHASE_FILE] [options of bench]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
phase="${1:-config/phase3_docking_initial.yaml}"
shift || true
exec install/adrc_attitude/lib/adrc_attitude/bench "$phase" "$@"

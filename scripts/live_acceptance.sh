#!/usr/bin/env bash
# The main job repeated: every phase recorded N times over DDS (default 10), then every
# phase offline under the pooled timing of those recordings (default 20 draws); writes
# results/LIVE.md.   scripts/live_acceptance.sh [--runs N] [--seeds M] [--phase FILE]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
exec python -m adrc_attitude.tools.live_acceptance "$@"

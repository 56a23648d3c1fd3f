#!/usr/bin/env bash
# The on/off actuator's gains: the enhanced controller tuned for the plant's relay actuator
# (designed pulses, no fine stage) on every phase, from the paper's gains over the phase
# files, under the live timing model with its stalls (config/timing_live_tails.json, pooled by live-acceptance
# from 30 recorded runs), written to config/onoff/<phase file>: what `bench PHASE --actuator
# relay`, `simulate PHASE --actuator relay` and `scripts/run.sh PHASE --actuator relay` run.
#   scripts/tune_onoff.sh [--trials N]   (default 200; phase 2 twice that)
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
trials=200
while [ $# -gt 0 ]; do
  case "$1" in
    --trials) trials="$2"; shift 2 ;;
    *) echo "tune_onoff.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p runs/tune config/onoff
# the choice among the trials: nominal switching at most 1.8 times the phase's floor
# (docs/CHATTER.md: 3.03, 4.34 and 1.57 transitions/s for the phases' disturbances); in
# phase 2 none of 400 trials both passes and switches that little at nominal, and 9.2
# (2.1 times) is the least that keeps the pass share of the best (0.958)
most() {
  case "$(basename "$1" .yaml)" in
    phase1_attitude_setting) echo "--max-switching 5.4 --trials $trials" ;;
    # phase 2's shipped on/off settings (docs/MATH.md 5b): the pulses' own observer and
    # the filter on z3 that sizes them, against the separation impulse
    phase2_separation_hold) echo "--max-switching 9.2 --trials $((2 * trials)) \
      --set pulse_omega_o_rad_s=60 --set pulse_filter_s=0.1" ;;
    phase3_docking_initial) echo "--max-switching 2.8 --trials $trials" ;;
  esac
}
for n in phase1_attitude_setting phase2_separation_hold phase3_docking_initial; do
  f="config/$n.yaml"
  # shellcheck disable=SC2046
  python -m adrc_attitude.tools.tune "$f" --gains "config/paper/$n.yaml" \
    --controller enhanced --actuator relay \
    $(most "$f") --population 10 --set observer_input=applied --wide 32 \
    --timing config/timing_live_tails.json --quiet --force \
    --out "config/onoff/$(basename "$f")" > "runs/tune/onoff-$(basename "$f" .yaml).json"
done
echo "wrote config/onoff/ (summaries in runs/tune/)"

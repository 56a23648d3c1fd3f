#!/usr/bin/env bash
# The shipped tuned files: every controller on every phase, tuned by the same study
# (trials, population, design, seed) under the live timing model config/timing_live_2core.json
# (pooled by live-acceptance from 30 recorded runs of the phase files), from the paper's
# gains (config/paper/, never changed) over the phase files, written as gains files to
# config/tuned/<controller>/<phase file>. The shipped config/<phase file> carries the enhanced controller's tuned gains. The
# studies stay in runs/tune/ (running it again resumes them).
#   scripts/tune_all.sh [--trials N] [--controllers a,b]   (default 200, all six)
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/enter.sh"
trials=200
controllers="enhanced,literal,relay,relay_rate,ladrc,pid"
while [ $# -gt 0 ]; do
  case "$1" in
    --trials) trials="$2"; shift 2 ;;
    --controllers) controllers="$2"; shift 2 ;;
    *) echo "tune_all.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
mkdir -p runs/tune
# the enhanced controller's studies also weigh the wide joint design (README, "Tuning";
# docs/measurements.md, "Robustness"), with the observer input the shipped files use
extra() {
  case "$1 $(basename "$2" .yaml)" in
    "enhanced phase1_attitude_setting") echo "--population 10 --set observer_input=applied \
      --wide 32 --max-switching 5 --min-wide 0.5" ;;
    "enhanced phase2_separation_hold") echo "--population 10 --set observer_input=applied \
      --wide 32 --max-switching 5 --min-wide 0.45" ;;
    "enhanced phase3_docking_initial") echo "--population 10 --set observer_input=applied \
      --wide 32 --max-switching 5 --min-wide 0.6" ;;
    *) echo "--population 20" ;;
  esac
}
# one study at a time: two at once, each with a thread per core, ran several times slower
# than one after the other on this 2-core machine
for c in ${controllers//,/ }; do
  for n in phase1_attitude_setting phase2_separation_hold phase3_docking_initial; do
    f="config/$n.yaml"
    # shellcheck disable=SC2046
    python -m adrc_attitude.tools.tune "$f" --gains "config/paper/$n.yaml" \
      --controller "$c" --trials "$trials" \
      --timing config/timing_live_2core.json --quiet --force $(extra "$c" "$f") \
      --out "config/tuned/$c/$(basename "$f")" > "runs/tune/$c-$(basename "$f" .yaml).json"
  done
done
echo "wrote config/tuned/ (summaries in runs/tune/)"

#!/usr/bin/env bash
# The shipped tuned files: every controller on every phase, tuned by the same study
# (trials, population, design, seed) under the live timing model config/timing_live_2core.json
# (pooled by live-acceptance from 30 recorded runs of the phase files), from the paper's
# phase files (config/paper/, never changed), written to config/tuned/<controller>/<phase
# file>. The shipped config/<phase file> carries the enhanced controller's tuned gains. Two
# studies run at a time; the studies stay in runs/tune/ (running it again resumes them).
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
jobs=()
for c in ${controllers//,/ }; do
  for f in config/paper/phase1_attitude_setting.yaml config/paper/phase2_separation_hold.yaml \
           config/paper/phase3_docking_initial.yaml; do
    jobs+=("$c $f")
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 sh -c \
  'python -m adrc_attitude.tools.tune "$1" --controller "$0" --trials '"$trials"' --population 20 \
     --timing config/timing_live_2core.json --quiet --force \
     --out "config/tuned/$0/$(basename "$1")" > "runs/tune/$0-$(basename "$1" .yaml).json"'
echo "wrote config/tuned/ (summaries in runs/tune/)"

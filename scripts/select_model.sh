#!/usr/bin/env bash
# Picks one of a run's kept models (cemrl_train --keep-models-from EPOCH) on episodes of
# the training tasks, so that the test tasks stay for the report:
#   scripts/select_model.sh RUN_DIR [EPISODES [JOBS]]
# RUN_DIR   a cemrl_train output with models/model_<epoch>.ckpt
# EPISODES  per model, with the task fixed and with task changes inside episodes (50)
# JOBS      models evaluated at once, one cemrl_eval process each (CEMRL_JOBS, else 1)
# Prints one line per model (epoch, env steps, both mean returns, their mean, the file),
# writes them to RUN_DIR/models/selection.txt and names the model with the highest mean
# last. The table is the same for any JOBS: each model's evaluation is seeded by its
# episodes alone. CEMRL_EVAL names the cemrl_eval to run (default: the workspace's,
# $CEMRL_WS or .ws).
# The deterministic policy's return moves a lot from one epoch to the next (see
# docs/results.md), so the last epoch is not always a good one to ship.
set -euo pipefail
export PATH=/usr/bin:/bin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
usage="usage: select_model.sh RUN_DIR [EPISODES [JOBS]]"
run=${1:?$usage}
episodes=${2:-50}
jobs=${3:-${CEMRL_JOBS:-1}}
[[ $episodes =~ ^[1-9][0-9]*$ ]] || { echo "EPISODES must be a positive integer, got '$episodes'; $usage" >&2; exit 1; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "JOBS must be a positive integer, got '$jobs'; $usage" >&2; exit 1; }
eval_bin=${CEMRL_EVAL:-$ws/devel/lib/cemrl_ros/cemrl_eval}
[ -x "$eval_bin" ] || { echo "no $eval_bin: run scripts/cemrl.sh build first" >&2; exit 1; }
# `|| true`: without models/ find fails, and pipefail would end the script unexplained.
mapfile -t models < <(find -H "$run/models" -maxdepth 1 -name 'model_*.ckpt' 2>/dev/null | sort -V || true)
[ ${#models[@]} -gt 0 ] || { echo "no $run/models/model_*.ckpt: train with --keep-models-from" >&2; exit 1; }

out=$run/models/selection.txt
work=$(mktemp -d "$run/models/.selection.XXXXXX")
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT

mean_return() {  # cemrl_eval's output -> its mean return
  awk '/mean return/ {print $NF}'
}
score() {  # model, index -> the model's table line in $work/index
  local m=$1 fixed_out epoch steps fixed switching
  fixed_out=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train --no-switch)
  epoch=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*epoch ([0-9]+)\).*/\1/')
  steps=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*, ([0-9]+) env steps.*/\1/')
  fixed=$(mean_return <<<"$fixed_out")
  switching=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train | mean_return)
  awk -v e="$epoch" -v s="$steps" -v f="$fixed" -v w="$switching" -v m="$m" \
    'BEGIN {printf "%d %d %.1f %.1f %.1f %s\n", e, s, f, w, (f + w) / 2, m}' >"$work/$2.tmp"
  mv "$work/$2.tmp" "$work/$2"
}

echo "# cemrl_eval --tasks train --episodes $episodes: epoch env_steps fixed switching mean file" >"$work/table"
printed=0
flush() {  # prints the finished lines that follow the printed ones, in epoch order
  while [ $printed -lt ${#models[@]} ] && [ -f "$work/$printed" ]; do
    tee -a "$work/table" <"$work/$printed"
    printed=$((printed + 1))
  done
}
running=0
for i in "${!models[@]}"; do
  if [ $running -ge "$jobs" ]; then
    wait -n || { echo "select_model.sh: an evaluation failed (above); no table written" >&2; exit 1; }
    running=$((running - 1))
    flush
  fi
  score "${models[$i]}" "$i" &
  running=$((running + 1))
done
while [ $running -gt 0 ]; do
  wait -n || { echo "select_model.sh: an evaluation failed (above); no table written" >&2; exit 1; }
  running=$((running - 1))
  flush
done
mv "$work/table" "$out"
best=$(grep -v '^#' "$out" | sort -k5 -g -r | head -n 1 | cut -d' ' -f6)
echo "best: $best (written to $out)"

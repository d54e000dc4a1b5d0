#!/usr/bin/env bash
# Picks one of a run's kept models (cemrl_train --keep-models-from EPOCH) on episodes of
# the training tasks, so that the test tasks stay for the report:
#   scripts/select_model.sh RUN_DIR [EPISODES]
# RUN_DIR   a cemrl_train output with models/model_<epoch>.ckpt
# EPISODES  per model, with the task fixed and with task changes inside episodes (50)
# Prints one line per model (epoch, env steps, both mean returns, their mean, the file),
# writes them to RUN_DIR/models/selection.txt and names the model with the highest mean
# last. CEMRL_EVAL names the cemrl_eval to run (default: the workspace's, $CEMRL_WS or
# .ws).
# The deterministic policy's return moves a lot from one epoch to the next (see
# docs/results.md), so the last epoch is not always a good one to ship.
set -euo pipefail
export PATH=/usr/bin:/bin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
run=${1:?usage: select_model.sh RUN_DIR [EPISODES]}
episodes=${2:-50}
eval_bin=${CEMRL_EVAL:-$ws/devel/lib/cemrl_ros/cemrl_eval}
[ -x "$eval_bin" ] || { echo "no $eval_bin: run scripts/cemrl.sh build first" >&2; exit 1; }
# `|| true`: without models/ find fails, and pipefail would end the script unexplained.
models=$(find -H "$run/models" -maxdepth 1 -name 'model_*.ckpt' 2>/dev/null | sort -V || true)
[ -n "$models" ] || { echo "no $run/models/model_*.ckpt: train with --keep-models-from" >&2; exit 1; }

mean_return() {  # cemrl_eval's output -> its mean return
  awk '/mean return/ {print $NF}'
}
out=$run/models/selection.txt
tmp=$out.tmp
echo "# cemrl_eval --tasks train --episodes $episodes: epoch env_steps fixed switching mean file" >"$tmp"
for m in $models; do
  fixed_out=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train --no-switch)
  epoch=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*epoch ([0-9]+)\).*/\1/')
  steps=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*, ([0-9]+) env steps.*/\1/')
  fixed=$(mean_return <<<"$fixed_out")
  switching=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train | mean_return)
  awk -v e="$epoch" -v s="$steps" -v f="$fixed" -v w="$switching" -v m="$m" \
    'BEGIN {printf "%d %d %.1f %.1f %.1f %s\n", e, s, f, w, (f + w) / 2, m}' | tee -a "$tmp"
done
mv "$tmp" "$out"
best=$(grep -v '^#' "$out" | sort -k5 -g -r | head -n 1 | cut -d' ' -f6)
echo "best: $best (written to $out)"

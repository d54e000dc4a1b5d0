#!/usr/bin/env bash
# Picks one of a run's kept models (cemrl_train --keep-models-from EPOCH) on episodes of
# the training tasks, so that the test tasks stay for the report:
#   scripts/select_model.sh RUN_DIR [EPISODES [JOBS]]
# RUN_DIR   a cemrl_train output with models/model_<epoch>.ckpt
# EPISODES  per model, with the task fixed and with task changes inside episodes (50)
# JOBS      models evaluated at once, one cemrl_eval process each (CEMRL_JOBS, else 1)
# Prints one line per model (epoch, env steps, both mean returns, their mean, the held
# share, the classes, the file), writes them to RUN_DIR/models/selection.txt and names the
# best model last. The table is the same for any JOBS: each model's evaluation is seeded
# by its episodes alone. CEMRL_EVAL names the cemrl_eval to run (default: the
# workspace's, $CEMRL_WS or .ws).
# The held share is cemrl_eval's percentage of the ticks after settling within the
# tolerance of the goal, on the episodes with changes ("-" where not measured: no
# velocity goals, or no segment outlasts eval.exclude_after_change). The classes are its
# verdict on the same episodes for direction tasks with several classes ("-" for
# others): "separated" when the directions mostly take different classes, "merged" when
# they share one. The best model is the highest mean among those holding at least
# CEMRL_MIN_HELD percent (99) whose classes are not merged, or, where none is, the
# highest mean of all, with a warning. Why: a model can score well and still stall below
# some goals after a change (docs/results.md, the schedule's seed 2 pick: 96.0 % held on
# the training tasks against 99.2 % for the shipped one), or run both directions on one
# class (the direction model shipped before: 97 % of ticks on their direction's class,
# merged).
# The deterministic policy's return moves a lot from one epoch to the next (see
# docs/results.md), so the last epoch is not always a good one to ship.
# Seeds: cemrl_eval --tasks train seeds episode e with (1000000 + e) + 2^63, and every
# test episode (the reported numbers: 1000000 + e, scripts/results.sh) lies below 2^63.
# For direction and mixed tasks both splits hold the same tasks, so the seeds are what
# keeps the selection episodes apart from the reported ones; an evaluator whose output
# does not state them (an older cemrl_eval) is refused.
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
min_held=${CEMRL_MIN_HELD:-99}
[[ $min_held =~ ^[0-9]+(\.[0-9]+)?$ ]] && awk -v h="$min_held" 'BEGIN {exit !(h <= 100)}' ||
  { echo "CEMRL_MIN_HELD must be a percentage from 0 to 100, got '$min_held'" >&2; exit 1; }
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
classes() {  # cemrl_eval's output -> separated, merged, or - without a verdict
  local c
  c=$(sed -nE 's/.*; classes (separated|merged)$/\1/p')
  echo "${c:--}"
}
held_share() {  # cemrl_eval's output -> its held percentage, or - without one
  local h
  h=$(sed -nE 's/.*; ([0-9.]+|nan)% of the ticks after settling within it.*/\1/p')
  [ "$h" = nan ] && h=""  # segments no longer than the settling time: nothing measured
  echo "${h:--}"
}
score() {  # model, index -> the model's table line in $work/index
  local m=$1 fixed_out switching_out epoch steps fixed switching held cls
  fixed_out=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train --no-switch)
  grep -q '^on the training tasks, episode seeds (.*) + 2^63' <<<"$fixed_out" || {
    echo "select_model.sh: $eval_bin does not report selection seeds apart from the test" \
      "episodes' ('on the training tasks, episode seeds (...) + 2^63'): an older" \
      "cemrl_eval would pick on test episodes; rebuild it (scripts/cemrl.sh build)" >&2
    exit 1
  }
  epoch=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*epoch ([0-9]+)\).*/\1/')
  steps=$(head -n 1 <<<"$fixed_out" | sed -E 's/.*, ([0-9]+) env steps.*/\1/')
  fixed=$(mean_return <<<"$fixed_out")
  switching_out=$("$eval_bin" --checkpoint "$m" --episodes "$episodes" --tasks train)
  switching=$(mean_return <<<"$switching_out")
  held=$(held_share <<<"$switching_out")
  cls=$(classes <<<"$switching_out")
  awk -v e="$epoch" -v s="$steps" -v f="$fixed" -v w="$switching" -v h="$held" -v c="$cls" \
    -v m="$m" 'BEGIN {printf "%d %d %.1f %.1f %.1f %s %s %s\n", e, s, f, w, (f + w) / 2, h, c, m}' \
    >"$work/$2.tmp"
  mv "$work/$2.tmp" "$work/$2"
}

echo "# cemrl_eval --tasks train --episodes $episodes (episode seeds (1000000 + e) + 2^63, no test episode's): epoch env_steps fixed switching mean held% classes file" >"$work/table"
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
# Eligible models first (held: "-" or at least min_held; classes not merged), then by
# mean; the stable sort keeps the earlier epoch on a tie.
best_line=$(grep -v '^#' "$out" |
  awk -v h="$min_held" '{print (($6 == "-" || $6 >= h) && $7 != "merged" ? 1 : 0), $0}' |
  sort -s -k1,1nr -k6,6gr | head -n 1)
if [ "${best_line%% *}" = 0 ]; then
  echo "warning: no model holds its goals on at least $min_held% of the ticks after settling" \
    "with classes not merged; naming the best mean return of all" >&2
fi
read -r _ _ _ _ _ _ best_held best_classes best <<<"$best_line"
held_text=""
[ "$best_held" = - ] || held_text="held $best_held%, "
[ "$best_classes" = - ] || held_text="${held_text}classes $best_classes, "
echo "best: $best (${held_text}written to $out)"

#!/usr/bin/env bash
# Every shipped model's numbers and figures for README.md and docs/results.md, with one
# protocol (docs/results.md, "Protocol"), by scripts/results.sh (after scripts/cemrl.sh
# build):
#   scripts/results_all.sh [MODEL ...]
# MODEL     folders of weights/ (default: every weights/*/ with a model.ckpt)
# Writes docs/results/MODEL/: results.sh's files (10 traced test episodes per mode, then
# 100 test episodes with the task fixed per episode, with eval.switching's changes inside
# episodes and with the env's own trigger: eval_{fixed,switch,env}_more.txt; every test
# episode seeded 1000000 + e), and released.txt, the released CEMRL figures that the
# tables compare with (median of 3 seeds, from plot_training.py's REFERENCE, which quotes
# cemrl.md section 8), and seed_curves.txt (scripts/seed_curves.py: the median per-epoch
# curve over the config's training seeds, from the runs pages' progress.csv files), for
# the models that have them. Models run one after the other, each
# evaluation on one core. GRAPH_SECONDS (default 45; 0 skips) is passed on: the ROS-graph
# bag and its plots.
# scripts/check_results_numbers.py then checks the README's top table against these files.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# The protocol's sizes: the traced tables' 10 episodes, and at least 100 for every
# reported number (fixed here, not taken from the environment).
episodes=10
export MORE_EPISODES=100

# Per model: the released curve for plot_training.py / released.txt ("" : none), and the
# trigger of the ROS-graph run (time; "" : the config's own, the landmarks of
# cheetah_continual_dir, which is what that model is about).
reference_of() {
  case $1 in
    cheetah_non_stationary_vel) echo cheetah-non-stationary-vel ;;
    cheetah_stationary_vel) echo cheetah-stationary-vel ;;
    cheetah_non_stationary_dir) echo cheetah-non-stationary-dir ;;
    cheetah_stationary_dir) echo cheetah-stationary-dir ;;
    *) echo "" ;;
  esac
}
# Per model: the progress.csv files of its config's training seeds, where a runs page
# has them (seed_curves.txt: the median per-epoch curve against the released figures);
# the shipped model's run is one of them.
seed_runs_of() {
  local r=$repo/docs/runs
  case $1 in
    cheetah_non_stationary_vel) echo "$r"/cheetah_non_stationary_vel_q_lr_schedule_269k/progress_control_seed{0,1,2,3,4}.csv ;;
    cheetah_stationary_vel) echo "$r"/cheetah_stationary_vel_critic_lr_502k/progress_q_lr_schedule_seed{0,1,2}.csv ;;
    cheetah_non_stationary_dir) echo "$r"/cheetah_non_stationary_dir_q_lr_schedule_211k/progress_seed{0,1,2,3,4}.csv ;;
    *) echo "" ;;
  esac
}
graph_trigger_of() {
  case $1 in
    cheetah_continual_dir) echo "" ;;
    *) echo time ;;
  esac
}

if [ $# -gt 0 ]; then
  models=("$@")
else
  mapfile -t models < <(find "$repo/weights" -mindepth 2 -maxdepth 2 -name model.ckpt -printf '%h\n' |
    sed 's|.*/||' | sort)
fi
[ ${#models[@]} -gt 0 ] || { echo "no weights/*/model.ckpt" >&2; exit 1; }
for m in "${models[@]}"; do
  [ -f "$repo/weights/$m/model.ckpt" ] || { echo "no weights/$m/model.ckpt (models: weights/*/)" >&2; exit 1; }
done

for m in "${models[@]}"; do
  out=$repo/docs/results/$m
  reference=$(reference_of "$m")
  echo "=== $m (reference: ${reference:-none})"
  GRAPH_TRIGGER=$(graph_trigger_of "$m") \
    "$repo/scripts/results.sh" "$repo/weights/$m" "$out" "$reference" "$episodes"
  if [ -n "$reference" ]; then
    # One source for the released figures: the curve plot_training.py draws.
    # The released evaluation's mode (issue 41): velocity goals fixed per episode,
    # directions flipped inside episodes.
    case $reference in
      *-vel) mode="goal fixed per episode" ;;
      *) mode="direction flipped inside episodes" ;;
    esac
    python3 - "$repo/scripts" "$reference" "$mode" >"$out/released.txt" <<'EOF'
import sys
sys.path.insert(0, sys.argv[1])
import plot_training  # noqa: E402

name, mode = sys.argv[2], sys.argv[3]
print(f"released CEMRL, {name}: median over 3 seeds (cemrl.md section 8, as quoted in "
      f"scripts/plot_training.py); released evaluation mode: {mode}")
for steps, ret in plot_training.REFERENCE[name]:
    print(f"{ret:.1f} at step {steps:.0f} ({steps / 1e3:g}k)")
EOF
  else
    rm -f "$out/released.txt"
  fi
  read -r -a seed_runs <<<"$(seed_runs_of "$m")"
  if [ -n "$reference" ] && [ ${#seed_runs[@]} -gt 0 ]; then
    python3 "$repo/scripts/seed_curves.py" --reference "$reference" "${seed_runs[@]}" \
      | tee "$out/seed_curves.txt"
  else
    rm -f "$out/seed_curves.txt"
  fi
done
echo "=== done: ${models[*]}"

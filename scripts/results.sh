#!/usr/bin/env bash
# Numbers and figures of docs/results.md for one trained model, from the package's own
# tools (run after scripts/cemrl.sh build):
#   scripts/results.sh RUN_DIR OUT_DIR [REFERENCE] [EPISODES]
# RUN_DIR   a cemrl_train output or weights/<name>: model.ckpt, progress.csv
# REFERENCE released-CEMRL curve for plot_training.py (e.g. cheetah-non-stationary-vel)
# EPISODES  evaluation episodes on test tasks, with and without task switches (10)
# MORE_EPISODES (environment, default 100): a second evaluation on that many test episodes,
#           the first EPISODES of them the same, without traces: a return with less spread
# Writes into OUT_DIR: eval_{switch,fixed,env}.txt/.csv (cemrl_eval: eval.switching, no
# change, the env's own trigger), eval_{switch,fixed,env}_more.txt (MORE_EPISODES),
# learning_curve.png, {switch,fixed,env}_encoding.png + .txt (z against the true goal,
# Spearman rho), and, from a bag recorded through the ROS graph in real time
# (GRAPH_SECONDS, default 45 s, 0 skips it and leaves any earlier graph files; task
# switches by GRAPH_TRIGGER, default time), graph.bag, graph_velocity.png and
# graph_belief.png.
# Protocol (docs/results.md): every evaluation here is on the test tasks with episode
# seeds 1000000 + e, e = 0, 1, ... (cemrl_eval's default, kDefaultEvalSeed), the same
# episodes in every run of this script and in every table; model selection
# (select_model.sh) runs on the training tasks with seeds that have bit 63 set, which no
# test episode uses. scripts/results_all.sh runs this for every shipped model.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
run=$(realpath "${1:?usage: results.sh RUN_DIR OUT_DIR [REFERENCE] [EPISODES]}")
out=${2:?usage: results.sh RUN_DIR OUT_DIR [REFERENCE] [EPISODES]}
reference=${3:-}
episodes=${4:-10}
# GRAPH_TRIGGER: the trigger of the ROS-graph run (time: changes every few seconds; empty:
# the config's own, e.g. the landmarks of cheetah-continual-dir).
graph_trigger=${GRAPH_TRIGGER-time}
graph_seconds=${GRAPH_SECONDS:-45}
[[ "$graph_seconds" =~ ^[0-9]+$ ]] || { echo "GRAPH_SECONDS must be a whole number of seconds (0: no graph run), got '$graph_seconds'" >&2; exit 1; }
more_episodes=${MORE_EPISODES:-100}
[[ "$more_episodes" =~ ^[1-9][0-9]*$ ]] || { echo "MORE_EPISODES must be a positive integer, got '$more_episodes'" >&2; exit 1; }
[[ "$episodes" =~ ^[1-9][0-9]*$ ]] || { echo "EPISODES must be a positive integer, got '$episodes'" >&2; exit 1; }
# The protocol's test episodes: stated here rather than left to cemrl_eval's default, so
# that a change of that default cannot move the reported numbers unnoticed.
seed=1000000
mkdir -p "$out"
out=$(realpath "$out")
bin=$ws/devel/lib/cemrl_ros
[ -x "$bin/cemrl_eval" ] || { echo "no $bin/cemrl_eval: run scripts/cemrl.sh build first" >&2; exit 1; }
[ -f "$run/model.ckpt" ] || { echo "no $run/model.ckpt" >&2; exit 1; }

"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$episodes" --seed "$seed" \
  --trace "$out/eval_switch.csv" | tee "$out/eval_switch.txt"
"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$episodes" --seed "$seed" --no-switch \
  --trace "$out/eval_fixed.csv" | tee "$out/eval_fixed.txt"
# As trained: the env's own trigger (landmarks), which for cheetah-continual-dir is what
# the run is about.
"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$episodes" --seed "$seed" --env-trigger \
  --trace "$out/eval_env.csv" | tee "$out/eval_env.txt"
"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$more_episodes" --seed "$seed" \
  | tee "$out/eval_switch_more.txt"
"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$more_episodes" --seed "$seed" --no-switch \
  | tee "$out/eval_fixed_more.txt"
"$bin/cemrl_eval" --checkpoint "$run/model.ckpt" --episodes "$more_episodes" --seed "$seed" --env-trigger \
  | tee "$out/eval_env_more.txt"
for kind in switch fixed env; do
  # cheetah-continual-dir's fixed episodes all run forward: nothing to rank z against.
  if [ "$(tail -n +2 "$out/eval_$kind.csv" | cut -d, -f4 | sort -u | wc -l)" -lt 2 ]; then
    echo "eval_$kind: one task value only, no encoding plot" | tee "$out/${kind}_encoding.txt"
    rm -f "$out/${kind}_encoding.png"
    continue
  fi
  python3 "$repo/scripts/plot_encoding.py" "$out/eval_$kind.csv" --out-prefix "$out/$kind" \
    --title "encodings, test tasks ($kind)" | tee "$out/${kind}_encoding.txt"
done
if [ -f "$run/progress.csv" ]; then
  python3 "$repo/scripts/plot_training.py" "$run/progress.csv" --out "$out/learning_curve.png" \
    --title "$(basename "$run")/progress.csv" \
    ${reference:+--reference "$reference"}
fi

# The same model through the node graph, as the demo runs it.
if [ "$graph_seconds" = 0 ]; then
  echo "GRAPH_SECONDS=0: no ROS-graph run; graph.* in $out, if any, are from an earlier run"
  exit 0
fi
set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u
export ROS_HOME=${ROS_HOME:-$out/ros_home}
rm -f "$out/graph.bag"
# The run's own env section (task family, observation layout) for the sim.
run_config=
[ -f "$run/config.yaml" ] && run_config=$run/config.yaml
timeout -s INT $((graph_seconds + 5)) roslaunch cemrl_ros cheetah_nonstationary.launch \
  checkpoint:="$run/model.ckpt" ${run_config:+config:="$run_config"} status_period:=5 \
  trigger:="$graph_trigger" >"$out/graph_launch.log" 2>&1 &
launch=$!
sleep 3
timeout -s INT "$graph_seconds" rosbag record -O "$out/graph.bag" transition belief >/dev/null 2>&1 || true
kill -INT "$launch" 2>/dev/null || true
wait "$launch" 2>/dev/null || true
python3 "$repo/scripts/plot_bag.py" "$out/graph.bag" --out-prefix "$out/graph"

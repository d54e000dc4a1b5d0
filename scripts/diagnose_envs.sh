#!/usr/bin/env bash
# The cheap measurements of issue 42's diagnosis pages (docs/runs/*_diagnosis/): no
# training, under a minute of one core.
#   scripts/diagnose_envs.sh OUT_DIR
# Writes OUT_DIR/probe_{hopper,walker2d,ant,cheetah_mixed}.txt (cemrl_probe: lifetimes,
# why episodes end and the reward terms per step under zero and random actions, postures)
# and OUT_DIR/ablation_{hopper,walker2d}_non_stationary_vel.txt (cemrl_eval --ablation all
# on the shipped model, then scripts/trace_episodes.py on its trace).
# CEMRL_WS names the workspace (default .ws); PROBE and EVAL override the two binaries.
set -euo pipefail
export PATH=/usr/bin:/bin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
probe=${PROBE:-$ws/devel/lib/cemrl_ros/cemrl_probe}
evaluate=${EVAL:-$ws/devel/lib/cemrl_ros/cemrl_eval}
[ $# -eq 1 ] || { sed -n '2,10p' "$0"; exit 2; }
out=$1
mkdir -p "$out"
cd "$repo"

p() { echo "\$ cemrl_probe $*"; "$probe" "$@"; echo; }
# Only the summary lines: 30 episodes of per-episode rows say the same at length.
ps() { echo "\$ cemrl_probe $*"; "$probe" "$@" | sed -n '1,2p;/^mean of/,$p'; echo; }

for robot in hopper walker2d; do
  {
    for cfg in ${robot}_non_stationary_vel ${robot}_stationary_vel; do
      ps --config "config/$cfg.yaml" --policy zero --episodes 30
      ps --config "config/$cfg.yaml" --policy random --episodes 30
    done
    # One goal, every episode listed: why each one ends.
    p --config "config/${robot}_non_stationary_vel.yaml" --policy zero --episodes 10 --task 1.5
    p --config "config/${robot}_non_stationary_vel.yaml" --policy random --episodes 10 --task 1.5
  } >"$out/probe_$robot.txt"
done

{
  for cfg in ant_non_stationary_vel ant_stationary_vel ant_non_stationary_dir ant_stationary_dir; do
    ps --config "config/$cfg.yaml" --policy zero --episodes 30
    ps --config "config/$cfg.yaml" --policy random --episodes 30
  done
  p --config config/ant_non_stationary_vel.yaml --policy random --episodes 30 --task 1
  p --config config/ant_non_stationary_dir.yaml --policy random --episodes 30 --task 1
  # As the 173k run (termination off): where a random ant spends its steps.
  ps --config config/ant_non_stationary_vel.yaml --policy random --episodes 20 --task 3 \
    --set terminate_when_unhealthy=false
  ps --config config/ant_non_stationary_vel.yaml --policy random --episodes 20 --task 3 \
    --set terminate_when_unhealthy=false --set 'healthy_z_range=[0.3, 10.0]'
} >"$out/probe_ant.txt"

{
  for task in "goal_velocity --task 2" "rollover --task 1" "rollover --task -1" "stand_up --task 0"; do
    for policy in zero random; do
      # shellcheck disable=SC2086
      ps --config config/cheetah_mixed_tasks.yaml --family $task --policy $policy --episodes 10
    done
  done
  # The rollover term summed over an episode telescopes to dir * (pitch change) / dt.
  p --config config/cheetah_mixed_tasks.yaml --family rollover --task 1 --policy random --episodes 3
  # Stand-up: the torso height a rigid posture on the floor reaches (the reward before the
  # control cost), over the back leg's joint limits and the pitch, no reset noise.
  echo "stand-up postures: torso height (m above the 0.7 m start = stand-up reward per step)"
  for r in 0 -0.6 -0.9 -1.2 -1.5; do
    for t in -0.52 0 1.05; do
      for s in -0.785 0 0.785; do
        for f in -0.4 0 0.785; do
          h=$("$probe" --config config/cheetah_mixed_tasks.yaml --family stand_up --task 0 \
            --episodes 1 --set episode_length=1 --set 'reset_noise={qpos: 0, qvel: 0}' \
            --pose "rooty=$r" --pose "bthigh=$t" --pose "bshin=$s" --pose "bfoot=$f" |
            awk '/pose:/ {print $4}')
          echo "$h rooty=$r bthigh=$t bshin=$s bfoot=$f"
        done
      done
    done
  done | sort -g | sed -n '1p;$p' | sed 's/^/  lowest and highest: /'
  "$probe" --config config/cheetah_mixed_tasks.yaml --family stand_up --task 0 --episodes 1 \
    --set 'reset_noise={qpos: 0, qvel: 0}' --pose rooty=0 | awk '/pose:/ {print "  lying as reset (rooty=0): " $4}'
} >"$out/probe_cheetah_mixed.txt"

for model in hopper_non_stationary_vel walker2d_non_stationary_vel; do
  {
    echo "\$ cemrl_eval --checkpoint weights/$model/model.ckpt --episodes 6 --no-switch --ablation all"
    "$evaluate" --checkpoint "weights/$model/model.ckpt" --episodes 6 --no-switch --ablation all \
      --trace "$out/trace_$model.csv"
    echo
    echo "\$ scripts/trace_episodes.py trace_$model.csv --alive-from 3 --alive-to 1"
    python3 scripts/trace_episodes.py "$out/trace_$model.csv" --alive-from 3 --alive-to 1
  } >"$out/ablation_$model.txt"
  rm -f "$out/trace_$model.csv"
done
echo "wrote $out/probe_*.txt and $out/ablation_*.txt"

#!/usr/bin/env bash
# Trains one config on several seeds, some at once, each resumable:
#   scripts/train_seeds.sh CONFIG OUT_ROOT [options]
# Options:
#   --seeds "0 1 2"        training seeds (train.seed), default "0 1 2"
#   --jobs N               runs at once (default 2: one per core of a 2-core machine)
#   --threads N            cemrl_train --threads of each run (default 1)
#   --epochs N             cemrl_train --epochs (default: the config's train.epochs)
#   --keep-models-from E   cemrl_train --keep-models-from (models for select_model.sh)
#   --set KEY=VALUE        a config key to change, dotted (train.precision=bf16); repeatable
# Each seed gets OUT_ROOT/config_seed<S>.yaml (CONFIG with train.seed and the --set keys)
# and the run folder OUT_ROOT/seed<S> (cemrl_train's output: checkpoint, progress.csv,
# models/), its log in OUT_ROOT/seed<S>.log. Started again with the same arguments, a
# run that has a checkpoint resumes (cemrl_train --resume gives the bits of a straight
# run) and a run that has all its epochs is skipped, so an interrupted session picks up
# where it stopped. The config of a resumed seed must not change: a different one is
# refused. Exit status: 0 when every seed finished, 1 otherwise (the failed seeds named).
# CEMRL_WS names the workspace (default .ws).
set -euo pipefail
export PATH=/usr/bin:/bin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
usage() { sed -n '2,19p' "$0"; exit "${1:-2}"; }
[ $# -ge 2 ] || usage
config=$1
out_root=$2
shift 2
seeds="0 1 2"
jobs=2
threads=1
epochs=""
keep=""
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) seeds=${2:?--seeds needs a list}; shift ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift ;;
    --threads) threads=${2:?--threads needs 1 or 2}; shift ;;
    --epochs) epochs=${2:?--epochs needs a number}; shift ;;
    --keep-models-from) keep=${2:?--keep-models-from needs an epoch}; shift ;;
    --set) sets+=("${2:?--set needs KEY=VALUE}"); shift ;;
    -h|--help) usage 0 ;;
    *) echo "train_seeds.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[ -f "$config" ] || { echo "train_seeds.sh: no config file '$config'" >&2; exit 2; }
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "train_seeds.sh: --jobs must be a whole number, got '$jobs'" >&2; exit 2; }
for s in $seeds; do
  [[ $s =~ ^[0-9]+$ ]] || { echo "train_seeds.sh: seed '$s' is not a whole number" >&2; exit 2; }
done
train=$ws/devel/lib/cemrl_ros/cemrl_train
[ -x "$train" ] || { echo "train_seeds.sh: no $train (run scripts/cemrl.sh build)" >&2; exit 2; }
mkdir -p "$out_root"

# CONFIG with train.seed = S and the --set keys, to stdout.
derive() {
  python3 - "$config" "$1" "${sets[@]+"${sets[@]}"}" <<'EOF'
import sys
import yaml

path, seed, sets = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
with open(path) as f:
    cfg = yaml.safe_load(f)
def put(key, value):
    node = cfg
    parts = key.split(".")
    for p in parts[:-1]:
        if not isinstance(node.setdefault(p, {}), dict):
            sys.exit(f"train_seeds.sh: --set {key}: {p} is not a section")
        node = node[p]
    node[parts[-1]] = value
put("train.seed", seed)
for s in sets:
    if "=" not in s:
        sys.exit(f"train_seeds.sh: --set wants KEY=VALUE, got '{s}'")
    key, value = s.split("=", 1)
    put(key, yaml.safe_load(value))
sys.stdout.write(f"# {path} with train.seed: {seed}" +
                 "".join(f", {s}" for s in sets) + " (scripts/train_seeds.sh)\n")
yaml.safe_dump(cfg, sys.stdout, sort_keys=False)
EOF
}

done_epochs() {  # epochs in a run's progress.csv (0 without one)
  local csv=$1/progress.csv
  [ -f "$csv" ] || { echo 0; return; }
  echo $(( $(wc -l <"$csv") - 1 ))
}

run_seed() {
  local s=$1 dir=$out_root/seed$1 cfg=$out_root/config_seed$1.yaml
  local args=(--config "$cfg" --out "$dir" --threads "$threads")
  [ -z "$epochs" ] || args+=(--epochs "$epochs")
  [ -z "$keep" ] || args+=(--keep-models-from "$keep")
  [ ! -f "$dir/checkpoint.ckpt" ] || args+=(--resume)
  echo "[train_seeds] seed $s: cemrl_train ${args[*]}" >&2
  "$train" "${args[@]}" >>"$out_root/seed$s.log" 2>&1
}

want=${epochs:-$(python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["train"]["epochs"])' "$config")}
pending=()
for s in $seeds; do
  cfg=$out_root/config_seed$s.yaml
  new=$(derive "$s")
  if [ -f "$out_root/seed$s/checkpoint.ckpt" ] && [ -f "$cfg" ] && [ "$new" != "$(cat "$cfg")" ]; then
    echo "train_seeds.sh: seed $s has a run with another config ($cfg); use another OUT_ROOT" >&2
    exit 2
  fi
  printf '%s\n' "$new" >"$cfg.tmp" && mv "$cfg.tmp" "$cfg"
  if [ "$(done_epochs "$out_root/seed$s")" -ge "$want" ]; then
    echo "[train_seeds] seed $s: all $want epochs done" >&2
  else
    pending+=("$s")
  fi
done

failed=()
declare -A pid_seed=()
for s in "${pending[@]+"${pending[@]}"}"; do
  while [ "${#pid_seed[@]}" -ge "$jobs" ]; do
    wait -n -p finished "${!pid_seed[@]}" && rc=0 || rc=$?
    [ "$rc" -eq 0 ] || failed+=("${pid_seed[$finished]}")
    unset "pid_seed[$finished]"
  done
  run_seed "$s" &
  pid_seed[$!]=$s
done
for p in "${!pid_seed[@]}"; do
  wait "$p" || failed+=("${pid_seed[$p]}")
done
if [ "${#failed[@]}" -gt 0 ]; then
  echo "[train_seeds] failed: seed ${failed[*]} (see $out_root/seed<S>.log)" >&2
  exit 1
fi
echo "[train_seeds] done: seeds $seeds in $out_root" >&2

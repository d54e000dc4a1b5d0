#!/usr/bin/env bash
# Where an epoch of cemrl_train goes, per setting, on this machine:
#   bench/epoch_profile.sh [--config CONFIG] [--epochs N] [--out DIR] [--settings "S ..."]
# CONFIG    default config/cheetah_non_stationary_vel.yaml (the shipped cheetah's)
# N         epochs per setting (default 6); the first is left out of the medians (its
#           buffer is nearly empty, and collection beside the updates has nothing staged)
# DIR       where the runs go (default a new folder in /tmp, removed afterwards)
# settings  each PRECISION-THREADS[-beside]; default
#           "fp32-1 fp32-2 bf16-1 bf16-2 bf16-2-beside"
# Each setting is a fresh run of the same config and seed (train.seed 0) through
# scripts/train_seeds.sh, one after the other in this script; the table gives each
# phase's median seconds per epoch (progress.csv's collect_s ... checkpoint_s), the whole
# epoch, env steps per second and the ratio against the first setting (the baseline,
# measured in the same script run). The CPU is named at the top. Run it on an idle
# machine: the figures are wall-clock.
set -euo pipefail
export PATH=/usr/bin:/bin:${PATH}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
config=$repo/config/cheetah_non_stationary_vel.yaml
epochs=6
out=""
settings="fp32-1 fp32-2 bf16-1 bf16-2 bf16-2-beside"
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=${2:?}; shift ;;
    --epochs) epochs=${2:?}; shift ;;
    --out) out=${2:?}; shift ;;
    --settings) settings=${2:?}; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "epoch_profile.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done
[[ $epochs =~ ^[0-9]+$ ]] && [ "$epochs" -ge 2 ] ||
  { echo "epoch_profile.sh: --epochs must be at least 2" >&2; exit 2; }
if [ -z "$out" ]; then
  out=$(mktemp -d /tmp/epoch_profile.XXXXXX)
  trap 'rm -rf "$out"' EXIT
fi

cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
fam=$(grep -m1 'cpu family' /proc/cpuinfo | sed 's/.*: //')
model=$(grep -m1 '^model[[:space:]]*:' /proc/cpuinfo | sed 's/.*: //')
bf16=$(grep -qw avx512_bf16 /proc/cpuinfo && echo "avx512_bf16: yes" || echo "avx512_bf16: no (bf16 emulated)")
echo "# epoch_profile: $(date -u +%Y-%m-%dT%H:%MZ), commit $(git -C "$repo" rev-parse --short HEAD)"
echo "# CPU: $cpu (family $fam, model $model), $(nproc) cores, $bf16; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# config: ${config#"$repo"/}, $epochs epochs per setting, medians of epochs 2-$epochs"

for s in $settings; do
  IFS=- read -r precision threads beside <<<"$s"
  case "$precision" in fp32|bf16) ;; *) echo "epoch_profile.sh: bad setting '$s'" >&2; exit 2 ;; esac
  args=(--seeds 0 --jobs 1 --threads "$threads" --epochs "$epochs" --set "train.precision=$precision")
  [ "$beside" != beside ] || args+=(--set train.collect_beside_updates=true)
  "$repo/scripts/train_seeds.sh" "$config" "$out/$s" "${args[@]}" 2>/dev/null ||
    { echo "epoch_profile.sh: setting $s failed: $out/$s/seed0.log" >&2; tail -5 "$out/$s/seed0.log" >&2; exit 1; }
done

python3 - "$out" $settings <<'EOF'
import csv, statistics, sys
out, settings = sys.argv[1], sys.argv[2:]
phases = ["collect_s", "reconstruction_s", "relabel_s", "sac_s", "eval_s", "checkpoint_s"]
rows = []
for s in settings:
    with open(f"{out}/{s}/seed0/progress.csv") as f:
        r = list(csv.DictReader(f))
    prev = [0.0] + [float(x["wall_time_s"]) for x in r]
    epoch_s = [float(x["wall_time_s"]) - prev[i] for i, x in enumerate(r)][1:]
    steps = [int(r[i]["env_steps"]) - int(r[i - 1]["env_steps"]) for i in range(1, len(r))]
    med = {p: statistics.median(float(x[p]) for x in r[1:]) for p in phases}
    rows.append((s, med, statistics.median(epoch_s), statistics.median(steps),
                 statistics.median(int(x["recon_steps"]) for x in r[1:])))
base = rows[0][2]
print("| setting | " + " | ".join(p[:-2] for p in phases) +
      " | epoch | env steps/s | ELBO steps | speed vs " + rows[0][0] + " |")
print("|---" * (len(phases) + 5) + "|")
for s, med, ep, steps, recon in rows:
    print(f"| {s} | " + " | ".join(f"{med[p]:.2f}" for p in phases) +
          f" | {ep:.2f} | {steps / ep:.0f} | {recon:.0f} | {base / ep:.2f}x |")
EOF

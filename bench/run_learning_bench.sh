#!/bin/bash
# Learning benchmarks, ours (bench/learning_bench.cpp) against PyTorch
# (bench/pytorch_baseline.py), one after the other in this one run, printed as one table.
#
# Usage: bench/run_learning_bench.sh [--quick] [path/to/learning_bench]
#   The binary defaults to $LEARNING_BENCH, else the catkin workspace's
#   .ws/devel/lib/cemrl_ros/learning_bench. PyTorch needs the packages in
#   scripts/bench_packages.txt (python3-torch, libopenblas0-pthread).
#   $LEARNING_BENCH_LOGS: folder for the raw logs (default: a new temporary folder).
#
# Threads: ours runs on one thread (our gemm is single-threaded, Eigen threads off), and
# the training steps once more with 2 threads (train.threads; *_2t: SAC's critics beside
# its policy, the encoder's two column halves, the decoder's two MLPs), compared with
# PyTorch's 2-thread run and with its best run.
# PyTorch runs three times: 1 torch thread with OpenBLAS held to 1 thread (the like-for-
# like run), 1 torch thread with OpenBLAS's own 2-thread pool, and 2 torch threads with
# OMP_WAIT_POLICY=PASSIVE. Only for the PyTorch command, OPENBLAS_CORETYPE and
# OPENBLAS_L2_SIZE are unset (OpenBLAS then picks its AVX-512 kernels) and glibc malloc
# gets MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=4294967296 (docs trap 6).
# Ours runs its training steps at both precisions: fp32 and bf16 (learning_bench
# --precision bf16: bf16 operands, fp32 accumulation, what train.precision bf16 trains
# with; keys *_bf16; the per-tick latencies are fp32 only, as the nodes run). Ours fp32,
# ours bf16 and PyTorch run 1 run their training steps twice, interleaved: pass 1 in that
# order, pass 2 in the reverse one, so that drift of the other load on a shared machine
# hits all three alike; each keeps its lower pass median. The bf16 rows' share of peak is
# against one core's vdpbf16ps peak, measured as gemm_bf16_bench measures it (where the
# CPU has AVX512-BF16; elsewhere the emulation runs and no bf16 peak is given).
# About 4 minutes on the 2-core build machine.
set -euo pipefail
export PATH=/usr/bin:$PATH

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
quick=()
bin=""
for arg in "$@"; do
  case "$arg" in
    --quick) quick=(--quick) ;;
    -h|--help) sed -n '2,18p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) bin=$arg ;;
  esac
done
bin=${bin:-${LEARNING_BENCH:-$root/.ws/devel/lib/cemrl_ros/learning_bench}}
python=/usr/bin/python3  # Debian's interpreter: the one on PATH may be a pyenv one without torch

if [[ ! -x "$bin" ]]; then
  echo "learning_bench not found at $bin (build it, or pass its path / set LEARNING_BENCH)" >&2
  exit 1
fi
if ! "$python" -c 'import torch' 2>/dev/null; then
  echo "$python cannot import torch; install the baseline's packages with" >&2
  echo "  apt-get install -y \$(grep -v '^#' $root/scripts/bench_packages.txt)" >&2
  exit 1
fi
if ! ls /usr/lib/x86_64-linux-gnu/openblas-pthread/libopenblasp-r*.so >/dev/null 2>&1; then
  echo "warning: libopenblas0-pthread is missing; PyTorch then runs on the slow reference BLAS" >&2
fi

logs=${LEARNING_BENCH_LOGS:-$(mktemp -d /tmp/learning_bench.XXXXXX)}
mkdir -p "$logs"
torch_env=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE
           MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=4294967296)
start=$SECONDS

steps=sac_update,sac_update_2t,elbo_200,elbo_200_2t,elbo_470,elbo_470_2t
cpu=$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
bf16_flag=$(grep -qw avx512_bf16 /proc/cpuinfo && echo "with avx512_bf16" || echo "without avx512_bf16")
echo "== machine: $cpu ($bf16_flag), $(nproc) cores, load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== Two passes (ours fp32, ours bf16, PyTorch; then the reverse order); a training"
echo "   step's result on each side is the lower of its two pass medians (the same rule for"
echo "   every side), so that a burst of other load on this shared machine during one side's"
echo "   pass weighs less. Latencies: pass 1 only, fp32."
echo
echo "== pass 1, ours: $bin (1 thread; *_2t: 2 threads)"
"$bin" "${quick[@]}" | tee "$logs/ours.log"

echo
echo "== pass 1, ours bf16: $bin --precision bf16 (training steps only)"
"$bin" "${quick[@]}" --precision bf16 --only "$steps" | tee "$logs/ours_bf16.log"

echo
echo "== pass 1, PyTorch run 1: torch.set_num_threads(1), OPENBLAS_NUM_THREADS=1,"
echo "   OMP_NUM_THREADS=1"
echo "   (set for the PyTorch commands only: OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset,"
echo "    MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=4294967296)"
"${torch_env[@]}" OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
  "$python" "$here/pytorch_baseline.py" --threads 1 "${quick[@]}" | tee "$logs/torch_1.log"

echo
echo "== pass 2, PyTorch run 1 again: training steps"
"${torch_env[@]}" OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 \
  "$python" "$here/pytorch_baseline.py" --threads 1 "${quick[@]}" --only "$steps" |
  tee "$logs/torch_1_pass2.log"

echo
echo "== pass 2, ours bf16: training steps"
"$bin" "${quick[@]}" --precision bf16 --only "$steps" | tee "$logs/ours_bf16_pass2.log"

echo
echo "== pass 2, ours fp32: training steps"
"$bin" "${quick[@]}" --only "$steps" | tee "$logs/ours_pass2.log"

echo
echo "== PyTorch run 2: torch.set_num_threads(1), OpenBLAS with its own 2-thread pool"
echo "   (same OpenBLAS and malloc settings as run 1)"
"${torch_env[@]}" \
  "$python" "$here/pytorch_baseline.py" --threads 1 "${quick[@]}" | tee "$logs/torch_1b.log"

echo
echo "== PyTorch run 3: torch.set_num_threads(2), OMP_WAIT_POLICY=PASSIVE, OpenBLAS 2 threads"
echo "   (same OpenBLAS and malloc settings as run 1)"
"${torch_env[@]}" OMP_WAIT_POLICY=PASSIVE \
  "$python" "$here/pytorch_baseline.py" --threads 2 "${quick[@]}" | tee "$logs/torch_2.log"

echo
echo "== load average after: $(cut -d' ' -f1-3 /proc/loadavg); $((SECONDS - start)) s in all"
echo "   raw logs in $logs"
echo
"$python" - "$logs" <<'EOF'
import sys

logs = sys.argv[1]
RUNS = [("ours", "ours.log"), ("ours", "ours_pass2.log"), ("bf16", "ours_bf16.log"),
        ("bf16", "ours_bf16_pass2.log"), ("t1", "torch_1.log"),
        ("t1", "torch_1_pass2.log"), ("t1b", "torch_1b.log"), ("t2", "torch_2.log")]
LABELS = {"t1": "1 thr", "t1b": "1 thr+BLAS2", "t2": "2 thr"}
results, simd, peak, bf16_peak, bf16_kernel = {}, "AVX-512", 0.0, 0.0, "?"
for run, name in RUNS:
    results.setdefault(run, {})
    with open(f"{logs}/{name}") as f:
        for line in f:
            parts = line.split()
            if parts[:2] == ["SETTING", "ours_simd"]:
                simd = parts[2]
            if parts[:2] == ["SETTING", "peak_gflops_per_core"]:
                peak = float(parts[2])
            if parts[:2] == ["SETTING", "bf16_peak_gflops_per_core"]:
                bf16_peak = float(parts[2])
            if parts[:2] == ["SETTING", "bf16_kernel"]:
                bf16_kernel = parts[2]
            if parts and parts[0] == "RESULT":
                key, values = parts[1], [float(x) for x in parts[3:]]
                old = results[run].get(key)
                # Two passes of a training step: keep the pass with the lower median.
                if old is None or (parts[2] == "step" and values[0] < old[1][0]):
                    results[run][key] = (parts[2], values)
# One core's FMA peak for the ISA ours uses, as learning_bench measured it on this run's
# CPU (docs/platform.md's machine: 228 AVX-512, 114 AVX2); if missing, platform.md's.
if peak <= 0:
    peak = {"AVX-512": 228.0, "AVX2": 114.0}.get(simd, 114.0)

# (our key, label, PyTorch's key, PyTorch run with the same thread count)
STEPS = [("sac_update", "SAC update (B 256, 3x300)", "sac_update", "t1"),
         ("sac_update_2t", "SAC update, 2 threads", "sac_update", "t2"),
         ("elbo_200", "ELBO step (enc 3x200, dec 2x200)", "elbo_200", "t1"),
         ("elbo_200_2t", "ELBO step 3x200, 2 threads", "elbo_200", "t2"),
         ("elbo_470", "ELBO step (enc 3x470, dec 2x270)", "elbo_470", "t1"),
         ("elbo_470_2t", "ELBO step 3x470, 2 threads", "elbo_470", "t2")]
TICKS = [("belief_t10", "belief tick T=10 (3x200)"), ("belief_t32", "belief tick T=32 (3x200)"),
         ("belief_t32_whole", "belief T=32, whole window"), ("policy_act", "policy act, batch 1")]


def best_torch(key, index):
    runs = [(results[r][key][1][index], r) for r in ("t1", "t1b", "t2") if key in results[r]]
    return min(runs) if runs else (float("nan"), "-")


header = ("computation", "ours", "PyTorch same thr", "ratio", "PyTorch best (run)", "ratio",
          "GFLOP/s ours", "% of peak")
rows = []
# Each training step: ours bf16, then ours fp32, against the same PyTorch figures.
for key, label, tkey, same in STEPS:
    if tkey not in results[same]:
        continue
    for side, suffix, tag, side_peak in (("bf16", "_bf16", "bf16", bf16_peak),
                                         ("ours", "", "fp32", peak)):
        if key + suffix not in results[side]:
            continue
        ours = results[side][key + suffix][1]
        torch_same = results[same][tkey][1]
        best, run = best_torch(tkey, 0)
        gflops = ours[3] / (ours[0] * 1e6)
        cores = 2 if same == "t2" else 1
        share = f"{100 * gflops / (side_peak * cores):.0f} %" if side_peak > 0 else "-"
        rows.append((f"{label}, ours {tag} [ms]", f"{ours[0]:.2f}",
                     f"{torch_same[0]:.2f} ({LABELS[same]})", f"{torch_same[0] / ours[0]:.2f}",
                     f"{best:.2f} ({LABELS[run]})", f"{best / ours[0]:.2f}", f"{gflops:.1f}",
                     share))
for key, label in TICKS:
    for index, stat in ((0, "p50"), (1, "p99")):
        ours = results["ours"][key][1][index]
        torch1 = results["t1"][key][1][index]
        best, run = best_torch(key, index)
        rows.append((f"{label} {stat} [us]", f"{ours:.1f}", f"{torch1:.1f}",
                     f"{torch1 / ours:.2f}",
                     f"{best:.1f} ({LABELS[run]})", f"{best / ours:.2f}", "-", "-"))
widths = [max(len(r[i]) for r in rows + [header]) for i in range(len(header))]


def show(row):
    print(" | ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in
                     enumerate(zip(row, widths))))


show(header)
print("-+-".join("-" * w for w in widths))
for row in rows:
    show(row)
print(f"\nWall-clock medians; ratio = PyTorch / ours (> 1: ours faster). GFLOP/s from the "
      f"analytic matrix-product FLOPs printed above (the whole step's time, its non-product "
      f"work included); fp32 rows: % of the measured {simd} FMA peak of the cores used "
      f"({peak:.0f} GFLOP/s per core, {2 * peak:.0f} for both); bf16 rows (kernel "
      f"{bf16_kernel}): % of the measured vdpbf16ps peak "
      + (f"({bf16_peak:.0f} GFLOP/s per core, {2 * bf16_peak:.0f} for both)" if bf16_peak > 0
         else "(not measured: no AVX512-BF16 here)")
      + ". Latency p99s include preemption by other processes whenever the load average "
      f"(printed above) exceeds the core count.")

print("\nProcess CPU time per training step [ms] (all threads; less sensitive to other load),"
      "\nwith GFLOP/s per CPU second for ours and PyTorch 1 thr:")
for key, label, tkey, same in STEPS:
    if key not in results["ours"]:
        continue
    ours_cpu = results["ours"][key][1][2]
    flops = results["ours"][key][1][3]
    cells = [f"ours {ours_cpu:.2f} ({flops / (ours_cpu * 1e6):.0f} GFLOP/s)"]
    if key + "_bf16" in results["bf16"]:
        bf16_cpu = results["bf16"][key + "_bf16"][1][2]
        cells.append(f"ours bf16 {bf16_cpu:.2f} ({flops / (bf16_cpu * 1e6):.0f} GFLOP/s)")
    for r in ("t1", "t1b", "t2"):
        if tkey in results[r]:
            cpu = results[r][tkey][1][2]
            extra = f" ({flops / (cpu * 1e6):.0f} GFLOP/s)" if r == "t1" else ""
            cells.append(f"PyTorch {LABELS[r]} {cpu:.2f}{extra}")
    print(f"  {label:<34} " + ", ".join(cells))
    print(f"  {'':<34} CPU-time ratio PyTorch 1 thr / ours: "
          f"{results['t1'][tkey][1][2] / ours_cpu:.2f}")

print("\nTargets:")
for key, label, tkey, same in STEPS:
    for side, suffix, tag in (("bf16", "_bf16", "bf16"), ("ours", "", "fp32")):
        if key + suffix not in results[side]:
            continue
        ours = results[side][key + suffix][1][0]
        ratio = results[same][tkey][1][0] / ours
        best, run = best_torch(tkey, 0)
        print(f"  {label}, ours {tag}: ours >= 2x faster than PyTorch: same threads "
              f"({LABELS[same]}) {ratio:.2f}x, best run {best / ours:.2f}x -> "
              f"{'met' if min(ratio, best / ours) >= 2.0 else 'NOT met'}")
# Issue 46 item 2: on one thread, ours bf16 at least 2x PyTorch's best run (any threads).
for key in ("sac_update", "elbo_200"):
    if key + "_bf16" in results["bf16"]:
        ours = results["bf16"][key + "_bf16"][1][0]
        best, run = best_torch(key, 0)
        fp32 = results["ours"][key][1][0] if key in results["ours"] else float("nan")
        print(f"  issue 46: {key} ours bf16 1 thread {ours:.2f} ms (fp32 {fp32:.2f} ms, "
              f"{fp32 / ours:.2f}x) vs PyTorch best {best:.2f} ms ({LABELS[run]}): "
              f"{best / ours:.2f}x -> {'met' if best / ours >= 2.0 else 'NOT met'}")
        # The same on process CPU time (what other load on a shared machine distorts least):
        # PyTorch's lowest CPU time of its runs against ours bf16 on one thread.
        ours_cpu = results["bf16"][key + "_bf16"][1][2]
        best_cpu, run_cpu = best_torch(key, 2)
        print(f"  issue 46 (CPU time): {key} ours bf16 {ours_cpu:.2f} ms vs PyTorch lowest "
              f"{best_cpu:.2f} ms ({LABELS[run_cpu]}): {best_cpu / ours_cpu:.2f}x")
for key, limit in (("belief_t10", 100.0), ("belief_t32", 100.0), ("policy_act", 30.0)):
    p99 = results["ours"][key][1][1]
    print(f"  {key} p99 {p99:.1f} us <= {limit:.0f} us: {'met' if p99 <= limit else 'NOT met'}")
EOF

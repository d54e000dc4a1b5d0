#!/usr/bin/env bash
# libFuzzer targets for every reader of outside data (test/fuzz/fuzz_*.cpp), built with
# clang++-14 -fsanitize=fuzzer,address,undefined straight from the sources (no catkin).
#
#   scripts/fuzz.sh           build, replay test/fuzz/regressions/<target>/*, then fuzz
#                             each target for FUZZ_SECONDS on a copy of its corpus
#   scripts/fuzz.sh build     build only
#   scripts/fuzz.sh seeds     (re)write the generated seed corpora in test/fuzz/corpus/
#   scripts/fuzz.sh TARGET..  only these targets (e.g. fuzz_checkpoint)
# Exits non-zero on any crash, sanitizer report, leak, timeout or out-of-memory.
#
# Needs the message headers of a normal build (scripts/cemrl.sh build) in
# $CEMRL_WS/devel/include (default .ws/ in the clone), and the Debian packages clang-14
# and libclang-rt-14-dev (the libFuzzer runtime).
# Environment: FUZZ_SECONDS (per target, default 20; 0: replay only), FUZZ_PARALLEL
# (targets fuzzed at once, default nproc), CEMRL_JOBS (compile jobs, default nproc),
# CEMRL_FUZZ_DIR (build and work folder, default $CEMRL_WS/fuzz), FUZZ_RSS_MB (memory
# limit per target, default 2048), CXX_FUZZ (the compiler, default clang++-14: the one
# clang-14 of scripts/debian_packages.txt installs; unversioned clang++ is package clang).
set -euo pipefail

export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
out=${CEMRL_FUZZ_DIR:-$ws/fuzz}
jobs=${CEMRL_JOBS:-$(nproc)}
seconds=${FUZZ_SECONDS:-20}
parallel=${FUZZ_PARALLEL:-$(nproc)}
rss_mb=${FUZZ_RSS_MB:-2048}
fuzzdir=$repo/test/fuzz
cxx=${CXX_FUZZ:-clang++-14}

log() { printf '[fuzz] %s\n' "$*" >&2; }

# The readers themselves, compiled with the fuzzer's coverage, ASan and UBSan. The rest
# of the core they call into (networks, physics) is compiled plainly (-O1, Eigen's
# asserts on), to keep the build short; a fault there still shows as an assert or a
# crash. Paths relative to the repository.
readers="src/core/io/checkpoint.cpp src/core/io/crc32.cpp src/core/io/config_reader.cpp
  src/core/config/cemrl_config.cpp src/core/config/latent_ablation_config.cpp
  src/core/model/latent_ablation.cpp src/core/env/env_config.cpp
  src/core/env/task.cpp
  src/core/model/cemrl_model.cpp src/core/data/replay_buffer.cpp src/core/data/normalizer.cpp
  src/core/nn/adam.cpp src/core/model/task_inference.cpp src/core/data/context_window.cpp
  src/ros/belief_conversions.cpp src/ros/transition_source.cpp src/ros/transition_wire_check.cpp"
# Everything else the readers need: the robots and the networks (all of env/, config/, model/,
# nn/, data/, io/), never the trainer loop or the nodes.
support() {
  local f
  for f in "$repo"/src/core/{env,config,model,nn,data,io}/*.cpp; do
    f=${f#"$repo"/}
    case " $(echo $readers) " in *" $f "*) ;; *) echo "$f" ;; esac
  done
}

check_tools() {
  command -v "$cxx" >/dev/null ||
    { log "no $cxx: install clang-14 (or set CXX_FUZZ to a clang++ with libFuzzer)"; exit 1; }
  local rt
  rt="$("$cxx" -print-resource-dir)/lib/linux/libclang_rt.fuzzer-x86_64.a"
  [ -f "$rt" ] || { log "no libFuzzer runtime ($rt): install libclang-rt-14-dev"; exit 1; }
  [ -f "$ws/devel/include/cemrl_ros/Transition.h" ] || {
    log "no generated message headers in $ws/devel/include: run scripts/cemrl.sh build first"
    exit 1
  }
}

targets_all() { for f in "$fuzzdir"/fuzz_*.cpp; do basename "$f" .cpp; done; }

build() {
  check_tools
  mkdir -p "$out/obj"
  local mk=$out/Makefile
  {
    echo "CXX := $cxx"
    echo "COMMON := -std=c++17 -O1 -fno-omit-frame-pointer -I$repo/include -I$fuzzdir" \
         "-I$ws/devel/include -isystem /usr/include/eigen3 -DCEMRL_PACKAGE_DIR='\"$repo\"'"
    echo "INSTR := -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
    echo "PLAIN := -gline-tables-only"
    echo "LINK := -fsanitize=fuzzer,address,undefined -lmujoco -lyaml-cpp" \
         "-lroscpp_serialization -lrostime -lcpp_common"
    local r s t objs_r="" objs_s=""
    for r in $readers; do
      echo "obj/r_$(basename "$r" .cpp).o: $repo/$r"
      printf '\t$(CXX) $(COMMON) $(INSTR) -MMD -MP -c $< -o $@\n'
      objs_r+=" obj/r_$(basename "$r" .cpp).o"
    done
    for s in $(support); do
      local o="obj/s_$(echo "${s%.cpp}" | tr / _).o"
      echo "$o: $repo/$s"
      printf '\t$(CXX) $(COMMON) $(PLAIN) -MMD -MP -c $< -o $@\n'
      objs_s+=" $o"
    done
    echo "libreaders.a:$objs_r"
    printf '\trm -f $@ && ar rcs $@ $^\n'
    echo "libsupport.a:$objs_s"
    printf '\trm -f $@ && ar rcs $@ $^\n'
    local all=""
    for t in $(targets_all) make_seeds; do
      local src=$fuzzdir/$t.cpp flags='$(INSTR)'
      [ "$t" = make_seeds ] && { src=$fuzzdir/make_seeds.cpp; flags='$(PLAIN) -fsanitize=address,undefined'; }
      echo "obj/t_$t.o: $src"
      printf '\t$(CXX) $(COMMON) %s -MMD -MP -c $< -o $@\n' "$flags"
      if [ "$t" = make_seeds ]; then
        echo "$t: obj/t_$t.o libreaders.a libsupport.a"
        printf '\t$(CXX) -fsanitize=address,undefined $^ -lmujoco -lyaml-cpp -lroscpp_serialization -lrostime -lcpp_common -o $@\n'
      else
        echo "$t: obj/t_$t.o libreaders.a libsupport.a"
        printf '\t$(CXX) $^ $(LINK) -o $@\n'
        all+=" $t"
      fi
    done
    echo "all:$all"
    echo "-include obj/*.d"
  } >"$mk.new"
  mv "$mk.new" "$mk"
  log "building$(printf ' %s' "$@") in $out ($jobs jobs)"
  make -C "$out" -j"$jobs" "$@" >"$out/build.log" 2>&1 || {
    grep -E 'error|Error' "$out/build.log" | head -n 40
    log "build failed; full log: $out/build.log"
    exit 1
  }
}

# The per-target libFuzzer options.
options() {
  local t=$1 opts=(-rss_limit_mb="$rss_mb" -malloc_limit_mb="$rss_mb" -timeout=30
                    -print_final_stats=1 -use_value_profile=1)
  [ -f "$fuzzdir/${t#fuzz_}.dict" ] && opts+=(-dict="$fuzzdir/${t#fuzz_}.dict")
  printf '%s\n' "${opts[@]}"
}

fuzz_env() {
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:allocator_may_return_null=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # Every scratch file of the targets, and MuJoCo's MUJOCO_LOG.TXT, in one place.
  export FUZZ_SCRATCH=$out/scratch
  rm -rf "$FUZZ_SCRATCH" && mkdir -p "$FUZZ_SCRATCH"
}

# One target's fuzzing on a copy of its committed corpus (new inputs stay out of the
# repository); writes its summary line to $out/$t.result and "ok"/"crash" to $out/$t.rc.
fuzz_one() {
  local t=$1 opts work=$out/work/$1 crashes=$out/crashes/$1 rc=0 start=$SECONDS execs
  mapfile -t opts < <(options "$t")
  rm -rf "$work" && mkdir -p "$work" "$crashes"
  [ -d "$fuzzdir/corpus/$t" ] && cp -r "$fuzzdir/corpus/$t/." "$work/"
  # Each target its own scratch folder: they may run side by side.
  mkdir -p "$FUZZ_SCRATCH/$t"
  (cd "$FUZZ_SCRATCH/$t" && FUZZ_SCRATCH=$FUZZ_SCRATCH/$t "$out/$t" "${opts[@]}" \
      -max_total_time="$seconds" -artifact_prefix="$crashes/" "$work" >"$out/$t.log" 2>&1) || rc=$?
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$out/$t.log" | tail -n1)
  printf '%-24s %10s execs %4d s  corpus %4d -> %4d  %s\n' "$t" "${execs:-?}" \
    $((SECONDS - start)) "$(ls "$fuzzdir/corpus/$t" 2>/dev/null | wc -l)" "$(ls "$work" | wc -l)" \
    "$([ "$rc" -eq 0 ] && echo ok || echo "CRASH (rc $rc)")" >"$out/$t.result"
  [ "$rc" -eq 0 ] && echo ok >"$out/$t.rc" || echo crash >"$out/$t.rc"
}

run() {
  local failed=() t
  fuzz_env
  # 1. Regressions: every input that once was a finding must now be handled.
  for t in "$@"; do
    [ -x "$out/$t" ] || { log "no target $t"; exit 2; }
    local opts reg=$fuzzdir/regressions/$t
    mapfile -t opts < <(options "$t")
    if [ -d "$reg" ] && [ -n "$(ls -A "$reg")" ]; then
      if (cd "$FUZZ_SCRATCH" && "$out/$t" "${opts[@]}" "$reg"/* >"$out/$t.regressions.log" 2>&1); then
        log "$t: $(ls "$reg" | wc -l) regression inputs pass"
      else
        grep -E -A20 '^==[0-9]+==|runtime error|FUZZ_CHECK|out-of-memory|timeout|^Running' \
          "$out/$t.regressions.log" | grep -vE '^ +#[0-9]+ 0x' | head -n 30 || true
        log "$t: a regression input fails again; log: $out/$t.regressions.log"
        failed+=("$t(regression)")
      fi
    fi
  done
  # 2. Fuzzing, $parallel targets at a time.
  if [ "$seconds" -gt 0 ]; then
    local running=0
    for t in "$@"; do
      rm -f "$out/$t.result" "$out/$t.rc"
      fuzz_one "$t" &
      running=$((running + 1))
      if [ "$running" -ge "$parallel" ]; then wait -n || true; running=$((running - 1)); fi
    done
    wait || true
    for t in "$@"; do
      cat "$out/$t.result"
      if [ "$(cat "$out/$t.rc" 2>/dev/null)" != ok ]; then
        grep -E -A30 '^==[0-9]+==|runtime error|FUZZ_CHECK|deadly signal|out-of-memory|timeout' \
          "$out/$t.log" | grep -vE '^ +#[0-9]+ 0x' | head -n 40 || tail -n 40 "$out/$t.log"
        log "$t: finding; inputs: $(ls "$out/crashes/$t" | tr '\n' ' ')"
        log "keep each as a regression: cp $out/crashes/$t/<file> test/fuzz/regressions/$t/"
        failed+=("$t")
      fi
    done
  fi
  if [ ${#failed[@]} -gt 0 ]; then
    log "FAILED: ${failed[*]}"
    exit 1
  fi
}

start=$SECONDS
case "${1:-}" in
  build) build all ;;
  seeds)
    build make_seeds
    log "writing generated seeds into $fuzzdir/corpus"
    (mkdir -p "$out/scratch" && cd "$out/scratch" && "$out/make_seeds" "$fuzzdir/corpus" "$repo")
    ;;
  help|-h|--help) sed -n '2,19p' "$0" ;;
  *)
    targets=("$@")
    [ ${#targets[@]} -gt 0 ] || mapfile -t targets < <(targets_all)
    build "${targets[@]}"
    log "built in $((SECONDS - start)) s; ${seconds} s per target"
    run "${targets[@]}"
    ;;
esac
log "done in $((SECONDS - start)) s"

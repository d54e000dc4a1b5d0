#!/usr/bin/env bash
# Builds the package with AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer
# on) in a workspace of its own and runs every unit test and the rostests of the loop.
# Any sanitizer report from any process (tests, nodes started by rostest, cemrl_train
# run by a test) fails the run, as does any failed test.
#
#   scripts/sanitize.sh            build + unit tests + rostests (CEMRL_ASAN_ROSTESTS)
#   scripts/sanitize.sh build      build only
#   scripts/sanitize.sh --ci [build]  the lean mode that `scripts/cemrl.sh test` runs:
#                                  -O1 -g1, only the core, the ROS library, the nodes
#                                  and cemrl_train, the unit tests of CEMRL_ASAN_CI_UNIT
#                                  and the graph_lockstep rostest (the whole loop)
#
# Environment:
#   CEMRL_ASAN_WS       workspace (default: .ws_asan/ in the clone, .ws_asan_ci/ for --ci)
#   CEMRL_JOBS          parallel compile jobs (default: nproc)
#   CEMRL_ASAN_ROSTESTS rostests to run, names of test/ros/*.test without .test
#                       (default: graph_lockstep sim_lockstep trainer_live trainer_bag,
#                       with --ci graph_lockstep; the *_hz tests check rates, which a
#                       sanitized build cannot hold)
#   CEMRL_ASAN_UNIT     0: skip the unit tests (default 1)
#   CEMRL_ROSTEST_LOCK  a file to hold with flock while the tests run (a machine whose
#                       users share rostests), none by default
#   CEMRL_ASAN_CI_UNIT  --ci's unit tests, <area>_test_<name> (default below: nn, model,
#                       data, io, env, train and ros readers, chosen for coverage per
#                       compile minute)
#   CEMRL_ASAN_CI_FILTER  --ci's gtest filter (GTEST_FILTER; default: -SacLearning.*)
set -euo pipefail

export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
unset ROS_IP

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ci=0
if [ "${1:-}" = --ci ]; then ci=1; shift; fi
jobs=${CEMRL_JOBS:-$(nproc)}
if [ "$ci" = 1 ]; then
  ws=${CEMRL_ASAN_WS:-$repo/.ws_asan_ci}
  rostests=${CEMRL_ASAN_ROSTESTS:-graph_lockstep}
  # What the nodes and the loop stand on: layers and losses, the encoder and SAC, the
  # buffer, checkpoints, the environment, the trainer's save/resume, the bag guard, the
  # AVX-512 product kernel and the two-thread pair.
  # Left to the full mode: the slow learning tests, the kill tests (fork-heavy), each
  # robot's model tests and the one-function nn tests covered by these.
  ci_unit=${CEMRL_ASAN_CI_UNIT:-nn_test_gemm nn_test_sgemm_avx512_kernel nn_test_task_pair nn_test_linear nn_test_mlp
    nn_test_adam nn_test_tanh_gaussian nn_test_gaussian_kl model_test_gmm_encoder
    model_test_sac model_test_elbo data_test_replay_buffer data_test_normalizer
    io_test_checkpoint io_test_crc32 env_test_environment env_test_task_trigger
    env_test_env_config train_test_cemrl_trainer ros_test_transition_wire_check
    ros_test_bag_transition}
  # Test cases left out of those binaries: SacLearning trains a policy to a goal, 134 s
  # under ASan here, more than everything else together.
  ci_filter=${CEMRL_ASAN_CI_FILTER:--SacLearning.*}
  # What graph_lockstep starts (graph.launch) and runs (cemrl_train, via rosrun).
  ci_programs="sim_node inference_node policy_node cemrl_train"
  opt="-O1 -g1"
else
  ws=${CEMRL_ASAN_WS:-$repo/.ws_asan}
  rostests=${CEMRL_ASAN_ROSTESTS:-graph_lockstep sim_lockstep trainer_live trainer_bag}
  opt="-O1 -g"
fi
logs=$ws/sanitizer_reports

log() { printf '[sanitize] %s\n' "$*" >&2; }
if [ -n "${CMAKE_PREFIX_PATH:-}" ]; then
  log "note: CMAKE_PREFIX_PATH is set: $CMAKE_PREFIX_PATH become underlays of $ws" \
      "(a program not built here would run from there, uninstrumented)"
fi

# -O1 without NDEBUG: Eigen's own bounds and shape asserts stay on, on top of ASan.
# -g1 (--ci): line tables only, enough for the reports' stack traces, a faster build.
# -fno-sanitize-recover: the first undefined-behaviour report aborts the process.
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"

build() {
  mkdir -p "$ws/src"
  ln -sfn "$repo" "$ws/src/cemrl_ros"
  log "building in $ws (ASan+UBSan, $opt, $jobs jobs$([ "$ci" = 1 ] && echo ', CI subset'))"
  local rc=0 configure=(-DCMAKE_BUILD_TYPE=RelWithDebInfo
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$opt"
      -DCMAKE_CXX_FLAGS="$san"
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined")
  if [ "$ci" = 1 ]; then
    # Named targets only: not the benchmarks, the other tools and tests, nor the other
    # rostests' drivers.
    local t targets=($ci_programs)
    for t in $ci_unit; do
      [ -f "$repo/test/unit/${t%%_test_*}/${t#*_}.cpp" ] ||
        { log "CEMRL_ASAN_CI_UNIT: no test/unit/${t%%_test_*}/${t#*_}.cpp for $t"; exit 2; }
    done
    for t in $rostests; do
      [ -f "$repo/test/ros/$t.cpp" ] && targets+=("${t}_rostest")
    done
    [ "${CEMRL_ASAN_UNIT:-1}" = 1 ] && targets+=($ci_unit)
    (cd "$ws" && catkin_make "${configure[@]}" -j"$jobs" "${targets[@]}" >"$ws/build.log" 2>&1) ||
      rc=$?
  else
    (cd "$ws" && catkin_make "${configure[@]}" -j"$jobs" >"$ws/build.log" 2>&1 &&
      catkin_make tests -j"$jobs" >>"$ws/build.log" 2>&1) || rc=$?
  fi
  if [ "$rc" -ne 0 ]; then
    tail -n 60 "$ws/build.log"
    log "build failed; full log: $ws/build.log"
    exit 1
  fi
}

# Suppressions for third-party code only; our own code gets none.
write_suppressions() {
  cat >"$ws/lsan.supp" <<'EOF'
# LeakSanitizer suppressions: third-party libraries only, each with its reason.
# Python's own allocations are never seen (no Python process is instrumented).
EOF
  cat >"$ws/ubsan.supp" <<'EOF'
# UndefinedBehaviorSanitizer suppressions: third-party code only.
EOF
}

sanitizer_env() {
  rm -rf "$logs"
  mkdir -p "$logs"
  # Reports go to files ($logs/asan.<pid>, ubsan.<pid>) so that those of nodes started
  # by roslaunch, whose stderr rostest does not keep, are seen too; the gate below is
  # "no such file". halt_on_error: the first report ends the process.
  export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:detect_invalid_pointer_pairs=0:strict_string_checks=1:print_summary=1:log_path=$logs/asan"
  export LSAN_OPTIONS="suppressions=$ws/lsan.supp:print_suppressions=0:report_objects=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$ws/ubsan.supp:log_path=$logs/ubsan"
}

ros_env() {
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  set -u
}

run_tests() {
  rm -rf "$ws/build/test_results"
  local targets=() t
  if [ "${CEMRL_ASAN_UNIT:-1}" = 1 ]; then
    if [ "$ci" = 1 ]; then
      for t in $ci_unit; do targets+=("run_tests_cemrl_ros_gtest_$t"); done
    else
      targets+=(run_tests_cemrl_ros_gtest)
    fi
  fi
  for t in $rostests; do
    [ -f "$repo/test/ros/$t.test" ] || { log "no test/ros/$t.test"; exit 2; }
    targets+=("run_tests_cemrl_ros_rostest_test_ros_$t.test")
  done
  log "running ${targets[*]}"
  # -j1: tests run one after the other (timing-sensitive rostests must not compete).
  local lock=()
  [ -n "${CEMRL_ROSTEST_LOCK:-}" ] && lock=(flock "$CEMRL_ROSTEST_LOCK")
  local filter=()
  [ -n "${ci_filter:-}" ] && filter=(env GTEST_FILTER="$ci_filter")
  (cd "$ws" && "${lock[@]}" "${filter[@]}" catkin_make "${targets[@]}" -j1 >"$ws/test.log" 2>&1) ||
    true
  grep -E '^\[ *(FAILED|PASSED) *\]|^\[ROSTEST\]|FAILURE|ERROR: ' "$ws/test.log" | tail -n 200 || true

  local rc=0 summary counts
  # catkin_make run_tests exits 0 even when tests fail: the verdict is
  # catkin_test_results' (non-zero on any failure or missing result).
  summary=$(catkin_test_results --verbose "$ws/build/test_results" 2>&1) || rc=1
  # Its per-file lines; the counts per test case from the XML (its Summary counts each
  # gtest case twice), skipped never as passed.
  # (grep finds nothing when every file passed: with pipefail that must not end the run.)
  printf '%s\n' "$summary" | { grep -v '^Summary:' || true; } | tail -n 40
  if [ -z "$(find "$ws/build/test_results" -name '*.xml' 2>/dev/null)" ]; then
    log "no test results found"; tail -n 80 "$ws/test.log"; exit 1
  fi
  counts=$(/usr/bin/python3 "$repo/scripts/test_summary.py" "$ws/build/test_results") || rc=1
  printf '%s\n' "$counts" | tail -n +2

  local reports
  reports=$(find "$logs" -type f | sort)
  if [ -n "$reports" ]; then
    for f in $reports; do
      log "sanitizer report $f:"
      head -n 60 "$f" >&2
    done
    rc=1
  fi
  echo "$(head -n 1 <<<"$counts"); sanitizer reports: $(printf '%s' "$reports" | grep -c . || true)"
  if [ "$rc" -ne 0 ]; then
    log "FAILED; logs: $ws/test.log, reports: $logs"
    exit 1
  fi
}

start=$(date +%s)
case "${1:-all}" in
  build) build ;;
  all) build; write_suppressions; sanitizer_env; ros_env; run_tests ;;
  *) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 2 ;;
esac
log "done in $(( $(date +%s) - start )) s"

#!/usr/bin/env bash
# Builds the package with AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer
# on) in a workspace of its own and runs every unit test and the rostests of the loop.
# Any sanitizer report from any process (tests, nodes started by rostest, cemrl_train
# run by a test) fails the run, as does any failed test.
#
#   scripts/sanitize.sh            build + unit tests + rostests (CEMRL_ASAN_ROSTESTS)
#   scripts/sanitize.sh build      build only
#
# Environment:
#   CEMRL_ASAN_WS       workspace (default: .ws_asan/ in the clone)
#   CEMRL_JOBS          parallel compile jobs (default: nproc)
#   CEMRL_ASAN_ROSTESTS rostests to run, names of test/ros/*.test without .test
#                       (default: graph_lockstep sim_lockstep trainer_live trainer_bag;
#                       the *_hz tests check rates, which a sanitized build cannot hold)
#   CEMRL_ASAN_UNIT     0: skip the unit tests (default 1)
set -euo pipefail

export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
unset ROS_IP

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_ASAN_WS:-$repo/.ws_asan}
jobs=${CEMRL_JOBS:-$(nproc)}
rostests=${CEMRL_ASAN_ROSTESTS:-graph_lockstep sim_lockstep trainer_live trainer_bag}
logs=$ws/sanitizer_reports

log() { printf '[sanitize] %s\n' "$*" >&2; }

# -O1 -g without NDEBUG: Eigen's own bounds and shape asserts stay on, on top of ASan.
# -fno-sanitize-recover: the first undefined-behaviour report aborts the process.
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"

build() {
  mkdir -p "$ws/src"
  ln -sfn "$repo" "$ws/src/cemrl_ros"
  log "building in $ws (ASan+UBSan, -O1 -g, $jobs jobs)"
  local rc=0
  (cd "$ws" && catkin_make -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
      -DCMAKE_CXX_FLAGS="$san" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
      -j"$jobs" >"$ws/build.log" 2>&1 &&
    catkin_make tests -j"$jobs" >>"$ws/build.log" 2>&1) || rc=$?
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
  local targets=()
  [ "${CEMRL_ASAN_UNIT:-1}" = 1 ] && targets+=(run_tests_cemrl_ros_gtest)
  for t in $rostests; do
    [ -f "$repo/test/ros/$t.test" ] || { log "no test/ros/$t.test"; exit 2; }
    targets+=("run_tests_cemrl_ros_rostest_test_ros_$t.test")
  done
  log "running ${targets[*]}"
  # -j1: tests run one after the other (timing-sensitive rostests must not compete).
  (cd "$ws" && catkin_make "${targets[@]}" -j1 >"$ws/test.log" 2>&1) || true
  grep -E '^\[ *(FAILED|PASSED) *\]|^\[ROSTEST\]|FAILURE|ERROR: ' "$ws/test.log" | tail -n 200 || true

  local rc=0 summary line tests errors failures skipped
  # catkin_make run_tests exits 0 even when tests fail: the verdict is
  # catkin_test_results' (non-zero on any failure or missing result).
  summary=$(catkin_test_results --verbose "$ws/build/test_results" 2>&1) || rc=1
  printf '%s\n' "$summary" | tail -n 40
  line=$(grep -E '^Summary:' <<<"$summary" || true)
  tests=$(sed -E 's/.* ([0-9]+) tests.*/\1/' <<<"$line")
  errors=$(sed -E 's/.* ([0-9]+) errors.*/\1/' <<<"$line")
  failures=$(sed -E 's/.* ([0-9]+) failures.*/\1/' <<<"$line")
  skipped=$(sed -nE 's/.* ([0-9]+) skipped.*/\1/p' <<<"$line")
  if [ -z "$line" ] || [ "${tests:-0}" -eq 0 ]; then
    log "no test results found"; tail -n 80 "$ws/test.log"; exit 1
  fi

  local reports
  reports=$(find "$logs" -type f | sort)
  if [ -n "$reports" ]; then
    for f in $reports; do
      log "sanitizer report $f:"
      head -n 60 "$f" >&2
    done
    rc=1
  fi
  echo "tests: $((tests - errors - failures - ${skipped:-0})) passed, $((errors + failures))" \
       "failed, ${skipped:-0} skipped (disabled);" \
       "sanitizer reports: $(printf '%s' "$reports" | grep -c . || true)"
  if [ "$rc" -ne 0 ]; then
    log "FAILED; logs: $ws/test.log, reports: $logs"
    exit 1
  fi
}

start=$(date +%s)
case "${1:-all}" in
  build) build ;;
  all) build; write_suppressions; sanitizer_env; ros_env; run_tests ;;
  *) sed -n '2,16p' "$0"; exit 2 ;;
esac
log "done in $(( $(date +%s) - start )) s"

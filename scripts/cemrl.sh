#!/usr/bin/env bash
# One entry point for users and CI. On a fresh Debian 12 machine, as root:
#   scripts/cemrl.sh demo   install packages, build, run the non-stationary cheetah
#   scripts/cemrl.sh test   install packages, build, run every test, the fuzzers and
#                           the sanitizer build (non-zero on failure; CEMRL_SANITIZE=0
#                           skips the sanitizer build, about 15 min on 2 cores)
#   scripts/cemrl.sh build  install packages and build only
#   scripts/cemrl.sh packages  install packages and check that they cover every command
#                           and Python module used (scripts/check_packages.py)
#   scripts/cemrl.sh bench [CKPT]  build, run the benchmarks in bench/ (environment step,
#                           matrix products, relabelling, the full graph on the shipped
#                           weights or on CKPT)
# The catkin workspace lives in $CEMRL_WS (default: .ws/ in the clone, ignored by git),
# with src/cemrl_ros linked to this repository.
set -euo pipefail

# Debian's python3 must win over any pyenv/venv one: catkin and every ROS python tool
# need the ROS modules that only Debian's interpreter has.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
# roslaunch/rostest must reach their own XML-RPC server even where the hostname does
# not resolve.
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
unset ROS_IP

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
jobs=${CEMRL_JOBS:-$(nproc)}

log() { printf '[cemrl] %s\n' "$*" >&2; }

install_packages() {
  local wanted missing=()
  wanted=$(grep -v '^\s*#' "$repo/scripts/debian_packages.txt" | tr -s ' \n' ' ')
  for pkg in $wanted; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' ||
      missing+=("$pkg")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "all $(wc -w <<<"$wanted") Debian packages present"
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    log "missing packages: ${missing[*]}; run as root (or install them) first"
    exit 1
  fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
}

build() {
  mkdir -p "$ws/src"
  ln -sfn "$repo" "$ws/src/cemrl_ros"
  log "building in $ws (Release, $jobs jobs)"
  (cd "$ws" && catkin_make -DCMAKE_BUILD_TYPE=Release -j"$jobs" "$@" >"$ws/build.log" 2>&1) || {
    tail -n 60 "$ws/build.log"
    log "build failed; full log: $ws/build.log"
    exit 1
  }
}

ros_env() {
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  set -u
}

run_tests() {
  rm -rf "$ws/build/test_results"
  log "building and running the tests (gtest unit tests and rostests)"
  local rc=0
  # Unit tests two at a time, then the rostests one at a time: several of them check
  # real-time rates and latencies, which a second graph on the same 2 cores would cut.
  (cd "$ws" && catkin_make tests -j"$jobs" &&
    catkin_make run_tests_cemrl_ros_gtest -j"$jobs" &&
    catkin_make run_tests_cemrl_ros_rostest -j1) >"$ws/test.log" 2>&1 || rc=$?
  # catkin_make run_tests exits 0 even when tests fail: the verdict is
  # catkin_test_results' (non-zero on any failure or missing result).
  grep -E '^\[ *(RUN|OK|FAILED|PASSED) *\]|^\[ROSTEST\]|^\[ROSUNIT\]|FAILURE|Error' "$ws/test.log" | tail -n 400 || true
  local summary
  summary=$(catkin_test_results --verbose "$ws/build/test_results" 2>&1) || rc=1
  # Its per-file lines, not its Summary: that one counts each gtest case twice and
  # counts skipped cases in its total.
  # (grep finds nothing when every file passed: with pipefail that must not end the run.)
  printf '%s\n' "$summary" | { grep -v '^Summary:' || true; } | tail -n 80
  # "tests: N passed, M failed, K skipped", counted per test case from the XML files;
  # skipped (DISABLED_, GTEST_SKIP) never count as passed.
  local counted=0
  /usr/bin/python3 "$repo/scripts/test_summary.py" "$ws/build/test_results" || counted=$?
  if [ -z "$(find "$ws/build/test_results" -name '*.xml' 2>/dev/null)" ]; then
    log "no test results found"; tail -n 80 "$ws/test.log"; exit 1
  fi
  [ "$counted" -eq 0 ] || rc=1
  if [ "$rc" -ne 0 ]; then
    log "tests failed; full log: $ws/test.log"
    exit 1
  fi
}

cmd=${1:-help}
case "$cmd" in
  build) install_packages; build ;;
  packages)
    install_packages
    /usr/bin/python3 "$repo/scripts/check_packages.py" "$repo" ;;
  test)
    install_packages
    # Every program and Python module the scripts, launch files and tests use must come
    # from the package list (or a minbase root), not from what this machine happens to
    # have: a second machine would lack it (issue 48).
    log "package list covers every command and import (scripts/check_packages.py)"
    /usr/bin/python3 "$repo/scripts/check_packages.py" "$repo"
    # No core layer includes a layer above it, nor ROS (issue 45; the order and the
    # known exceptions: scripts/check_layers.py, scripts/layer_exceptions.txt).
    # Every package.xml key resolves through the shipped rosdep source to an installed
    # Debian package, and the package list is covered by the keys (issue 43).
    log "rosdep keys of package.xml (scripts/check_rosdep.py)"
    /usr/bin/python3 "$repo/scripts/check_rosdep.py" "$repo"
    log "layering of the core (scripts/check_layers.py)"
    /usr/bin/python3 "$repo/scripts/check_layers.py" "$repo"
    # The docs' relative links and anchors (a second, cheap check of the README's truth).
    log "documentation links (scripts/check_docs.py)"
    /usr/bin/python3 "$repo/scripts/check_docs.py" "$repo"
    # Every number of the README's results table is in its model's docs/results files
    # (issue 41; scripts/results_all.sh writes them).
    log "README results table against docs/results (scripts/check_results_numbers.py)"
    /usr/bin/python3 "$repo/scripts/check_results_numbers.py" "$repo"
    build
    # In a subshell: the sanitizer workspace below must not get this one as an underlay
    # (a program it lacks would be found here, uninstrumented).
    (ros_env; run_tests)
    # What a person sees: rviz on the demo, the belief monitor's window and terminal
    # view, under Xvfb (software OpenGL) and tmux (issue 43).
    log "rviz and the belief monitor on the demo, under Xvfb and tmux (scripts/check_monitors.sh)"
    CEMRL_WS=$ws "$repo/scripts/check_monitors.sh"
    # The install space alone runs the demo, nodelets, a tool and scripts (issue 43.2).
    log "install space without the source tree (scripts/check_install.sh)"
    CEMRL_WS=$ws CEMRL_JOBS=$jobs "$repo/scripts/check_install.sh"
    # Every reader of outside data, fuzzed for a bounded time (FUZZ_SECONDS per target,
    # 20 by default; 0 replays the corpus and the crash regressions only).
    log "fuzzing (scripts/fuzz.sh)"
    CEMRL_WS=$ws "$repo/scripts/fuzz.sh"
    # The core, the nodes, a subset of the unit tests and the lockstep loop under ASan +
    # UBSan (scripts/sanitize.sh --ci: its own workspace, -O1). On by default (CI runs
    # exactly this command); CEMRL_SANITIZE=0 skips it on a developer's machine.
    if [ "${CEMRL_SANITIZE:-1}" != 0 ]; then
      log "sanitizers (scripts/sanitize.sh --ci)"
      CEMRL_ASAN_WS=${CEMRL_ASAN_WS:-$ws/asan_ci} CEMRL_JOBS=$jobs "$repo/scripts/sanitize.sh" --ci
    else
      log "CEMRL_SANITIZE=0: sanitizer build skipped"
    fi ;;
  demo)
    install_packages; build; ros_env; shift
    log "roslaunch cemrl_ros cheetah_nonstationary.launch $* (Ctrl-C stops)"
    exec roslaunch cemrl_ros cheetah_nonstationary.launch "$@" ;;
  bench)
    install_packages; build; ros_env
    "$ws/devel/lib/cemrl_ros/env_step_bench"
    "$ws/devel/lib/cemrl_ros/gemm_bench"
    "$ws/devel/lib/cemrl_ros/relabel_bench"
    roslaunch "$repo/bench/lockstep_bench.launch"
    # The full graph on the shipped weights, or on another model.ckpt given here: as
    # separate processes, then as nodelets in one manager.
    ckpt=$(realpath "${2:-$repo/weights/cheetah_non_stationary_vel/model.ckpt}")
    roslaunch "$repo/bench/graph_bench.launch" checkpoint:="$ckpt" count:=20000
    roslaunch "$repo/bench/graph_bench.launch" checkpoint:="$ckpt" count:=20000 nodelets:=true ;;
  *) sed -n '2,14p' "$0"; [ "$cmd" = help ] || exit 2 ;;
esac

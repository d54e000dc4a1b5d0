#!/usr/bin/env bash
# Static checks of the package:
#   clang-tidy (checks in .clang-tidy) over every source in src/ and the headers of
#   include/ they pull in, on a compile_commands.json of its own (a plain cmake
#   configure of the package in $CEMRL_LINT_DIR, plus the generated message and
#   dynamic_reconfigure headers);
#   catkin_lint (Debian package catkin-lint) on package.xml and CMakeLists.txt.
#
#   scripts/lint.sh              both; exits non-zero on any finding
#   scripts/lint.sh tidy|catkin  one of them
# Environment: CEMRL_JOBS (clang-tidy processes, default nproc), CEMRL_LINT_DIR (work
# folder, default $CEMRL_WS/lint, CEMRL_WS defaulting to .ws/ in the clone),
# LINT_FILES (a regex of the sources to check, default every file under src/).
# Needs the Debian packages clang-tidy-14 (or clang-tidy) and catkin-lint.
set -euo pipefail

export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
work=${CEMRL_LINT_DIR:-$ws/lint}
jobs=${CEMRL_JOBS:-$(nproc)}
files=${LINT_FILES:-^$repo/src/}

log() { printf '[lint] %s\n' "$*" >&2; }

tidy() {
  local tidy_bin run_bin
  tidy_bin=$(command -v clang-tidy-14 || command -v clang-tidy) ||
    { log "no clang-tidy: install clang-tidy-14"; exit 1; }
  run_bin=$(command -v run-clang-tidy-14 || command -v run-clang-tidy) ||
    { log "no run-clang-tidy: install clang-tidy-14"; exit 1; }
  mkdir -p "$work"
  log "configuring $repo in $work/build (compile_commands.json, generated headers)"
  # The flags of the real build, minus -march=native (clang-tidy parses, never runs code).
  (cmake -S "$repo" -B "$work/build" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
      -DCMAKE_BUILD_TYPE=Release -DCEMRL_NATIVE=OFF -DCATKIN_ENABLE_TESTING=OFF \
      -DCATKIN_DEVEL_PREFIX="$work/build/devel" >"$work/configure.log" 2>&1 &&
    make -C "$work/build" cemrl_ros_generate_messages_cpp cemrl_ros_gencfg \
      >>"$work/configure.log" 2>&1) || {
    tail -n 40 "$work/configure.log"; log "configure failed: $work/configure.log"; exit 1
  }
  log "clang-tidy ($("$tidy_bin" --version | sed -n 's/.*version \([0-9.]*\).*/\1/p' | head -1))," \
      "$jobs jobs, files matching $files"
  local start=$SECONDS
  # run-clang-tidy exits non-zero when clang-tidy printed anything; the findings below
  # are the verdict.
  # Headers: ours only (not the generated messages, Eigen, ROS, MuJoCo). run-clang-tidy
  # 14 always asks for colour: the escapes are stripped.
  "$run_bin" -clang-tidy-binary "$tidy_bin" -p "$work/build" -quiet -j "$jobs" \
      -header-filter="^$repo/include/" "$files" 2>&1 |
    sed 's/\x1b\[[0-9;]*m//g' >"$work/tidy.log" || true
  if grep -qE 'error: .*\[clang-diagnostic-error\]|fatal error' "$work/tidy.log"; then
    grep -E 'error:' "$work/tidy.log" | sort -u | head -n 20
    log "clang-tidy could not parse some files: $work/tidy.log"
    exit 1
  fi
  # One line per finding (a header's finding repeats for every file that includes it).
  grep -E '^/.*:[0-9]+:[0-9]+: (warning|error): ' "$work/tidy.log" |
    sed "s|^$repo/||" | sort -u >"$work/tidy.findings" || true
  local n
  n=$(wc -l <"$work/tidy.findings")
  log "clang-tidy: $n findings in $((SECONDS - start)) s (full log: $work/tidy.log)"
  if [ "$n" -gt 0 ]; then
    sed -E 's/.*\[([^]]+)\]$/\1/' "$work/tidy.findings" | sort | uniq -c | sort -rn >&2
    cat "$work/tidy.findings"
    return 1
  fi
}

catkin() {
  command -v catkin_lint >/dev/null || { log "no catkin_lint: install catkin-lint"; exit 1; }
  # Ignored, with reasons:
  #   uninstalled_script   scripts/ and bench/ hold tools run from the clone (cemrl.sh,
  #                        fuzz.sh, plot_*.py ...), not programs for rosrun.
  #   package_path_name    a clone may have any folder name; the package is cemrl_ros.
  # -W1: errors and warnings; the notices of -W2 (header path layout include/cemrl/,
  # list order, literal project name) are style and shown by `catkin_lint -W2 .`.
  local out rc=0
  out=$(catkin_lint -W1 --offline --ignore uninstalled_script --ignore package_path_name \
        "$repo" 2>&1) || rc=$?
  printf '%s\n' "$out" | grep -vE 'rosdep database|unknown dependencies will be ignored' || true
  if [ "$rc" -ne 0 ] || grep -qE ': (error|warning):' <<<"$out"; then return 1; fi
}

failed=()
case "${1:-all}" in
  tidy) tidy || failed+=(clang-tidy) ;;
  catkin) catkin || failed+=(catkin_lint) ;;
  all) tidy || failed+=(clang-tidy); catkin || failed+=(catkin_lint) ;;
  *) sed -n '2,13p' "$0"; exit 2 ;;
esac
if [ ${#failed[@]} -gt 0 ]; then
  log "findings from: ${failed[*]}"
  exit 1
fi
log "clean"

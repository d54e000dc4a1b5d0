#!/usr/bin/env bash
# The ways to see the robot and its belief, checked on the running demo (issue 43.6):
#   scripts/check_monitors.sh [--docs] [OUT_DIR]
# Starts a virtual X server (Xvfb, two screens), the demo
# (cheetah_nonstationary.launch rviz:=true, real time, shipped weights) on a master port
# of its own, and on it
#   - rviz (rviz/cemrl.rviz, software OpenGL: LIBGL_ALWAYS_SOFTWARE=1, Mesa's llvmpipe)
#     on screen 0: its screenshot must show the robot model near the middle of the 3D
#     view (test/ros/monitor_images.py rviz);
#   - scripts/belief_monitor.py as a window on screen 1: two screenshots 3 s apart must
#     show the figure with data in it, and differ (test/ros/monitor_images.py window);
#   - scripts/belief_monitor.py --tty in a tmux session of its own: two captures of the
#     pane (tmux capture-pane -p) must show every row of the view, and the transition
#     count must grow between them.
# Writes rviz.png, window.png, window_2.png, tty_1.txt, tty_2.txt and the logs into
# OUT_DIR (default: a temporary folder, removed when the check passes). --docs also
# copies the screenshots to docs/images/rviz_demo.png and docs/images/belief_monitor.png
# (the README's pictures). Exit 0 when every check passes; 1 with the failed check's
# reason (and the tail of the log that explains it) otherwise. Everything it starts
# (Xvfb, roslaunch and its nodes, the monitors, the tmux server) is ended on any exit.
# DOCS_WAIT (seconds, default 30): --docs waits that long before the screenshots.
# Takes 25-40 s on 2 cores (measured at load 17); needs `scripts/cemrl.sh build` first.
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
docs=0
if [ "${1:-}" = "--docs" ]; then docs=1; shift; fi
# Checked before anything is made or started: nothing to clean up yet.
[ -f "$ws/devel/setup.bash" ] || { echo "check_monitors: FAIL: no $ws/devel/setup.bash: run scripts/cemrl.sh build first (CEMRL_WS=$ws)" >&2; exit 1; }
for prog in Xvfb tmux rviz roslaunch rostopic; do
  command -v "$prog" >/dev/null || { echo "check_monitors: FAIL: $prog not installed (scripts/debian_packages.txt; scripts/cemrl.sh packages)" >&2; exit 1; }
done
keep=1
if [ -n "${1:-}" ]; then
  out=$1
  mkdir -p "$out" || exit 1
else
  out=$(mktemp -d /tmp/cemrl_monitors.XXXXXX) || exit 1
  keep=0
fi
out=$(realpath "$out")
start=$SECONDS

log() { echo "[check_monitors] $*"; }
fail() {
  echo "check_monitors: FAIL: $*" >&2
  keep=1
  exit 1
}
# Shows the end of a log that explains a failure, then fails.
fail_log() {
  local msg=$1 file=$2
  if [ -s "$file" ]; then
    echo "--- last lines of $file:" >&2
    tail -n 25 "$file" >&2
    echo "---" >&2
  fi
  fail "$msg (files in $out)"
}

set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u

xvfb_pid='' launch_pid='' window_pid=''
tmux_sock=cemrl_monitors_$$
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  tmux -L "$tmux_sock" kill-server 2>/dev/null
  [ -n "$window_pid" ] && kill -INT "$window_pid" 2>/dev/null
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    # roslaunch ends its nodes on SIGINT; its process group (setsid below) is killed
    # only if that hangs, so that no node of this check outlives it.
    kill -INT "$launch_pid" 2>/dev/null
    for _ in $(seq 1 40); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.5; done
    kill -KILL -- "-$launch_pid" 2>/dev/null
  fi
  [ -n "$window_pid" ] && { sleep 0.5; kill -KILL "$window_pid" 2>/dev/null; }
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null
  wait 2>/dev/null
  if [ "$rc" -eq 0 ] && [ "$keep" -eq 0 ]; then rm -rf "$out"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Logs of the nodes into OUT_DIR, not into ~/.ros.
export ROS_HOME=$out/ros_home
export XDG_RUNTIME_DIR=$out/xdg
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
# A master of its own: another graph (a developer's roscore on 11311) may be running.
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port

# -displayfd: the server picks a free display number and writes it, so parallel runs
# and a developer's own X do not collide.
log "Xvfb (screen 0: rviz, screen 1: the monitor window)"
Xvfb -displayfd 3 -screen 0 1000x620x24 -screen 1 1000x760x24 -nolisten tcp \
  3>"$out/display" >"$out/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 1 50); do [ -s "$out/display" ] && break; sleep 0.1; done
[ -s "$out/display" ] || fail_log "Xvfb did not start" "$out/xvfb.log"
display=:$(tr -d '\n' <"$out/display")

log "demo with rviz:=true on $display.0, master port $port"
DISPLAY=$display.0 LIBGL_ALWAYS_SOFTWARE=1 setsid roslaunch -p "$port" cemrl_ros \
  cheetah_nonstationary.launch rviz:=true status_period:=0 >"$out/launch.log" 2>&1 &
launch_pid=$!
deadline=$((SECONDS + 40))
until timeout 5 rostopic echo -n 1 belief/step >/dev/null 2>&1; do
  kill -0 "$launch_pid" 2>/dev/null || fail_log "the demo's roslaunch ended before a belief came" "$out/launch.log"
  [ "$SECONDS" -lt "$deadline" ] || fail_log "no message on /belief within 40 s of the launch" "$out/launch.log"
done
log "beliefs flow ($((SECONDS - start)) s)"

DISPLAY=$display.1 /usr/bin/python3 "$repo/scripts/belief_monitor.py" --rate 5 \
  >"$out/window.log" 2>&1 &
window_pid=$!
# The tty view in its own tmux server (-L), which inherits this environment (master,
# workspace); the exit status is kept so that a crash is reported, not a blank pane.
tmux -L "$tmux_sock" -f /dev/null new-session -d -s monitor -x 110 -y 32 \
  "/usr/bin/python3 '$repo/scripts/belief_monitor.py' --tty --rate 5 2>'$out/tty.log'; echo \$? >'$out/tty.rc'; sleep 600" \
  || fail "tmux could not start a session"

# rviz needs a while to start under software GL on a loaded machine: retried until a
# deadline rather than after a fixed sleep that is either too long or too short.
sleep 5
deadline=$((SECONDS + 25))
until /usr/bin/python3 "$repo/test/ros/monitor_images.py" rviz "$display.0" "$out/rviz.png" 2>"$out/rviz_check.log"; do
  kill -0 "$launch_pid" 2>/dev/null || fail_log "the demo's roslaunch ended" "$out/launch.log"
  if [ "$SECONDS" -ge "$deadline" ]; then
    cat "$out/rviz_check.log" >&2
    fail_log "rviz does not show the robot model (screenshot $out/rviz.png)" "$out/launch.log"
  fi
  sleep 2
done
log "rviz shows the robot ($((SECONDS - start)) s)"

tmux_capture() { tmux -L "$tmux_sock" capture-pane -p -t monitor >"$1" 2>&1; }
# The number after "transitions" in a capture (empty when the row is missing).
transitions_in() { sed -n 's/^transitions \([0-9][0-9]*\) .*/\1/p' "$1" | head -n 1; }
if [ "$docs" -eq 1 ]; then
  # The README's pictures: long enough for a task change or two in the plots.
  log "--docs: waiting ${DOCS_WAIT:-30} s (DOCS_WAIT) before the screenshots"
  sleep "${DOCS_WAIT:-30}"
  /usr/bin/python3 "$repo/test/ros/monitor_images.py" rviz "$display.0" "$out/rviz.png" \
    || fail_log "rviz does not show the robot model (screenshot $out/rviz.png)" "$out/launch.log"
fi
tmux_capture "$out/tty_1.txt"
kill -0 "$window_pid" 2>/dev/null || fail_log "the monitor window ended" "$out/window.log"
/usr/bin/python3 "$repo/test/ros/monitor_images.py" window "$display.1" "$out/window.png" \
  "$out/window_2.png" 3 || fail_log "the belief monitor window (screenshots $out/window.png, window_2.png)" "$out/window.log"
tmux_capture "$out/tty_2.txt"

[ -f "$out/tty.rc" ] && fail_log "belief_monitor.py --tty exited (status $(cat "$out/tty.rc"))" "$out/tty.log"
for row in "^transitions [0-9]" "^episode [0-9]* step [0-9]*  task goal_velocity" \
           "^velocity  *[-+][0-9.]* m/s" "^goal  *[-+][0-9]" "^z\[0\]  *[-+][0-9.]* +/- " \
           "^true task  *[-+][0-9]" "^q(y=0)  *[0-9.]"; do
  grep -q -- "$row" "$out/tty_1.txt" || {
    cat "$out/tty_1.txt" >&2
    fail "the --tty view (above, $out/tty_1.txt) has no row matching '$row'"
  }
done
n1=$(transitions_in "$out/tty_1.txt")
n2=$(transitions_in "$out/tty_2.txt")
if [ -z "$n1" ] || [ -z "$n2" ] || [ "$n2" -le "$n1" ]; then
  cat "$out/tty_2.txt" >&2
  fail "the --tty view did not refresh: transitions ${n1:-?} then ${n2:-?} (captures $out/tty_1.txt, tty_2.txt)"
fi
log "--tty view shows every row; transitions $n1 -> $n2"

if [ "$docs" -eq 1 ]; then
  mkdir -p "$repo/docs/images"
  cp "$out/rviz.png" "$repo/docs/images/rviz_demo.png"
  cp "$out/window.png" "$repo/docs/images/belief_monitor.png"
  log "copied to docs/images/rviz_demo.png and docs/images/belief_monitor.png"
fi
if [ "$keep" -eq 1 ]; then log "PASS in $((SECONDS - start)) s (files in $out)"; else log "PASS in $((SECONDS - start)) s"; fi

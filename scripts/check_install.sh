#!/usr/bin/env bash
# The install space works on its own (issue 43, item 2): `catkin_make install` into the
# workspace's install/, a copy of it in a temporary folder, and then, in a private mount
# namespace where the source tree and the whole workspace (src, build, devel, install)
# are hidden under empty read-only tmpfs mounts, from that copy only:
#   - rospack finds cemrl_ros in the copy's share/;
#   - the installed cemrl_eval runs one episode of the installed weights;
#   - installed Python scripts answer --help through their own shebang, with a decoy
#     python3 first on PATH (pyenv's, which has no ROS modules, would be found there);
#   - the demo (cheetah_nonstationary.launch, lockstep, its default installed checkpoint)
#     and graph.launch as nodelets run a few hundred ticks: beliefs and actions flow, both
#     nodes load the installed checkpoint;
#   - every installed launch file resolves (roslaunch --nodes).
# A copy rather than the install space in place: it proves the space is relocatable too,
# and hiding everything the build knows (the binaries still carry the source path as
# packageDir()'s last resort) proves nothing outside the copy is read. Needs root or
# unprivileged user namespaces (the mount namespace); about a minute on top of a build.
#   CEMRL_WS=/path/to/ws scripts/check_install.sh      (default: .ws/ in the clone)
# Non-zero, with the reason, on any failure; cleans up after itself either way.
set -euo pipefail

# Debian's python3 and ROS tools first (pyenv's python3 has no ROS modules).
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
unset ROS_IP

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws=${CEMRL_WS:-$repo/.ws}
jobs=${CEMRL_JOBS:-$(nproc)}
ticks=${CEMRL_INSTALL_TICKS:-300}

log() { printf '[check_install] %s\n' "$*" >&2; }
fail() { log "FAIL: $*"; exit 1; }

{ [ -d "$ws/build" ] && [ -e "$ws/src/cemrl_ros" ]; } ||
  fail "no built workspace in $ws (run: CEMRL_WS=$ws scripts/cemrl.sh build)"
# The source tree is hidden in a private mount namespace: as root a plain one, else in
# a user namespace of its own (Debian 12 allows them unprivileged by default).
unshare_opts=(--mount --propagation private)
[ "$(id -u)" -eq 0 ] || unshare_opts=(--map-root-user "${unshare_opts[@]}")
unshare "${unshare_opts[@]}" true 2>/dev/null ||
  fail "cannot make a private mount namespace (unshare ${unshare_opts[*]}): run as root"
src=$(readlink -f "$ws/src/cemrl_ros")
ws=$(readlink -f "$ws")

# A fresh install/: `make install` never deletes, so files left by an earlier install
# would hide a file that the install rules no longer install.
log "catkin_make install into $ws/install"
rm -rf "$ws/install"
(cd "$ws" && catkin_make install -j"$jobs" >"$ws/install.log" 2>&1) || {
  tail -n 40 "$ws/install.log" >&2
  fail "catkin_make install failed; full log: $ws/install.log"
}

tmp=$(mktemp -d /tmp/cemrl_check_install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
case "$tmp/" in "$ws"/* | "$src"/*) fail "temporary folder $tmp lies in what is to be hidden" ;; esac
cp -a "$ws/install" "$tmp/install"
# One mount for a folder inside the other (the default .ws/ lies in the clone; a
# workspace may hold its source as src/cemrl_ros): the inner one vanishes with it.
case "$ws/" in
  "$src"/*) hide=("$src") ;;
  *) case "$src/" in "$ws"/*) hide=("$ws") ;; *) hide=("$src" "$ws") ;; esac ;;
esac
log "install space copied to $tmp/install; hiding ${hide[*]}"

# The checks run from a file of their own in the copy's folder: bash reads a script as
# it goes, and this one is about to be hidden.
cat >"$tmp/inner.sh" <<'INNER'
set -euo pipefail
tmp=$1 ticks=$2
shift 2
log() { printf '[check_install] %s\n' "$*" >&2; }
fail() { log "FAIL: $*"; exit 1; }

for dir in "$@"; do
  mount -t tmpfs -o ro,size=16k,mode=0555 cemrl_hidden "$dir" || fail "cannot hide $dir"
  [ -z "$(ls -A "$dir")" ] || fail "$dir still visible after hiding it"
done

prefix=$tmp/install
share=$prefix/share/cemrl_ros
ckpt=$share/weights/cheetah_non_stationary_vel/model.ckpt
export ROS_HOME=$tmp/ros_home ROS_LOG_DIR=$tmp/ros_log
set +u
# shellcheck disable=SC1091
source "$prefix/setup.bash"
set -u

found=$(rospack find cemrl_ros 2>&1) || fail "rospack find cemrl_ros: $found"
[ "$found" = "$share" ] || fail "rospack finds cemrl_ros in '$found', not in the copy ($share)"
for f in package.xml nodelet_plugins.xml launch/cheetah_nonstationary.launch \
         launch/graph.launch bench/graph_bench.launch config/cheetah_non_stationary_vel.yaml \
         models/half_cheetah.xml models/half_cheetah.urdf; do
  [ -f "$share/$f" ] || fail "not installed: share/cemrl_ros/$f"
done
[ -f "$ckpt" ] || fail "not installed: $ckpt"
log "rospack: cemrl_ros in $share"

# Every installed launch file resolves from the copy: each $(find cemrl_ros)/... path,
# include and arg (roslaunch --nodes parses the whole tree, starts nothing).
for f in "$share"/launch/*.launch "$share"/bench/*.launch; do
  args=()
  # The one launch file without a default checkpoint.
  [ "${f##*/}" != graph_bench.launch ] || args=(checkpoint:="$ckpt")
  nodes=$(roslaunch --nodes cemrl_ros "${f##*/}" "${args[@]}" 2>&1) && [ -n "$nodes" ] ||
    fail "installed ${f#"$share"/} does not resolve: $nodes"
done
log "every installed launch file resolves ($(ls "$share"/launch/*.launch "$share"/bench/*.launch | wc -l))"

# An installed tool, on the installed weights (its config names the robot; the model
# file must come from the installed share/).
out=$(rosrun cemrl_ros cemrl_eval --checkpoint "$ckpt" --episodes 1 2>&1) ||
  fail "installed cemrl_eval on $ckpt failed: $(tail -n 5 <<<"$out")"
log "cemrl_eval --episodes 1: $(tail -n 1 <<<"$out")"

# Installed scripts, through their shebang: a python3 first on PATH that is not
# Debian's must not be the one that runs them. plot_encoding.py imports the modules
# installed beside it; plot_bag.py imports rosbag.
mkdir -p "$tmp/decoy"
printf '#!/bin/sh\necho "decoy python3 ran: a shebang goes through PATH" >&2\nexit 97\n' \
  >"$tmp/decoy/python3"
chmod +x "$tmp/decoy/python3"
for script in plot_encoding.py plot_bag.py diagnose_holds.py; do
  out=$(PATH=$tmp/decoy:$PATH rosrun cemrl_ros "$script" --help 2>&1) ||
    fail "installed $script --help: $(tail -n 3 <<<"$out")"
  grep -q '^usage:' <<<"$out" || fail "installed $script --help printed no usage: $out"
done
log "installed scripts answer --help (plot_encoding.py, plot_bag.py, diagnose_holds.py)"

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
launch_pid=
stop_launch() {
  [ -n "$launch_pid" ] || return 0
  kill -INT -- "-$launch_pid" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.2; done
  kill -KILL -- "-$launch_pid" 2>/dev/null || true
  wait "$launch_pid" 2>/dev/null || true
  launch_pid=
}
trap stop_launch EXIT

# One graph, started from the installed launch files, until $ticks beliefs and actions
# arrived (or 90 s): they must come from the installed checkpoint.
run_graph() {
  local name=$1 logf=$tmp/$2.log
  shift 2
  # Line-buffered through stdbuf's environment, which the nodes inherit: a nodelet
  # manager's stdout into a file is block-buffered, and its "loaded checkpoint" line was
  # lost when the launch was stopped.
  setsid stdbuf -oL -eL roslaunch -p "$port" "$@" >"$logf" 2>&1 &
  launch_pid=$!
  local counted rc=0
  counted=$(timeout 90 /usr/bin/python3 "$tmp/count.py" "$ticks" "$launch_pid" \
    2>"$logf.count") || rc=$?
  # Its verdict is its last line (rospy prints "master may not be running yet" before).
  counted=$(tail -n 1 <<<"$counted")
  local state
  state=$(ps -o stat= -p "$launch_pid" 2>/dev/null || true)
  if [ "$rc" -ne 0 ] || [ -z "$state" ] || [ "${state:0:1}" = Z ]; then
    # The errors first: a dying required node buries them under roslaunch's shutdown.
    grep -E 'ERROR|FATAL|died|cannot|refused' "$logf" | head -n 20 >&2 || true
    tail -n 12 "$logf" "$logf.count" >&2
    [ "$rc" -ne 124 ] || counted="timed out after 90 s"
    fail "$name: fewer than $ticks beliefs and actions, or the launch died: $counted"
  fi
  stop_launch
  for node in inference policy; do
    grep -q "$node: loaded checkpoint '$ckpt'" "$logf" || {
      tail -n 30 "$logf" >&2
      fail "$name: $node did not log loading the installed checkpoint $ckpt (log above)"
    }
  done
  ! grep -E 'refused|cannot load|\[FATAL\]|process has died' "$logf" >&2 ||
    fail "$name: errors in the launch log (above)"
  log "$name: $counted, both nodes on the installed checkpoint"
}

# Counts beliefs and actions of a running graph until argv[1] of each arrived; exits
# non-zero on a belief or action of no model (version 0), an empty or a non-finite one,
# and as soon as the launch (pid argv[2]) has gone.
cat >"$tmp/count.py" <<'PY'
import math, os, sys
import rospy
from cemrl_ros.msg import Action, TaskBelief
need, launch = int(sys.argv[1]), int(sys.argv[2])
n = {"belief": 0, "action": 0}
bad = []
versions = set()
def on_belief(m):
    n["belief"] += 1
    versions.add(m.model_version)
    if m.model_version == 0 or not m.z or not all(math.isfinite(v) for v in m.z):
        bad.append("belief of version %d, z %s" % (m.model_version, list(m.z)))
def on_action(m):
    n["action"] += 1
    if m.model_version == 0 or not m.action or not all(math.isfinite(v) for v in m.action):
        bad.append("action of version %d: %s" % (m.model_version, list(m.action)))
rospy.init_node("check_install", anonymous=True)
rospy.Subscriber("/belief", TaskBelief, on_belief, queue_size=1000)
rospy.Subscriber("/action", Action, on_action, queue_size=1000)
def launch_alive():
    # Gone, or a zombie (its parent, the shell, reaps it only after this script).
    try:
        with open("/proc/%d/stat" % launch) as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False
while not rospy.is_shutdown() and min(n.values()) < need and not bad:
    if not launch_alive():
        bad.append("the launch exited")
        break
    rospy.sleep(0.05)
print("beliefs %d, actions %d (model versions %s)%s" % (n["belief"], n["action"], sorted(versions),
      "; bad: " + bad[0] if bad else ""))
sys.exit(1 if bad or min(n.values()) < need else 0)
PY

run_graph "demo (nodes, lockstep)" demo cemrl_ros cheetah_nonstationary.launch mode:=lockstep
run_graph "graph.launch (nodelets, lockstep)" nodelets cemrl_ros graph.launch mode:=lockstep \
  nodelets:=true checkpoint:="$ckpt"
INNER

# A clean environment: nothing of a sourced devel space (ROS_PACKAGE_PATH, PYTHONPATH,
# LD_LIBRARY_PATH, CEMRL_PACKAGE_DIR) may lead back to the source tree.
keep=(PATH=/usr/bin:/bin:/usr/sbin:/sbin HOME="$HOME" ROS_HOSTNAME="$ROS_HOSTNAME")
[ -z "${OPENBLAS_CORETYPE:-}" ] || keep+=(OPENBLAS_CORETYPE="$OPENBLAS_CORETYPE")
env -i "${keep[@]}" unshare "${unshare_opts[@]}" \
  bash "$tmp/inner.sh" "$tmp" "$ticks" "${hide[@]}" ||
  fail "the install space does not work without the source tree (above)"
log "OK: the install space runs with ${hide[*]} hidden"

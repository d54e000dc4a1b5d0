#!/usr/bin/env bash
# The README's commands where nothing is preinstalled: a minimal Debian 12 root
# (debootstrap --variant=minbase bookworm, the starting point of a debian:bookworm
# container) made from this machine's own apt sources, a clone of the repository's
# committed HEAD inside it, the command run there as root in a chroot with CI=true, then
# the root torn down (also on failure or Ctrl-C). As root:
#
#   scripts/minimal_root.sh [test]    scripts/cemrl.sh test (about 25 min on 2 cores)
#   scripts/minimal_root.sh demo      scripts/cemrl.sh build, then scripts/cemrl.sh demo
#                                     for DEMO_SECONDS (60); passes when the demo was still
#                                     running then, printed at least 3 status lines and
#                                     no node died
#   scripts/minimal_root.sh --until packages
#                                     scripts/cemrl.sh packages only: the package install
#                                     and scripts/check_packages.py (a few minutes)
# Options: --repo PATH (the repository to clone, default this one; its HEAD commit, so
# uncommitted changes are not tried), --keep (leave the root, unmounted, for a look).
# Prints one verdict line (date, commit, command, verdict, minutes); a full test or demo
# run also appends it to docs/minimal_root_results.txt of the repository it was started
# from (to copy into the README's test section).
# Environment: CEMRL_ROOT_DIR (where the root is made, default a new folder in /var/tmp),
# CEMRL_JOBS, OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE (passed into the root), DEMO_SECONDS,
# CEMRL_APT_CACHE (a folder of .deb files, e.g. /var/cache/apt/archives: debootstrap and
# apt inside the root take packages from it instead of downloading them again; what
# gets installed is still decided by the root's own apt, so the check is the same).
# Runs when the package list or the scripts change: too slow for every CI run.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
repo=$here
mode="test"
until=""
keep=0
demo_seconds=${DEMO_SECONDS:-60}
usage() { sed -n '2,23p' "$0"; exit "${1:-2}"; }
while [ $# -gt 0 ]; do
  case "$1" in
    test|demo) mode=$1 ;;
    --until) until=${2:?--until needs a stage (packages)}; shift ;;
    --repo) repo=$(cd "${2:?--repo needs a path}" && pwd); shift ;;
    --keep) keep=1 ;;
    -h|--help) usage 0 ;;
    *) echo "minimal_root.sh: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[ -z "$until" ] || [ "$until" = packages ] ||
  { echo "minimal_root.sh: --until knows one stage, packages (got '$until')" >&2; exit 2; }
[[ $demo_seconds =~ ^[1-9][0-9]*$ ]] ||
  { echo "minimal_root.sh: DEMO_SECONDS must be a whole number, got '$demo_seconds'" >&2; exit 2; }

log() { printf '[minimal_root] %s\n' "$*" >&2; }
[ "$(id -u)" -eq 0 ] || { log "run as root (debootstrap, mount and chroot need it)"; exit 1; }
commit=$(git -C "$repo" rev-parse HEAD)
short=$(git -C "$repo" rev-parse --short=7 HEAD)
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  log "note: $repo has uncommitted changes; the root gets the commit $short without them"
fi

# --- apt sources of this machine: one-line .list entries and deb822 .sources files,
# the enabled ones only (sources.list.d/*.list and *.sources; other names apt ignores).
# Prints "URI SUITE COMPONENTS SIGNED_BY" for each Debian bookworm* entry of type deb.
# shellcheck disable=SC2120  # the argument is for trying the parser by hand
host_sources() {
  local etc_apt=${1:-/etc/apt}  # another folder only to try the parsing on samples
  local f
  for f in "$etc_apt"/sources.list "$etc_apt"/sources.list.d/*.list; do
    [ -f "$f" ] || continue
    # deb [opt=val ...] URI SUITE COMPONENT...
    sed -E 's/#.*//' "$f" | awk '
      $1 == "deb" {
        signed = "-"; i = 2
        if ($2 ~ /^\[/) {
          while (i <= NF) {
            if ($i ~ /^\[?signed-by=/) { s = $i; sub(/^\[?signed-by=/, "", s); sub(/\]$/, "", s); signed = s }
            if ($i ~ /\]$/) { i++; break }
            i++
          }
        }
        comps = ""
        for (j = i + 2; j <= NF; j++) comps = comps (comps ? "," : "") $j
        if ($(i + 1) ~ /^bookworm/) print $i, $(i + 1), comps, signed
      }'
  done
  for f in "$etc_apt"/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    # Stanzas separated by blank lines; Enabled: no skips one.
    awk -v RS= '
      {
        types = uris = suites = comps = ""; signed = "-"; enabled = "yes"
        n = split($0, lines, "\n")
        for (k = 1; k <= n; k++) {
          l = lines[k]; if (l ~ /^#/) continue
          key = tolower(l); sub(/:.*/, "", key); val = l; sub(/^[^:]*:[ \t]*/, "", val)
          if (key == "types") types = val
          else if (key == "uris") uris = val
          else if (key == "suites") suites = val
          else if (key == "components") comps = val
          else if (key == "signed-by") signed = val
          else if (key == "enabled") enabled = tolower(val)
        }
        if (enabled == "no" || (" " types " ") !~ / deb /) next
        gsub(/ +/, ",", comps)
        nu = split(uris, u, " "); ns = split(suites, s, " ")
        for (a = 1; a <= nu; a++) for (b = 1; b <= ns; b++)
          if (s[b] ~ /^bookworm/) print u[a], s[b], comps, signed
      }' "$f"
  done
}

mapfile -t sources < <(host_sources)
mirror=""
for s in "${sources[@]}"; do
  read -r uri suite _ _ <<<"$s"
  [ "$suite" = bookworm ] && { mirror=$uri; break; }
done
[ -n "$mirror" ] || { log "no 'deb ... bookworm main' entry in /etc/apt/sources.list{,.d/}"; exit 1; }

if ! command -v debootstrap >/dev/null; then
  log "installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap >/dev/null
fi

root=${CEMRL_ROOT_DIR:-$(mktemp -d /var/tmp/cemrl_minroot.XXXXXX)}
mkdir -p "$root"
start=$SECONDS
apt_cache=${CEMRL_APT_CACHE:-}
[ -z "$apt_cache" ] || [ -d "$apt_cache" ] ||
  { log "CEMRL_APT_CACHE=$apt_cache is not a folder"; exit 2; }

# --- teardown: processes left in the root (a rosmaster), then every mount below it
# (deepest first), then the folder; never removes anything while a mount remains.
mounts_below() { awk -v r="$root" '$2 == r || index($2, r "/") == 1 {print $2}' /proc/mounts | sort -r; }
teardown() {
  local rc=$? p m
  trap - EXIT INT TERM
  for p in /proc/[0-9]*; do
    [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ] && kill -KILL "${p#/proc/}" 2>/dev/null
  done
  for m in $(mounts_below); do
    umount "$m" 2>/dev/null || umount -l "$m" || true
  done
  if [ -n "$(mounts_below)" ]; then
    log "still mounted below $root (not removed): $(mounts_below | tr '\n' ' ')"
  elif [ "$keep" = 1 ]; then
    log "kept $root (unmounted; remove with rm -rf --one-file-system $root)"
  else
    rm -rf --one-file-system "$root"
  fi
  exit "$rc"
}
trap teardown EXIT
trap 'exit 130' INT TERM

log "debootstrap --variant=minbase bookworm $root $mirror"
debootstrap --variant=minbase ${apt_cache:+--cache-dir="$apt_cache"} bookworm "$root" "$mirror" \
  >"$root.debootstrap.log" 2>&1 || {
  tail -n 30 "$root.debootstrap.log"; log "debootstrap failed (log above)"; rm -f "$root.debootstrap.log"; exit 1
}
rm -f "$root.debootstrap.log"

# The same sources inside (Debian's bookworm* entries; a Signed-By keyring the root
# lacks is left out, so apt falls back to its default Debian keyring), and the host's
# apt Acquire settings (proxy, Valid-Until for a snapshot mirror), nothing else.
{
  for s in "${sources[@]}"; do
    read -r uri suite comps signed <<<"$s"
    opt=""
    [ "$signed" != - ] && [ -f "$root$signed" ] && opt="[signed-by=$signed] "
    echo "deb $opt$uri $suite ${comps//,/ }"
  done
} >"$root/etc/apt/sources.list"
rm -f "$root"/etc/apt/sources.list.d/*
for f in /etc/apt/apt.conf.d/*; do
  [ -f "$f" ] && grep -q '^[[:space:]]*Acquire::' "$f" && cp "$f" "$root/etc/apt/apt.conf.d/"
done
cp /etc/resolv.conf "$root/etc/resolv.conf"
cp /etc/hosts "$root/etc/hosts"
# No service may start inside a chroot.
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d"
chmod +x "$root/usr/sbin/policy-rc.d"

# The root is a mount point of its own, as a container's is: a chroot into a plain folder
# cannot change the propagation of its / (unshare --mount --propagation private, which
# scripts/check_install.sh needs, fails there with "Invalid argument").
mount --bind "$root" "$root"
mount -t proc proc "$root/proc"
mount -t sysfs sysfs "$root/sys"
mount --rbind /dev "$root/dev"
mount --make-rslave "$root/dev"
if [ -n "$apt_cache" ]; then
  mount --bind "$apt_cache" "$root/var/cache/apt/archives"
fi

log "cloning $repo at $short into /root/cemrl_ros"
git clone -q --no-hardlinks "$repo" "$root/root/cemrl_ros"
git -C "$root/root/cemrl_ros" checkout -q --detach "$commit"

# A master port of its own: the host's own roscore (11311) may be running.
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
in_root() {
  chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb CI=true \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    DEBIAN_FRONTEND=noninteractive ROS_MASTER_URI="http://localhost:$port" \
    ${CEMRL_JOBS:+CEMRL_JOBS=$CEMRL_JOBS} \
    ${OPENBLAS_CORETYPE:+OPENBLAS_CORETYPE=$OPENBLAS_CORETYPE} \
    ${OPENBLAS_L2_SIZE:+OPENBLAS_L2_SIZE=$OPENBLAS_L2_SIZE} \
    /bin/bash -c "cd /root/cemrl_ros && $1"
}

rc=0 what=$mode verdict=""
if [ "$until" = packages ]; then
  what="packages"
  log "in the root: scripts/cemrl.sh packages (install + scripts/check_packages.py)"
  in_root "scripts/cemrl.sh packages" || rc=$?
elif [ "$mode" = test ]; then
  log "in the root: scripts/cemrl.sh test (CI=true)"
  in_root "scripts/cemrl.sh test" || rc=$?
else
  log "in the root: scripts/cemrl.sh build, then scripts/cemrl.sh demo for $demo_seconds s"
  in_root "scripts/cemrl.sh build" || rc=$?
  if [ "$rc" -eq 0 ]; then
    out=$root/root/demo.log
    in_root "timeout -s INT -k 20 $demo_seconds scripts/cemrl.sh demo" >"$out" 2>&1 || rc=$?
    # The sim's status lines ("episode 1 step  402 | goal velocity ..."), and no node
    # that died on the way.
    lines=$(grep -cE 'episode [0-9]+ step +[0-9]+ \| ' "$out" || true)
    died=$(grep -E 'process has died|\[FATAL\]' "$out" | head -n 3 || true)
    tail -n 5 "$out"
    # 124: still running when the time was up, as a demo should be.
    if [ "$rc" -eq 124 ] && [ "$lines" -ge 3 ] && [ -z "$died" ]; then
      rc=0
    else
      tail -n 40 "$out"
      log "the demo ended by itself (rc $rc), printed $lines status lines (3 needed)" \
          "or lost a node: ${died:-none died}"
      case $rc in 0|124) rc=1 ;; esac
    fi
    verdict=" ($lines status lines in $demo_seconds s)"
  fi
fi

minutes=$(awk -v s=$((SECONDS - start)) 'BEGIN {printf "%.0f", s / 60}')
line="$(date -u +%Y-%m-%d) | $short | \`scripts/cemrl.sh $what\` | $([ "$rc" -eq 0 ] && echo pass || echo "FAIL (rc $rc)")$verdict | $minutes min | debootstrap minbase bookworm, $(nproc) cores"
echo "minimal root: $line"
if [ -z "$until" ]; then
  echo "$line" >>"$here/docs/minimal_root_results.txt"
  log "appended to $here/docs/minimal_root_results.txt; for the README's test section:"
  echo "| $line |"
fi
exit "$rc"

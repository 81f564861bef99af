#!/usr/bin/env bash
# Copies a pickline .deb to a compute module over ssh, installs it, restarts the service and checks
# that it came up (systemd reports it active and its status line is set).
#   board/deploy.sh [--dry-run] [--user USER] [--port PORT] HOST [PACKAGE.deb]
# PACKAGE defaults to the newest build/aarch64/pickline_*_arm64.deb (cpack in the aarch64 build).
# --dry-run prints every command instead of running it.
set -euo pipefail

dry=0 user=root port=22 host="" deb=""
while [ $# -gt 0 ]; do
  case "$1" in
    --dry-run) dry=1 ;;
    --user) user=$2; shift ;;
    --port) port=$2; shift ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "deploy: unknown option $1" >&2; exit 2 ;;
    *) if [ -z "$host" ]; then host=$1; elif [ -z "$deb" ]; then deb=$1; else echo "deploy: too many arguments" >&2; exit 2; fi ;;
  esac
  shift
done
[ -n "$host" ] || { echo "deploy: which host? (board/deploy.sh --help)" >&2; exit 2; }
if [ -z "$deb" ]; then
  deb=$(ls -t "$(dirname "$0")"/../build/aarch64/pickline_*_arm64.deb 2>/dev/null | head -1 || true)
fi
[ -n "$deb" ] && [ -f "$deb" ] || { echo "deploy: no package (build one: cmake --build --preset aarch64 --target package)" >&2; exit 1; }

run() {
  if [ $dry = 1 ]; then printf 'would run: %s\n' "$*"; else "$@"; fi
}
remote="$user@$host"
name=$(basename "$deb")
ssh_opts=(-p "$port" -o BatchMode=yes -o ConnectTimeout=10)

run scp -P "$port" -o BatchMode=yes "$deb" "$remote:/tmp/$name"
run ssh "${ssh_opts[@]}" "$remote" "dpkg -i /tmp/$name && rm -f /tmp/$name"
run ssh "${ssh_opts[@]}" "$remote" "systemctl restart pickline.service"
# Type=notify: `is-active` turns active only after the firmware said READY=1.
run ssh "${ssh_opts[@]}" "$remote" "for i in \$(seq 1 30); do systemctl is-active --quiet pickline.service && exit 0; sleep 1; done; systemctl status --no-pager pickline.service; exit 1"
run ssh "${ssh_opts[@]}" "$remote" "systemctl status --no-pager --lines=5 pickline.service"
[ $dry = 1 ] || echo "deploy: pickline is running on $host"

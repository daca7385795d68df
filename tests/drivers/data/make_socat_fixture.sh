#!/usr/bin/env bash
# Makes a real `socat -v -x` transcript between two ptys, as a person capturing a VAL line by
# hand would (device first, so '>' is device -> host = rx):
#   socat -v -x PTY,link=<dir>/dev,raw,echo=0 PTY,link=<dir>/host,raw,echo=0 2> transcript
# The "device" side writes two robotalk frames and some binary bytes, the "host" side a
# probocom request. Usage: make_socat_fixture.sh OUT_FILE
set -euo pipefail
out=${1:?usage: make_socat_fixture.sh OUT_FILE}
dir=$(mktemp -d)
trap 'kill "$socat_pid" "$cat_dev" "$cat_host" 2>/dev/null || true; rm -rf "$dir"' EXIT
socat -v -x PTY,link="$dir/dev",raw,echo=0 PTY,link="$dir/host",raw,echo=0 2> "$dir/transcript" &
socat_pid=$!
for _ in $(seq 50); do [[ -e $dir/dev && -e $dir/host ]] && break; sleep 0.1; done
cat "$dir/dev" > /dev/null 2>&1 & cat_dev=$!
cat "$dir/host" > /dev/null 2>&1 & cat_host=$!
sleep 0.2
printf 'C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n' > "$dir/dev"; sleep 0.05
printf 'L\r' > "$dir/host"; sleep 0.05
printf 'C 1300.0 -97.9 780.0 -6.4 -90.0 0.0\r\nP 0.0 -90.0 90.0 0.0 0.0 0.0\r\n' > "$dir/dev"; sleep 0.05
printf '\x00\xff"\\\t\x7f' > "$dir/dev"; sleep 0.2
kill "$socat_pid"; wait "$socat_pid" 2>/dev/null || true
cp "$dir/transcript" "$out"

#!/usr/bin/env bash
# Replay.Realtime: gazereplay --realtime (ptys and the gazed binary, on the real clock) over the
# first second of a capture, up to three attempts. The comparison is to 1 deg/s within 40 ms,
# and the machine's scheduling moves gazed's read stamps by milliseconds: at the arm's start
# that is a velocity command apart by 1-4 deg/s now and then (1 run in 3 with two busy loops
# beside it, docs/replay.md "Real time"). A regression fails every attempt; a late read fails
# one. Every attempt's result is printed.
#   realtime.sh GAZEREPLAY GAZED CAPTURE
set -uo pipefail
replay=$1 gazed=$2 capture=$3
for attempt in 1 2 3; do
  echo "attempt $attempt:"
  if "$replay" --realtime --gazed "$gazed" --compare-until 1 "$capture"; then
    exit 0
  fi
done
echo "FAIL: no attempt of three matched" >&2
exit 1

#!/usr/bin/env bash
# Records tests/captures/NAME.gazecap for each NAME of scenarios.txt (or `all`): gazesim-serve
# plays VAL and the motor controller on ptys with the line's flags, gazed runs against it with
# record.path set for the line's seconds, and the capture gets header lines saying how it was
# made (the commands, the date, the commit, the config beside it) and the simulator's ground
# truth of the run. docs/replay.md "Recording".
#
#   tests/captures/record.sh [--build DIR] NAME...|all      (DIR default: build/release)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$root/build/release
if [ "${1:-}" = --build ]; then build=$(cd "$2" && pwd); shift 2; fi
[ $# -gt 0 ] || { echo "usage: $0 [--build DIR] NAME...|all" >&2; exit 2; }
serve=$build/sim/devices/gazesim-serve
gazed=$build/daemon/gazed
for b in "$serve" "$gazed"; do [ -x "$b" ] || { echo "record.sh: $b is missing (build it)" >&2; exit 2; }; done

names=("$@")
if [ "$1" = all ]; then mapfile -t names < <(grep -Ev '^(#|$)' "$here/scenarios.txt" | cut -d'|' -f1 | tr -d ' '); fi

trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; printf '%s' "${s%"${s##*[![:space:]]}"}"; }

for name in "${names[@]}"; do
  line=$(grep -E "^$name +\|" "$here/scenarios.txt") || { echo "record.sh: no scenario '$name' in scenarios.txt" >&2; exit 2; }
  IFS='|' read -r _ cfg flags secs note <<<"$line"
  cfg=$(trim "$cfg"); flags=$(trim "$flags"); secs=$(trim "$secs"); note=$(trim "${note:-}")
  tmp=$(mktemp -d)
  serve_s=$(awk "BEGIN { print $secs + 5 }")
  trap 'rm -rf "$tmp"' EXIT
  serve_cmd=("$serve" --dir "$tmp/dev" --duration "$serve_s" --truth-from 6 --truth-until "$secs" --status-every 0)
  # shellcheck disable=SC2206
  serve_cmd+=($flags)
  "${serve_cmd[@]}" >"$tmp/serve.out" 2>"$tmp/serve.err" &
  spid=$!
  # Its last path line: `motor: PATH`, or `motor.R: PATH` with --motor-lines per-axis.
  for _ in $(seq 100); do grep -Eq '^motor(\.R)?:' "$tmp/serve.out" 2>/dev/null && break; sleep 0.05; done
  grep -Eq '^motor(\.R)?:' "$tmp/serve.out" || { cat "$tmp/serve.err" >&2; echo "record.sh: gazesim-serve did not start" >&2; exit 1; }
  if grep -q '^motor\.T:' "$tmp/serve.out"; then
    motor_args=(--motor-tilt "$tmp/dev/motor.T" --motor-left "$tmp/dev/motor.L" --motor-right "$tmp/dev/motor.R")
    motor_text="--motor-tilt DIR/motor.T --motor-left DIR/motor.L --motor-right DIR/motor.R"
  else
    motor_args=(--motor-device "$tmp/dev/motor")
    motor_text="--motor-device DIR/motor"
  fi
  { cat "$here/$cfg"
    printf 'control:\n  socket: %s/gazed.sock\nrecord:\n  path: %s/raw.gazecap\ncalibration:\n  path: %s/none.yaml\n' "$tmp" "$tmp" "$tmp"
  } >"$tmp/config.yaml"
  gazed_cmd=("$gazed" --config "$tmp/config.yaml" --val-device "$tmp/dev/val" "${motor_args[@]}" --duration "$secs")
  "${gazed_cmd[@]}" 2>"$tmp/gazed.log" || { cat "$tmp/gazed.log" >&2; echo "record.sh: gazed failed" >&2; kill "$spid"; exit 1; }
  kill -TERM "$spid"; wait "$spid" || true
  truth=$(grep '^{' "$tmp/serve.out" | tail -1)
  commit=$(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet HEAD -- daemon control drivers config kinematics sim engine common || echo "+uncommitted")
  out=$here/$name.gazecap
  {
    head -1 "$tmp/raw.gazecap"
    echo "# made: tests/captures/record.sh $name (scenarios.txt), on $(uname -sm)"
    echo "# sim: gazesim-serve --dir DIR --duration $serve_s --truth-from 6 --truth-until $secs --status-every 0 $flags"
    echo "# gazed: gazed --config $cfg+{control.socket,record.path,calibration.path in DIR} --val-device DIR/val $motor_text --duration $secs"
    echo "# config: $cfg"
    echo "# date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "# commit: $commit"
    echo "# truth: $truth"
    [ -z "$note" ] || echo "# note: $note"
    tail -n +2 "$tmp/raw.gazecap"
  } >"$out"
  echo "$out: $(wc -c <"$out") bytes, $(grep -c '^[0-9]' "$out") records; truth $(echo "$truth" | grep -o '"rms_deg":[^,]*')"
  rm -rf "$tmp"; trap - EXIT
done

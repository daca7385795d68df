#!/usr/bin/env bash
# Checks of gazereplay that need more than its exit status (tests/captures/CMakeLists.txt).
#   check.sh deterministic GAZEREPLAY CAPTURE   two replays write the same bytes
#   check.sh altered GAZEREPLAY CAPTURE         a tx velocity changed by +0.5 deg/s after 6 s is a
#                                               mismatch naming it; +0.005 deg/s is not
#   check.sh badline GAZEREPLAY CAPTURE         a broken record line: exit 2 naming file:line
#   check.sh golden GAZEREPLAY CAPTURE          --write-golden is refused (exit 2), the capture unchanged
#   check.sh plot GAZEREPLAY CAPTURE GAZEPLOT   the replay's record (--record) plots: every figure
#                                               a PNG (docs/figures.md)
#   check.sh valonly GAZEREPLAY CAPTURE         the capture without its motor line closes the loop
#                                               in simulation: commands, a record with angles and
#                                               gaze error; nothing compared is exit 1
set -euo pipefail
what=$1 replay=$2 capture=$3 plot=${4:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cfg=$(dirname "$capture")/$(sed -n 's/^# config: //p' "$capture" | head -1)
fail() { echo "FAIL: $*" >&2; exit 1; }

case $what in
deterministic)
  "$replay" "$capture" --output "$tmp/a.gazecap" >/dev/null
  "$replay" "$capture" --output "$tmp/b.gazecap" >/dev/null
  grep -q ' tx ' "$tmp/a.gazecap" || fail "the replay sent nothing"
  cmp "$tmp/a.gazecap" "$tmp/b.gazecap" || fail "two replays of $capture differ"
  echo "two replays identical: $(grep -c ' tx ' "$tmp/a.gazecap") tx records"
  ;;
altered)
  # The first velocity command of the left pan after 6 s (stabilizing), value v: alone in its
  # record or written with others in one (a host that wrote "VT ...\rVL ...\r" at once).
  # (On the shared line `motor`, or on the left pan's own line `motor.L`.)
  line=$(awk '$1 >= 6 && ($2 == "motor" || $2 == "motor.L") && $3 == "tx" && /("|\\r)VL -?[0-9.]+\\r/ { print NR; exit }' "$capture")
  [ -n "$line" ] || fail "no VL command after 6 s in $capture"
  t=$(awk -v n="$line" 'NR == n { print $1 }' "$capture")
  v=$(awk -v n="$line" 'NR == n { match($0, /VL -?[0-9.]+\\r/); print substr($0, RSTART + 3, RLENGTH - 5) }' "$capture")
  for delta in 0.5 0.005; do
    nv=$(awk -v v="$v" -v d="$delta" 'BEGIN { printf "%.3f", v + d }')
    awk -v n="$line" -v v="$v" -v nv="$nv" 'NR == n { i = index($0, "VL " v "\\r"); $0 = substr($0, 1, i + 2) nv substr($0, i + 3 + length(v)) } { print }' "$capture" >"$tmp/altered.gazecap"
    cp "$cfg" "$tmp/"
    grep -q "VL $nv" "$tmp/altered.gazecap" || fail "alteration not written"
    rc=0
    "$replay" "$tmp/altered.gazecap" >"$tmp/out.txt" || rc=$?
    cat "$tmp/out.txt"
    if [ "$delta" = 0.5 ]; then
      [ $rc -eq 1 ] || fail "VL $v -> $nv at $t s: exit $rc, expected 1"
      # The table names the time (to the microsecond), the axis, the capture's value and the replay's.
      grep -Eq "^ +$t +L +$nv +$v " "$tmp/out.txt" || fail "the difference at $t s (L, expected $nv, got $v) is not printed"
    else
      [ $rc -eq 0 ] || fail "VL $v -> $nv (within 0.01 deg/s) at $t s: exit $rc, expected 0"
    fi
  done
  ;;
badline)
  n=$(awk '$1 >= 1 && !/^#/ { print NR; exit }' "$capture")
  awk -v n="$n" 'NR == n { sub(/ "/, "  \"") } { print }' "$capture" >"$tmp/bad.gazecap"
  cp "$cfg" "$tmp/"
  rc=0
  "$replay" "$tmp/bad.gazecap" 2>"$tmp/err.txt" >/dev/null || rc=$?
  cat "$tmp/err.txt"
  [ $rc -eq 2 ] || fail "exit $rc, expected 2"
  grep -q "bad.gazecap:$n:" "$tmp/err.txt" || fail "the error does not name bad.gazecap:$n"
  ;;
plot)
  "$replay" "$capture" --record "$tmp/r.csv" --no-compare >/dev/null
  rows=$(($(wc -l <"$tmp/r.csv") - 1))
  [ "$rows" -gt 100 ] || fail "the record has $rows rows"
  "$plot" "$tmp/r.csv" --all --out-dir "$tmp/figs" >"$tmp/out.txt" 2>"$tmp/err.txt" || { cat "$tmp/err.txt"; fail "gazeplot --all failed"; }
  n=0
  for png in $(cat "$tmp/out.txt"); do
    [ "$(head -c 4 "$png" | od -An -c | tr -d ' ')" = "211PNG" ] || fail "$png is not a PNG"
    n=$((n + 1))
  done
  # Every figure but the one needing several records' truth of a simulator may be left out.
  [ "$n" -ge 17 ] || { cat "$tmp/err.txt"; fail "only $n figures drawn"; }
  echo "$rows rows, $n figures"
  ;;
valonly)
  grep -v ' motor ' "$capture" >"$tmp/val.gazecap"
  cp "$cfg" "$tmp/"
  rc=0
  "$replay" "$tmp/val.gazecap" --record "$tmp/r.csv" >"$tmp/out.txt" || rc=$?
  cat "$tmp/out.txt"
  [ $rc -eq 1 ] || fail "exit $rc, expected 1 (nothing compared)"
  grep -q "nothing compared" "$tmp/out.txt" || fail "no 'nothing compared'"
  sent=$(sed -n 's/.*got \([0-9]*\) (\([0-9]*\) V).*/\2/p' "$tmp/out.txt")
  [ "${sent:-0}" -gt 50 ] || fail "the closed loop sent ${sent:-0} velocity commands"
  # The record has the host's angles and the true gaze error against the capture's motion.
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
           $c["row"] == "sample" && $c["angle_left_deg"] != "" && $c["true_gaze_left_deg"] != "" { n++ }
           END { exit !(n > 100) }' "$tmp/r.csv" || fail "the record lacks angles or the gaze error"
  rc=0
  "$replay" "$tmp/val.gazecap" --no-compare >/dev/null || rc=$?
  [ $rc -eq 0 ] || fail "--no-compare: exit $rc"
  ;;
golden)
  cp "$capture" "$tmp/c.gazecap"
  cp "$cfg" "$tmp/"
  rc=0
  "$replay" "$tmp/c.gazecap" --write-golden 2>"$tmp/err.txt" >/dev/null || rc=$?
  cat "$tmp/err.txt"
  [ $rc -eq 2 ] || fail "--write-golden: exit $rc, expected 2"
  cmp "$capture" "$tmp/c.gazecap" || fail "--write-golden changed the capture"
  ;;
*) echo "usage: $0 deterministic|altered|badline|golden GAZEREPLAY CAPTURE" >&2; exit 2 ;;
esac

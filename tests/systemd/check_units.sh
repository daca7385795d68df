#!/usr/bin/env bash
# Installs a built tree of gazed into a staging folder and checks what systemd will see of it:
#   1. `DESTDIR=<stage> cmake --install <build> --prefix /usr` succeeds and lays out every expected
#      file (programs, units, sysusers.d entry, /etc/gazed/gazed.yaml, docs), each file identical
#      to its source; the installed gazed accepts the installed default config (the unit's
#      ExecStartPre); systemd-sysusers accepts the sysusers.d entry (run against a scratch root).
#   2. `systemd-analyze verify --root=<vroot>` of gazed.service and of gazed@test.service exits 0
#      and prints nothing about either unit. <vroot> is a scratch root holding the installed units
#      unchanged, the installed /usr/bin/gazed, copies of the other absolute programs the units run
#      (/bin/kill) and a copy of the host's /usr/lib/systemd/system (targets the units order
#      against). Lines about host units are printed as notes, never as failures.
#   3. `systemd-analyze security --offline=true --threshold=20 --root=<vroot>` of both units exits
#      0 and its "Overall exposure level" is at most 2.0.
# Usage: check_units.sh BUILD_DIR SOURCE_DIR     (exit 0: every check passed)
set -uo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build_dir=$1
source_dir=$2
max_exposure=2.0
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
ok() { echo "ok:   $*"; }

for tool in cmake systemd-analyze systemd-sysusers; do
  if ! command -v "$tool" >/dev/null; then
    echo "FAIL: $tool not found on PATH (scripts/install-deps installs systemd)"
    exit 1
  fi
done

work=$(mktemp -d "${TMPDIR:-/tmp}/gazed-units.XXXXXX")
trap 'rm -rf "$work"' EXIT
stage=$work/stage
vroot=$work/vroot

# 1. Installation ------------------------------------------------------------------------------
echo "== DESTDIR=$stage cmake --install $build_dir --prefix /usr"
if ! DESTDIR=$stage cmake --install "$build_dir" --prefix /usr >"$work/install.log" 2>&1; then
  cat "$work/install.log"
  echo "FAIL: cmake --install failed: every installed program must be built first (cmake --build on the whole tree)"
  exit 1
fi

expect_same() { # installed-path source-path
  if [[ ! -f $stage$1 ]]; then
    fail "$1 not installed"
  elif ! cmp -s "$stage$1" "$2"; then
    fail "$1 differs from $2"
  else
    ok "$1"
  fi
}
for program in gazed gazectl gazekin gazesim; do
  if [[ -x $stage/usr/bin/$program ]]; then ok "/usr/bin/$program"; else fail "/usr/bin/$program not installed or not executable"; fi
done
expect_same /usr/lib/systemd/system/gazed.service "$source_dir/systemd/gazed.service"
expect_same /usr/lib/systemd/system/gazed@.service "$source_dir/systemd/gazed@.service"
expect_same /usr/lib/sysusers.d/gazed.conf "$source_dir/systemd/gazed.sysusers.conf"
expect_same /etc/gazed/gazed.yaml "$source_dir/config/gazed.yaml"
expect_same /usr/share/doc/gazed/README.md "$source_dir/README.md"
for page in "$source_dir"/docs/*.md; do
  expect_same "/usr/share/doc/gazed/$(basename "$page")" "$page"
done
if [[ -e $stage/usr/etc ]]; then fail "/usr/etc exists: the configuration must go to /etc for prefix /usr"; fi

echo "== $stage/usr/bin/gazed --check-config $stage/etc/gazed/gazed.yaml"
if "$stage/usr/bin/gazed" --check-config "$stage/etc/gazed/gazed.yaml" >"$work/check.log" 2>&1; then
  ok "the installed default configuration passes the unit's ExecStartPre check"
else
  cat "$work/check.log"
  fail "gazed --check-config rejects the installed default configuration"
fi

echo "== systemd-sysusers --root=<scratch> $stage/usr/lib/sysusers.d/gazed.conf"
mkdir -p "$work/users/etc"
if systemd-sysusers --root="$work/users" "$stage/usr/lib/sysusers.d/gazed.conf" >"$work/sysusers.log" 2>&1 &&
  grep -q '^gazed:' "$work/users/etc/passwd" && grep -Eq '^dialout:.*[:,]gazed(,|$)' "$work/users/etc/group"; then
  ok "sysusers.d entry creates user gazed, member of dialout"
else
  cat "$work/sysusers.log"
  fail "systemd-sysusers did not create user gazed in group dialout from gazed.conf"
fi

# 2. systemd-analyze verify --------------------------------------------------------------------
mkdir -p "$vroot/usr/bin" "$vroot/usr/lib/systemd" "$vroot/etc/gazed"
ln -s usr/lib "$vroot/lib"
ln -s usr/bin "$vroot/bin"
cp -a /usr/lib/systemd/system "$vroot/usr/lib/systemd/"
cp "$stage"/usr/lib/systemd/system/gazed*.service "$vroot/usr/lib/systemd/system/"
cp "$stage/usr/bin/gazed" "$vroot/usr/bin/gazed"
cp "$stage/etc/gazed/gazed.yaml" "$vroot/etc/gazed/gazed.yaml"
# Every other absolute program a unit runs comes from the host, at the same path.
for program in $(sed -nE 's/^Exec[A-Za-z]*=[-@:+!]*(\/[^ ]+).*/\1/p' "$stage"/usr/lib/systemd/system/gazed*.service | sort -u); do
  if [[ $program == /usr/bin/gazed ]]; then continue; fi
  if [[ -x $program ]]; then
    [[ -e $vroot$program ]] || cp "$program" "$vroot$program"
  else
    fail "the units run $program, which this host does not have"
  fi
done

for unit in gazed.service gazed@test.service; do
  echo "== systemd-analyze verify --root=<vroot> $unit"
  systemd-analyze verify --root="$vroot" "$unit" >"$work/verify.log" 2>&1
  rc=$?
  unit_lines=$(grep -i 'gazed' "$work/verify.log")
  other_lines=$(grep -vi 'gazed' "$work/verify.log")
  if [[ -n $other_lines ]]; then
    echo "note: lines about host units (not checked):"
    sed 's/^/      /' <<<"$other_lines"
  fi
  if [[ $rc -ne 0 ]]; then
    cat "$work/verify.log"
    fail "systemd-analyze verify $unit exited $rc"
  elif [[ -n $unit_lines ]]; then
    sed 's/^/      /' <<<"$unit_lines"
    fail "systemd-analyze verify $unit printed the warnings above about the unit"
  else
    ok "verify $unit: exit 0, no warnings"
  fi
done

# 3. systemd-analyze security ------------------------------------------------------------------
for unit in gazed.service gazed@test.service; do
  echo "== systemd-analyze security --offline=true --threshold=20 --root=<vroot> $unit"
  systemd-analyze security --offline=true --threshold=20 --root="$vroot" "$unit" >"$work/security.log" 2>&1
  rc=$?
  exposure=$(sed -nE "s/.*Overall exposure level for ${unit}: ([0-9]+\.[0-9]+).*/\1/p" "$work/security.log")
  if [[ -z $exposure ]]; then
    cat "$work/security.log"
    fail "no 'Overall exposure level for $unit' line in the output of systemd-analyze security"
    continue
  fi
  grep '✗' "$work/security.log" | sed -E 's/ {2,}/  /g; s/^/      /'
  if [[ $rc -ne 0 ]]; then
    fail "$unit: exposure $exposure, systemd-analyze security exited $rc (threshold 20 = $max_exposure)"
  elif ! awk -v e="$exposure" -v m="$max_exposure" 'BEGIN { exit !(e <= m) }'; then
    fail "$unit: exposure $exposure exceeds $max_exposure"
  else
    ok "$unit: overall exposure $exposure (at most $max_exposure)"
  fi
done

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"

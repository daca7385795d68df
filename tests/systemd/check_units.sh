#!/usr/bin/env bash
# Installs a built tree of gazed into a staging folder and checks what systemd will see of it:
#   1. `DESTDIR=<stage> cmake --install <build> --prefix /usr` succeeds and lays out every expected
#      file (programs, units, sysusers.d entry, /etc/gazed/gazed.yaml, docs), each file identical
#      to its source; the installed gazed accepts the installed default config (the unit's
#      ExecStartPre); systemd-sysusers accepts the sysusers.d entry (run against a scratch root).
#   2. `systemd-analyze verify --root=<stage>` of gazed.service and of gazed@test.service exits 0
#      and prints nothing about either unit. The staging tree gets copies of the other absolute
#      programs the units run (/bin/kill) and of the host's /usr/lib/systemd/system (targets the
#      units order against): units_lib.sh prepare_root. Lines about host units are notes only.
#   3. `systemd-analyze security --offline=true --threshold=20 --root=<stage>` of both units exits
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
# shellcheck source=units_lib.sh
source "$(dirname "$0")/units_lib.sh"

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
expect_same /usr/lib/tmpfiles.d/gazed.conf "$source_dir/systemd/gazed.tmpfiles.conf"
expect_same /etc/gazed/gazed.yaml "$source_dir/config/gazed.yaml"
expect_same /usr/share/doc/gazed/README.md "$source_dir/README.md"
for page in "$source_dir"/docs/*.md; do
  expect_same "/usr/share/doc/gazed/$(basename "$page")" "$page"
done
if [[ -e $stage/usr/etc ]]; then fail "/usr/etc exists: the configuration must go to /etc for prefix /usr"; fi

config_accepted "$stage"

echo "== systemd-sysusers --root=<scratch> $stage/usr/lib/sysusers.d/gazed.conf"
sysusers_creates_gazed "$stage/usr/lib/sysusers.d/gazed.conf"

# 2. and 3. systemd-analyze verify and security on the staged tree ------------------------------
prepare_root "$stage"
verify_units "$stage" gazed.service gazed@test.service
security_units "$stage" "$max_exposure" gazed.service gazed@test.service

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"

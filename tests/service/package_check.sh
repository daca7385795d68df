#!/usr/bin/env bash
# Builds the Debian package from a built tree (cpack -G DEB) and checks it as an operator's
# machine would see it (docs/install.md):
#   1. dpkg-deb --info and --contents (printed); the control archive has the maintainer
#      scripts, executable, and conffiles naming /etc/gazed/gazed.yaml; no maintainer script
#      starts, enables or restarts a unit unconditionally (only try-restart, which restarts what
#      was running); postinst runs systemd-sysusers and daemon-reload.
#   2. lintian reports no error.
#   3. The package extracted into a scratch root (dpkg-deb -x): every file the units name is
#      there (Exec programs, the config file, Documentation= man pages and files, the sysusers.d
#      and tmpfiles.d entries); systemd-sysusers and systemd-tmpfiles accept them on a scratch
#      root; `systemd-analyze verify --root` passes on the installed units and `security` gives
#      an exposure of at most 2.0; the man pages agree with the installed programs' --help.
# Usage: package_check.sh BUILD_DIR SOURCE_DIR          (every installed program built first)
set -uo pipefail
if [[ $# -ne 2 ]]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR" >&2
  exit 2
fi
build_dir=$(cd "$1" && pwd)
source_dir=$(cd "$2" && pwd)
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok:   $*"; }
for tool in cpack dpkg-deb lintian systemd-analyze systemd-sysusers systemd-tmpfiles man; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (scripts/install-deps installs it)"; exit 1; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/gazed-deb.XXXXXX")
trap 'rm -rf "$work"' EXIT
# shellcheck source=../systemd/units_lib.sh
source "$source_dir/tests/systemd/units_lib.sh"

echo "== cpack -G DEB -B $work/out (in $build_dir)"
if ! (cd "$build_dir" && cpack -G DEB -B "$work/out") >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log"
  echo "FAIL: cpack failed: build every installed program and the man pages first"
  exit 1
fi
deb=$(ls "$work"/out/gazed_*.deb 2>/dev/null | head -1)
[[ -n $deb ]] || { cat "$work/cpack.log"; echo "FAIL: no gazed_*.deb made"; exit 1; }
ok "built $(basename "$deb")"

# 1. The package's metadata -------------------------------------------------------------------
echo "== dpkg-deb --info $(basename "$deb")"
dpkg-deb --info "$deb"
echo "== dpkg-deb --contents $(basename "$deb")"
dpkg-deb --contents "$deb"
dpkg-deb -e "$deb" "$work/control"
for script in postinst prerm postrm; do
  if [[ -x $work/control/$script ]]; then ok "$script is there and executable"; else fail "$script missing or not executable"; fi
done
if [[ "$(cat "$work/control/conffiles" 2>/dev/null)" == "/etc/gazed/gazed.yaml" ]]; then
  ok "conffiles: /etc/gazed/gazed.yaml"
else
  fail "conffiles does not list exactly /etc/gazed/gazed.yaml: $(cat "$work/control/conffiles" 2>/dev/null)"
fi
if grep -nE 'systemctl[^#]*\b(start|restart|enable|reload-or-restart)\b' "$work"/control/{postinst,prerm,postrm} | grep -v try-restart; then
  fail "a maintainer script starts, enables or restarts a unit (only try-restart is allowed)"
else
  ok "no maintainer script starts or enables a unit; upgrades use try-restart"
fi
grep -q 'systemd-sysusers gazed.conf' "$work/control/postinst" && grep -q 'daemon-reload' "$work/control/postinst" &&
  grep -q 'daemon-reload' "$work/control/postrm" && ok "postinst creates the user and reloads systemd; postrm reloads" ||
  fail "postinst must run systemd-sysusers and daemon-reload, postrm daemon-reload"

# 2. lintian ----------------------------------------------------------------------------------
echo "== lintian $(basename "$deb")"
lintian --fail-on error "$deb" 2>&1 | grep -v 'running with root privileges' | tee "$work/lintian.log"
lintian_rc=${PIPESTATUS[0]}
if [[ $lintian_rc -eq 0 ]] && ! grep -q '^E:' "$work/lintian.log"; then
  ok "lintian: no errors ($(grep -c '^W:' "$work/lintian.log") warnings)"
else
  fail "lintian reports errors (exit $lintian_rc)"
fi

# 3. Installed into a scratch root ------------------------------------------------------------
root=$work/root
dpkg-deb -x "$deb" "$root"
units=("$root"/usr/lib/systemd/system/gazed.service "$root"/usr/lib/systemd/system/gazed@.service)
for unit in "${units[@]}"; do [[ -f $unit ]] || fail "${unit#"$root"} not in the package"; done
# Every absolute path the units name (programs, files), %i instances aside.
for path in $(grep -hoE '(^|[ =])/(usr|etc|bin|lib)[^ ]*' "${units[@]}" | sed -E 's/^[ =]//' | grep -v '%' | sort -u); do
  if [[ -e $root$path ]]; then
    ok "named by the units: $path"
  elif owner=$(dpkg -S "$path" 2>/dev/null | cut -d: -f1 | head -1) && [[ -n $owner ]] &&
    dpkg-deb -f "$deb" Depends | tr ',' '\n' | awk '{print $1}' | grep -qx "$owner"; then
    ok "named by the units: $path, from $owner (a dependency of the package)"
  else
    fail "the units name $path, neither in the package nor in a package it depends on"
  fi
done
for doc in $(grep -h '^Documentation=' "${units[@]}" | sed 's/^Documentation=//' | tr ' ' '\n' | sort -u); do
  case $doc in
    man:*) name=${doc#man:}; section=${name##*(}; section=${section%)}; name=${name%(*}
      path=/usr/share/man/man$section/$name.$section.gz ;;
    file://*) path=${doc#file://} ;;
    *) fail "Documentation=$doc: neither man: nor file://"; continue ;;
  esac
  if [[ -f $root$path ]]; then ok "Documentation=$doc: $path"; else fail "Documentation=$doc: $path not in the package"; fi
done
sysusers_creates_gazed "$root/usr/lib/sysusers.d/gazed.conf"
cp -a "$work/users/etc" "$root/" 2>/dev/null
if systemd-tmpfiles --root="$root" --create "$root/usr/lib/tmpfiles.d/gazed.conf" >"$work/tmpfiles.log" 2>&1 &&
  [[ -d $root/run/gazed && -d $root/var/lib/gazed ]]; then
  ok "tmpfiles.d entry makes /run/gazed and /var/lib/gazed"
else
  cat "$work/tmpfiles.log"
  fail "systemd-tmpfiles --create gazed.conf failed on the scratch root"
fi
config_accepted "$root"
prepare_root "$root"
verify_units "$root" gazed.service gazed@arm.service
security_units "$root" 2.0 gazed.service gazed@arm.service
echo "== man pages of the package against its programs"
if bash "$source_dir/tests/service/man_pages.sh" "$root/usr/share/man" "$root/usr/bin" "$root/usr/share/doc/gazed"; then
  ok "man pages agree with --help"
else
  fail "man pages and --help disagree (above)"
fi

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"

# Functions shared by check_units.sh (a `cmake --install` staging tree) and
# tests/service/package_check.sh (the extracted .deb): what systemd will see of gazed's units
# in a root laid out as the real one. The caller defines fail() and ok() and sets $work.

# prepare_root ROOT: makes ROOT a tree `systemd-analyze --root` can load gazed's units from:
# /lib and /bin as on a merged-/usr system, a copy of the host's unit folder (the targets the
# units order against; gazed's own units are never overwritten), and the host's copy of every
# other absolute program a unit runs (/bin/kill), at the same path.
prepare_root() {
  local root=$1 program
  mkdir -p "$root/usr/lib/systemd/system" "$root/usr/bin"
  [[ -e $root/lib ]] || ln -s usr/lib "$root/lib"
  [[ -e $root/bin ]] || ln -s usr/bin "$root/bin"
  cp -an /usr/lib/systemd/system/. "$root/usr/lib/systemd/system/"
  for program in $(sed -nE 's/^Exec[A-Za-z]*=[-@:+!]*(\/[^ ]+).*/\1/p' "$root"/usr/lib/systemd/system/gazed*.service | sort -u); do
    [[ -e $root$program ]] && continue
    if [[ -x $program ]]; then
      cp "$program" "$root$program"
    else
      fail "the units run $program, which this host does not have"
    fi
  done
}

# verify_units ROOT UNIT...: `systemd-analyze verify --root=ROOT` exits 0 and prints nothing
# about gazed's units (lines about host units are printed as notes).
verify_units() {
  local root=$1 unit rc unit_lines other_lines
  shift
  for unit in "$@"; do
    echo "== systemd-analyze verify --root=$root $unit"
    # Documentation=man:...: verify runs man(1), which finds the pages of ROOT through MANPATH.
    MANPATH=$root/usr/share/man systemd-analyze verify --root="$root" "$unit" >"$work/verify.log" 2>&1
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
}

# security_units ROOT MAX UNIT...: `systemd-analyze security --offline=true --threshold=...`
# exits 0 and the overall exposure is at most MAX (0-10 scale; the threshold is 10 x MAX).
security_units() {
  local root=$1 max=$2 unit rc exposure threshold
  shift 2
  threshold=$(awk -v m="$max" 'BEGIN { printf "%d", m * 10 }')
  for unit in "$@"; do
    echo "== systemd-analyze security --offline=true --threshold=$threshold --root=$root $unit"
    systemd-analyze security --offline=true --threshold="$threshold" --root="$root" "$unit" >"$work/security.log" 2>&1
    rc=$?
    exposure=$(sed -nE "s/.*Overall exposure level for ${unit}: ([0-9]+\.[0-9]+).*/\1/p" "$work/security.log")
    if [[ -z $exposure ]]; then
      cat "$work/security.log"
      fail "no 'Overall exposure level for $unit' line in the output of systemd-analyze security"
      continue
    fi
    grep '✗' "$work/security.log" | sed -E 's/ {2,}/  /g; s/^/      /'
    if [[ $rc -ne 0 ]]; then
      fail "$unit: exposure $exposure, systemd-analyze security exited $rc (threshold $threshold = $max)"
    elif ! awk -v e="$exposure" -v m="$max" 'BEGIN { exit !(e <= m) }'; then
      fail "$unit: exposure $exposure exceeds $max"
    else
      ok "$unit: overall exposure $exposure (at most $max)"
    fi
  done
}

# sysusers_creates_gazed CONF: systemd-sysusers, run on a scratch root, makes user gazed, a
# member of dialout, from CONF (as the package's postinst does on the real root).
sysusers_creates_gazed() {
  local conf=$1 users=$work/users
  mkdir -p "$users/etc"
  if systemd-sysusers --root="$users" "$conf" >"$work/sysusers.log" 2>&1 &&
    grep -q '^gazed:' "$users/etc/passwd" && grep -Eq '^dialout:.*[:,]gazed(,|$)' "$users/etc/group"; then
    ok "sysusers.d entry creates user gazed, member of dialout"
  else
    cat "$work/sysusers.log"
    fail "systemd-sysusers did not create user gazed in group dialout from $conf"
  fi
}

# config_accepted ROOT: the gazed in ROOT accepts ROOT's /etc/gazed/gazed.yaml, as the units'
# ExecStartPre=gazed --check-config checks it before every start.
config_accepted() {
  local root=$1
  echo "== $root/usr/bin/gazed --check-config $root/etc/gazed/gazed.yaml"
  if "$root/usr/bin/gazed" --check-config "$root/etc/gazed/gazed.yaml" >"$work/check.log" 2>&1; then
    ok "the installed default configuration passes the unit's ExecStartPre check"
  else
    cat "$work/check.log"
    fail "gazed --check-config rejects the installed default configuration"
  fi
}

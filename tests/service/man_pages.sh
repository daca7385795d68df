#!/usr/bin/env bash
# The man pages against what they document, read independently of man/gen_man.py:
#   - for each program, the options its --help lists (and each subcommand's --help: the
#     "Subcommands:" of --help, and `gazesim serve`) are exactly those the rendered man page's
#     OPTIONS and COMMANDS list, with as many occurrences (-h,--help once per command);
#   - gazed.yaml(5) has exactly the keys of docs/config.md's parameter table;
#   - every page renders with `man --warnings` and no warning.
# Usage: man_pages.sh MAN_DIR BIN_DIR DOCS_DIR
#   MAN_DIR holds man1/ man5/ man8/ (an installed tree) or the pages themselves (the build's man/).
set -uo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: $0 MAN_DIR BIN_DIR DOCS_DIR" >&2
  exit 2
fi
man_dir=$1 bin_dir=$2 docs_dir=$3
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok:   $*"; }

page_of() { # NAME SECTION -> the page's path
  if [[ -f $man_dir/man$2/$1.$2.gz ]]; then echo "$man_dir/man$2/$1.$2.gz"; else echo "$man_dir/$1.$2.gz"; fi
}
render() { MANWIDTH=100 LC_ALL=C.UTF-8 man -l "$1" 2>/dev/null | col -b; }

# Option names, one per line, of an entry list: the first field of each line that starts
# (after its indentation) with '-', split at commas ("-h,--help" gives -h and --help).
names_of_help() { grep -E '^  -' | awk '{print $1}' | tr ',' '\n' | grep -E '^-'; }
names_of_man() { grep -E '^       -' | awk '{print $1}' | tr ',' '\n' | grep -E '^-'; }

check_program() { # NAME SECTION [EXTRA_COMMAND...]
  local name=$1 section=$2 page bin help_names man_names sub
  shift 2
  page=$(page_of "$name" "$section")
  bin=$bin_dir/$name
  [[ -f $page ]] || { fail "$name($section): no page at $page"; return; }
  [[ -x $bin ]] || { fail "$name: no program at $bin"; return; }
  help_names=$("$bin" --help | names_of_help)
  for sub in $("$bin" --help | sed -n '/^Subcommands:/,/^$/p' | grep -E '^  [a-z]' | awk '{print $1}') "$@"; do
    help_names+=$'\n'$("$bin" "$sub" --help | names_of_help)
  done
  man_names=$(render "$page" | sed -n '/^OPTIONS/,/^[A-Z][A-Z ]*$/{/^OPTIONS/b;p};/^COMMANDS/,/^[A-Z][A-Z ]*$/{/^COMMANDS/b;p}' | names_of_man)
  if diff <(sort <<<"$help_names") <(sort <<<"$man_names") >"$TMPDIR_/diff" 2>&1; then
    ok "$name($section): the $(wc -l <<<"$help_names") option entries of --help are the page's"
  else
    sed 's/^/      /' "$TMPDIR_/diff"
    fail "$name($section) and $name --help disagree on the options (< --help, > man page)"
  fi
}

TMPDIR_=$(mktemp -d)
trap 'rm -rf "$TMPDIR_"' EXIT

check_program gazed 8
check_program gazectl 1
check_program gazesim 1 serve
check_program gazereplay 1
check_program gazekin 1

# gazed.yaml(5) against docs/config.md's table (| key | type | default | ...).
page=$(page_of gazed.yaml 5)
doc_keys=$(sed -n '/^| key | type | default/,/^$/p' "$docs_dir/config.md" | sed -nE 's/^\| `([a-z0-9_.]+)` \|.*/\1/p' | sort)
man_keys=$(render "$page" | sed -n '/^KEYS/,/^EXAMPLE/p' | sed -nE 's/^       ([a-z0-9_]+\.[a-z0-9_.]+) \(.*/\1/p' | sort)
if [[ -z $doc_keys ]]; then
  fail "no keys read from $docs_dir/config.md"
elif diff <(echo "$doc_keys") <(echo "$man_keys") >"$TMPDIR_/diff"; then
  ok "gazed.yaml(5): the $(wc -l <<<"$doc_keys") keys of docs/config.md"
else
  sed 's/^/      /' "$TMPDIR_/diff"
  fail "gazed.yaml(5) and docs/config.md disagree on the keys (< config.md, > man page)"
fi

# Rendering warnings (what lintian's groff-message check looks at).
for spec in gazed:8 gazectl:1 gazesim:1 gazereplay:1 gazekin:1 gazed.yaml:5; do
  page=$(page_of "${spec%:*}" "${spec#*:}")
  warnings=$(LC_ALL=C.UTF-8 MANROFFSEQ='' MANWIDTH=80 man --warnings -E UTF-8 -l -Tutf8 -Z "$page" 2>&1 >/dev/null)
  if [[ -n $warnings ]]; then
    sed 's/^/      /' <<<"$warnings"
    fail "$spec renders with warnings"
  else
    ok "$spec renders without warnings"
  fi
done

if [[ $failures -ne 0 ]]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"

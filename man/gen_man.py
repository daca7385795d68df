#!/usr/bin/env python3
"""Writes a man page from its template and the program's own --help (CLI11), so the page's
OPTIONS and COMMANDS cannot go stale: they are made from the same option definitions the
program parses with. Used by man/CMakeLists.txt at build time; tests/service/man_pages.sh
checks the result against --help independently.

  gen_man.py --template T --output O [--program BIN [--command SUB]...] [--insert KEY=BIN]...
             [--replace OLD=NEW]... [--date YYYY-MM-DD] [--version V]

Template placeholders: @OPTIONS@ (the program's options and positionals), @COMMANDS@ (each
subcommand's one-line summary and its own options), @VERSION@, @DATE@, and @KEY@ for each
--insert (the output of BIN, inserted as roff)."""

import argparse
import gzip
import re
import subprocess
import sys

ENTRY = re.compile(r"^  (\S.*?)(?:\s{2,}(\S.*))?$")


def roff(text):
    text = text.replace("\\", "\\e").replace("-", "\\-")
    return "\\&" + text if text[:1] in (".", "'") else text


def parse_help(text):
    """{'Options': [(names, description)], 'Positionals': [...], 'Subcommands': [...]}."""
    sections, current, last = {}, None, None
    for line in text.splitlines():
        if re.match(r"^[A-Z][a-z]+:$", line):
            current = line[:-1]
            sections[current] = []
            continue
        if current is None or not line.strip():
            continue
        if line.startswith(" " * 10) and last is not None:  # a description on its own line
            names, desc = last
            last = (names, (desc + " " if desc else "") + line.strip())
            sections[current][-1] = last
            continue
        m = ENTRY.match(line)
        if m:
            last = (m.group(1).strip(), (m.group(2) or "").strip())
            sections[current].append(last)
    return sections


def run_help(program, *args):
    out = subprocess.run([program, *args, "--help"], capture_output=True, text=True, check=False)
    if out.returncode != 0:
        sys.exit(f"gen_man.py: {program} {' '.join(args)} --help exited {out.returncode}: {out.stderr}")
    return out.stdout


def entries(items, replace):
    out = []
    for names, desc in items:
        for old, new in replace:
            names, desc = names.replace(old, new), desc.replace(old, new)
        # "--config TEXT Excludes: --x": the option and its argument in bold/italic, the rest as text.
        head, _, rest = names.partition(" ")
        out.append(".TP\n\\fB" + roff(head) + "\\fR" + (" \\fI" + roff(rest) + "\\fR" if rest else ""))
        out.append(roff(desc) if desc else "(no description)")
    return "\n".join(out)


def options_block(help_text, replace):
    s = parse_help(help_text)
    parts = []
    if s.get("Positionals"):
        parts.append(entries(s["Positionals"], replace))
    if s.get("Options"):
        parts.append(entries(s["Options"], replace))
    return "\n".join(parts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--template", required=True)
    ap.add_argument("--output", required=True)
    ap.add_argument("--program")
    ap.add_argument("--command", action="append", default=[], help="a subcommand not listed by --help")
    ap.add_argument("--insert", action="append", default=[])
    ap.add_argument("--replace", action="append", default=[])
    ap.add_argument("--date", default="")
    ap.add_argument("--version", default="")
    a = ap.parse_args()
    replace = [tuple(r.split("=", 1)) for r in a.replace]
    page = open(a.template, encoding="utf-8").read()
    if a.program:
        main_help = run_help(a.program)
        page = page.replace("@OPTIONS@", options_block(main_help, replace))
        commands = [(n.split()[0], d) for n, d in parse_help(main_help).get("Subcommands", [])]
        commands += [(c, "") for c in a.command]
        blocks = []
        for name, summary in commands:
            sub = run_help(a.program, name)
            if not summary:  # a command dispatched by hand prints its summary first
                summary = sub.splitlines()[0].split(": ", 1)[-1] if sub else ""
            blocks.append(".SS " + roff(name) + "\n" + roff(summary) + "\n" + options_block(sub, replace))
        page = page.replace("@COMMANDS@", "\n".join(blocks))
    for ins in a.insert:
        key, program = ins.split("=", 1)
        text = subprocess.run([program], capture_output=True, text=True, check=True).stdout
        page = page.replace("@" + key + "@", text.rstrip("\n"))
    page = page.replace("@VERSION@", a.version).replace("@DATE@", a.date)
    left = re.findall(r"@[A-Z]+@", page)
    if left:
        sys.exit(f"gen_man.py: {a.template}: placeholders left: {left}")
    data = page.encode("utf-8")
    if a.output.endswith(".gz"):  # Debian policy 12.3: gzip -9n (no name, no time stamp)
        with open(a.output, "wb") as f, gzip.GzipFile(filename="", mode="wb", compresslevel=9, fileobj=f, mtime=0) as g:
            g.write(data)
    else:
        open(a.output, "wb").write(data)


if __name__ == "__main__":
    main()

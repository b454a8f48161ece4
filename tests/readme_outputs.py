#!/usr/bin/env python3
"""The README's printed tables are what their commands print.

A table in README.md preceded by a line
    <!-- printed by: build/<program> <arguments> -->
must equal, line for line, the table lines (those starting with '|') the
command prints, build/ standing for the build folder given here. Where the
whole command is too slow for CI the marker reads
    <!-- printed by: build/<program> <arguments>; checked with: <more arguments> -->
and the command run with the extra arguments (a subset of its rows: fewer
scenes, say) must print the README's header and, for each row it prints,
the README's row that starts with the same cell, byte for byte; its summary
rows ("mean"), which depend on every row, are not compared. A number typed
by hand, or left over from an older rule, fails the test.

    readme_outputs.py <README.md> <build folder>
"""
import re
import shlex
import subprocess
import sys

MARKER = re.compile(r"^<!-- printed by: (.+?)(?:; checked with: (.+))? -->$")
SUMMARY_ROWS = {"mean"}


def marked_tables(readme):
    """(command, extra arguments or None, table lines) per marked table."""
    lines = readme.splitlines()
    found = []
    for i, line in enumerate(lines):
        m = MARKER.match(line.strip())
        if not m:
            continue
        table = []
        for following in lines[i + 1:]:
            if not following.startswith("|"):
                break
            table.append(following.rstrip())
        found.append((m.group(1), m.group(2), table))
    return found


def first_cell(row):
    return row.strip("|").split("|")[0].strip()


def check(command, extra, expected, build):
    """'' when the README's table agrees with what the command prints, else why not."""
    args = shlex.split(command) + (shlex.split(extra) if extra else [])
    if not args[0].startswith("build/"):
        return "the program must be under build/"
    if not expected:
        return "no table follows the marker"
    args[0] = build + "/" + args[0][len("build/"):]
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        return f"exited {run.returncode}:\n{run.stderr}"
    printed = [line.rstrip() for line in run.stdout.splitlines() if line.startswith("|")]
    if extra is None:
        if printed != expected:
            return "the README's table is not what it prints. It prints:\n" + "\n".join(printed) + \
                   "\nThe README has:\n" + "\n".join(expected)
        return ""
    if printed[:2] != expected[:2]:
        return "the header differs. It prints:\n" + "\n".join(printed[:2]) + "\nThe README has:\n" + \
               "\n".join(expected[:2])
    rows = {first_cell(r): r for r in expected[2:]}
    compared = 0
    for row in printed[2:]:
        name = first_cell(row)
        if name in SUMMARY_ROWS:
            continue
        if rows.get(name) != row:
            return f"row '{name}' differs. It prints:\n{row}\nThe README has:\n{rows.get(name, '(no such row)')}"
        compared += 1
    if compared == 0:
        return "the check printed no row to compare"
    return ""


def main():
    readme_path, build = sys.argv[1], sys.argv[2]
    with open(readme_path, encoding="utf-8") as f:
        marked = marked_tables(f.read())
    if not marked:
        print(f"FAIL: {readme_path} has no '<!-- printed by: ... -->' table")
        return 1
    failures = 0
    for command, extra, expected in marked:
        what = command + (f" {extra}" if extra else "")
        problem = check(command, extra, expected, build)
        if problem:
            print(f"FAIL: '{what}': {problem}")
            failures += 1
        else:
            print(f"ok: '{what}' prints the README's rows")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

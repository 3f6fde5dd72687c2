#!/usr/bin/env python3
"""tidy.py: clang-tidy (the checks of .clang-tidy) on the host code, against a baseline.

Usage: tidy.py --build BUILD [-j N] [--baseline FILE] [--update-baseline] [--files REGEX]

Runs clang-tidy on every translation unit of BUILD/compile_commands.json under host-sim/, tools/,
hal/ and firmware/ (the firmware as the host build compiles it; tests/ are not checked), headers
of those folders included. A finding is `file<TAB>check<TAB>message` (no line numbers, so moving
code does not make it new); the baseline (tools/tidy/baseline.txt) lists the findings accepted
today, each as often as it occurs. Exit 0: no finding beyond the baseline; 1: new findings (each
printed with its line) or a file clang-tidy could not compile; 2: usage error (no
compile_commands.json: configure first, ./alley build; no clang-tidy: ./alley setup).
--update-baseline writes the baseline from this run instead.
"""
import argparse
import collections
import json
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

ROOT = Path(__file__).resolve().parents[2]
FOLDERS = ("host-sim/", "tools/", "hal/", "firmware/")
FINDING = re.compile(r"^(/[^:]+):(\d+):(\d+): (warning|error): (.*?) \[([\w.,-]+)\]$")


def parse_args(argv):
    p = argparse.ArgumentParser(prog="tidy.py", description=__doc__.split("\n\n")[1])
    p.add_argument("--build", required=True, help="the build folder with compile_commands.json")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="clang-tidy processes at once")
    p.add_argument("--baseline", default=str(ROOT / "tools" / "tidy" / "baseline.txt"), metavar="FILE")
    p.add_argument("--update-baseline", action="store_true", help="write the baseline from this run")
    p.add_argument("--files", default="", metavar="REGEX", help="only translation units whose path matches")
    p.add_argument("--root", default=str(ROOT), help="the source tree the findings are relative to (default: this one)")
    p.add_argument("--clang-tidy", default="clang-tidy", help=argparse.SUPPRESS)
    version.add_argument(p, "alley tidy")
    args = p.parse_args(argv)
    db = Path(args.build) / "compile_commands.json"
    if not db.is_file():
        p.error(f"{db}: no such file (configure the build first: ./alley build)")
    if shutil.which(args.clang_tidy) is None:
        p.error(f"{args.clang_tidy} not found (Debian package clang-tidy: ./alley setup)")
    if args.jobs < 1:
        p.error(f"-j {args.jobs}: give at least 1")
    return args, db


def units(db, pattern, root):
    rx = re.compile(pattern) if pattern else None
    out = []
    for entry in json.loads(db.read_text()):
        rel = os.path.relpath(os.path.join(entry.get("directory", ""), entry["file"]), root)
        if rel.startswith(FOLDERS) and (rx is None or rx.search(rel)):
            out.append(rel)
    return sorted(set(out))


def tidy(args, unit):
    r = subprocess.run([args.clang_tidy, "-p", args.build, "--quiet", os.path.join(args.root, unit)],
                       capture_output=True, text=True)
    return unit, r.stdout


def findings(outputs, root):
    """(located findings, broken units): each finding once, however many units include its header."""
    seen, broken = {}, []
    for unit, text in outputs:
        for line in text.splitlines():
            m = FINDING.match(line)
            if not m:
                continue
            path, ln, col, kind, msg, check = m.groups()
            rel = os.path.relpath(path, root)
            if check == "clang-diagnostic-error":
                broken.append(f"{unit}: {rel}:{ln}:{col}: {msg}")
                continue
            if rel.startswith(FOLDERS):
                seen.setdefault((rel, int(ln), int(col), check, msg), kind)
    return sorted(seen), broken


def key(f):
    rel, _, _, check, msg = f
    return f"{rel}\t{check}\t{msg}"


def read_baseline(path):
    if not os.path.isfile(path):
        return collections.Counter()
    lines = [l for l in Path(path).read_text().splitlines() if l and not l.startswith("#")]
    for n, l in enumerate(lines, 1):
        if l.count("\t") != 2:
            raise ValueError(f"{path}: line {n}: not FILE<TAB>CHECK<TAB>MESSAGE")
    return collections.Counter(lines)


HEADER = """# clang-tidy findings accepted today (tools/tidy/tidy.py): FILE<TAB>CHECK<TAB>MESSAGE, one per
# finding (a line twice: two such findings in that file). CI fails on any finding not listed.
# Regenerate after fixing some: ./alley tidy --update-baseline
"""


def main(argv=None):
    args, db = parse_args(sys.argv[1:] if argv is None else argv)
    todo = units(db, args.files, args.root)
    start = time.monotonic()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        outputs = list(pool.map(lambda u: tidy(args, u), todo))
    found, broken = findings(outputs, args.root)
    took = time.monotonic() - start
    counts = collections.Counter(key(f) for f in found)
    if args.update_baseline:
        Path(args.baseline).write_text(HEADER + "".join(f"{k}\n" for k in sorted(counts.elements())))
        print(f"tidy: {len(todo)} files, {sum(counts.values())} findings written to {args.baseline}")
        return 1 if broken else 0
    try:
        base = read_baseline(args.baseline)
    except ValueError as e:
        print(f"tidy: {e}", file=sys.stderr)
        return 2
    excess = counts - base   # a finding found more often than the baseline lists it
    for b in broken:
        print(f"tidy: clang-tidy could not compile {b}")
    for rel, ln, col, check, msg in (f for f in found if excess[key(f)] > 0):
        k = key((rel, ln, col, check, msg))
        more = f" (found {counts[k]} times in this file, listed {base[k]})" if counts[k] > 1 else ""
        print(f"{rel}:{ln}:{col}: {msg} [{check}]{more}")
    new = list(excess.elements())
    gone = 0 if args.files else sum((base - counts).values())   # a subset finds only some
    note = f"; {gone} baseline findings are gone (./alley tidy --update-baseline)" if gone else ""
    print(f"tidy: {len(todo)} files in {took:.0f} s, {sum(counts.values())} findings, "
          f"{sum(base.values())} in the baseline, {len(new)} new{note}")
    return 1 if new or broken else 0


if __name__ == "__main__":
    sys.exit(main())

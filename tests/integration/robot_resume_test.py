#!/usr/bin/env python3
"""A robot reset mid-move resumes in its cell and escapes; no collision caused by the reset.

Runs the scenario fault-free, picks a move of the robot under test from its log (a forward move
inside the alley), and runs it again twice with that robot cut 0.4 s into the move: an external
reset (--fault kind=reset) and a power cut of 2 s (--fault kind=power,for=2). Each faulted run
must: log the resume from the journal at the x it had (not the start's -(order+1)), go on with
its slot lines from there, escape, keep position_mismatches at 0 and have the fault-free run's
collision count.

usage: robot_resume_test.py --sim ALLEY_SIM --scenario TOML --work DIR [--robot ID] [--native] [--kinds reset,power,reset-late]
"""
import argparse
import json
import os
import re
import subprocess
import sys

SLOT_RE = re.compile(r"^\s*([\d.]+) n(\d+)\s+slot (\d+) x=(-?\d+) d=\d+ a=(-?\d+) res=(\w+) te=(\d+)")
RESUME_RE = re.compile(r"resume slot (\d+) x=(-?\d+) te=(\d+) from journal")


def run(args, out, faults):
    cmd = [args.sim, "--scenario", args.scenario, "-o", out, "-q"] + (["--native"] if args.native else [])
    for f in faults:
        cmd += ["--fault", f]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return p, summary


def lines(out, node):
    with open(os.path.join(out, f"node-{node}.log")) as f:
        return f.read().splitlines()


def slot_rows(log):
    return [(float(m[1]), int(m[3]), int(m[4]), int(m[5]), m[6]) for m in map(SLOT_RE.match, log) if m]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--robot", type=int, default=1)
    ap.add_argument("--native", action="store_true")
    ap.add_argument("--kinds", default="reset,power,reset-late", help="which cuts to run: reset, power, reset-late (comma list)")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)

    base_dir = os.path.join(args.work, "fault-free")
    p, base = run(args, base_dir, [])
    if p.returncode != 0 or not base["all_escaped"]:
        print(f"FAIL: the fault-free run did not finish (exit {p.returncode})\n{p.stderr}")
        return 1
    rows = slot_rows(lines(base_dir, args.robot))
    # The first forward move inside the alley that succeeded, after a slot in the alley.
    pick = next(((i, r) for i, r in enumerate(rows) if i > 0 and rows[i - 1][2] >= 1 and r[3] == 1 and r[4] == "ok"), None)
    if pick is None:
        print("FAIL: no forward move inside the alley in the fault-free run")
        return 1
    i, (t_line, slot, x_after, _, _) = pick
    x_before = rows[i - 1][2]
    # The slot line comes 2.84 s into the 3 s movement phase (kStandMs): the phase began 2.84 s before it.
    t_move = t_line - 2.84
    at = round(t_move + 0.4, 3)
    base_col = sum(r["collisions"] for r in base["robots"])
    print(f"fault-free: robot {args.robot} moves {x_before} -> {x_after} in slot {slot} (phase at {t_move:.3f} s); "
          f"collisions {base_col}; cutting it at {at} s")

    failed = 0
    # reset-late: cut past the middle of the cell; it resumes in the cell it was heading for.
    late = round(t_move + 1.5, 3)
    cuts = {"reset": (f"kind=reset,node={args.robot},at={at}", x_before),
            "power": (f"kind=power,node={args.robot},at={at},for=2", x_before),
            "reset-late": (f"kind=reset,node={args.robot},at={late}", x_after)}
    kinds = args.kinds.split(",")
    if not kinds or any(k not in cuts for k in kinds):
        print(f"robot_resume_test.py: --kinds takes reset, power and/or reset-late, not {args.kinds!r}", file=sys.stderr)
        return 2
    for name in kinds:
        fault, x_resume = cuts[name]
        out = os.path.join(args.work, name)
        p, s = run(args, out, [fault])
        log = lines(out, args.robot)
        problems = []
        if p.returncode != 0:
            problems.append(f"exit {p.returncode}: {p.stderr.strip()[-300:]}")
        resumes = [RESUME_RE.search(l) for l in log]
        resumes = [m for m in resumes if m]
        if not resumes:
            problems.append("no 'resume slot ... from journal' line")
        elif int(resumes[0][2]) != x_resume:
            problems.append(f"resumed at x={resumes[0][2]}, expected x={x_resume} (the cut move {x_before} -> {x_after})")
        after = [r for r in slot_rows(log) if r[1] >= slot]
        if after and after[0][2] < x_before:
            problems.append(f"first slot line after the cut has x={after[0][2]} < {x_before}")
        robot = next(r for r in s["robots"] if r["id"] == args.robot)
        if not robot["escaped"]:
            problems.append("did not escape")
        if s["position_mismatches"] != 0:
            problems.append(f"position_mismatches {s['position_mismatches']}")
        col = sum(r["collisions"] for r in s["robots"])
        if col != base_col:
            problems.append(f"collisions {col}, fault-free {base_col}")
        for l in log:
            if "resume" in l or "back into cell" in l or "journal:" in l or "reset=" in l:
                print(f"  {name}: {l.strip()}")
        print(f"{name}: {'FAIL: ' + '; '.join(problems) if problems else 'ok'} (escaped slot {robot.get('escape_slot')}, "
              f"elapsed {robot.get('elapsed')}, collisions {col}, mismatches {s['position_mismatches']})")
        failed += bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

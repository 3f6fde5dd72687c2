#!/usr/bin/env python3
"""A robot keeps its cell centre: a move that starts off its cell's centre ends at the target's.

Runs alley-sim on the compare matrix's scenario of a shape (e.g. 4v1: ideal radio, noise-free
sensors) at a level and seed for a number of slots, and reads the bodies' world positions
(positions.csv) at the start of each movement phase and at each robot's accounting (its
"slot S x=X ... res=ok" line, 3.84 s into the slot, the body at rest). At least one move that
advanced its robot a cell must have started more than --min-start mm off its start cell's
centre (a bump or a way back cut short before it), and every such move must end within
--tolerance mm of the target cell's centre (a cell's length from where it stood would keep the
offset).
"""
import argparse
import bisect
import csv
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools" / "compare"))
import matrix  # noqa: E402  (the compare matrix's scenarios)

RECORD = re.compile(r"^\s*(\d+\.\d+) n(\d+)\s+slot (\d+) x=(-?\d+) .* res=ok ")


def positions(path):
    """robot -> (times, x_mm) in the alley, in time order."""
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            if row["place"] != "alley":
                continue
            t, xs = out.setdefault(int(row["robot"]), ([], []))
            t.append(float(row["t_s"]))
            xs.append(float(row["x_mm"]))
    return out


def offset_at(track, t, cell_mm):
    """How far from its cell's centre the body stood at the last sample at or before t (None: not in the alley)."""
    times, xs = track
    i = bisect.bisect_right(times, t) - 1
    if i < 0 or t - times[i] > 0.2:
        return None
    x = xs[i]
    return x - (cell_mm * (x // cell_mm) + cell_mm / 2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--shape", required=True, help="a compare matrix shape, e.g. 4v1")
    ap.add_argument("--level", required=True)
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--slots", type=int, required=True, help="simulated slots (4 s each)")
    ap.add_argument("--work", required=True)
    ap.add_argument("--native", action="store_true")
    ap.add_argument("--tolerance", type=float, default=10.0)
    ap.add_argument("--min-start", type=float, default=20.0)
    a = ap.parse_args()
    out = Path(a.work)
    scenario = matrix.write_scenario(a.work, a.shape)
    cmd = [a.sim, "--scenario", scenario, "--level", a.level, "--seed", str(a.seed), "-q", "--out", str(out),
           "--duration", str(4 * a.slots)] + (["--native"] if a.native else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):   # 3: not every robot escaped in the time given
        print(f"FAIL: {' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()}")
        return 1
    cell_mm = 450.0
    track = positions(out / "positions.csv")
    last_x, moves, off_start, bad = {}, 0, [], []
    for line in (out / "uart.log").read_text().splitlines():
        m = RECORD.match(line)
        if not m:
            continue
        t, rid, slot, x = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
        before, last_x[rid] = last_x.get(rid), x
        if before is None or abs(x - before) != 1 or rid not in track:
            continue
        start = offset_at(track[rid], t - 2.84, cell_mm)   # the movement phase's start (kStandMs before)
        end = offset_at(track[rid], t, cell_mm)
        if start is None or end is None:
            continue
        moves += 1
        if abs(start) > a.min_start:
            off_start.append((rid, slot, start, end))
            if abs(end) > a.tolerance:
                bad.append((rid, slot, start, end))
    for rid, slot, start, end in off_start:
        print(f"robot {rid} slot {slot}: started {start:+.1f} mm off its cell's centre, ended {end:+.1f} mm off")
    if bad:
        for rid, slot, start, end in bad:
            print(f"FAIL: robot {rid} slot {slot}: a move from {start:+.1f} mm ended {end:+.1f} mm off the centre")
        return 1
    if not off_start:
        print(f"FAIL: none of {moves} moves started more than {a.min_start} mm off its cell's centre")
        return 1
    print(f"ok: {len(off_start)} of {moves} moves started off their cell's centre, each ended within {a.tolerance} mm of the target's")
    return 0


if __name__ == "__main__":
    sys.exit(main())

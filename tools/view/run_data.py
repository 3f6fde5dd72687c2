"""A run directory as alley-view reads it: summary.json, trace.csv, positions.csv, uart.log and
the node-ID.leds.csv files (docs/trace-format.md), each checked as it is read: a missing file or a
bad line is a RunDirError naming the file and line."""
import csv
import glob
import json
import os
import re

SLOT_S = 4.0        # the slot clock: 1 s communication window + 3 s movement phase
CELL_MM = 450.0     # firmware/boards/robot_mechanics.hpp
POS_STEP_MM = 5     # positions.csv's samples kept when the body moved this far
SLOT_LINE = re.compile(r"^slot (\d+) x=(-?\d+) d=(\d+) a=(-?\d+) res=(\w+) te=(\d+)")
DEGRADED = re.compile(r"^slot (\d+): decided at (\w+) \((.*)\)")
UART_LINE = re.compile(r"^\s*(\d+\.\d+) n(\d+)\s+(.*)$")
# Lines that repeat every window or frame: counted per slot, not listed.
CHATTY = ("flood rx ", "flood tx ", "hb ")


class RunDirError(Exception):
    """A run directory's file missing or malformed (exit 2)."""


def _open(path):
    try:
        return open(path, newline="")
    except OSError as e:
        raise RunDirError(f"{path}: cannot read: {e.strerror}")


def read_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    with _open(path) as f:
        try:
            s = json.load(f)
        except json.JSONDecodeError as e:
            raise RunDirError(f"{path}:{e.lineno}: {e.msg}")
    if not isinstance(s.get("robots"), list):
        raise RunDirError(f"{path}:1: robots: missing")
    return s


def read_trace(run_dir, ids):
    """(params, {robot id: [[x, action, collision, t_e] per slot]})."""
    path = os.path.join(run_dir, "trace.csv")
    params, rows = {}, {i: [] for i in ids}
    with _open(path) as f:
        for n, line in enumerate(f, start=1):
            line = line.strip()
            if line.startswith("# alley trace"):
                params = dict(kv.split("=", 1) for kv in line.split(": ", 1)[1].split() if "=" in kv)
                continue
            if not line or line.startswith("#") or line.startswith("slot,"):
                continue
            cols = line.split(",")
            try:
                slot, rid, x, a, c, te = int(cols[0]), int(cols[1]), int(cols[3]), int(cols[4]), int(cols[5]), int(cols[6])
            except (ValueError, IndexError):
                raise RunDirError(f"{path}:{n}: expected slot,robot,group,x,action,collision,t_e")
            if rid not in rows:
                raise RunDirError(f"{path}:{n}: robot: {rid} is not in summary.json")
            if slot != len(rows[rid]):
                raise RunDirError(f"{path}:{n}: slot: {slot} out of order for robot {rid}")
            rows[rid].append([x, a, c, te])
    return params, rows


def read_positions(run_dir, ids):
    """{robot id: [[t_cs, x_mm], ...]} at each change (t in 0.01 s units), and [[t_cs, robot id]] bumps."""
    path = os.path.join(run_dir, "positions.csv")
    pos, bumps, last, last_bump = {i: [] for i in ids}, [], {}, {}
    with _open(path) as f:
        r = csv.reader(f)
        if next(r, None) != ["t_s", "robot", "x_mm", "place", "bump"]:
            raise RunDirError(f"{path}:1: header: expected t_s,robot,x_mm,place,bump")
        for n, row in enumerate(r, start=2):
            try:
                t, rid, x, bump = round(float(row[0]) * 100), int(row[1]), round(float(row[2])), row[4] == "1"
            except (ValueError, IndexError):
                raise RunDirError(f"{path}:{n}: expected t_s,robot,x_mm,place,bump")
            if rid not in pos:
                raise RunDirError(f"{path}:{n}: robot: {rid} is not in summary.json")
            if rid not in last or abs(last[rid] - x) >= POS_STEP_MM:   # steps under 5 mm are not drawn
                pos[rid].append([t, x])
                last[rid] = x
            if bump and last_bump.get(rid, -1e9) + 100 <= t:   # a second apart at least
                bumps.append([t, rid])
                last_bump[rid] = t
    return pos, bumps


def read_uart(run_dir):
    """{node id: {"lines": [[t, text]], "slots": {game slot: [x, d, a, res, te, t]}, "degraded": {slot: text},
    "chatty": count}}."""
    path = os.path.join(run_dir, "uart.log")
    nodes = {}
    with _open(path) as f:
        for n, line in enumerate(f, start=1):
            m = UART_LINE.match(line)
            if not m:
                raise RunDirError(f"{path}:{n}: expected 'TIME nID TEXT'")
            t, nid, text = float(m.group(1)), int(m.group(2)), m.group(3).rstrip()
            node = nodes.setdefault(nid, {"lines": [], "slots": {}, "degraded": {}, "chatty": 0})
            s = SLOT_LINE.match(text)
            if s:
                node["slots"][int(s.group(1))] = [int(s.group(2)), int(s.group(3)), int(s.group(4)), s.group(5),
                                                  int(s.group(6)), round(t, 3)]
            d = DEGRADED.match(text)
            if d:
                node["degraded"][int(d.group(1))] = f"{d.group(2)} (no {d.group(3)})"
            if text.startswith(CHATTY):
                node["chatty"] += 1
            else:
                node["lines"].append([round(t, 3), text])
    return nodes


def read_leds(run_dir):
    """{node id: [[t, led, lit], ...]} from every node-ID.leds.csv."""
    out = {}
    for path in sorted(glob.glob(os.path.join(run_dir, "node-*.leds.csv"))):
        nid = int(re.search(r"node-(\d+)\.leds\.csv$", path).group(1))
        with _open(path) as f:
            rows = [line.rstrip("\n").split(",") for line in f if line.strip() and not line.startswith("#")]
        try:
            out[nid] = [[round(float(t), 6), led, lit == "1"] for t, _, led, lit in rows[1:]]
        except ValueError:
            raise RunDirError(f"{path}: expected t_s,cycle,led,lit rows")
    return out


def game_slot_offset(uart, ids):
    """Clock slots between a game slot and the slot clock's window it was decided in (the firmware
    starts the game one window after it synced): from the slot records' times."""
    diffs = sorted(int(rec[5] // SLOT_S) - slot for i in ids for slot, rec in uart.get(i, {}).get("slots", {}).items())
    return diffs[len(diffs) // 2] if diffs else 1


def read_cpu(run_dir):
    """{robot id: [[t_s, CPU-awake fraction since boot], ...]} from cpu.csv ({} without one)."""
    path = os.path.join(run_dir, "cpu.csv")
    if not os.path.exists(path):
        return {}
    out = {}
    with _open(path) as f:
        r = csv.reader(f)
        if next(r, None) != ["t_s", "node", "cpu_awake"]:
            raise RunDirError(f"{path}:1: header: expected t_s,node,cpu_awake")
        for n, row in enumerate(r, start=2):
            try:
                out.setdefault(int(row[1]), []).append([float(row[0]), float(row[2])])
            except (ValueError, IndexError):
                raise RunDirError(f"{path}:{n}: expected t_s,node,cpu_awake")
    return out

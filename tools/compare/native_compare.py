#!/usr/bin/env python3
"""alley compare-native: the same firmware under simavr and built for the host HAL (native
nodes), in the same simulated alley, slot by slot.

Each case runs alley-sim --scenario with every node under simavr (the reference), then with
every node native (--native) and/or a mixed fleet (every other robot native, the first under
simavr, and the assistance node native), same level, seed and run, and compares the
trace.csv files row by row (docs/trace-format.md). On a difference it prints the first
differing row and, for the robot of that row, its log lines of that game slot in both runs
(node-ID.log). The cases run -j N at a time (default: the machine's cores) with an N/M progress
line of the alley-sim runs and an ETA on stderr (--quiet: none). Prints one line per fleet and
case, in case order; exits 1 if any differs."""
import argparse
import concurrent.futures
import os
import re
import subprocess
import sys
import tempfile
import tomllib
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
from progress import Progress  # noqa: E402

LEVELS = ["RANDOM", "RANDOM-C", "NOCOMM", "TYPES", "STATE"]


def mixed_scenario(path, out_path):
    """The scenario with every other robot native (robots 1, 3, ...: 0-based odd ones) and the
    assistance node native too, written as a new TOML file."""
    text = open(path).read()
    with open(path, "rb") as f:
        s = tomllib.load(f)
    if any("runner" in r for r in s.get("robot", [])) or "beacon_runner" in s.get("network", {}):
        raise SystemExit(f"{path}: sets runners already; the mixed fleet is made from an all-simavr scenario")
    lines, n = [], 0
    for line in text.splitlines():
        lines.append(line)
        if line.strip() == "[[robot]]":
            lines.append(f'runner = "{"native" if n % 2 else "simavr"}"')
            n += 1
    if "network" in s:
        out = []
        for line in lines:
            out.append(line)
            if line.strip() == "[network]":
                out.append('beacon_runner = "native"')
        lines = out
    else:
        lines += ["", "[network]", 'beacon_runner = "native"']
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return out_path


def run(a, scenario, level, seed, out, extra):
    with open(scenario, "rb") as f:
        cap = tomllib.load(f).get("slot_cap", 2000)
    # --slots N: both runs stop after game slot N (+ the start slots and the last record).
    duration = 4 * (min(cap, a.slots) + 4) if a.slots else 4 * (cap + 4)
    cmd = [a.sim, "--scenario", scenario, "--level", level, "--seed", str(seed), "--run", str(a.run), "-q",
           "--out", out, "--duration", str(duration)] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    # Exit 3: the fleet did not finish (--slots N stops both runs early on purpose, or the slot
    # cap): both traces are still compared slot by slot.
    if r.returncode not in (0, 3):
        return None, f"alley-sim failed ({r.returncode}): {r.stderr.strip()[-400:]}"
    return open(os.path.join(out, "trace.csv")).read().splitlines(), None


def slot_lines(out, node_id, slot):
    """The robot's log lines from its slot record before `slot` to its record of `slot`."""
    path = os.path.join(out, f"node-{node_id}.log")
    if not os.path.exists(path):
        return []
    lines = open(path).read().splitlines()
    pat = re.compile(r" slot (\d+) x=")
    end = next((i for i, l in enumerate(lines) if (m := pat.search(l)) and int(m.group(1)) == slot), None)
    if end is None:
        end = len(lines) - 1
    start = max((i for i, l in enumerate(lines[:end]) if pat.search(l)), default=max(0, end - 40))
    return [l for l in lines[start:end + 1] if " hb " not in l]


def explain(ref_out, out, row_ref, row_other):
    fields = (row_ref if row_ref[:1].isdigit() else row_other).split(",")
    try:
        slot, node = int(fields[0]), int(fields[1])   # the trace names robots by their node ids
    except ValueError:
        return ""
    text = f"    robot {node} in game slot {slot}:\n"
    for name, d in (("simavr", ref_out), ("other", out)):
        text += f"    -- {name}: {d}/node-{node}.log\n"
        text += "".join(f"      {l}\n" for l in slot_lines(d, node, slot)[-25:])
    return text


def rows_by_key(lines):
    """(slot, robot id) -> row, for the trace's data rows, in the trace's order."""
    out = {}
    for l in lines:
        p = l.split(",")
        if len(p) == 7 and p[0].isdigit():
            out[(int(p[0]), int(p[1]))] = l
    return out


def compare(ref, other):
    """None if identical, else (line, simavr row, other row) of the first (slot, robot) whose rows
    differ (a row one trace lacks shows as '(none)')."""
    if ref == other:
        return None
    if ref[:2] != other[:2]:
        return 1, " / ".join(ref[:2]), " / ".join(other[:2])
    a, b = rows_by_key(ref), rows_by_key(other)
    keys = sorted(list(a) + [k for k in b if k not in a], key=lambda k: k[0])   # stable: the trace's order in a slot
    for i, key in enumerate(keys):
        if a.get(key) != b.get(key):
            return i + 3, a.get(key, f"(none for slot {key[0]} robot {key[1]})"), \
                b.get(key, f"(none for slot {key[0]} robot {key[1]})")
    return 0, "(same rows)", "(different line order)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True, help="alley-sim binary")
    ap.add_argument("--scenario", action="append", required=True, help="scenario TOML (repeatable)")
    ap.add_argument("--levels", default=",".join(LEVELS))
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--run", type=int, default=0)
    ap.add_argument("--fleets", default="native,mixed", help="compared against all-simavr: native, mixed")
    ap.add_argument("--slots", type=int, default=0, help="compare the first N game slots only (default: to the end)")
    ap.add_argument("--work", help="keep the runs in this directory (default: a temporary one)")
    ap.add_argument("--quiet-diff", action="store_true", help="no log excerpts on a difference")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                    help="cases at a time (default: the machine's cores)")
    ap.add_argument("--quiet", action="store_true", help="no progress line on stderr")
    version.add_argument(ap, "alley compare-native")
    a = ap.parse_args()
    if a.jobs < 1:
        ap.error("--jobs must be at least 1")
    work = a.work or tempfile.mkdtemp(prefix="alley-native-")
    os.makedirs(work, exist_ok=True)
    fleets = [f for f in a.fleets.split(",") if f]
    for f in fleets:
        if f not in ("native", "mixed"):
            ap.error(f"--fleets: unknown fleet '{f}'")
    plan = []   # a scenario that does not apply (its line), or a case (scenario, mixed scenario, level, seed)
    for scen in a.scenario:
        with open(scen, "rb") as f:
            s = tomllib.load(f)
        if not s.get("radio", {}).get("ideal", True) or s.get("sensors", {}).get("ir_noise_mv", 0):
            plan.append(f"{scen}: not an ideal-radio, noise-free scenario: the slot-by-slot match does not apply")
            continue
        base = os.path.basename(scen)[:-5]
        mixed = mixed_scenario(scen, os.path.join(work, f"{base}-mixed.toml")) if "mixed" in fleets else None
        plan += [(scen, mixed, level, seed) for level in a.levels.split(",") for seed in a.seeds.split(",")]
    cases = [c for c in plan if not isinstance(c, str)]
    progress = Progress("alley compare-native", len(cases) * (1 + len(fleets)), "alley-sim runs", quiet=a.quiet)
    bad = total = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = iter([pool.submit(compare_case, a, c, fleets, work, progress) for c in cases])
        for item in plan:
            if isinstance(item, str):
                progress.print(item)
                bad += 1
                continue
            lines, differ = next(futures).result()
            if lines:
                progress.print("\n".join(lines))
            total += len(fleets)
            bad += differ
    progress.finish()
    print(f"{total - bad}/{total} cases give the simavr trace slot by slot (runs in {work})")
    return 1 if bad else 0


def compare_case(a, case, fleets, work, progress):
    """One level and seed of a scenario: the all-simavr run, then each fleet's against it. Returns
    the output lines (one per fleet, and log excerpts on a difference) and the fleets that differ."""
    scen, mixed, level, seed = case
    tag = f"{os.path.basename(scen)[:-5]}-{level}-s{seed}"
    ref_out = os.path.join(work, f"{tag}-simavr")
    ref, err = run(a, scen, level, seed, ref_out, [])
    progress.step(f"{tag} simavr")
    lines, bad = [], 0
    for fleet in fleets:
        label = f"{os.path.basename(scen):14} {level:9} seed {seed:>3} {fleet:6}"
        if err:
            lines.append(f"{label}: FAILED  simavr run: {err}")
            bad += 1
            progress.step()
            continue
        out = os.path.join(work, f"{tag}-{fleet}")
        if fleet == "native":
            other, err2 = run(a, scen, level, seed, out, ["--native"])
        else:
            other, err2 = run(a, mixed, level, seed, out, [])
        progress.step(f"{tag} {fleet}")
        if err2:
            lines.append(f"{label}: FAILED  {err2}")
            bad += 1
            continue
        d = compare(ref, other)
        slots = max((int(l.split(",")[0]) for l in ref[2:]), default=0)
        if d is None:
            lines.append(f"{label}: MATCH    {slots} slots, {len(ref) - 2} rows identical")
        else:
            bad += 1
            i, lr, lo = d
            lines.append(f"{label}: DIFFERS  from row {i}: simavr '{lr}' {fleet} '{lo}' ({out})")
            if not a.quiet_diff:
                lines += explain(ref_out, out, lr, lo).splitlines()
    return lines, bad


if __name__ == "__main__":
    sys.exit(main())

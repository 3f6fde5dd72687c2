#!/usr/bin/env python3
"""One vocabulary of robot ids: a run whose ids are not 1..n in group order (testbed-3 with ids
7 (W), 3 (E), 12 (E), the W robot listed first) names its robots by those ids, in that order, in
every file it writes: summary.json, summary.txt, trace.csv, positions.csv, both SVGs (tracks and
legends), the node-ID.log names, the uart.log prefixes, the radio capture's source addresses.
alley-model with the --ids that alley compare derives from the scenario writes the same trace.csv
byte for byte, and alley-plot draws the run's space-time.svg again from it.

usage: ids_cross_check_test.py --sim ALLEY_SIM --model ALLEY_MODEL --plot ALLEY_PLOT --root SRC --work DIR"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tomllib

LISTED = [7, 3, 12]          # scenario order
GROUPS = {7: "W", 3: "E", 12: "E"}
BEACON = 254
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def ran(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    check(r.returncode == 0, f"{os.path.basename(cmd[0])} exited {r.returncode}: {r.stderr.strip()[-300:]}")
    return r.returncode == 0


def scenario_text(root):
    """testbed-3 with its robots renumbered 7 (W), 3 (E), 12 (E), listed in that order."""
    text = open(os.path.join(root, "scenarios", "testbed-3.toml")).read()
    head = text[:text.index("[[robot]]")].replace('name = "testbed-3"', 'name = "ids-cross-check"')
    robots = "".join(f'[[robot]]\nid = {i}\ngroup = "{GROUPS[i]}"\nlevel = "STATE"\n\n' for i in LISTED)
    return head + robots


def first_listing(ids):
    """The ids in the order they first appear."""
    seen = []
    for i in ids:
        if i not in seen:
            seen.append(i)
    return seen


def svg_ids(svg):
    tracks = [int(m) for m in re.findall(r'<path class="track [EW]" data-robot="(\d+)"', svg)]
    legend = [int(m) for m in re.findall(r">robot (\d+) \([EW],", svg)]
    return tracks, legend


def pcap_sources(path):
    """The 16-bit source addresses of the captured IEEE 802.15.4 frames (LINKTYPE 195)."""
    data = open(path, "rb").read()
    check(struct.unpack("<I", data[:4])[0] == 0xA1B2C3D4 and struct.unpack("<I", data[20:24])[0] == 195,
          "radio.pcap: not a little-endian pcap of LINKTYPE 195")
    sources, at = set(), 24
    while at + 16 <= len(data):
        incl = struct.unpack("<I", data[at + 8:at + 12])[0]
        frame = data[at + 16:at + 16 + incl]
        at += 16 + incl
        if len(frame) < 3:
            continue
        fcf = frame[0] | frame[1] << 8
        dst_mode, src_mode, compressed = (fcf >> 10) & 3, (fcf >> 14) & 3, (fcf >> 6) & 1
        if src_mode != 2 or dst_mode not in (0, 2):
            continue   # acks, long addresses: none name a node by its short id
        off = 3 + (4 if dst_mode == 2 else 0) + (0 if compressed and dst_mode else 2)
        if off + 2 <= len(frame):
            sources.add(frame[off] | frame[off + 1] << 8)
    return sources


def check_run(out):
    summary = json.load(open(os.path.join(out, "summary.json")))
    check([r["id"] for r in summary["robots"]] == LISTED, f"summary.json robots {[r['id'] for r in summary['robots']]}")
    check([r["group"] for r in summary["robots"]] == [GROUPS[i] for i in LISTED], "summary.json groups")
    check(summary["assistance"]["id"] == BEACON, f"summary.json assistance {summary['assistance']}")
    table = [int(l.split()[0]) for l in open(os.path.join(out, "summary.txt")) if re.match(r"\s+\d+\s+[EW]\s", l)]
    check(table == LISTED, f"summary.txt robots {table}")

    trace = [l.split(",") for l in open(os.path.join(out, "trace.csv")).read().splitlines()[2:]]
    check(open(os.path.join(out, "trace.csv")).readline().startswith("# alley trace v2: "), "trace.csv: not v2")
    for slot in sorted({int(f[0]) for f in trace}):
        listed = [int(f[1]) for f in trace if int(f[0]) == slot]
        want = [i for i in LISTED if i in listed]   # escaped robots drop out; the rest keep the order
        if not (listed == want and set(listed) <= set(LISTED)):
            check(False, f"trace.csv slot {slot} (and maybe later ones): robots {listed}")
            break
    check(all(GROUPS.get(int(f[1])) == f[2] for f in trace), "trace.csv: a robot's group is not its scenario group")

    positions = [l.split(",") for l in open(os.path.join(out, "positions.csv")).read().splitlines()[1:]]
    check(first_listing(int(f[1]) for f in positions) == LISTED,
          f"positions.csv robots {first_listing(int(f[1]) for f in positions)}")
    check([int(f[1]) for f in positions[:3]] == LISTED, "positions.csv: the first sample not in scenario order")

    for name in ("space-time.svg", "positions.svg"):
        tracks, legend = svg_ids(open(os.path.join(out, name)).read())
        check(tracks == LISTED, f"{name}: tracks {tracks}")
        check(legend == LISTED, f"{name}: legend {legend}")

    logs = sorted(int(m.group(1)) for f in os.listdir(out) if (m := re.fullmatch(r"node-(\d+)\.log", f)))
    check(logs == sorted(LISTED + [BEACON]), f"node logs {logs}")
    prefixes = {int(m.group(1)) for l in open(os.path.join(out, "uart.log")) if (m := re.match(r"\s*[\d.]+ n(\d+) ", l))}
    check(prefixes == set(LISTED + [BEACON]), f"uart.log prefixes {sorted(prefixes)}")
    for i in LISTED + [BEACON]:
        own = {m.group(1) for l in open(os.path.join(out, f"node-{i}.log")) if (m := re.match(r"\s*[\d.]+ n(\d+) ", l))}
        check(own == {str(i)}, f"node-{i}.log: lines of {sorted(own)}")
    sources = pcap_sources(os.path.join(out, "radio.pcap"))
    check(sources and sources <= set(LISTED + [BEACON]), f"radio.pcap source addresses {sorted(sources)}")


def check_model(a, scenario, out):
    """The model's trace of the same game, its robots named by alley compare's --ids."""
    sys.path.insert(0, os.path.join(a.root, "tools", "compare"))
    import alley_stat
    robots = tomllib.load(open(scenario, "rb"))["robot"]
    ids = alley_stat.model_ids(robots)
    check(ids == "7:W0,3:E0,12:E1", f"alley compare's --ids: {ids}")
    model_trace = os.path.join(a.work, "model-trace.csv")
    if ran([a.model, "-q", "-e", "2", "-w", "1", "-p", "state", "-s", "1", "--ids", ids, "--trace", model_trace]):
        check(open(model_trace).read() == open(os.path.join(out, "trace.csv")).read(),
              "alley-model --ids: its trace differs from the firmware's trace.csv")
    plotted = os.path.join(a.work, "plotted.svg")
    if ran([a.plot, os.path.join(out, "trace.csv"), "-o", plotted]):
        check(open(plotted).read() == open(os.path.join(out, "space-time.svg")).read(),
              "alley-plot of trace.csv differs from the run's space-time.svg")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for opt in ("--sim", "--model", "--plot", "--root", "--work"):
        ap.add_argument(opt, required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    scenario = os.path.join(a.work, "ids.toml")
    with open(scenario, "w") as f:
        f.write(scenario_text(a.root))
    out = os.path.join(a.work, "run")
    r = subprocess.run([a.sim, "--scenario", scenario, "-q", "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"FAIL: alley-sim exited {r.returncode}: {r.stderr[-600:]}")
        return 1
    check_run(out)
    check_model(a, scenario, out)
    for f in failures:
        print(f"FAIL: {f}")
    print("ok" if not failures else f"{len(failures)} check(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""alley-sim.radio-log: a run's radio.csv (docs/trace-format.md "Radio events") against the run's
other records, on the noisy test-bed (lossy radio: collisions, losses): per robot its tx lines are
its CC2420's tx_frames, its rx_collision / rx_lost / rx_bad lines the medium's collisions /
link_losses / bit_errors of summary.json; the tx lines are radio.pcap's frames; RF on/off and CCA
busy/clear alternate per node; every reception names a frame that was sent, by its sender; and
cpu.csv's last sample of each robot is summary.json's cpu_awake.
Usage: radio_log_test.py ALLEY-SIM SCENARIO WORK-DIR"""
import collections
import csv
import json
import os
import shutil
import subprocess
import sys


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def main():
    sim, scenario, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    run = os.path.join(work, "run")
    subprocess.run([sim, "--scenario", scenario, "-q", "-o", run], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(run, "radio.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    count = collections.Counter((r["node"], r["event"]) for r in rows)
    summary = json.load(open(os.path.join(run, "summary.json")))
    pairs = {"tx": "tx_frames", "rx_collision": "collisions", "rx_lost": "link_losses", "rx_bad": "bit_errors"}
    for robot in summary["robots"]:
        for event, key in pairs.items():
            got, want = count[(str(robot["id"]), event)], robot["radio"][key]
            if got != want:
                fail(f"robot {robot['id']}: {got} {event} lines, summary.json radio.{key} = {want}")
    with open(os.path.join(run, "radio.pcap"), "rb") as f:
        data = f.read()
    frames, at = 0, 24
    while at + 16 <= len(data):
        at += 16 + int.from_bytes(data[at + 8:at + 12], "little")
        frames += 1
    txs = [r for r in rows if r["event"] == "tx"]
    if len(txs) != frames:
        fail(f"{len(txs)} tx lines, {frames} frames in radio.pcap")
    sender = {r["frame"]: r["node"] for r in txs}
    state = {}
    for r in sorted(rows, key=lambda r: float(r["t_s"])):
        if r["event"].startswith("rx_") and sender.get(r["frame"]) != r["peer"]:
            fail(f"{r['event']} of frame {r['frame']} at node {r['node']}: peer {r['peer']}, sent by {sender.get(r['frame'])}")
        for on, off in (("radio_on", "radio_off"), ("cca_busy", "cca_clear")):
            if r["event"] in (on, off):
                if state.get((r["node"], on)) == r["event"]:
                    fail(f"node {r['node']}: two {r['event']} in a row at {r['t_s']}")
                state[(r["node"], on)] = r["event"]
    with open(os.path.join(run, "cpu.csv"), newline="") as f:   # the CPU-awake samples end at summary.json's
        last = {r["node"]: float(r["cpu_awake"]) for r in csv.DictReader(f)}
    for robot in summary["robots"]:
        if abs(last.get(str(robot["id"]), -1) - robot["cpu_awake"]) > 6e-5:
            fail(f"robot {robot['id']}: cpu.csv ends at {last.get(str(robot['id']))}, summary.json {robot['cpu_awake']}")
    kinds = collections.Counter(r["event"] for r in rows)
    if kinds["rx_ok"] == 0 or kinds["rx_collision"] + kinds["rx_lost"] == 0:
        fail(f"the noisy run has no receptions or no losses: {dict(kinds)}")
    print(f"radio.csv: {len(rows)} events, {dict(sorted(kinds.items()))}; counts match summary.json and radio.pcap")


if __name__ == "__main__":
    main()

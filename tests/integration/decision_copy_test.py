#!/usr/bin/python3
"""A queued robot follows its head although the head's first decision frame is lost to it.

At TYPES and STATE an acting robot sends its decision twice (firmware/app/robot/messages.hpp).
Native runs of the test-bed (STATE; robot 1 heads the east queue, robot 2 is queued behind it):
a fault-free run gives the time robot 1's first decision frame of slot 1 goes on air
(radio.csv, radio.pcap); a second run loses exactly that frame on the link 1 -> 2 (a loss fault 1 ms wide
around it). Robot 2 must still follow robot 1 in: the trace is the fault-free run's, byte for
byte. Without the copy robot 2 stays behind and closes up a slot later.

usage: decision_copy_test.py ALLEY_SIM SCENARIO WORK_DIR
"""
import csv
import shutil
import struct
import subprocess
import sys
from pathlib import Path

MAC_HEADER = 9          # 802.15.4 data frame: FCF, sequence number, PAN, destination, source
NET_TYPE = MAC_HEADER + 1
BODY = MAC_HEADER + 7   # net/messages.hpp: kNetHeaderSize
MSG_STATE = 2
UNDECIDED = 0x7F


def run(sim, scenario, out, *extra):
    cmd = [sim, "--scenario", scenario, "--native", "-q", "-o", str(out), *extra]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()[-400:]}")


def rows(out):
    with open(out / "radio.csv", newline="") as f:
        return list(csv.DictReader(f))


def pcap_frames(path):
    """The MPDUs of a pcap file (linktype 195: 802.15.4 with FCS), in file order."""
    d = path.read_bytes()
    out, o = [], 24
    while o + 16 <= len(d):
        incl = struct.unpack_from("<I", d, o + 8)[0]
        out.append(d[o + 16:o + 16 + incl])
        o += 16 + incl
    return out


def first_decision(out, node, slot):
    """(start time, frame id) of NODE's first decision frame of game slot SLOT. radio.csv's tx
    lines in (start time, frame id) order are radio.pcap's frames (docs/trace-format.md)."""
    tx = sorted((r for r in rows(out) if r["event"] == "tx"), key=lambda r: (float(r["t_s"]), int(r["frame"])))
    for r, b in zip(tx, pcap_frames(out / "radio.pcap")):
        if r["node"] != str(node) or len(b) < BODY + 10 or b[NET_TYPE] != MSG_STATE:
            continue
        if b[BODY + 7] != UNDECIDED and b[BODY + 8] | (b[BODY + 9] << 8) == slot:
            return float(r["t_s"]), r["frame"]
    sys.exit(f"FAIL: no decision frame of robot {node} in slot {slot} in {out}/radio.pcap")


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    sim, scenario, work = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    run(sim, scenario, work / "clean")
    t, frame = first_decision(work / "clean", 1, 1)
    run(sim, scenario, work / "lost", "--fault", f"kind=loss,from=1,to=2,p=1,at={t - 0.0005:.6f},for=0.001")
    lost = [r for r in rows(work / "lost") if r["event"] == "rx_lost"]
    if [(r["node"], r["peer"], r["frame"]) for r in lost] != [("2", "1", frame)]:
        sys.exit(f"FAIL: the fault should lose frame {frame} (1 -> 2) and nothing else; it lost "
                 f"{[(r['frame'], r['peer'] + ' -> ' + r['node']) for r in lost]}")
    clean, faulted = (work / "clean/trace.csv").read_text(), (work / "lost/trace.csv").read_text()
    if clean != faulted:
        first = next(i for i, (a, b) in enumerate(zip(clean.splitlines(), faulted.splitlines())) if a != b)
        sys.exit(f"FAIL: robot 1's decision frame {frame} lost to robot 2 changed the trace at line "
                 f"{first + 1}: '{faulted.splitlines()[first]}', fault-free '{clean.splitlines()[first]}'")
    print(f"ok: robot 1's first decision of slot 1 (frame {frame}, {t:.6f} s) lost to robot 2; "
          f"robot 2 followed on the copy, the trace is the fault-free one")


if __name__ == "__main__":
    main()

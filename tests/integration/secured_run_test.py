#!/usr/bin/env python3
"""A scenario run with every node keyed (security on, level 5) under simavr against the same
run without keys: the robots' slot-by-slot trace (positions, actions, collisions, elapsed
time) must be identical, every frame on air must carry the security bit (802.15.4-2006,
auxiliary header at level 5, key id mode 1) and no node may count a dropped frame.

The keys go into each node's EEPROM image (the key store block at 0x0300, the layout of
firmware/core/key_store.hpp) taken from the unsecured run's --dump-eeprom, so this test needs
no key-file option. Usage: secured_run_test.py ALLEY_SIM SCENARIO WORK_DIR [LEVEL (5)]
"""
import json
import os
import shutil
import struct
import subprocess
import sys

KEY = bytes(range(0xC0, 0xD0))   # a test key (never a fleet's)
KEY_INDEX, LEVEL = 1, 5


def crc16_ccitt(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def key_block():
    body = bytes([0x5E, 1, KEY_INDEX, LEVEL]) + KEY + bytes(2)
    return body + struct.pack("<H", crc16_ccitt(body))


def read_hex(path):
    mem = bytearray(b"\xff" * 4096)
    for line in open(path):
        line = line.strip()
        if not line.startswith(":"):
            continue
        raw = bytes.fromhex(line[1:])
        n, addr, kind = raw[0], (raw[1] << 8) | raw[2], raw[3]
        if kind == 0:
            mem[addr:addr + n] = raw[4:4 + n]
    return mem


def run(sim, scenario, out, extra):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [sim, "--scenario", scenario, "-q", "-o", out] + extra   # the run writes radio.pcap
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exit {p.returncode}: {p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def pcap_frames(path):
    data = open(path, "rb").read()
    off, frames = 24, []
    while off + 16 <= len(data):
        incl = struct.unpack_from("<I", data, off + 8)[0]
        frames.append(data[off + 16:off + 16 + incl])
        off += 16 + incl
    return frames


def trace_rows(out):
    return [l for l in open(os.path.join(out, "trace.csv")) if not l.startswith("#")]


def main():
    global LEVEL
    sim, scenario, work = sys.argv[1:4]
    LEVEL = int(sys.argv[4]) if len(sys.argv) > 4 else LEVEL
    os.makedirs(work, exist_ok=True)
    dump = os.path.join(work, "eeprom")
    plain = run(sim, scenario, os.path.join(work, "plain"), ["--dump-eeprom", dump])
    assert plain["security"] == "off", plain["security"]
    extra = []
    for name in sorted(os.listdir(dump)):
        node = name.split("-")[1].split(".")[0]
        mem = read_hex(os.path.join(dump, name))
        mem[0x300:0x300 + 24] = key_block()
        path = os.path.join(work, f"node-{node}.keyed.bin")
        open(path, "wb").write(bytes(mem))
        extra += ["--eeprom", f"{node}={path}"]
    sec_out = os.path.join(work, "secured")
    sec = run(sim, scenario, sec_out, extra)
    fails = []
    if sec["security"] != "on":
        fails.append(f"summary security is {sec['security']}, not on")
    if trace_rows(os.path.join(work, "plain")) != trace_rows(sec_out):
        fails.append("trace.csv differs from the unsecured run")
    for a, b in zip(plain["robots"], sec["robots"]):
        for k in ("escaped", "escape_slot", "elapsed", "collisions"):
            if a[k] != b[k]:
                fails.append(f"robot {a['id']} {k}: {a[k]} unsecured, {b[k]} secured")
    nodes = [(r["id"], r["security"]) for r in sec["robots"]] + [("assistance", sec["assistance"]["security"])]
    for who, s in nodes:
        dropped = {k: v for k, v in s.items() if k != "on" and v}
        if not s["on"] or dropped:
            fails.append(f"node {who}: security {s}")
    frames = pcap_frames(os.path.join(sec_out, "radio.pcap"))
    unsecured = [f for f in frames if len(f) < 15 or not (f[0] & 0x08) or (f[1] >> 4) & 3 != 1 or f[9] != 0x08 | LEVEL]
    if not frames or unsecured:
        fails.append(f"{len(unsecured)} of {len(frames)} frames on air not secured at level {LEVEL}")
    # The radio wrote a MIC (the firmware loads zeros in its place) and encrypted the message
    # (in the clear it starts with the flooding header's version, 2).
    no_mic = [f for f in frames if f[-6:-2] == bytes(4)]
    clear = [f for f in frames if f[15] == 2 and f[16] in (1, 2, 3)]
    if LEVEL < 4:   # MIC only: the message stays in the clear
        clear = [f for f in frames if f not in clear]
    if no_mic or len(clear) > len(frames) // 20:
        fails.append(f"{len(no_mic)} frames without a MIC, {len(clear)} encrypted or not as level {LEVEL} says, "
                     f"of {len(frames)}")
    plain_frames = pcap_frames(os.path.join(work, "plain", "radio.pcap"))
    if any(f[0] & 0x08 for f in plain_frames):
        fails.append("the unsecured run sent secured frames")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        return 1
    print(f"secured {os.path.basename(scenario)}: trace identical ({len(trace_rows(sec_out)) - 1} rows), "
          f"{len(frames)} frames on air all secured (level {LEVEL}), no drops; slots {sec['slots']} "
          f"(unsecured {plain['slots']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

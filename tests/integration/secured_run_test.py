#!/usr/bin/env python3
"""A scenario run with every node keyed (security on) under simavr against the same run without
keys, both as a user starts them: `alley-sim --scenario S` and `alley-sim --scenario S --keys
FILE`. Every frame on air must carry the security bit at the key file's level (802.15.4-2006,
auxiliary header, key id mode 1) with a MIC the radio wrote, no node may count a dropped frame,
and with --same-trace the robots' slot-by-slot trace (positions, actions, collisions, elapsed
time) must be identical; without it every robot must still escape as it does unsecured.

Usage: secured_run_test.py ALLEY_SIM SCENARIO WORK_DIR [LEVEL (5)] [--same-trace]
"""
import json
import os
import shutil
import struct
import subprocess
import sys

KEY_HEX = "000102030405060708090a0b0c0d0e0f"   # a test key (never a fleet's)
LEVEL = 5


def write_key_file(path, level):
    with open(path, "w") as f:
        f.write(f'[fleet]\nkey = "{KEY_HEX}"\nkey_index = 1\nlevel = {level}\ndemo = true\n')
    os.chmod(path, 0o600)


def run(sim, scenario, out, extra):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [sim, "--scenario", scenario, "-q", "-o", out] + extra   # the run writes radio.pcap
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exit {p.returncode}: {p.stderr[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), p.stderr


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
    args = [a for a in sys.argv[1:] if a != "--same-trace"]
    same_trace = "--same-trace" in sys.argv
    sim, scenario, work = args[:3]
    LEVEL = int(args[3]) if len(args) > 3 else LEVEL
    os.makedirs(work, exist_ok=True)
    plain, plain_err = run(sim, scenario, os.path.join(work, "plain"), [])
    fails = []
    if plain["security"] != "off" or "security OFF" not in plain_err:
        fails.append(f"the run without keys: summary security {plain['security']}, stderr {plain_err[-300:]!r}")
    keys = os.path.join(work, "fleet-key.toml")
    write_key_file(keys, LEVEL)
    sec_out = os.path.join(work, "secured")
    sec, _ = run(sim, scenario, sec_out, ["--keys", keys])
    if sec["security"] != "on":
        fails.append(f"summary security is {sec['security']}, not on")
    same = trace_rows(os.path.join(work, "plain")) == trace_rows(sec_out)
    if same_trace and not same:
        fails.append("trace.csv differs from the unsecured run")
    for a, b in zip(plain["robots"], sec["robots"]):
        for k in ("escaped", "escape_slot", "elapsed", "collisions") if same_trace else ("escaped",):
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
    print(f"secured {os.path.basename(scenario)}: trace {'identical' if same else 'different'} "
          f"({len(trace_rows(sec_out)) - 1} rows), escape slots {[r['escape_slot'] for r in sec['robots']]} "
          f"(unsecured {[r['escape_slot'] for r in plain['robots']]}), "
          f"{len(frames)} frames on air all secured (level {LEVEL}), no drops; slots {sec['slots']} "
          f"(unsecured {plain['slots']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

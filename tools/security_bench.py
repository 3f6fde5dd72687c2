#!/usr/bin/env python3
"""What security costs on the test-bed (docs/security.md, "Cost"): testbed-3 under simavr
without keys, then with every node keyed at level 5 (ENC-MIC-32) and at level 1 (MIC-32).
Per run: slots, frames on air, air time per slot (each frame's PPDU: 4 preamble + SFD + length
byte + MPDU at 32 us a byte, from radio.pcap), and the CPU's awake time per frame against the
unsecured run, in cycles at 7.3728 MHz (summary.json cpu_awake, all robots). The keyed runs are
`alley-sim --keys FILE` with a key file of that level (docs/security.md, "Keys").
Usage: security_bench.py BUILD_DIR"""
import json
import os
import struct
import subprocess
import sys
import tempfile

F_CPU = 7372800
KEY_HEX = "c0c1c2c3c4c5c6c7c8c9cacbcccdcecf"   # the published demo key: a bench, not a fleet


def write_key_file(path, level):
    with open(path, "w") as f:
        f.write(f'[fleet]\nkey = "{KEY_HEX}"\nkey_index = 1\nlevel = {level}\ndemo = true\n')
    os.chmod(path, 0o600)


def run(sim, scenario, out, extra):
    subprocess.run([sim, "--scenario", scenario, "-q", "-o", out] + extra, check=True, capture_output=True)
    s = json.load(open(os.path.join(out, "summary.json")))
    data = open(os.path.join(out, "radio.pcap"), "rb").read()
    off, frames, air_us = 24, 0, 0
    while off + 16 <= len(data):
        n = struct.unpack_from("<I", data, off + 8)[0]
        frames += 1
        air_us += (6 + n) * 32
        off += 16 + n
    awake = sum(r["cpu_awake"] for r in s["robots"]) * s["simulated_s"]
    return s, frames, air_us, awake


def ram_parts(root):
    """The static RAM of security's parts in the robot image: tools/security/ram_probe.cpp built
    with the firmware's flags, each array's size from avr-nm."""
    probe = os.path.join(root, "tools", "security", "ram_probe.cpp")
    with tempfile.TemporaryDirectory() as tmp:
        obj = os.path.join(tmp, "ram_probe.o")
        subprocess.run(["avr-g++", "-mmcu=atmega128", "-DF_CPU=7372800UL", "-Os", "-std=gnu++14", "-fno-exceptions",
                        "-fno-rtti", "-I", os.path.join(root, "firmware"),
                        "-I", os.path.join(root, "firmware", "boards", "robot"),
                        "-I", os.path.join(root, "hal", "include"), "-c", probe, "-o", obj], check=True)
        out = subprocess.run(["avr-nm", "-S", obj], capture_output=True, text=True, check=True).stdout
    parts = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) == 4 and f[3].startswith("ram_"):
            parts[f[3][4:].replace("_", " ")] = int(f[1], 16)
    return parts


def main():
    build = sys.argv[1]
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    sim = os.path.join(build, "host-sim", "alley-sim")
    scenario = os.path.join(os.path.dirname(__file__), "..", "scenarios", "testbed-3.toml")
    print("== security cost on testbed-3 under simavr (tools/security_bench.py)")
    with tempfile.TemporaryDirectory() as tmp:
        base = run(sim, scenario, os.path.join(tmp, "plain"), [])
        rows = [("off", base)]
        for level in (5, 1):
            keys = os.path.join(tmp, f"keys-l{level}.toml")
            write_key_file(keys, level)
            rows.append((f"level {level}", run(sim, scenario, os.path.join(tmp, f"l{level}"), ["--keys", keys])))
    print(f"{'security':<9} {'slots':>5} {'frames':>6} {'B/frame':>7} {'air ms/slot':>11} {'robot CPU awake s':>17} {'extra cycles/frame':>18}")
    _, f0, _, a0 = base
    for name, (s, frames, air_us, awake) in rows:
        extra = "-" if name == "off" else f"{(awake - a0) * F_CPU / frames:.0f}"
        print(f"{name:<9} {s['slots']:>5} {frames:>6} {air_us / 32 / frames - 6:>7.1f} {air_us / 1000 / s['slots']:>11.2f} "
              f"{awake:>17.3f} {extra:>18}")
    print("(extra cycles/frame: the robots' awake time above the unsecured run's, over the frames on air;"
          " each frame is encrypted once and checked by every robot that hears it)")
    parts = ram_parts(root)
    print("static RAM security takes in the robot image (sizeof, avr-g++): " +
          ", ".join(f"{name} {size} B" for name, size in parts.items()) + f"; {sum(parts.values())} B in all")


if __name__ == "__main__":
    main()

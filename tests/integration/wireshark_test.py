#!/usr/bin/env python3
"""Wireshark knows alley (tools/wireshark/alley.lua, docs/radio.md "Reading a capture in Wireshark").

dissector: the test-bed run (testbed-3): every frame alley; then one whose nodes have booted many
  times (boot counts 255, 16, 64, 34 in their EEPROM: epochs 0, 17, 65, 35, which LwMesh's
  heuristic takes for its endpoint byte): without the dissector tshark shows its frames as LwMesh;
  with only `-X lua_script:alley.lua` every data frame decodes as alley, none as LwMesh, none
  malformed, the robots' frames are all their radios sent, and the fields agree with the run's uart.log: each origin's epoch, each slot message the
  beacon logged (`flood tx slot=N seq=S`: origin, seq, slot, hops left 32) and each flood message
  a node logged as received (`flood rx o=O s=S h=H`: a frame from another node with that origin,
  seq and hops left 33 - H). With the PAN preference set elsewhere the heuristic alone takes every
  frame, before LwMesh's. Then a secured run (the demo key): with the key table
  (alley_wireshark_keys.py) every frame decrypts and decodes as alley; without it none does.
tap: `alley-sim --pcap-tap` on a line of four: tshark shows wpan-tap with FCS type 16-bit, channel
  26 page 0, an LQI and an RSS per frame, the RSS the log-distance path loss from the sender to the
  middle of the line for every frame at LQI 110 (SINR 20 dB or more), and the dissector decodes every
  frame as alley.
setup: `./alley setup --wireshark` with a fresh HOME puts alley.lua into ~/.config/wireshark/plugins
  (twice: the same file), says so, and tshark started with that HOME decodes alley without -X (and
  with -X as well, without a Lua error: the script loaded twice steps aside); with
  WIRESHARK_CONFIG_DIR set, into its plugins folder.

usage: wireshark_test.py --sim ALLEY_SIM --root CHECKOUT --work DIR CASE
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

HOP_LIMIT = 32   # firmware/app/radio_link.hpp kHopLimit: an originated message's hops left
BOOT_COUNTS = {1: 16, 2: 64, 3: 34, 254: 255}   # the stored counts; this boot is count + 1


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def run(cmd, env=None, ok=(0,)):
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if p.returncode not in ok:
        fail(f"{' '.join(map(str, cmd))}: exit {p.returncode}: {p.stderr[-2000:]}")
    return p


def tshark(pcap, *args, env=None):
    return run(["tshark", "-r", str(pcap), *args], env=env).stdout


def fields(pcap, names, *args, env=None):
    """One dict per frame: the first occurrence of each field ('' when absent)."""
    cols = [a for n in names for a in ("-e", n)]
    out = tshark(pcap, *args, "-T", "fields", "-E", "separator=\t", "-E", "occurrence=f", *cols, env=env)
    return [dict(zip(names, line.split("\t"))) for line in out.splitlines()]


def crc16_ccitt_false(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def add_boot_record(hex_path, count):
    """An Intel HEX record at 0x0080: the boot record of firmware/core/boot_record.hpp."""
    rec = bytes([0xB0, 1]) + count.to_bytes(4, "little")
    rec += crc16_ccitt_false(rec).to_bytes(2, "little")
    line = bytes([len(rec), 0x00, 0x80, 0x00]) + rec
    line = ":" + line.hex().upper() + f"{(-sum(line)) & 0xFF:02X}"
    lines = hex_path.read_text().split()
    hex_path.write_text("\n".join(lines[:-1] + [line, lines[-1]]) + "\n")   # before the EOF record


def tx_frames(summary):
    return sum(int(n) for n in re.findall(r'"tx_frames": (\d+)', summary.read_text()))


def uart(path):
    """(node id, message) per line of uart.log."""
    for line in path.read_text().splitlines():
        m = re.match(r"\s*[\d.]+ n(\d+)\s+(.*)", line)
        if m:
            yield int(m.group(1)), m.group(2)


def booted_testbed(args, work):
    """testbed-3 with stored boot counts: its capture, uart.log and summary.json."""
    scenario = Path(args.root) / "scenarios/testbed-3.toml"
    dump = work / "eeprom"
    run([args.sim, "--scenario", scenario, "-q", "-o", work / "plain", "--dump-eeprom", dump])
    eeprom = []
    for node, count in BOOT_COUNTS.items():
        add_boot_record(dump / f"node-{node}.eeprom.hex", count)
        eeprom += ["--eeprom", f"{node}={dump / f'node-{node}.eeprom.hex'}"]
    run([args.sim, "--scenario", scenario, "-q", "-o", work / "run", *eeprom])
    return work / "run"


def check_uart_fields(frames, log):
    epochs = {n: int(m.group(1)) for n, line in log if (m := re.search(r"radio ok .* epoch=(\d+)", line))}
    for node, count in BOOT_COUNTS.items():
        if epochs.get(node) != (count + 1) % 256:
            fail(f"node {node} booted with epoch {epochs.get(node)}, its stored count was {count}")
    for f in frames:
        if int(f["alley.epoch"]) != epochs[int(f["alley.origin"])]:
            fail(f"frame {f['frame.number']}: epoch {f['alley.epoch']}, its origin logged {epochs}")
    key = {(int(f["wpan.src16"], 16), int(f["alley.origin"]), int(f["alley.seq"]), int(f["alley.hops_left"]),
            f["alley.slot.number"]) for f in frames}
    by_copy = {(o, s, h) for (_, o, s, h, _) in key}
    senders = {(src, o, s, h) for (src, o, s, h, _) in key}
    tx = rx = 0
    for node, line in log:
        if m := re.match(r"flood tx slot=(\d+) seq=(\d+)", line):
            tx += 1
            if (node, node, int(m.group(2)), HOP_LIMIT, m.group(1)) not in key:
                fail(f"n{node} '{line}': no such slot message in the capture")
        elif m := re.match(r"flood rx o=(\d+) s=(\d+) h=(\d+)", line):
            rx += 1
            o, s, h = int(m.group(1)), int(m.group(2)), HOP_LIMIT + 1 - int(m.group(3))
            if (o, s, h) not in by_copy or not any(src != node for (src, o2, s2, h2) in senders
                                                    if (o2, s2, h2) == (o, s, h)):
                fail(f"n{node} '{line}': no frame from another node with origin {o} seq {s} hops left {h}")
    if tx < 40 or rx < 400:
        fail(f"only {tx} slot messages sent and {rx} received in the log")
    return tx, rx


def case_dissector(args, work):
    lua = Path(args.root) / "tools/wireshark/alley.lua"
    out = booted_testbed(args, work)
    pcap = out / "radio.pcap"
    plain = fields(pcap, ["frame.protocols"])
    lwm_without = sum("lwm" in f["frame.protocols"] for f in plain)
    if lwm_without == 0:
        fail("without the dissector no frame dissects as LwMesh: the capture does not show the problem")
    names = ["frame.number", "frame.protocols", "wpan.frame_type", "wpan.src16", "alley.origin", "alley.seq",
             "alley.hops_left", "alley.epoch", "alley.type", "alley.slot.number", "_ws.expert.message"]
    frames = fields(pcap, names, "-X", f"lua_script:{lua}")
    robots_sent = tx_frames(out / "summary.json")   # the robots' radios (the beacon's are not in it)
    from_robots = sum(int(f["wpan.src16"], 16) in BOOT_COUNTS and int(f["wpan.src16"], 16) != 254 for f in frames)
    if from_robots != robots_sent:
        fail(f"{from_robots} frames from the robots in the capture, their radios sent {robots_sent}")
    data = [f for f in frames if f["wpan.frame_type"] == "0x0001"]
    alley = [f for f in data if f["frame.protocols"].endswith(":alley")]
    lwm = [f for f in frames if "lwm" in f["frame.protocols"]]
    expert = [f for f in frames if f["_ws.expert.message"]]
    if len(alley) != len(data) or lwm or expert:
        bad = [f for f in data if f not in alley] + lwm + expert
        fail(f"{len(alley)} of {len(data)} data frames alley, {len(lwm)} LwMesh, {len(expert)} with expert "
             f"info; first: {bad[0]}")
    tx, rx = check_uart_fields(alley, list(uart(out / "uart.log")))
    # The same run as `alley-sim --scenario scenarios/testbed-3.toml` gives it (every epoch 1).
    fresh = fields(work / "plain/radio.pcap", ["frame.protocols"], "-X", f"lua_script:{lua}")
    if not fresh or any(f["frame.protocols"] != "wpan:alley" for f in fresh):
        fail(f"the plain test-bed run: {sorted({f['frame.protocols'] for f in fresh})}")
    # The PAN preference elsewhere: the heuristic alone still takes every frame before LwMesh's.
    heur = fields(pcap, ["frame.protocols"], "-X", f"lua_script:{lua}", "-o", "alley.pan_id:1")
    if any(f["frame.protocols"] != "wpan:alley" for f in heur):
        fail(f"by the heuristic: {sorted({f['frame.protocols'] for f in heur})}")
    print(f"dissector: {len(frames)} frames ({len(data)} data, {len(frames) - len(data)} other), "
          f"{len(alley)} decoded as alley ({100 * len(alley) // len(data)} %), 0 as LwMesh "
          f"({lwm_without} without the dissector), also by the heuristic alone; {tx} slot tx and {rx} flood rx "
          f"lines of uart.log found; the plain run (epoch 1): {len(fresh)} of {len(fresh)} frames alley")
    secured(args, work, lua)


def secured(args, work, lua):
    root = Path(args.root)
    keys, scenario = root / "scenarios/keys/demo.toml", root / "scenarios/testbed-3.toml"
    run([args.sim, "--scenario", scenario, "-q", "-d", "20", "-o", work / "secured", "--keys", keys], ok=(0, 3))
    opts = run(["/usr/bin/python3", root / "tools/wireshark/alley_wireshark_keys.py", "--keys", keys,
                "--scenario", scenario, "--tshark-options"]).stdout
    tables = re.findall(r"-o '([^']*)'", opts)   # the key tables only, no heuristic turned off
    env = dict(os.environ, WIRESHARK_CONFIG_DIR=str(work / "wireshark-empty"))
    pcap = work / "secured/radio.pcap"
    names = ["frame.protocols", "wpan.security"]
    with_key = fields(pcap, names, "-X", f"lua_script:{lua}", *[a for t in tables for a in ("-o", t)], env=env)
    no_key = fields(pcap, names, "-X", f"lua_script:{lua}", env=env)
    decoded = sum(f["frame.protocols"].endswith(":alley") for f in with_key)
    if not with_key or any(f["wpan.security"] != "1" for f in with_key) or decoded != len(with_key):
        fail(f"secured run: {decoded} of {len(with_key)} frames decrypted and decoded as alley")
    if any("alley" in f["frame.protocols"] or "lwm" in f["frame.protocols"] for f in no_key):
        fail("secured run without the key: ciphertext decoded as alley or LwMesh")
    print(f"secured: {decoded} of {len(with_key)} secured frames decoded as alley with the key, 0 without it")


def case_tap(args, work):
    lua = Path(args.root) / "tools/wireshark/alley.lua"
    pcap, spacing = work / "tap.pcap", 10.0
    run([args.sim, "-n", "3", "--beacon", "--radio", "line", "--spacing", str(spacing), "-d", "17", "-q",
         "-o", work / "run", "--pcap", pcap, "--pcap-tap"])
    names = ["frame.protocols", "wpan-tap.fcs_type", "wpan-tap.ch_num", "wpan-tap.ch_page", "wpan-tap.rss",
             "wpan-tap.lqi", "wpan.fcs_ok", "wpan.src16"]
    frames = fields(pcap, names, "-X", f"lua_script:{lua}")
    if len(frames) < 15 or len(frames) != tx_frames(work / "run/summary.json"):
        fail(f"{len(frames)} frames in the capture, the radios sent {tx_frames(work / 'run/summary.json')}")
    ids = [1, 2, 3, 254]   # --radio line: x = index * spacing in id order, the beacon last
    middle = spacing * (len(ids) - 1) / 2
    checked = 0
    for n, f in enumerate(frames, 1):
        if not f["frame.protocols"].startswith("wpan-tap") or not f["frame.protocols"].endswith(":alley"):
            fail(f"frame {n}: {f['frame.protocols']}, not wpan-tap carrying alley")
        if (f["wpan-tap.fcs_type"], f["wpan-tap.ch_num"], f["wpan-tap.ch_page"], f["wpan.fcs_ok"]) != ("1", "26", "0", "1"):
            fail(f"frame {n}: FCS type, channel, page, FCS ok {f}")
        if not f["wpan-tap.rss"] or not 50 <= int(f["wpan-tap.lqi"]) <= 110:
            fail(f"frame {n}: RSS '{f['wpan-tap.rss']}' LQI '{f['wpan-tap.lqi']}'")
        if f["wpan-tap.lqi"] == "110":   # SINR >= 20 dB: the RSS is its own power (0 dBm sent) to 0.05 dB
            d = max(0.1, abs(ids.index(int(f["wpan.src16"], 16)) * spacing - middle))
            want = -(40.0 + 30.0 * math.log10(d))
            if abs(float(f["wpan-tap.rss"]) - want) > 0.05:
                fail(f"frame {n} from {f['wpan.src16']}: RSS {f['wpan-tap.rss']} dBm, path loss says {want:.2f}")
            checked += 1
    rss = sorted({round(float(f["wpan-tap.rss"]), 1) for f in frames})
    print(f"tap: {len(frames)} frames, all wpan-tap channel 26 with RSS and LQI, all alley; RSS of the {checked} "
          f"frames at LQI 110 as the path loss to the middle predicts; RSS values {rss} dBm")


def case_setup(args, work):
    home = work / "home"
    env = {k: v for k, v in os.environ.items() if k not in ("XDG_CONFIG_HOME", "WIRESHARK_CONFIG_DIR")}
    env["HOME"] = str(home)
    alley = Path(args.root).resolve() / "alley"
    plugin = home / ".config/wireshark/plugins/alley.lua"
    for _ in range(2):   # idempotent
        p = run([alley, "setup", "--wireshark"], env=env)
        if str(plugin) not in p.stderr:
            fail(f"setup did not say where the dissector went: {p.stderr}")
    if plugin.read_bytes() != (Path(args.root) / "tools/wireshark/alley.lua").read_bytes():
        fail(f"{plugin} is not tools/wireshark/alley.lua")
    pcap = work / "air.pcap"
    run([args.sim, "-n", "2", "--beacon", "--radio", "line", "-d", "2", "-q", "-o", work / "run", "--pcap", pcap])
    protocols = tshark(pcap, "-T", "fields", "-e", "frame.protocols", env=env).split()
    if not protocols or any(not p.endswith(":alley") for p in protocols):
        fail(f"tshark with the installed plugin: {sorted(set(protocols))}")
    # WIRESHARK_CONFIG_DIR, when set, is Wireshark's personal configuration: the plugin goes there.
    conf_env = dict(env, WIRESHARK_CONFIG_DIR=str(work / "wireshark-conf"))
    run([alley, "setup", "--wireshark"], env=conf_env)
    in_conf = tshark(pcap, "-T", "fields", "-e", "frame.protocols", env=conf_env).split()
    if not (work / "wireshark-conf/plugins/alley.lua").is_file() or in_conf != protocols:
        fail(f"with WIRESHARK_CONFIG_DIR: {sorted(set(in_conf))}")
    # Installed and given with -X as well: the installed one decodes, no Lua error.
    lua = Path(args.root) / "tools/wireshark/alley.lua"
    p = run(["tshark", "-r", pcap, "-X", f"lua_script:{lua}", "-T", "fields", "-e", "frame.protocols"], env=env)
    if "Lua" in p.stderr or p.stdout.split() != protocols:
        fail(f"tshark with the installed plugin and -X: {p.stderr[-500:]} {sorted(set(p.stdout.split()))}")
    print(f"setup: {plugin} installed twice (the same file); tshark decodes {len(protocols)} frames as alley, "
          f"with -X lua_script as well")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("case", choices=["dissector", "tap", "setup"])
    args = ap.parse_args()
    if not shutil.which("tshark"):
        print("tshark not installed (./alley setup)")
        sys.exit(77)
    work = Path(args.work) / args.case
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    os.environ["WIRESHARK_CONFIG_DIR"] = str(work / "wireshark")   # never the user's own profiles
    {"dissector": case_dissector, "tap": case_tap, "setup": case_setup}[args.case](args, work)


if __name__ == "__main__":
    main()

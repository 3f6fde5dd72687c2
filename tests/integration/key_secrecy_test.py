#!/usr/bin/env python3
"""key_secrecy_test.py SIM EEPROM_TOOL SOURCE_DIR WORK: the fleet key never leaves the EEPROM.

Runs a secured testbed-3 (alley-sim --keys, the demo key file and a random key made here)
with --dump-eeprom, and alley-eeprom dump/fleet on the results, then looks for the key in
every output file (logs, UART, summary, trace, pcap, fleet.json) and in stdout/stderr: as
hex in either case, with or without separators between the bytes, and as raw bytes, also
any 6 bytes of it in a row. The EEPROM dumps must hold it (they are the EEPROM image: the
positive control that the search finds it) and be mode 0600; the run without keys must say
security OFF. Exit 0 when all holds, 1 with every failure listed."""
import os
import re
import secrets
import stat
import subprocess
import sys

sim, eeprom_tool, src, work = sys.argv[1:5]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def run(cmd, name):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    check(p.returncode == 0, "%s: exit %d: %s" % (name, p.returncode, p.stderr.decode(errors="replace")[-600:]))
    return p.stdout + p.stderr


def leaks(data, key):
    """Where `data` (bytes) holds the key or 6 bytes of it in a row: raw, or as hex."""
    found = []
    text = data.decode("latin-1").lower()
    for i in range(len(key) - 5):
        part = key[i:i + 6]
        if part in data:
            found.append("raw bytes %d-%d" % (i, i + 5))
        if re.search(r"[\s:,.\-_]?".join(re.escape("%02x" % b) for b in part), text):
            found.append("hex bytes %d-%d" % (i, i + 5))
    return found


def scan(label, data, key):
    for f in leaks(data, key):
        failures.append("%s holds the key (%s)" % (label, f))


def files_under(d):
    for root, _, names in os.walk(d):
        for n in names:
            yield os.path.join(root, n)


def secured_run(name, key_file, key):
    out, dump = os.path.join(work, name, "out"), os.path.join(work, name, "eeprom")
    console = run([sim, "--scenario", os.path.join(src, "scenarios", "testbed-3.toml"), "--keys", key_file,
                   "-o", out, "--dump-eeprom", dump], name + ": alley-sim")
    check(b"security OFF" not in console, name + ": a run with keys says security OFF")
    scan(name + ": alley-sim stdout/stderr", console, key)
    outputs = list(files_under(out))
    for want in ("summary.json", "trace.csv", "uart.log", "radio.pcap", "node-1.log", "node-254.log"):
        check(os.path.join(out, want) in outputs, "%s: no %s (the scan would miss it)" % (name, want))
    for path in outputs:
        with open(path, "rb") as f:
            scan("%s: %s" % (name, os.path.relpath(path, work)), f.read(), key)
    with open(os.path.join(out, "summary.json")) as f:
        check('"security": "on"' in f.read(), name + ': summary.json does not say "security": "on"')
    dumps = sorted(files_under(dump))
    check(len(dumps) == 4, "%s: %d EEPROM dumps, not 4" % (name, len(dumps)))
    for path in dumps:
        with open(path, "rb") as f:
            check(leaks(f.read(), key), "%s: %s does not hold the key (the search is broken)" % (name, path))
        check(stat.S_IMODE(os.stat(path).st_mode) == 0o600, "%s: %s is not mode 0600" % (name, path))
        for args in (["dump", path], ["dump", path, "--json"]):
            shown = subprocess.run([eeprom_tool] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            scan("%s: alley-eeprom %s" % (name, " ".join(args[:1] + args[2:])), shown.stdout + shown.stderr, key)
            check(args[-1] == "--json" or b"key: present (index 1, level 5)" in shown.stdout,
                  "%s: alley-eeprom dump %s does not say the key is present" % (name, path))
    fleet_dir = os.path.join(work, name, "fleet")
    console = run([eeprom_tool, "fleet", "--scenario", os.path.join(src, "scenarios", "testbed-3.toml"),
                   "--keys", key_file, "-o", fleet_dir, "--json"], name + ": alley-eeprom fleet")
    scan(name + ": alley-eeprom fleet stdout/stderr", console, key)
    with open(os.path.join(fleet_dir, "fleet.json"), "rb") as f:
        scan(name + ": fleet.json", f.read(), key)


def main():
    os.makedirs(work, exist_ok=True)
    demo = os.path.join(src, "scenarios", "keys", "demo.toml")
    secured_run("demo", demo, bytes(range(0xC0, 0xD0)))
    key = secrets.token_bytes(16)
    own = os.path.join(work, "fleet-key.toml")
    fd = os.open(own, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as f:
        f.write('[fleet]\nkey = "%s"\nkey_index = 1\nlevel = 5\n' % key.hex().upper())
    secured_run("random", own, key)
    p = subprocess.run([sim, "--scenario", os.path.join(src, "scenarios", "testbed-3.toml"), "-q",
                        "-o", os.path.join(work, "off")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = [l for l in p.stderr.splitlines() if "security OFF" in l]
    check(lines == ["alley-sim: security OFF: no key file (--keys); anyone in radio range can steer the fleet"],
          "the run without keys: stderr %r" % p.stderr[-400:])
    with open(os.path.join(work, "off", "summary.json")) as f:
        check('"security": "off"' in f.read(), 'the run without keys: summary.json does not say "security": "off"')
    for f in failures:
        print("FAIL: " + f)
    print("key_secrecy_test: %s" % ("ok" if not failures else "%d failures" % len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

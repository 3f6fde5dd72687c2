"""Flashing node after node for alley flash: a progress line per node, the final table, the
manifest (--resume), the read-back check (--verify-only) and the serial monitor after."""
import json
import os
import re
import subprocess
import sys
import time

import fleet
import fuse_steps
from avrdude_run import Avrdude, FlashError, say

MONITOR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "monitor", "alley_monitor.py")


def flash_node(args, node, workdir):
    """Writes and verifies one node; returns what was written, for its progress line."""
    avrdude = Avrdude(args, port=node["port"])
    if args.fuses:
        fuse_steps.program_fuses(avrdude, args, workdir)
    # avrdude erases the chip (EEPROM too: the board keeps EESAVE unprogrammed) before writing
    # flash, and verifies every memory it writes.
    out = avrdude.run(["flash:w:%s:i" % node["image_path"], "eeprom:w:%s:i" % node["eeprom_path"]], "flashing")
    if args.dry_run:
        return "dry run, EEPROM image " + node["eeprom_path"]
    m = re.search(r"(\d+) bytes of flash verified", out)
    e = re.search(r"(\d+) bytes of eeprom verified", out)
    if not (m and e):
        raise FlashError("flashing: avrdude finished without reporting both flash and EEPROM verified")
    return "flash %s B and EEPROM %s B written and verified" % (m.group(1), e.group(1))


def monitor(args, port, image=None):
    """The monitor on `port`; its log tokens expanded with the ELF beside the HEX `image`."""
    if port.startswith("net:") or port == "usb":
        raise FlashError("--monitor needs the robot's serial port; %s is not one" % port, 2)
    cmd = [sys.executable, MONITOR, "--port", port]
    elf = os.path.splitext(image)[0] + ".elf" if image else None
    if elf and os.path.isfile(elf):
        cmd += ["--image", elf]
    if args.monitor_until:
        cmd += ["--until", args.monitor_until]
    if args.monitor_seconds is not None:
        cmd += ["--duration", str(args.monitor_seconds)]
    say("serial monitor on %s (Ctrl-C ends it)" % port)
    return subprocess.call(cmd)


def flash_single(args, node):
    try:
        result = flash_node(args, node, args.work_dir)
    except FlashError as e:
        print("%s: FAILED, %s" % (node["describe"], e), flush=True)
        return e.code
    print("%s: ok, %s" % (node["describe"], result), flush=True)
    return monitor(args, node["port"], node["image_path"]) if args.monitor and not args.dry_run else 0


def print_table(rows):
    head = ("node", "label", "port", "image", "image sha256", "EEPROM sha256", "result")
    widths = [max(len(str(r[i])) for r in [head] + rows) for i in range(len(head))]
    for r in [head] + rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip(), flush=True)


def nodes_to_do(args, plan, manifest_path):
    """All nodes, or with --resume those the manifest does not hold as written with today's images."""
    if not args.resume:
        return plan["nodes"], {}
    old = fleet.Manifest.load(manifest_path)
    if old.get("scenario", {}).get("sha256") != plan["scenario"]["sha256"] or old.get("run") != args.run:
        raise FlashError("--resume: %s was written for another scenario file or run; flash without --resume" %
                         manifest_path, 2)
    todo = []
    for node in plan["nodes"]:
        was = old["nodes"].get(str(node["id"]))
        if was and was["result"] == "ok" and was["image_sha256"] == node["image_sha256"] and \
                was["eeprom_sha256"] == node["eeprom_sha256"]:
            say("--resume: %s already flashed (%s)" % (fleet.node_name(node), was["time"]))
            continue
        todo.append(node)
    return todo, old["nodes"]


def flash_fleet(args, plan, manifest_path, workdir):
    todo, done_before = nodes_to_do(args, plan, manifest_path)
    manifest = fleet.Manifest(manifest_path, plan, args)
    manifest.data["nodes"] = dict(done_before)
    rows, failed, last_ok = [], 0, None
    for i, node in enumerate(todo):
        tag = "[%d/%d] %s on %s" % (i + 1, len(todo), fleet.node_name(node), node["port"])
        if args.pause and len(todo) > 1:
            sys.stderr.write("alley flash: connect %s and press Enter " % tag)
            sys.stderr.flush()
            if not sys.stdin.readline():
                raise FlashError("no more input: stopping before %s" % fleet.node_name(node))
        if not node["port"]:
            raise FlashError("%s: no port (give --port or the roster's port column)" % fleet.node_name(node), 2)
        t0 = time.monotonic()
        try:
            result, state = flash_node(args, node, workdir), "ok"
            last_ok = node
        except FlashError as e:
            failed += 1
            result, state = "FAILED, %s" % e, "failed"
        print("%s: %s%s (%.1f s)" % (tag, "ok, " if state == "ok" else "", result, time.monotonic() - t0), flush=True)
        if not args.dry_run:
            manifest.record(node, state, "" if state == "ok" else result)
        rows.append((node["id"], node.get("label", ""), node["port"], os.path.basename(node["image_path"]),
                     node["image_sha256"][:12], node["eeprom_sha256"][:12], state))
        if state == "failed" and args.stop_on_error:
            break
    if rows:
        print_table(rows)
    print("%d of %d nodes flashed%s" % (len(rows) - failed, len(todo), "" if args.dry_run else
                                        "; manifest %s" % manifest_path), flush=True)
    if failed:
        return 1
    if args.monitor and last_ok and not args.dry_run:
        return monitor(args, last_ok["port"], last_ok["image_path"])
    return 0


def identify(args, readback):
    p = subprocess.run([args.eeprom_tool, "dump", readback, "--scenario", args.scenario, "--run", str(args.run),
                        "--json"] + (["--level", args.level] if args.level else []) +
                       (["--keys", args.keys] if getattr(args, "keys", None) else []),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode == 2:
        raise FlashError("reading back: " + p.stderr.strip().replace("alley-eeprom: ", ""), 2)
    return json.loads(p.stdout).get("scenario_node")


def verify_port(args, plan, port, expect, workdir):
    """Reads the EEPROM on `port`, says which scenario node it is, and verifies its flash."""
    back = os.path.join(workdir, "readback-%s.eep.hex" % re.sub(r"[^A-Za-z0-9]+", "_", port))
    if os.path.exists(back):
        os.remove(back)
    avrdude = Avrdude(args, port=port)
    avrdude.run(["eeprom:r:%s:i" % back], "reading the EEPROM")
    if args.dry_run:
        return True
    who = identify(args, back)
    if not who:
        print("%s: holds no node of the scenario (alley-eeprom dump %s says why)" % (port, back), flush=True)
        return False
    node = next(n for n in plan["nodes"] if n["id"] == who["id"]) if any(
        n["id"] == who["id"] for n in plan["nodes"]) else None
    problems = ["%s is %s, the scenario's is %s" % (d["field"], d["got"], d["want"]) for d in who.get("differences", [])]
    if expect is not None and who["id"] != expect["id"]:
        problems.append("the roster puts %s on this port" % fleet.node_name(expect))
    flash_ok = False
    if node:
        try:
            avrdude.run(["flash:v:%s:i" % node["image_path"]], "verifying flash")
            flash_ok = True
        except FlashError as e:
            problems.append(str(e))
    name = fleet.node_name(node) if node else "node %s" % who["id"]
    if problems:
        print("%s: %s: MISMATCH\n  %s" % (port, name, "\n  ".join(problems)), flush=True)
        return False
    print("%s: %s of scenario '%s' run %d: EEPROM matches, flash matches %s" % (
        port, name, plan["scenario"]["name"], args.run, os.path.basename(node["image_path"])), flush=True)
    return flash_ok


def verify(args, plan, workdir):
    os.makedirs(workdir, exist_ok=True)
    if args.roster or args.robot is not None:
        checks = [(n["port"], n) for n in plan["nodes"]]
    else:
        checks = [(args.port, None)]   # which node is on this port?
    bad = 0
    for port, expect in checks:
        if args.pause and len(checks) > 1:
            sys.stderr.write("alley flash: connect %s and press Enter " % fleet.node_name(expect))
            sys.stderr.flush()
            sys.stdin.readline()
        try:
            bad += 0 if verify_port(args, plan, port, expect, workdir) else 1
        except FlashError as e:
            bad += 1
            print("%s: FAILED, %s" % (port, e), flush=True)
    return 1 if bad else 0

#!/usr/bin/env python3
"""alley flash: program robots with avrdude - the image into flash and the EEPROM each node
boots from, both verified; fuses only with --fuses (read back first, checked for lock-out).

A fleet comes from the scenario alley-sim runs: --scenario F.toml --roster fleet.csv writes
every node of it (robots and the assistance node) with the node and experiment blocks the
simulator boots the same node from, and with --keys FILE the fleet key block (no key file,
from --keys or the scenario's keys: a loud warning, security is off). --emit DIR writes
those images without a programmer (alley-sim boots them: see DIR/alley-sim.args);
--verify-only reads robots back and says which scenario node each is; --resume redoes only
what failed. Every file it writes is the owner's only (EEPROM images hold the key). Called
through `./alley flash`, which builds first. Stdlib only.
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from avrdude_run import Avrdude, FlashError, explain_avrdude_failure, say  # noqa: E402,F401
import batch  # noqa: E402
import fleet  # noqa: E402
import fuse_steps  # noqa: E402
import ports  # noqa: E402
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

EXIT_STATUS = """Exit status: 0 every node flashed (or verified); 1 a node failed, or a runtime failure;
2 usage error or bad input (scenario, roster, image: the message names file, line and field);
3 unsafe fuses refused; 4 a tool or image is missing (run ./alley build)."""


def legacy_config(args, workdir):
    """--robot without --scenario: the node block from the command line only (a board test)."""
    os.makedirs(workdir, exist_ok=True)
    eep = os.path.join(workdir, "robot-%s.eep.hex" % args.robot)
    cmd = [args.eeprom_tool, "make", "--id", str(args.robot), "--group", args.group, "--role", args.role,
           "--channel", str(args.channel), "--pan", str(args.pan), "--level", args.level or "NOCOMM", "-o", eep]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    except FileNotFoundError:
        raise FlashError("EEPROM tool '%s' not found: run ./alley build" % args.eeprom_tool, 4)
    if p.returncode != 0:
        raise FlashError("robot configuration: " + p.stdout.strip().replace("alley-eeprom: ", ""), 2)
    image = args.firmware or os.path.join(args.firmware_dir, "alley-%s.hex" % args.role.lower())
    if not os.path.isfile(image):
        raise FlashError("firmware image '%s' not found: run ./alley build" % image, 4)
    say("no --scenario: writing the node block only; this node has no experiment block and will not play")
    return {"id": args.robot, "role": args.role.lower(), "group": args.group, "level": args.level, "port": args.port,
            "image_path": image, "eeprom_path": eep, "label": "",
            "describe": "robot %s (group %s, %s, ch %s, pan %s, level %s)" % (
                args.robot, args.group, args.role, args.channel, args.pan, args.level or "NOCOMM")}


def resolve_port(args):
    if args.port != "auto":
        return
    found = ports.list_ports(os.environ.get("ALLEY_PORTS_ROOT", "/"))
    if not found:
        raise FlashError("--port auto: no serial port found (./alley ports lists them; plugged in?)", 1)
    if len(found) > 1:
        raise FlashError("--port auto: %d serial ports, give one with --port:\n  %s" % (
            len(found), "\n  ".join("%s  %s" % (p["port"], p["description"]) for p in found)), 2)
    args.port = found[0]["by_id"] or found[0]["port"]
    say("--port auto: %s (%s)" % (args.port, found[0]["description"]))


def parse_args(argv):
    build = os.environ.get("ALLEY_BUILD_DIR", os.path.join(HERE, "..", "..", "build"))
    ap = argparse.ArgumentParser(prog="alley flash", description=__doc__, epilog=EXIT_STATUS,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", help="the scenario TOML (as ./alley sim runs it) the fleet plays")
    ap.add_argument("--roster", help="with --scenario: CSV id[,port,label,group,level,role], one line per node")
    ap.add_argument("--robot", help="one node: with --scenario its id there; without, a board test (node block only)")
    ap.add_argument("--keys", metavar="FILE", help="the fleet key file (TOML [fleet] key, key_index, level; "
                                                   "docs/security.md): every node's EEPROM gets the key block")
    ap.add_argument("--run", type=int, default=0, help="the scenario's run index (its run seed), as alley-sim --run")
    ap.add_argument("--emit", metavar="DIR", help="write each node's flash and EEPROM image into DIR; no programmer")
    ap.add_argument("--verify-only", action="store_true", help="read robots back: which scenario node, image matches?")
    ap.add_argument("--resume", action="store_true", help="redo only the nodes the manifest does not list as ok")
    ap.add_argument("--manifest", help="manifest file (default: WORK-DIR/SCENARIO/manifest.json)")
    ap.add_argument("--monitor", action="store_true", help="then open the serial monitor on the node just flashed")
    ap.add_argument("--monitor-until", help="monitor: stop at the first line matching this regular expression")
    ap.add_argument("--monitor-seconds", type=float, help="monitor: stop after this many seconds")
    ap.add_argument("--group", default="E", help="without --scenario: E or W (default E)")
    ap.add_argument("--role", default="robot", help="without --scenario: robot or beacon (default robot)")
    ap.add_argument("--channel", default="26", help="without --scenario: radio channel 11..26 (default 26)")
    ap.add_argument("--pan", default="0xA11E", help="without --scenario: PAN id (default 0xA11E)")
    ap.add_argument("--level", help="RANDOM RANDOM-C NOCOMM TYPES STATE: with --scenario every robot at this level "
                                    "(as alley-sim --level); without, the node block's (default NOCOMM)")
    ap.add_argument("--port", help="programmer port: /dev/ttyUSB0, usb, net:HOST:PORT, or auto (the only serial port)")
    ap.add_argument("--programmer", default="avrispmkII", help="avrdude programmer id: stk500v1, mib510, avrispmkII...")
    ap.add_argument("-B", "--bitclock", help="avrdude -B: ISP clock period (slow it down for a 1 MHz part)")
    ap.add_argument("-b", "--baud", type=int, help="avrdude -b: serial baud rate of the programmer")
    ap.add_argument("--fuses", action="store_true", help="also write the robot board's fuses (read back first)")
    for f in ("lfuse", "hfuse", "efuse"):
        ap.add_argument("--" + f, help="override the board's %s (with --fuses; checked for lock-out)" % f)
    ap.add_argument("--dry-run", action="store_true", help="check everything and print the avrdude commands only")
    ap.add_argument("--stop-on-error", action="store_true", help="fleet: stop at the first failing node")
    ap.add_argument("--pause", action="store_true", help="fleet: wait for Enter before each node (robots swapped by hand)")
    ap.add_argument("--firmware", help="robots get this Intel HEX image (default: alley-ROLE.hex in --firmware-dir)")
    ap.add_argument("--firmware-dir", default=os.path.join(build, "firmware-avr"))
    ap.add_argument("--eeprom-tool", default=os.path.join(build, "tools", "eeprom", "alley-eeprom"))
    ap.add_argument("--avrdude", default=os.environ.get("ALLEY_AVRDUDE", "avrdude"))
    ap.add_argument("--work-dir", default=os.path.join(build, "flash"), help="EEPROM images, read-backs, manifest")
    ap.add_argument("-v", "--verbose", action="store_true", help="show avrdude's commands and output")
    version.add_argument(ap, "alley flash")
    args = ap.parse_args(argv)
    if (args.lfuse or args.hfuse or args.efuse) and not args.fuses:
        ap.error("--lfuse/--hfuse/--efuse need --fuses")
    if args.roster and not args.scenario:
        ap.error("--roster names nodes of a scenario: give --scenario F.toml too")
    if not args.scenario and args.robot is None:
        ap.error("give --scenario F.toml (with --roster or --robot), or --robot ID for a board test")
    if not args.emit and not args.port and not args.roster:
        ap.error("--port is needed (or a roster whose every line names its port; --port auto picks the only one)")
    if args.emit and (args.verify_only or args.resume or args.monitor):
        ap.error("--emit only writes images: it does not go with --verify-only, --resume or --monitor")
    if args.keys and not args.scenario:
        ap.error("--keys provisions a scenario's fleet: give --scenario F.toml too")
    if args.keys and not os.path.isfile(args.keys):
        ap.error("--keys %s: no such file" % args.keys)
    if (args.resume or args.verify_only or args.emit) and not args.scenario:
        ap.error("--resume, --verify-only and --emit work on a scenario's fleet: give --scenario")
    return args


def run(args):
    if args.port:
        resolve_port(args)
    if not args.scenario:
        node = legacy_config(args, args.work_dir)
        return batch.flash_single(args, node)
    workdir = os.path.join(args.work_dir, os.path.splitext(os.path.basename(args.scenario))[0])
    plan = fleet.make_plan(args, workdir)
    if plan.get("security") != "on":
        say("security OFF: no key file (--keys FILE, or the scenario's keys); anyone in radio range can steer the fleet")
    if args.emit:
        fleet.emit(plan, args.emit)
        for node in plan["nodes"]:
            print("%s: flash.hex (sha256 %s) and eeprom.hex (sha256 %s) in %s/node-%s" % (
                fleet.node_name(node), node["image_sha256"][:12], node["eeprom_sha256"][:12], args.emit, node["id"]))
        print("alley-sim boots them: build/host-sim/alley-sim --scenario %s $(cat %s/alley-sim.args)" %
              (args.scenario, args.emit))
        return 0
    if args.verify_only:
        return batch.verify(args, plan, workdir)
    return batch.flash_fleet(args, plan, args.manifest or os.path.join(workdir, "manifest.json"), workdir)


def main(argv=None):
    args = parse_args(argv)
    os.umask(0o077)   # EEPROM images and read-backs may hold the fleet key: every file is the owner's only
    try:
        return run(args)
    except FlashError as e:
        say(str(e))
        return e.code


if __name__ == "__main__":
    sys.exit(main())

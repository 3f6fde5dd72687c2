#!/usr/bin/env python3
"""`alley flash --scenario F --roster R`: a scenario's fleet from the command line to the
emulated programmers, as a user runs it - roster errors refused before anything is written,
the dry run's checks, the batch with its table and manifest, --resume, --verify-only,
--port auto and `alley ports` on a fixture /sys.

usage: fleet_test.py BUILD_DIR [unittest args]
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import flash_e2e_test as e2e  # noqa: E402  (Programmer, free_port)
import pty_test  # noqa: E402  (Programmer on a pty, avrdude)

ROOT = e2e.ROOT
SCENARIO = os.path.join(ROOT, "scenarios", "testbed-3.toml")
FLASH = os.path.join(ROOT, "tools", "flash", "alley_flash.py")
PORTS = os.path.join(ROOT, "tools", "flash", "ports.py")
BUILD = None


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


class FleetBase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="alley-fleet-test-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        e2e.BUILD = pty_test.BUILD = BUILD
        self.avrdude_log = os.path.join(self.tmp, "avrdude.calls")
        # Logs every call, then runs the real avrdude (or fails, with FAKE_FAIL set).
        self.avrdude = write(os.path.join(self.tmp, "avrdude"),
                             '#!/bin/sh\necho "$@" >> %s\n[ -n "$FAKE_FAIL" ] && exit 1\nexec avrdude "$@"\n'
                             % self.avrdude_log)
        os.chmod(self.avrdude, 0o755)

    def flash(self, *args, env=None):
        cmd = [sys.executable, FLASH, "--programmer", "stk500v1", "--work-dir", os.path.join(self.tmp, "work"),
               "--firmware-dir", os.path.join(BUILD, "firmware-avr"), "--avrdude", self.avrdude,
               "--eeprom-tool", os.path.join(BUILD, "tools", "eeprom", "alley-eeprom")] + list(args)
        e = dict(os.environ)
        e.update(env or {})
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300, env=e)
        return p.returncode, p.stdout, p.stderr

    def avrdude_calls(self):
        if not os.path.exists(self.avrdude_log):
            return []
        with open(self.avrdude_log) as f:
            return f.read().splitlines()

    def programmers(self, n):
        progs = [e2e.Programmer(self.tmp, "--sessions", "0", "--no-boot") for _ in range(n)]
        for p in progs:
            self.addCleanup(p.stop)
        return progs

    def roster(self, ports, name="fleet.csv", labels=("blue", "red", "green", "beacon")):
        rows = ["id,port,label"] + ["%s,%s,%s" % (i, p, l) for i, p, l in zip((1, 2, 3, 254), ports, labels)]
        return write(os.path.join(self.tmp, name), "# the test-bed\n" + "\n".join(rows) + "\n")

    def read_back(self, prog, name):
        path = os.path.join(self.tmp, name)
        r = e2e.avrdude(prog.address, "eeprom:r:%s:i" % path)
        self.assertEqual(r.returncode, 0, r.stdout)
        p = subprocess.run([os.path.join(BUILD, "tools", "eeprom", "alley-eeprom"), "dump", path, "--scenario",
                            SCENARIO], capture_output=True, text=True)
        return p.returncode, p.stdout


class RosterErrors(FleetBase):
    BAD = {
        "duplicate": ("id\n1\n2\n2\n3\n254\n", "bad.csv:4: column 'id': node 2 is listed twice (lines 3 and 4)"),
        "reserved_0": ("id\n0\n1\n2\n3\n254\n", "bad.csv:2: column 'id': 0 is reserved"),
        "reserved_255": ("id\n1\n2\n3\n254\n255\n", "bad.csv:6: column 'id': 255 is reserved"),
        "254_as_robot": ("id,role\n1,robot\n2,robot\n3,robot\n254,robot\n",
                         "bad.csv:5: column 'role': node 254 is the assistance node (beacon) in the scenario, not robot"),
        "not_in_scenario": ("id\n1\n2\n3\n254\n9\n", "bad.csv:6: column 'id': 9 is not a node of scenario 'testbed-3'"),
        "missing_robot": ("id\n1\n3\n254\n", "bad.csv: scenario robot 2 (group E) is not in the roster"),
        "missing_beacon": ("id\n1\n2\n3\n", "bad.csv: the scenario's assistance node 254 is not in the roster"),
        "unknown_column": ("id,colour\n1,r\n2,r\n3,g\n254,w\n", "bad.csv:1: unknown column 'colour'"),
        "group": ("id,group\n1,E\n2,W\n3,W\n254,\n", "bad.csv:3: column 'group': robot 2 is in group E in the scenario"),
        "level": ("id,level\n1,STATE\n2,STATE\n3,TYPES\n254,\n",
                  "bad.csv:4: column 'level': robot 3 plays at level STATE in the scenario"),
    }

    def test_every_roster_error_is_refused_before_anything_is_written(self):
        prog = self.programmers(1)[0]
        for case, (text, message) in sorted(self.BAD.items()):
            with self.subTest(case):
                roster = write(os.path.join(self.tmp, "bad.csv"), text)
                rc, out, err = self.flash("--scenario", SCENARIO, "--roster", roster, "--port", prog.address)
                self.assertEqual(rc, 2, out + err)
                self.assertIn(message, err)
                self.assertEqual(self.avrdude_calls(), [], "avrdude ran for a roster that fails validation")
                self.assertFalse(os.path.exists(os.path.join(self.tmp, "work", "testbed-3", "plan")), case)
        rc, out = self.read_back(prog, "untouched.hex")
        self.assertIn("status: blank", out)   # the part was never written

    def test_dry_run_checks_the_images_and_runs_no_avrdude(self):
        roster = self.roster(["net:127.0.0.1:1"] * 4)
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", roster, "--dry-run")
        self.assertEqual(rc, 0, out + err)
        self.assertEqual(self.avrdude_calls(), [])
        cmds = [l for l in out.splitlines() if l.startswith(self.avrdude)]
        self.assertEqual(len(cmds), 4, out)
        self.assertRegex(cmds[3], r"-U flash:w:\S+alley-beacon.hex:i -U eeprom:w:\S+node-254.eeprom.hex:i")
        broken = write(os.path.join(self.tmp, "broken.hex"), ":100000000C9446000C9465000C9465000C946500FF\n")
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", roster, "--dry-run", "--firmware", broken)
        self.assertEqual(rc, 2, out + err)
        self.assertIn("broken.hex' line 1: not an Intel HEX record (bad length or checksum)", err)


class FleetBatch(FleetBase):
    def test_fleet_flashed_table_manifest_and_each_robot_reads_back_as_its_node(self):
        progs = self.programmers(4)
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", self.roster([p.address for p in progs]))
        self.assertEqual(rc, 0, out + err)
        self.assertRegex(out, r"\[1/4\] robot 1 \[blue\] \(group E, order 0, STATE\) on net:\S+: ok, flash \d+ B "
                              r"and EEPROM 43 B written and verified")
        self.assertRegex(out, r"\[4/4\] assistance node 254 \[beacon\] on net:\S+: ok")
        self.assertRegex(out, r"node +label +port +image +image sha256 +EEPROM sha256 +result")
        self.assertRegex(out, r"\n3 +green +net:\S+ +alley-robot.hex +[0-9a-f]{12} +[0-9a-f]{12} +ok")
        self.assertIn("4 of 4 nodes flashed", out)
        with open(os.path.join(self.tmp, "work", "testbed-3", "manifest.json")) as f:
            manifest = json.load(f)
        self.assertEqual(sorted(manifest["nodes"]), ["1", "2", "254", "3"])
        self.assertTrue(all(n["result"] == "ok" for n in manifest["nodes"].values()))
        for prog, who in zip(progs, ("robot 1 (group E, order 0)", "robot 2 (group E, order 1)",
                                     "robot 3 (group W, order 0)", "assistance node 254")):
            rc, text = self.read_back(prog, "back.hex")
            self.assertEqual(rc, 0, text)
            self.assertIn("scenario 'testbed-3' run 0: %s: both blocks match" % who, text)

    def test_resume_redoes_only_the_failed_robot(self):
        progs = self.programmers(4)
        dead = "net:127.0.0.1:%d" % e2e.free_port()
        addresses = [p.address for p in progs]
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster",
                                  self.roster(addresses[:1] + [dead] + addresses[2:], name="first.csv"))
        self.assertEqual(rc, 1, out + err)
        self.assertRegex(out, r"\[2/4\] robot 2 \[red\] .*: FAILED, flashing: no programmer")
        self.assertIn("3 of 4 nodes flashed", out)
        before = len(self.avrdude_calls())
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", self.roster(addresses, name="fixed.csv"),
                                  "--resume")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("[1/1] robot 2 [red]", out)
        self.assertIn("1 of 1 nodes flashed", out)
        self.assertEqual(len(self.avrdude_calls()) - before, 1, self.avrdude_calls())
        self.assertIn("--resume: robot 1 [blue] (group E, order 0, STATE) already flashed", err)
        self.assertIn("both blocks match", self.read_back(progs[1], "r2.hex")[1])
        rc, out, err = self.flash("--scenario", os.path.join(ROOT, "scenarios", "1v1.toml"), "--resume",
                                  "--port", dead)
        self.assertEqual(rc, 2, out + err)   # a manifest of another scenario is never resumed
        self.assertIn("no manifest", err)

    def test_verify_only_says_which_robot_and_catches_a_swap(self):
        progs = self.programmers(4)
        addresses = [p.address for p in progs]
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", self.roster(addresses))
        self.assertEqual(rc, 0, out + err)
        rc, out, err = self.flash("--scenario", SCENARIO, "--verify-only", "--port", addresses[2])
        self.assertEqual(rc, 0, out + err)
        self.assertRegex(out, r"robot 3 \(group W, order 0, STATE\) of scenario 'testbed-3' run 0: EEPROM matches, "
                              r"flash matches alley-robot.hex")
        swapped = self.roster([addresses[1], addresses[0]] + addresses[2:], name="swapped.csv")
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", swapped, "--verify-only")
        self.assertEqual(rc, 1, out + err)
        self.assertIn("the roster puts robot 1 [blue] (group E, order 0, STATE) on this port", out)
        rc, out, err = self.flash("--scenario", SCENARIO, "--verify-only", "--port", addresses[0], "--run", "1")
        self.assertEqual(rc, 1, out + err)
        self.assertIn("experiment.run_seed is", out)   # flashed for run 0, checked against run 1


class FleetKeys(FleetBase):
    DEMO = os.path.join(ROOT, "scenarios", "keys", "demo.toml")

    def test_the_key_block_is_flashed_verified_and_never_printed(self):
        prog = self.programmers(1)[0]
        rc, out, err = self.flash("--scenario", SCENARIO, "--robot", "3", "--port", prog.address)
        self.assertEqual(rc, 0, out + err)
        self.assertIn("alley flash: security OFF: no key file", err)
        rc, out, err = self.flash("--scenario", SCENARIO, "--robot", "3", "--port", prog.address, "--keys", self.DEMO)
        self.assertEqual(rc, 0, out + err)
        self.assertNotIn("security OFF", err)
        for text in (out, err):
            self.assertNotIn("c0c1c2c3", text.lower())
        rc, text = self.read_back(prog, "keyed.hex")
        self.assertIn("key: present (index 1, level 5)", text)
        self.assertNotIn("c0 c1 c2", text.lower())
        # The frame counter's first record starts the node at 16 counters a second since 2026
        # (tools/flash/fleet.py counter_start): a node flashed again resumes above what it sent.
        start = counter_record(os.path.join(self.tmp, "keyed.hex"))
        now = 16 * (int(time.time()) - 1767225600)
        self.assertTrue(now - 16 * 900 <= start <= now, "counter record %r, now %d" % (start, now))
        rc, out, err = self.flash("--scenario", SCENARIO, "--verify-only", "--port", prog.address, "--keys", self.DEMO)
        self.assertEqual(rc, 0, out + err)
        self.assertIn("EEPROM matches", out)
        rc, out, err = self.flash("--scenario", SCENARIO, "--verify-only", "--port", prog.address)
        self.assertEqual(rc, 1, out + err)
        self.assertIn("key.status is ok, the scenario's is blank", out)
        other = write(os.path.join(self.tmp, "other.toml"), '[fleet]\nkey = "%s"\n' % ("5a" * 16))
        rc, out, err = self.flash("--scenario", SCENARIO, "--verify-only", "--port", prog.address, "--keys", other)
        self.assertEqual(rc, 1, out + err)
        self.assertIn("key.key is another key", out)
        self.assertNotIn("5a5a5a", (out + err).lower())
        for root, _, names in os.walk(os.path.join(self.tmp, "work")):
            for n in names:
                mode = os.stat(os.path.join(root, n)).st_mode & 0o777
                self.assertEqual(mode & 0o077, 0, "%s is mode %o" % (os.path.join(root, n), mode))


def counter_record(hex_path):
    """The limit of the frame counter record at EEPROM 0x0320 (core/frame_counter.hpp), or None."""
    mem = bytearray(b"\xff" * 4096)
    for line in open(hex_path):
        raw = bytes.fromhex(line.strip()[1:]) if line.startswith(":") else b""
        if len(raw) > 4 and raw[3] == 0:
            addr = (raw[1] << 8) | raw[2]
            mem[addr:addr + raw[0]] = raw[4:4 + raw[0]]
    rec = mem[0x320:0x328]
    return struct.unpack_from("<I", rec, 2)[0] if rec[:2] == b"\xfc\x01" else None


def fleet_nodes(emitted):
    with open(os.path.join(emitted, "fleet.json")) as f:
        return json.load(f)["nodes"]


def without_wall_clock(summary_path):
    with open(summary_path) as f:
        j = json.load(f)
    for k in ("wall_s", "speed"):
        j.pop(k, None)
    return j


class EmitAndBoot(FleetBase):
    """The images `alley flash` writes, booted in alley-sim: the same run as `./alley sim`."""

    def sim(self, scenario, out, *extra):
        cmd = [os.path.join(BUILD, "host-sim", "alley-sim"), "--scenario", scenario, "-q", "--out", out] + list(extra)
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)

    def check_scenario(self, name):
        scenario = os.path.join(ROOT, "scenarios", name + ".toml")
        emitted = os.path.join(self.tmp, "emit-" + name)
        rc, out, err = self.flash("--scenario", scenario, "--emit", emitted)
        self.assertEqual(rc, 0, out + err)
        self.assertEqual(self.avrdude_calls(), [])
        with open(os.path.join(emitted, "alley-sim.args")) as f:
            args = f.read().split()
        self.assertEqual(len(args), 2 * len(fleet_nodes(emitted)))
        self.sim(scenario, os.path.join(self.tmp, "sim-" + name))
        self.sim(scenario, os.path.join(self.tmp, "flashed-" + name), *args)
        for f in ("trace.csv", "uart.log"):
            with open(os.path.join(self.tmp, "sim-" + name, f)) as a, \
                    open(os.path.join(self.tmp, "flashed-" + name, f)) as b:
                self.assertEqual(a.read(), b.read(), "%s: %s differs" % (name, f))
        self.assertEqual(without_wall_clock(os.path.join(self.tmp, "sim-" + name, "summary.json")),
                         without_wall_clock(os.path.join(self.tmp, "flashed-" + name, "summary.json")))

    def test_testbed_emitted_images_play_the_simulated_run(self):
        self.check_scenario("testbed-3")

    def test_1v1_emitted_images_play_the_simulated_run(self):
        self.check_scenario("1v1")

    def test_3v3_emitted_images_play_the_simulated_run(self):
        self.check_scenario("3v3")


class PtyFleet(FleetBase):
    """The fleet of the test-bed flashed with the real avrdude over ptys, read back with avrdude,
    and the read-backs booted in alley-sim: the run of `./alley sim`, byte for byte."""

    def fleet_over_pty(self, programmer):
        extra = ["--mib510"] if programmer == "mib510" else []
        progs = [pty_test.Programmer(self.tmp, "--sessions", "0", "--no-boot", *extra, name="tty%s%d" % (programmer, i))
                 for i in range(4)]
        for p in progs:
            self.addCleanup(p.stop)
        rc, out, err = self.flash("--scenario", SCENARIO, "--roster", self.roster([p.link for p in progs]),
                                  "--programmer", programmer, "--fuses")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("4 of 4 nodes flashed", out)
        sim_args = []
        for node, p in zip((1, 2, 3, 254), progs):
            f, e = os.path.join(self.tmp, "flash-%d.hex" % node), os.path.join(self.tmp, "eeprom-%d.hex" % node)
            r = pty_test.avrdude(programmer, p.link, "flash:r:%s:i" % f, "eeprom:r:%s:i" % e, "lfuse:r:-:h",
                                 "hfuse:r:-:h", "efuse:r:-:h")
            self.assertEqual(r.stdout.split()[-3:], ["0x9f", "0xd9", "0xff"], r.stdout)   # the board's fuses
            # The image's ELF beside the read-back: its log text (docs/debugging.md), taken only
            # if the read-back is that image's flash.
            elf = "alley-%s.elf" % ("beacon" if node == 254 else "robot")
            shutil.copyfile(os.path.join(BUILD, "firmware-avr", elf), f[:-len(".hex")] + ".elf")
            sim_args += ["--image", "%d=%s" % (node, f), "--eeprom", "%d=%s" % (node, e)]
        sim = os.path.join(BUILD, "host-sim", "alley-sim")
        for out_dir, args in (("sim", []), ("flashed", sim_args)):
            p = subprocess.run([sim, "--scenario", SCENARIO, "-q", "--out", os.path.join(self.tmp, out_dir)] + args,
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        for f in ("trace.csv", "uart.log"):
            with open(os.path.join(self.tmp, "sim", f)) as a, open(os.path.join(self.tmp, "flashed", f)) as b:
                self.assertEqual(a.read(), b.read(), f)
        self.assertEqual(without_wall_clock(os.path.join(self.tmp, "sim", "summary.json")),
                         without_wall_clock(os.path.join(self.tmp, "flashed", "summary.json")))

    def test_stk500v1_fleet_read_back_plays_the_simulated_run(self):
        self.fleet_over_pty("stk500v1")

    def test_mib510_fleet_read_back_plays_the_simulated_run(self):
        self.fleet_over_pty("mib510")

    def test_monitor_after_flashing_shows_the_robot_booting(self):
        prog = pty_test.Programmer(self.tmp, "--mib510", "--sessions", "1", "--boot-seconds", "3")
        self.addCleanup(prog.stop)
        rc, out, err = self.flash("--scenario", SCENARIO, "--robot", "3", "--port", prog.link, "--programmer",
                                  "mib510", "--monitor", "--monitor-until", "^hb 1$", "--monitor-seconds", "30")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("[1/1] robot 3 (group W, order 0, STATE) on %s: ok" % prog.link, out)
        self.assertRegex(out, r"\d\d:\d\d:\d\d\.\d{3} \+ *\d+\.\d{3}  alley robot fw \S+ id=3 group=W role=robot "
                              r".*level=STATE .*cfg=ok")
        self.assertRegex(out, r"\+ *\d+\.\d{3}  robot game id=2 L=20 k=10 .*east=2 west=1 order=0 start=2 ready")
        self.assertRegex(out.splitlines()[-1], r"  hb 1$")


class Ports(FleetBase):
    def fixture(self, n_usb):
        root = os.path.join(self.tmp, "root")
        for i in range(n_usb):
            usb = os.path.join(root, "sys", "devices", "pci0000:00", "usb1", "1-%d" % (i + 1))
            tty = os.path.join(usb, "1-%d:1.0" % (i + 1), "ttyUSB%d" % i)
            os.makedirs(tty)
            for k, v in (("idVendor", "0403"), ("idProduct", "6001"), ("serial", "A10K%d" % i),
                         ("manufacturer", "FTDI"), ("product", "FT232R USB UART")):
                write(os.path.join(usb, k), v + "\n")
            os.makedirs(os.path.join(root, "sys", "class", "tty", "ttyUSB%d" % i))
            os.symlink(tty, os.path.join(root, "sys", "class", "tty", "ttyUSB%d" % i, "device"))
            byid = os.path.join(root, "dev", "serial", "by-id")
            os.makedirs(byid, exist_ok=True)
            os.symlink("../../ttyUSB%d" % i, os.path.join(byid, "usb-FTDI_FT232R_USB_UART_A10K%d-if00-port0" % i))
        plat = os.path.join(root, "sys", "devices", "platform", "serial8250", "tty", "ttyS1")
        os.makedirs(os.path.join(plat, "x"))
        os.makedirs(os.path.join(root, "sys", "bus", "platform"), exist_ok=True)
        os.symlink(os.path.join(root, "sys", "bus", "platform"), os.path.join(plat, "x", "subsystem"))
        os.makedirs(os.path.join(root, "sys", "class", "tty", "ttyS1"))
        os.symlink(os.path.join(plat, "x"), os.path.join(root, "sys", "class", "tty", "ttyS1", "device"))
        os.makedirs(os.path.join(root, "sys", "class", "tty", "tty0"))   # a virtual terminal: no device
        return root

    def test_ports_lists_usb_serial_adapters_like_pio_device_list(self):
        root = self.fixture(2)
        p = subprocess.run([sys.executable, PORTS, "--root", root], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("/dev/ttyUSB0\n------------\nHardware ID: USB VID:PID=0403:6001 SER=A10K0\n"
                      "Description: FTDI FT232R USB UART\n"
                      "Stable name: /dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K0-if00-port0", p.stdout)
        self.assertNotIn("ttyS1", p.stdout)
        self.assertNotIn("tty0", p.stdout)
        j = json.loads(subprocess.run([sys.executable, PORTS, "--root", root, "--json"], capture_output=True,
                                      text=True).stdout)
        self.assertEqual([x["port"] for x in j], ["/dev/ttyUSB0", "/dev/ttyUSB1"])
        empty = subprocess.run([sys.executable, PORTS, "--root", os.path.join(self.tmp, "none")],
                               capture_output=True, text=True)
        self.assertIn("no serial ports found", empty.stdout)

    def test_port_auto_picks_the_only_port_and_refuses_several(self):
        rc, out, err = self.flash("--robot", "3", "--port", "auto", "--dry-run",
                                  env={"ALLEY_PORTS_ROOT": self.fixture(1)})
        self.assertEqual(rc, 0, out + err)
        self.assertIn("--port auto: /dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K0-if00-port0", err)
        self.assertIn("-P /dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A10K0-if00-port0", out)
        shutil.rmtree(os.path.join(self.tmp, "root"))
        rc, out, err = self.flash("--robot", "3", "--port", "auto", "--dry-run",
                                  env={"ALLEY_PORTS_ROOT": self.fixture(2)})
        self.assertEqual(rc, 2, out + err)
        self.assertIn("--port auto: 2 serial ports, give one with --port", err)


if __name__ == "__main__":
    BUILD = os.path.abspath(sys.argv.pop(1))
    unittest.main()

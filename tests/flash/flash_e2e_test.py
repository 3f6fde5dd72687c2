#!/usr/bin/env python3
"""`alley flash` end to end: the real avrdude against the emulated STK500v1
programmer (alley-programmer) on loopback TCP, then the simulated robot boots
what was flashed.

usage: flash_e2e_test.py BUILD_DIR [unittest args, e.g. FlashE2E.test_flash_and_boot]
"""
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
FLASH = os.path.join(ROOT, "tools", "flash", "alley_flash.py")
BUILD = None
WORK = None  # the current test's temp dir


class Programmer:
    """One alley-programmer process: a simulated robot behind an STK500v1 on a free port."""

    def __init__(self, tmp, *args):
        self.port_file = os.path.join(tmp, "port-%d" % id(self))
        self.log_path = os.path.join(tmp, "programmer-%d.log" % id(self))
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen([os.path.join(BUILD, "host-sim", "alley-programmer"), "--port-file",
                                      self.port_file] + list(args), stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 10
        while not os.path.exists(self.port_file):
            if self.proc.poll() is not None or time.time() > deadline:
                raise RuntimeError("alley-programmer did not start: " + open(self.log_path).read())
            time.sleep(0.02)
        with open(self.port_file) as f:
            self.port = f.read().strip()  # a TCP port number, or (--pty) the pty's path

    @property
    def address(self):
        return "net:127.0.0.1:" + self.port if self.port.isdigit() else self.port

    def finish(self, timeout=60):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            rc = "timeout"
        self.log.close()
        with open(self.log_path) as f:
            return rc, f.read()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
        return self.finish()


def flash(*args, extra_env=None):
    env = dict(os.environ)
    env.update(extra_env or {})
    cmd = [sys.executable, FLASH, "--programmer", "stk500v1", "--work-dir", os.path.join(WORK, "flash"),
           "--firmware-dir", os.path.join(BUILD, "firmware-avr"),
           "--eeprom-tool", os.path.join(BUILD, "tools", "eeprom", "alley-eeprom")] + list(args)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120, env=env)
    return p.returncode, p.stdout, p.stderr


def avrdude(port, *ops):
    cmd = ["avrdude", "-q", "-q", "-c", "stk500v1", "-P", port, "-p", "m128"]
    for op in ops:
        cmd += ["-U", op]
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class FlashE2E(unittest.TestCase):
    def setUp(self):
        global WORK
        self.tmp = WORK = tempfile.mkdtemp(prefix="alley-flash-test-")
        self.addCleanup(shutil.rmtree, self.tmp, True)

    def test_flash_and_boot_shows_the_flashed_id(self):
        prog = Programmer(self.tmp, "--boot-seconds", "1.5")
        rc, out, err = flash("--robot", "7", "--group", "W", "--level", "STATE", "--channel", "15",
                             "--pan", "0x2A2A", "--port", prog.address)
        prc, log = prog.finish()
        self.assertEqual(rc, 0, out + err)
        self.assertRegex(out, r"robot 7 .*: ok, flash \d+ B and EEPROM 16 B written and verified")
        self.assertEqual(prc, 0, log)
        self.assertIn("EEPROM config ok", log)
        self.assertRegex(log, r"alley robot fw \S+ id=7 group=W role=robot ch=15 pan=0x2a2a level=STATE "
                              r"reset=power-on cfg=ok")
        self.assertRegex(log, r"n7 +hb 1")

    def test_fuses_are_read_back_first_then_written(self):
        # sessions: read fuses, write fuses, flash; then again: read (already set), flash
        prog = Programmer(self.tmp, "--sessions", "5", "--no-boot")
        rc, out, err = flash("--robot", "3", "--port", prog.address, "--fuses")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("fuses read back: lfuse=0xE1 hfuse=0x99 efuse=0xFD", err)  # factory, from the part
        self.assertIn("fuses written and verified: lfuse=0x9F hfuse=0xD9 efuse=0xFF", err)
        rc, out, err = flash("--robot", "3", "--port", prog.address, "--fuses")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("fuses read back: lfuse=0x9F hfuse=0xD9 efuse=0xFF", err)
        self.assertIn("fuses already set", err)
        prc, log = prog.finish()
        self.assertIn("session 2 ended: lfuse=0x9F hfuse=0xD9 efuse=0xFF", log)
        self.assertIn("session 5 ended", log)

    def test_dangerous_fuses_are_refused_before_touching_the_part(self):
        prog = Programmer(self.tmp, "--sessions", "1", "--no-boot")
        rc, out, err = flash("--robot", "3", "--port", prog.address, "--fuses", "--hfuse", "0xF9")
        self.assertEqual(rc, 3, out + err)
        self.assertIn("refusing to write fuses", out)
        self.assertIn("SPIEN unprogrammed", out)
        rc, out, err = flash("--robot", "3", "--port", prog.address, "--fuses", "--lfuse", "0x80")
        self.assertEqual(rc, 3, out + err)
        self.assertIn("external clock", out)
        r = avrdude(prog.address, "hfuse:r:-:h", "lfuse:r:-:h")  # the part is untouched
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertEqual(r.stdout.split(), ["0x99", "0xe1"])
        prc, log = prog.finish()
        self.assertIn("session 1 ended", log)  # that avrdude read was the first and only session

    def test_corrupted_write_fails_verification(self):
        prog = Programmer(self.tmp, "--corrupt-flash-at", "0x100", "--no-boot")
        rc, out, err = flash("--robot", "3", "--port", prog.address)
        prog.finish()
        self.assertEqual(rc, 1, out + err)
        self.assertRegex(out, r"FAILED, flashing: verify failed: flash byte 0x0100 reads back 0x.. but the image has 0x..")

    def test_corrupted_eeprom_write_fails_verification(self):
        prog = Programmer(self.tmp, "--corrupt-eeprom-at", "0x22", "--no-boot")  # the node id's low byte
        rc, out, err = flash("--robot", "3", "--port", prog.address)
        prog.finish()
        self.assertEqual(rc, 1, out + err)
        self.assertIn("FAILED, flashing: verify failed: eeprom byte 0x0022 reads back 0x02 but the image has 0x03", out)

    def test_wrong_signature_is_a_clear_error(self):
        prog = Programmer(self.tmp, "--signature", "0x1E9602", "--no-boot")
        rc, out, err = flash("--robot", "3", "--port", prog.address)
        prog.finish()
        self.assertEqual(rc, 1, out + err)
        self.assertIn("wrong part: signature 0x1e9602 is not an ATmega128", out)

    def test_no_target_on_the_programmer(self):
        prog = Programmer(self.tmp, "--no-target", "--no-boot")
        rc, out, err = flash("--robot", "3", "--port", prog.address)
        prog.finish()
        self.assertEqual(rc, 1, out + err)
        self.assertIn("target does not enter programming mode", out)

    def test_no_programmer(self):
        port = "net:127.0.0.1:%d" % free_port()
        rc, out, err = flash("--robot", "3", "--port", port)
        self.assertEqual(rc, 1, out + err)
        self.assertIn("no programmer 'stk500v1' answering on " + port, out)

    def test_bad_robot_config_is_refused_before_avrdude(self):
        rc, out, err = flash("--robot", "3", "--channel", "27", "--port", "net:127.0.0.1:1",
                             "--avrdude", "/nonexistent/avrdude")
        self.assertEqual(rc, 2, out + err)
        self.assertIn("robot configuration: radio channel '27' is invalid", err)

    def test_dry_run_prints_avrdude_commands_and_runs_nothing(self):
        rc, out, err = flash("--robot", "3", "--port", "/dev/ttyUSB0", "--fuses", "--dry-run",
                             "--avrdude", "/nonexistent/avrdude")
        self.assertEqual(rc, 0, out + err)
        lines = [l for l in out.splitlines() if l.startswith("/nonexistent/avrdude")]
        self.assertEqual(len(lines), 3, out)
        self.assertIn("-U lfuse:r:", lines[0])
        self.assertIn("-U lfuse:w:0x9F:m -U hfuse:w:0xD9:m -U efuse:w:0xFF:m", lines[1])
        self.assertRegex(lines[2], r"-U flash:w:\S+alley-robot.hex:i -U eeprom:w:\S+robot-3.eep.hex:i")

    def test_programmer_serves_sessions_until_sigusr1_then_boots(self):
        prog = Programmer(self.tmp, "--sessions", "0", "--boot-seconds", "1.2")
        rc, out, err = flash("--robot", "4", "--port", prog.address)
        self.assertEqual(rc, 0, out + err)
        r = avrdude(prog.address, "eeprom:r:%s:i" % os.path.join(self.tmp, "back.hex"))  # a second session
        self.assertEqual(r.returncode, 0, r.stdout)
        p = subprocess.run([os.path.join(BUILD, "tools", "eeprom", "alley-eeprom"), "dump",
                            os.path.join(self.tmp, "back.hex")], capture_output=True, text=True)
        self.assertIn("config: id=4 group=E", p.stdout)
        prog.proc.send_signal(__import__("signal").SIGUSR1)
        prc, log = prog.finish()
        self.assertEqual(prc, 0, log)
        self.assertIn("session 2 ended", log)
        self.assertRegex(log, r"n4 +alley robot fw \S+ id=4 group=E .*cfg=ok")

    def test_monitor_on_the_flashed_robot(self):
        link = os.path.join(self.tmp, "robot")
        # flashed through the pty (a USB serial adapter), then the same port carries the robot's UART0
        prog = Programmer(self.tmp, "--boot-seconds", "3", "--pty", "--pty-link", link)
        self.assertTrue(prog.address.startswith("/dev/pts/"), prog.address)
        rc, out, err = flash("--robot", "8", "--group", "W", "--port", link)
        self.assertEqual(rc, 0, out + err)
        m = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "monitor", "alley_monitor.py"), "--port",
                            link, "--until", "hb 1", "--duration", "20"], capture_output=True, text=True, timeout=30)
        prog.finish()
        self.assertEqual(m.returncode, 0, m.stdout + m.stderr)
        self.assertRegex(m.stdout, r"\+ *\d+\.\d{3}  alley robot fw \S+ id=8 group=W")

    def test_eeprom_tool_dump_round_trip(self):
        tool = os.path.join(BUILD, "tools", "eeprom", "alley-eeprom")
        for fmt in ("ihex", "bin"):
            path = os.path.join(self.tmp, "cfg." + fmt)
            subprocess.run([tool, "make", "--id", "300", "--group", "W", "--role", "beacon", "--level", "RANDOM-C",
                            "-f", fmt, "-o", path], check=True, capture_output=True)
            p = subprocess.run([tool, "dump", path], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertIn("config: id=300 group=W role=beacon ch=26 pan=0xa11e level=RANDOM-C", p.stdout)
        with open(path, "r+b") as f:  # flip the node id in the raw image
            f.seek(0x22)
            f.write(b"\x2d")
        p = subprocess.run([tool, "dump", path], capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("status: bad-crc", p.stdout)


class SimDebug(unittest.TestCase):
    """Attaching to a simulated robot: its UART through `alley monitor`, gdb, VCD."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="alley-debug-test-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        self.sim_bin = os.path.join(BUILD, "host-sim", "alley-sim")
        self.elf = os.path.join(BUILD, "firmware-avr", "alley-robot.elf")

    def monitor_on_sim(self, nodes, node, seconds, monitor_args, stdin=None):
        """alley-sim with node `node`'s UART on a pty, and the monitor on that pty."""
        link = os.path.join(self.tmp, "robot%d" % node)
        sim = subprocess.Popen([self.sim_bin, "--nodes", str(nodes), "--duration", str(seconds), "--realtime", "-q",
                                "--pty", "%d=%s" % (node, link)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True)
        try:
            deadline = time.time() + 10
            while not os.path.islink(link) and time.time() < deadline and sim.poll() is None:
                time.sleep(0.02)
            p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "monitor", "alley_monitor.py"),
                                "--port", link, "--duration", "20"] + monitor_args, input=stdin,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=30)
        finally:
            sim.terminate()
            _, err = sim.communicate(timeout=10)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr + err)
        return p.stdout.splitlines()

    def test_monitor_on_a_simulated_robot(self):
        lines = self.monitor_on_sim(2, 2, 4, ["--send", "info", "--until", r"^hb 2$"])
        stamp = r"^\d\d:\d\d:\d\d\.\d{3} \+ *\d+\.\d{3}  "
        self.assertRegex(lines[0], stamp + r"alley robot fw \S+ id=2 group=W .*cfg=ok$")
        # `info` typed on the pty reaches the robot's console: the banner again
        self.assertEqual(len([l for l in lines if "alley robot fw" in l]), 2, lines)
        self.assertRegex(lines[-1], stamp + r"hb 2$")

    def test_monitor_sends_piped_stdin_to_the_robot(self):
        # The piped line reaches the console, which answers it (the monitor read stdin only from a TTY).
        lines = self.monitor_on_sim(1, 1, 5, ["--until", r"\? unknown command"], stdin="frobnicate\n")
        self.assertRegex(lines[-1], r"^\d\d:\d\d:\d\d\.\d{3} \+ *\d+\.\d{3}  \? unknown command$")

    def test_avr_gdb_batch_hits_a_breakpoint_and_reads_the_config(self):
        port = free_port()
        sim = subprocess.Popen([self.sim_bin, "--nodes", "3", "--duration", "2", "--gdb", "2:%d" % port],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            time.sleep(0.3)
            g = subprocess.run(["avr-gdb", "-batch", "-nx", "-ex", "target remote :%d" % port,
                                "-ex", "break app::NodeApp<board::Robot, app::RobotImage>::banner", "-ex", "continue",
                                "-ex", "print this->cfg_.node_id", "-ex", "print/x this->cfg_.pan_id", self.elf],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
            out, err = sim.communicate(timeout=60)  # the node runs on once gdb has gone
        finally:
            if sim.poll() is None:
                sim.kill()
                sim.wait()
        self.assertIn("Breakpoint 1, app::NodeApp<board::Robot, app::RobotImage>::banner", g.stdout)
        self.assertIn("$1 = 2", g.stdout)
        self.assertIn("$2 = 0xa11e", g.stdout)
        self.assertEqual(sim.returncode, 0, err)
        self.assertRegex(out, r"n2 +alley robot fw \S+ id=2 ")
        self.assertRegex(out, r"n2 +hb 1")

    def test_vcd_trace_of_pins(self):
        vcd = os.path.join(self.tmp, "trace.vcd")
        p = subprocess.run([self.sim_bin, "--nodes", "1", "--duration", "0.2", "-q", "--firmware",
                            os.path.join(BUILD, "firmware-avr", "spi-timing-probe.elf"), "--vcd", vcd,
                            "--vcd-pins", "PB0,PORTB"], capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(vcd) as f:
            text = f.read()
        self.assertIn("$var wire 1 ! PB0 $end", text)
        self.assertIn("$var wire 8 \" PORTB $end", text)
        self.assertRegex(text, r"\n#\d+\n0!")  # PB0 (the radio's CSn) driven to a level at a time stamp
        p = subprocess.run([self.sim_bin, "--nodes", "1", "--duration", "0.1", "--vcd", vcd, "--vcd-pins", "PB9"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 2)
        self.assertIn("'PB9' is not a pin", p.stderr)


if __name__ == "__main__":
    BUILD = os.path.abspath(sys.argv.pop(1))
    unittest.main()

#!/usr/bin/env python3
"""The emulated programmer on a pseudo-terminal, as a USB serial adapter or the
MIB510's RS-232 port appears, with the real avrdude: `-c stk500v1` and
`-c mib510` on /dev/pts/N, read-backs compared as memory images, the booted
robot's UART0 on the same pty.

usage: pty_test.py BUILD_DIR [unittest args, e.g. PtyE2E.test_stk500v1_on_a_pty]
"""
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MIB510_CONF = os.path.join(ROOT, "tools", "flash", "avrdude-mib510.conf")
BUILD = None
FUSES = {"lfuse": 0x9F, "hfuse": 0xD9, "efuse": 0xFF}  # the robot board's (tools/flash/robot_fuses.py)


def read_ihex(path):
    """An Intel HEX file as {address: byte} (record types 00, 01, 02, 04)."""
    mem, base = {}, 0
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            rec = bytes.fromhex(line[1:])
            if line[0] != ":" or sum(rec) & 0xFF or len(rec) != rec[0] + 5:
                raise ValueError("%s:%d: not an Intel HEX record" % (path, n))
            count, addr, kind, data = rec[0], rec[1] << 8 | rec[2], rec[3], rec[4:4 + rec[0]]
            if kind == 0:
                for i in range(count):
                    mem[base + addr + i] = data[i]
            elif kind == 2:
                base = (data[0] << 8 | data[1]) << 4
            elif kind == 4:
                base = (data[0] << 8 | data[1]) << 16
            elif kind == 1:
                break
    return mem


def same_image(written, read_back):
    """What avrdude read back holds every written byte, and erased cells (0xFF) elsewhere."""
    diffs = [a for a in sorted(set(written) | set(read_back))
             if read_back.get(a, 0xFF) != written.get(a, 0xFF)]
    return diffs[:5]


class Programmer:
    """alley-programmer --pty: its pty's path and a stable link to it."""

    def __init__(self, tmp, *args, name="ttyMIB0"):
        self.link = os.path.join(tmp, name)
        port_file = os.path.join(tmp, name + ".path")
        self.log_path = os.path.join(tmp, name + ".log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen([os.path.join(BUILD, "host-sim", "alley-programmer"), "--pty", "--pty-link",
                                      self.link, "--port-file", port_file] + list(args),
                                     stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 10
        while not os.path.exists(port_file):
            if self.proc.poll() is not None or time.time() > deadline:
                raise RuntimeError("alley-programmer did not start: " + self.output())
            time.sleep(0.02)
        with open(port_file) as f:
            self.path = f.read().strip()

    def output(self):
        with open(self.log_path) as f:
            return f.read()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
        return self.finish()

    def finish(self, timeout=60):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            rc = "timeout"
        self.log.close()
        return rc, self.output()


def avrdude(programmer, port, *ops, check=True, extra=()):
    cmd = ["avrdude", "-q", "-q", "-c", programmer, "-P", port] + list(extra)
    cmd += ["-C", "+" + MIB510_CONF, "-p", "m128mib"] if programmer == "mib510" else ["-b", "115200", "-p", "m128"]
    for op in ops:
        cmd += ["-U", op]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    # avrdude recovers from some protocol errors (a paged read that fails is retried byte by byte)
    # and says so only in its output: a clean run prints no error
    if check and (p.returncode != 0 or "error" in p.stdout):
        raise AssertionError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stdout))
    return p


def read_pty_until(path, pattern, timeout=20, send=None):
    """What a serial monitor opened on `path` reads until `pattern` (a regex) appears."""
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
    try:
        if send:
            os.write(fd, send)
        text, deadline = "", time.time() + timeout
        while not re.search(pattern, text) and time.time() < deadline:
            if select.select([fd], [], [], 0.2)[0]:
                text += os.read(fd, 4096).decode("ascii", "replace")
        return text
    finally:
        os.close(fd)


class PtyE2E(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="alley-pty-test-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        self.hex = os.path.join(BUILD, "firmware-avr", "alley-robot.hex")
        self.eep = os.path.join(self.tmp, "robot3.eep.hex")
        subprocess.run([os.path.join(BUILD, "tools", "eeprom", "alley-eeprom"), "make", "--id", "3", "--group", "E",
                        "-o", self.eep], check=True, capture_output=True)

    def flash_read_back_and_boot(self, programmer, *prog_args):
        prog = Programmer(self.tmp, "--sessions", "2", "--boot-seconds", "2.5", *prog_args)
        self.assertRegex(prog.output().splitlines()[0], r" on /dev/pts/\d+$")
        self.assertEqual(os.path.realpath(prog.link), prog.path)
        fuse_writes = ["%s:w:0x%02X:m" % kv for kv in FUSES.items()]
        avrdude(programmer, prog.link, "flash:w:%s:i" % self.hex, "eeprom:w:%s:i" % self.eep, *fuse_writes)
        back_flash, back_ee = os.path.join(self.tmp, "back.hex"), os.path.join(self.tmp, "back-ee.hex")
        r = avrdude(programmer, prog.path, "flash:r:%s:i" % back_flash, "eeprom:r:%s:i" % back_ee,
                    "lfuse:r:-:h", "hfuse:r:-:h", "efuse:r:-:h")
        self.assertEqual(same_image(read_ihex(self.hex), read_ihex(back_flash)), [])
        self.assertEqual(same_image(read_ihex(self.eep), read_ihex(back_ee)), [])
        self.assertEqual(r.stdout.split()[-3:], ["0x%02x" % v for v in FUSES.values()], r.stdout)
        on_pty = read_pty_until(prog.link, r"hb 1\n")
        rc, log = prog.finish()
        self.assertEqual(rc, 0, log)
        self.assertIn("session 2 ended: lfuse=0x9F hfuse=0xD9 efuse=0xFF", log)
        self.assertNotIn("warning", log)  # the board's fuses
        banner = r"alley robot fw \S+ id=3 group=E role=robot .*cfg=ok"
        self.assertRegex(log, r"n3 +" + banner)
        self.assertRegex(on_pty, r"^" + banner + r"\n(.*\n)*hb 1\n")  # nothing before it: no stale answers
        self.assertFalse(os.path.lexists(prog.link))  # gone with the programmer

    def test_stk500v1_on_a_pty(self):
        self.flash_read_back_and_boot("stk500v1")

    def test_mib510_on_a_pty(self):
        self.flash_read_back_and_boot("mib510", "--mib510")

    def test_mib510_on_tcp(self):
        port_file = os.path.join(self.tmp, "port")
        log = open(os.path.join(self.tmp, "tcp.log"), "w+")
        self.addCleanup(log.close)
        proc = subprocess.Popen([os.path.join(BUILD, "host-sim", "alley-programmer"), "--mib510", "--no-boot",
                                 "--port-file", port_file], stdout=log, stderr=subprocess.STDOUT)
        try:
            while not os.path.exists(port_file) and proc.poll() is None:
                time.sleep(0.02)
            with open(port_file) as f:
                port = "net:127.0.0.1:" + f.read().strip()
            back_ee = os.path.join(self.tmp, "back-ee.hex")
            avrdude("mib510", port, "eeprom:w:%s:i" % self.eep, "eeprom:r:%s:i" % back_ee)
            self.assertEqual(same_image(read_ihex(self.eep), read_ihex(back_ee)), [])
            self.assertEqual(proc.wait(30), 0)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        log.seek(0)
        self.assertIn("MIB510 with an ATmega128 (signature 1E 97 02) on 127.0.0.1:", log.read())

    def test_the_wrong_programmer_type_is_not_answered_and_the_next_session_is(self):
        prog = Programmer(self.tmp, "--mib510", "--sessions", "2", "--no-boot")
        r = avrdude("stk500v1", prog.link, "lfuse:r:-:h", check=False, extra=["-x", "attempts=1"])
        # its GET_SYNC goes to the mote's UART: no answer
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("not in sync", r.stdout)
        r = avrdude("mib510", prog.link, "lfuse:r:-:h")
        self.assertEqual(r.stdout.split()[-1], "0xe1")
        rc, log = prog.finish()
        self.assertEqual(rc, 0, log)
        self.assertIn("session 2 ended", log)

    def test_avrdude_killed_mid_way_then_the_next_session_is_served(self):
        prog = Programmer(self.tmp, "--mib510", "--sessions", "2", "--boot-seconds", "1.5", "--trace")
        cmd = ["avrdude", "-q", "-q", "-c", "mib510", "-P", prog.link, "-C", "+" + MIB510_CONF, "-p", "m128mib",
               "-U", "flash:w:%s:i" % self.hex]
        victim = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 60
        while prog.output().count("PROG_PAGE F") < 10 and victim.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        victim.kill()
        victim.wait()
        back = os.path.join(self.tmp, "back.hex")
        avrdude("mib510", prog.link, "flash:w:%s:i" % self.hex, "eeprom:w:%s:i" % self.eep, "flash:r:%s:i" % back)
        self.assertEqual(same_image(read_ihex(self.hex), read_ihex(back)), [])
        rc, log = prog.finish()
        self.assertEqual(rc, 0, log)
        self.assertIn("session 1 ended (cut off in programming mode)", log)
        self.assertRegex(log, r"session 2 ended: ")
        self.assertRegex(log, r"n3 +alley robot fw \S+ id=3 group=E .*cfg=ok")

    def test_the_robot_runs_until_sigterm_and_hears_the_pty(self):
        prog = Programmer(self.tmp, "--mib510", "--boot-seconds", "0")
        avrdude("mib510", prog.link, "flash:w:%s:i" % self.hex, "eeprom:w:%s:i" % self.eep)
        first = read_pty_until(prog.link, r"hb 1\n")
        self.assertRegex(first, r"alley robot fw \S+ id=3 group=E ")
        again = read_pty_until(prog.link, r"alley robot fw .*\n", send=b"info\n")  # typed on the serial port
        self.assertRegex(again, r"alley robot fw \S+ id=3 group=E ")
        prog.proc.send_signal(signal.SIGTERM)
        rc, log = prog.finish()
        self.assertEqual(rc, 0, log)
        self.assertIn("booting the flashed robot (EEPROM config ok) until SIGINT/SIGTERM", log)
        self.assertRegex(log, r"stopped after \d+\.\d simulated s")


if __name__ == "__main__":
    BUILD = os.path.abspath(sys.argv.pop(1))
    unittest.main()

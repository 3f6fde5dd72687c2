#!/usr/bin/env python3
"""Every listening socket of the project binds 127.0.0.1 by default (docs/debugging.md):
alley-sim's gdb server (simavr 1.6 binds INADDR_ANY; host-sim moves it: docs/simavr-workarounds.md)
and alley-programmer's STK500 server. Each test checks the socket in /proc/net/tcp (listening on
127.0.0.1 only), that a client connects on 127.0.0.1 (avr-gdb for the gdb server), and that the
port refuses a connection on the machine's other IPv4 addresses. `--gdb ID:ADDR:PORT` opens it
where asked, with a warning on stderr.

usage: listen_loopback_test.py BUILD_DIR
"""
import os
import re
import socket
import subprocess
import sys
import tempfile
import time
import unittest

BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else "build"
SIM = os.path.join(BUILD, "host-sim", "alley-sim")
PROGRAMMER = os.path.join(BUILD, "host-sim", "alley-programmer")
ELF = os.path.join(BUILD, "firmware-avr", "alley-robot.elf")


def listeners(port):
    """The local IPv4 addresses with a TCP socket listening on `port` (/proc/net/tcp, state 0A)."""
    found = set()
    with open("/proc/net/tcp") as f:
        for line in f.readlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            addr, p = local.split(":")
            if state == "0A" and int(p, 16) == port:
                found.add(socket.inet_ntoa(bytes.fromhex(addr)[::-1]))
    return found


def other_addresses():
    """This machine's IPv4 addresses outside 127.0.0.0/8 (`hostname -I`)."""
    out = subprocess.run(["hostname", "-I"], capture_output=True, text=True).stdout.split()
    return [a for a in out if re.fullmatch(r"\d+\.\d+\.\d+\.\d+", a) and not a.startswith("127.")]


def read_text(path):
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return ""


def refused(addr, port):
    try:
        with socket.create_connection((addr, port), timeout=2):
            return False
    except ConnectionRefusedError:
        return True


def wait_for_line(proc, pattern, seconds=20):
    """Reads proc's stderr until a line matches; returns (match, the lines read)."""
    lines, deadline = [], time.time() + seconds
    while time.time() < deadline:
        line = proc.stderr.readline()
        if not line:
            break
        lines.append(line)
        m = re.search(pattern, line)
        if m:
            return m, lines
    raise AssertionError("no line matching %r in %r" % (pattern, lines))


class GdbServer(unittest.TestCase):
    def start(self, gdb_arg):
        sim = subprocess.Popen([SIM, "--nodes", "1", "--duration", "0.5", "-q", "--gdb", gdb_arg],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.addCleanup(lambda: (sim.poll() is None and sim.kill(), sim.wait()))
        m, lines = wait_for_line(sim, r"waiting for gdb: avr-gdb -ex 'target remote ([0-9.]*):(\d+)'")
        return sim, m.group(1), int(m.group(2)), lines

    def test_loopback_by_default_reachable_there_only(self):
        sim, addr, port, lines = self.start("1:0")
        self.assertEqual(addr, "", lines)   # target remote :PORT
        self.assertEqual(listeners(port), {"127.0.0.1"})
        for other in other_addresses():
            self.assertTrue(refused(other, port), "gdb server reachable on %s:%d" % (other, port))
        g = subprocess.run(["avr-gdb", "-batch", "-nx", "-ex", "target remote 127.0.0.1:%d" % port,
                            "-ex", "print/x $pc", ELF], capture_output=True, text=True, timeout=60)
        self.assertIn("$1 = 0x0", g.stdout, g.stdout + g.stderr)   # halted at the reset vector
        _, err = sim.communicate(timeout=60)   # runs on to the end once gdb has gone
        self.assertEqual(sim.returncode, 0, err)
        self.assertNotIn("WARNING", "".join(lines) + err)

    def test_an_address_given_opens_it_there_with_a_warning(self):
        others = other_addresses()
        if not others:
            self.skipTest("no IPv4 address besides loopback")
        sim, addr, port, lines = self.start("1:%s:0" % others[0])
        self.assertEqual(addr, others[0])
        self.assertEqual(listeners(port), {others[0]})
        self.assertTrue(refused("127.0.0.1", port))
        self.assertRegex("".join(lines), r"WARNING: node 1's gdb server listens on %s:%d, not loopback" %
                         (re.escape(others[0]), port))

    def test_every_interface_only_when_asked(self):
        sim, addr, port, lines = self.start("1:0.0.0.0:0")
        self.assertEqual(listeners(port), {"0.0.0.0"})
        self.assertRegex("".join(lines), r"WARNING: node 1's gdb server listens on 0\.0\.0\.0:%d" % port)

    def test_a_bad_address_is_a_usage_error(self):
        p = subprocess.run([SIM, "--nodes", "1", "--gdb", "1:localhost:1234"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2)
        self.assertIn("'localhost' is not an IPv4 address", p.stderr)


class ProgrammerServer(unittest.TestCase):
    def test_stk500_server_on_loopback_only(self):
        with tempfile.TemporaryDirectory() as tmp:
            port_file = os.path.join(tmp, "port")
            prog = subprocess.Popen([PROGRAMMER, "--port", "0", "--port-file", port_file, "--sessions", "1",
                                     "--no-boot"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            try:
                deadline = time.time() + 20
                while not read_text(port_file).strip() and time.time() < deadline:
                    time.sleep(0.05)
                port = int(read_text(port_file))
                self.assertEqual(listeners(port), {"127.0.0.1"})
                for other in other_addresses():
                    self.assertTrue(refused(other, port), "STK500 server reachable on %s:%d" % (other, port))
            finally:
                prog.terminate()
                prog.wait(timeout=20)


if __name__ == "__main__":
    unittest.main(verbosity=2)

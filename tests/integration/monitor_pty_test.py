#!/usr/bin/env python3
"""alley monitor on a pseudo-terminal pair (the test plays the robot on the master side):
each line is stamped when its first byte arrives, even while the monitor's stdout is not read
(a full pipe); lines on stdin, piped or from a file, reach the port line by line until EOF."""
import os
import re
import select
import subprocess
import sys
import threading
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MONITOR = os.path.join(ROOT, "tools", "monitor", "alley_monitor.py")
STAMP = re.compile(r"^\d\d:\d\d:\d\d\.\d{3} \+ *(\d+\.\d{3})  (.*)$")


class MonitorPty(unittest.TestCase):
    def setUp(self):
        self.master, slave = os.openpty()
        os.set_blocking(self.master, False)
        self.port = os.ttyname(slave)
        self.addCleanup(os.close, self.master)
        self.addCleanup(os.close, slave)

    def monitor(self, *args, stdin=subprocess.DEVNULL):
        return subprocess.Popen([sys.executable, MONITOR, "--port", self.port, "--duration", "30"] + list(args),
                                stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE)

    def write(self, data, seconds=20):
        """All of data to the monitor, or a failure after `seconds` (a monitor that stopped reading)."""
        deadline = time.monotonic() + seconds
        while data and time.monotonic() < deadline:
            if select.select([], [self.master], [], 0.1)[1]:
                data = data[os.write(self.master, data):]
        self.written = not data

    def read_port(self, want, seconds=10):
        got, deadline = b"", time.monotonic() + seconds
        while not got.endswith(want) and time.monotonic() < deadline:
            try:
                got += os.read(self.master, 4096)
            except BlockingIOError:
                time.sleep(0.02)
        return got

    def test_each_line_is_stamped_at_its_arrival_while_stdout_waits(self):
        p = self.monitor("--until", "^end$")
        time.sleep(0.5)   # the monitor has the port open and raw
        # 200 KB at once: more than the pipe to the monitor's stdout holds, which nobody reads yet.
        burst = b"".join(b"burst %06d %s\n" % (i, b"x" * 87) for i in range(2000))
        writer = threading.Thread(target=self.write, args=(burst,))
        writer.start()
        writer.join(30)
        self.assertTrue(self.written, "the monitor stopped reading its port while its stdout was full")
        time.sleep(1.0)
        self.write(b"late\n", 5)
        time.sleep(1.0)
        self.write(b"end\n", 5)
        time.sleep(0.5)   # only now is stdout read
        out, err = p.communicate(timeout=30)
        self.assertEqual(p.returncode, 0, err)
        stamps = {}
        for line in out.decode().splitlines():
            m = STAMP.match(line)
            self.assertIsNotNone(m, line)
            stamps.setdefault(m.group(2).split(" ")[0], []).append(float(m.group(1)))
        self.assertEqual(len(stamps["burst"]), 2000)
        late, end = stamps["late"][0] - stamps["burst"][-1], stamps["end"][0] - stamps["late"][0]
        # Each about 1 s after the one before, as written; not when the printing got to them.
        self.assertTrue(0.8 < late < 1.6 and 0.8 < end < 1.6, "late +%.3f s, end +%.3f s" % (late, end))

    def test_piped_stdin_reaches_the_port_line_by_line(self):
        p = self.monitor(stdin=subprocess.PIPE)
        p.stdin.write(b"info\nradio\n")
        p.stdin.flush()
        self.assertEqual(self.read_port(b"radio\n"), b"info\nradio\n")
        p.stdin.write(b"probe\n")
        p.stdin.close()   # EOF: the monitor goes on printing the port
        self.assertEqual(self.read_port(b"probe\n"), b"probe\n")
        self.write(b"hb 1\n")
        time.sleep(0.5)
        self.assertIsNone(p.poll(), "the monitor stopped at the end of stdin")
        p.terminate()
        out = p.stdout.read()
        p.wait(10)
        p.stdout.close()
        p.stderr.close()
        self.assertRegex(out.decode(), r"\+ *\d+\.\d{3}  hb 1\n")

    def test_stdin_from_a_file(self):
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), "alley-monitor-cmds-%d.txt" % os.getpid())
        with open(path, "wb") as f:
            f.write(b"info\nreboot\n")
        self.addCleanup(os.remove, path)
        with open(path, "rb") as f:
            p = self.monitor("--until", "^ok$", stdin=f)
            self.assertEqual(self.read_port(b"reboot\n"), b"info\nreboot\n")
            self.write(b"ok\n")
            out, err = p.communicate(timeout=30)
        self.assertEqual(p.returncode, 0, err)
        self.assertRegex(out.decode(), r"\+ *\d+\.\d{3}  ok\n$")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1] + sys.argv[1:])

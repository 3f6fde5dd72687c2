#!/usr/bin/env python3
"""tools/common/progress.py, the progress line of sweep, compare and compare-native: on a
terminal it is rewritten in place and a result line printed meanwhile lands above it; in a log it
is printed every tenth of the jobs and after the last; the ETA is the mean time per job times the
jobs left; --quiet prints nothing; steps from several threads are all counted.
usage: progress_test.py SOURCE_DIR"""
import io
import sys
import threading
import unittest
from unittest import mock

sys.path.insert(0, f"{sys.argv.pop(1)}/tools/common")
import progress  # noqa: E402


class Stream(io.StringIO):
    def __init__(self, tty):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


class Clock:
    """time.monotonic() for the test: `now`, set by the test."""
    def __init__(self):
        self.now = 0.0
        self.patch = mock.patch.object(progress.time, "monotonic", lambda: self.now)


class ProgressTest(unittest.TestCase):
    def test_log_every_tenth_and_the_last_with_the_eta(self):
        err, clock = Stream(tty=False), Clock()
        with clock.patch:
            clock.now = 100.0
            p = progress.Progress("alley sweep", 20, "jobs", stream=err)
            for i in range(20):
                clock.now += 2.0   # 2 s a job
                p.step(f"{i + 1} done", "tail")
        lines = err.getvalue().splitlines()
        self.assertEqual([l.split(",")[0] for l in lines], [f"alley sweep: {n}/20 jobs" for n in range(2, 21, 2)])
        self.assertEqual(lines[0], "alley sweep: 2/20 jobs, 2 done, 4 s, ETA 36 s, tail")   # 2 s a job, 18 left
        self.assertEqual(lines[-1], "alley sweep: 20/20 jobs, 20 done, 40 s, ETA 0 s, tail")

    def test_terminal_rewrites_the_line_and_prints_results_above_it(self):
        err, out, clock = Stream(tty=True), Stream(tty=True), Clock()
        with clock.patch:
            p = progress.Progress("alley compare", 2, "cases", stream=err)
            clock.now = 3.0
            p.step()
            clock.now = 4.0
            p.print("case 1: MATCH", file=out)
            clock.now = 6.0
            p.step()
            p.finish()
        self.assertEqual(err.getvalue(),
                         "\r\033[Kalley compare: 0/2 cases, 0 s, ETA ?"
                         "\r\033[Kalley compare: 1/2 cases, 3 s, ETA 3 s"
                         "\r\033[K"                                          # cleared for the result
                         "\r\033[Kalley compare: 1/2 cases, 3 s, ETA 3 s"    # and drawn again below it
                         "\r\033[Kalley compare: 2/2 cases, 6 s, ETA 0 s\n")
        self.assertEqual(out.getvalue(), "case 1: MATCH\n")

    def test_quiet_prints_no_progress_but_the_results(self):
        err, out = Stream(tty=True), Stream(tty=False)
        p = progress.Progress("alley compare", 3, quiet=True, stream=err)
        for _ in range(3):
            p.step()
        p.print("a result", file=out)
        p.finish()
        self.assertEqual(err.getvalue(), "")
        self.assertEqual(out.getvalue(), "a result\n")
        self.assertEqual(p.done, 3)

    def test_steps_from_threads_are_all_counted(self):
        err = Stream(tty=False)
        p = progress.Progress("alley sweep", 400, stream=err)
        threads = [threading.Thread(target=lambda: [p.step() for _ in range(100)]) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(p.done, 400)
        self.assertTrue(err.getvalue().splitlines()[-1].startswith("alley sweep: 400/400 jobs, "))


if __name__ == "__main__":
    unittest.main()

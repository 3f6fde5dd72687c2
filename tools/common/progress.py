"""The progress line of the tools that run many jobs (alley sweep, alley compare, compare-native):
`WHAT: N/M UNIT[, DETAIL], WALL s, ETA S s[, TAIL]` on stderr. On a terminal the line is
rewritten in place after every job; otherwise (a log, a CI run) it is printed after every tenth
of the jobs and after the last. The ETA is the mean wall time per finished job times the jobs
left. Safe to call from worker threads."""
import sys
import threading
import time


class Progress:
    def __init__(self, what, total, unit="jobs", quiet=False, stream=None):
        self.what, self.total, self.unit, self.quiet = what, total, unit, quiet
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.done = 0
        self.t0 = time.monotonic()
        self._lock = threading.Lock()
        self._shown = False   # a progress line is on the terminal, not yet ended by a newline
        self._last = ""
        if self.tty and not quiet and total:
            self._draw(self.line())   # 0/M: the first job may take a while

    def elapsed(self):
        return time.monotonic() - self.t0

    def line(self, detail="", tail=""):
        wall = self.elapsed()
        eta = wall / self.done * (self.total - self.done) if self.done else float("nan")
        eta_text = f"{eta:.0f} s" if self.done else "?"
        return (f"{self.what}: {self.done}/{self.total} {self.unit}" + (f", {detail}" if detail else "")
                + f", {wall:.0f} s, ETA {eta_text}" + (f", {tail}" if tail else ""))

    def step(self, detail="", tail=""):
        """One more job done; `detail` follows the count, `tail` the ETA."""
        with self._lock:
            self.done += 1
            if self.quiet:
                return
            if self.tty:
                self._draw(self.line(detail, tail))
            elif self.done == self.total or self.done % max(1, self.total // 10) == 0:
                print(self.line(detail, tail), file=self.stream, flush=True)

    def print(self, text, file=None):
        """Print a result line (stdout by default) without mixing it into the progress line."""
        out = file or sys.stdout
        with self._lock:
            shared = self._shown and out.isatty()   # both on the terminal: the result above the progress
            if shared:
                self._clear()
            print(text, file=out, flush=True)
            if shared:
                self._draw(self._last)

    def finish(self):
        """End the progress line (on a terminal it stays, as the last state)."""
        with self._lock:
            if self._shown:
                print(file=self.stream, flush=True)
                self._shown = False

    def _draw(self, text):
        self._last = text
        self.stream.write(f"\r\033[K{text}")
        self.stream.flush()
        self._shown = True

    def _clear(self):
        if self._shown:
            self.stream.write("\r\033[K")
            self.stream.flush()
            self._shown = False

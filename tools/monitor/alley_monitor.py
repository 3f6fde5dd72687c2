#!/usr/bin/env python3
"""alley monitor: a robot's UART log, one timestamped line at a time.

Opens a serial port (a USB-serial adapter on the robot's UART0, or the pty
of a simulated robot: `alley-sim --pty ID=LINK`), sets it raw 8N1 at the
firmware's baud rate (115200, firmware/boards/robot/board.hpp), and prints
each line with the wall-clock time and the seconds since the monitor started:

  10:31:02.514 +  0.007  alley robot fw 0.1.0 id=3 group=E ...

Our robot images send each log string as a 3-byte token whose text is in the image's ELF,
not on the chip (docs/debugging.md, "The log on the wire"): the monitor expands the tokens
with --image (default: the robot image of this checkout's build); a token the image does not
have is shown as <log token 0xNNNN unknown to IMAGE: another image?>. --replay FILE reads a
recorded byte stream (e.g. `cat /dev/ttyUSB0 > robot.bin`) instead of a port.

Lines on stdin - typed, piped from a script (`printf 'info\n' | ./alley monitor ...`) or
from a file (< cmds.txt) - are sent to the robot line by line as they come (its console: info,
radio, probe, reboot, hang); at the end of the input the monitor goes on printing. The port is
read as its bytes come, in a thread of its own, so each line is stamped with the time its first
byte arrived, even while printing waits (a slow terminal, a full pipe).
Stdlib only (termios), no pyserial.
"""
import argparse
import datetime
import errno
import os
import queue
import re
import select
import sys
import termios
import threading
import time
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)
import log_tokens  # noqa: E402  (tools/monitor/log_tokens.py)

DEFAULT_IMAGE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                             "build", "firmware-avr", "alley-robot.elf")

BAUDS = {9600: termios.B9600, 19200: termios.B19200, 38400: termios.B38400, 57600: termios.B57600,
         115200: termios.B115200, 230400: termios.B230400}


def open_port(path, baud):
    try:
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
    except OSError as e:
        raise SystemExit("alley monitor: cannot open %s: %s" % (path, e.strerror))
    try:
        attrs = termios.tcgetattr(fd)
    except termios.error:
        os.close(fd)
        raise SystemExit("alley monitor: %s is not a serial port (or pty)" % path)
    # raw: no echo, no line editing, no CR/LF translation; 8 data bits, no parity, 1 stop bit
    attrs[0] = 0                                                   # iflag
    attrs[1] = 0                                                   # oflag
    attrs[2] = termios.CS8 | termios.CREAD | termios.CLOCAL        # cflag
    attrs[3] = 0                                                   # lflag
    attrs[4] = attrs[5] = BAUDS[baud]                              # ispeed, ospeed
    attrs[6][termios.VMIN] = 1
    attrs[6][termios.VTIME] = 0
    termios.tcsetattr(fd, termios.TCSANOW, attrs)
    return fd


class PortReader(threading.Thread):
    """Reads the port as bytes come, whatever the printing does (a slow terminal, a full pipe), and
    queues each line with the time of its first byte: (wall clock, seconds since start, bytes).
    None at the end: the port closed (a simulation that ended, an adapter unplugged)."""

    def __init__(self, fd, start, port_name):
        super().__init__(daemon=True)
        self.fd, self.t0, self.port_name = fd, start, port_name
        self.lines = queue.Queue()

    def run(self):
        partial, first = b"", None
        try:
            while True:
                select.select([self.fd], [], [])
                try:
                    data = os.read(self.fd, 4096)
                except BlockingIOError:
                    continue
                if not data:
                    break
                stamp = (datetime.datetime.now(), time.monotonic() - self.t0)
                *complete, rest = data.split(b"\n")
                for piece in complete:
                    self.lines.put((*(first or stamp), partial + piece))
                    partial, first = b"", None
                if rest:
                    partial, first = partial + rest, first or stamp
        except OSError as e:
            if e.errno != errno.EIO:   # EIO: the robot's pty closed, or the adapter unplugged
                print("alley monitor: %s: %s" % (self.port_name, e.strerror), file=sys.stderr)
            else:
                print("alley monitor: %s closed" % self.port_name, file=sys.stderr)
        self.lines.put(None)


def forward_stdin(fd):
    """Lines on stdin - typed, piped or from a file - to the robot, each as it comes, until EOF.
    Read unbuffered (os.read): a daemon thread must hold no lock of sys.stdin at exit."""
    pending = b""
    while True:
        try:
            data = os.read(0, 4096)
        except OSError:   # no stdin (closed), or not readable
            return
        if not data:
            break
        *lines, pending = (pending + data).split(b"\n")
        for line in lines:
            if not write_all(fd, line + b"\n"):
                return
    if pending:
        write_all(fd, pending)


def write_all(fd, data):
    try:
        while data:
            data = data[os.write(fd, data):]
        return True
    except BlockingIOError:   # the port's buffer full (O_NONBLOCK): wait for room
        select.select([], [fd], [])
        return write_all(fd, data)
    except OSError:
        return False


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="alley monitor", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    source = ap.add_mutually_exclusive_group(required=True)
    source.add_argument("--port", help="serial device, e.g. /dev/ttyUSB0, or a simulated robot's pty")
    source.add_argument("--replay", metavar="FILE", help="read a recorded byte stream from FILE instead of a port")
    ap.add_argument("--image", help="the robot's firmware ELF, whose log text its tokens stand for "
                                    "(default: build/firmware-avr/alley-robot.elf)")
    ap.add_argument("--baud", type=int, default=115200, choices=sorted(BAUDS), help="default 115200 (the firmware's)")
    ap.add_argument("--duration", type=float, help="stop after this many seconds")
    ap.add_argument("--until", help="stop (exit 0) at the first line matching this regular expression; "
                                    "with --duration, exit 1 if it never comes")
    ap.add_argument("--send", action="append", default=[], help="send this line to the robot at start (repeatable)")
    ap.add_argument("--log", help="also append the timestamped lines to this file")
    version.add_argument(ap, "alley monitor")
    return ap.parse_args(argv)


def load_log_text(image):
    """The image's log text; the default image may be missing (then tokens show as unknown)."""
    path = image or os.path.normpath(DEFAULT_IMAGE)
    if not image and not os.path.exists(path):
        print("alley monitor: no %s (./alley build makes it): log tokens are shown unexpanded" % path,
              file=sys.stderr)
        return log_tokens.LogText(b"", path)
    try:
        section = log_tokens.read_section(path)
    except log_tokens.ImageError as e:
        raise SystemExit("alley monitor: --image %s" % e)
    if section is None:
        print("alley monitor: %s has no log text (%s): its bytes are shown as they come"
              % (path, log_tokens.SECTION.decode()), file=sys.stderr)
    return log_tokens.LogText(section, path)


def open_source(args):
    if args.port:
        return open_port(args.port, args.baud), args.port
    try:
        return os.open(args.replay, os.O_RDONLY), args.replay
    except OSError as e:
        raise SystemExit("alley monitor: cannot open %s: %s" % (args.replay, e.strerror))


def main(argv=None):
    args = parse_args(argv)
    until = re.compile(args.until) if args.until else None
    text_of = load_log_text(args.image)
    fd, name = open_source(args)
    log = open(args.log, "a") if args.log else None
    for line in args.send if args.port else []:
        os.write(fd, (line + "\n").encode())
    start = time.monotonic()
    reader = PortReader(fd, start, name)
    reader.start()
    if args.port:
        threading.Thread(target=forward_stdin, args=(fd,), daemon=True).start()
    try:
        while True:
            timeout = None
            if args.duration is not None:
                timeout = args.duration - (time.monotonic() - start)
                if timeout <= 0:
                    return 1 if until else 0
            try:
                item = reader.lines.get(timeout=timeout)
            except queue.Empty:
                continue
            if item is None:
                return 1 if until else 0
            t_wall, t_rel, raw = item
            text = text_of.expand(raw).decode("ascii", errors="replace").rstrip("\r")
            out = "%s +%9.3f  %s" % (t_wall.strftime("%H:%M:%S.%f")[:-3], t_rel, text)
            print(out, flush=True)
            if log:
                log.write(out + "\n")
                log.flush()
            if until and until.search(text):
                return 0
    except KeyboardInterrupt:
        return 0
    except BrokenPipeError:   # the reader of stdout went away (| head)
        return 0


if __name__ == "__main__":
    sys.exit(main())

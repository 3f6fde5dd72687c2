#!/usr/bin/env python3
"""alley monitor: a robot's UART log, one timestamped line at a time.

Opens a serial port (a USB-serial adapter on the robot's UART0, or the pty
of a simulated robot: `alley-sim --pty ID=LINK`), sets it raw 8N1 at the
firmware's baud rate (115200, firmware/boards/robot/board.hpp), and prints
each line with the wall-clock time and the seconds since the monitor started:

  10:31:02.514 +  0.007  alley robot fw 0.1.0 id=3 group=E ...

Lines on stdin - typed, or piped from a script (`printf 'info\n' | ./alley monitor ...`) -
are sent to the robot (its console: info, radio, probe, reboot, hang); at the end of a piped
input the monitor goes on printing.
Stdlib only (termios), no pyserial.
"""
import argparse
import datetime
import errno
import os
import re
import select
import sys
import termios
import time
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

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


def stdin_readable():
    """A TTY or a pipe/file with input to come; not a closed or absent stdin."""
    try:
        return sys.stdin is not None and not sys.stdin.closed and os.fstat(sys.stdin.fileno()) is not None
    except (OSError, ValueError):
        return False


def main(argv=None):
    ap = argparse.ArgumentParser(prog="alley monitor", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--port", required=True, help="serial device, e.g. /dev/ttyUSB0, or a simulated robot's pty")
    ap.add_argument("--baud", type=int, default=115200, choices=sorted(BAUDS), help="default 115200 (the firmware's)")
    ap.add_argument("--duration", type=float, help="stop after this many seconds")
    ap.add_argument("--until", help="stop (exit 0) at the first line matching this regular expression; "
                                    "with --duration, exit 1 if it never comes")
    ap.add_argument("--send", action="append", default=[], help="send this line to the robot at start (repeatable)")
    ap.add_argument("--log", help="also append the timestamped lines to this file")
    version.add_argument(ap, "alley monitor")
    args = ap.parse_args(argv)
    until = re.compile(args.until) if args.until else None

    fd = open_port(args.port, args.baud)
    log = open(args.log, "a") if args.log else None
    for line in args.send:
        os.write(fd, (line + "\n").encode())
    start = time.monotonic()
    partial = b""
    line_start = None
    watch_stdin = stdin_readable()

    def emit(raw, t_wall, t_rel):
        text = raw.decode("ascii", errors="replace").rstrip("\r")
        out = "%s +%9.3f  %s" % (t_wall.strftime("%H:%M:%S.%f")[:-3], t_rel, text)
        print(out, flush=True)
        if log:
            log.write(out + "\n")
            log.flush()
        return bool(until and until.search(text))

    try:
        while True:
            timeout = None
            if args.duration is not None:
                timeout = args.duration - (time.monotonic() - start)
                if timeout <= 0:
                    return 1 if until else 0
            fds = [fd] + ([sys.stdin.fileno()] if watch_stdin else [])
            ready, _, _ = select.select(fds, [], [], timeout)
            if watch_stdin and sys.stdin.fileno() in ready:
                typed = os.read(sys.stdin.fileno(), 4096).decode(errors="replace")
                if not typed:
                    watch_stdin = False
                else:
                    os.write(fd, typed.encode())
            if fd not in ready:
                continue
            try:
                data = os.read(fd, 4096)
            except OSError as e:
                if e.errno == errno.EAGAIN:
                    continue
                if e.errno == errno.EIO:  # the robot's pty closed (simulation ended), or the adapter unplugged
                    print("alley monitor: %s closed" % args.port, file=sys.stderr)
                    return 1 if until else 0
                raise
            if not data:
                return 1 if until else 0
            now_wall, now_rel = datetime.datetime.now(), time.monotonic() - start
            for b in data:
                if line_start is None:
                    line_start = (now_wall, now_rel)
                if b == 0x0A:
                    if emit(partial, *line_start):
                        return 0
                    partial, line_start = b"", None
                else:
                    partial += bytes([b])
    except KeyboardInterrupt:
        return 0
    finally:
        os.close(fd)


if __name__ == "__main__":
    sys.exit(main())

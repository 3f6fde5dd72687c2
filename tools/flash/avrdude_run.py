"""avrdude for alley flash: one run of avrdude per step, its output turned into one clear
sentence when it fails (texts measured with Debian's avrdude 7.1)."""
import os
import re
import shlex
import subprocess
import sys

PART = "m128"  # avrdude's name for the ATmega128
EXPECTED_SIGNATURE = "1E 97 02"
MIB510_CONF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "avrdude-mib510.conf")


class FlashError(Exception):
    """A failure with a message meant for the user; exit status in .code."""

    def __init__(self, message, code=1):
        super().__init__(message)
        self.code = code


def say(msg):
    print("alley flash: " + msg, file=sys.stderr, flush=True)


# --- avrdude -----------------------------------------------------------------

def explain_avrdude_failure(output, port, programmer):
    """Turns avrdude 7.1's output into one clear sentence."""
    mem = "flash"
    vm = re.findall(r"verifying (\w+) memory against", output)
    if vm:
        mem = vm[-1]
    # avrdude 7.1: "device 0x72 != input 0x73 at addr 0x0123 (error)"
    m = re.search(r"device (0x[0-9a-fA-F]+) != input (0x[0-9a-fA-F]+) at addr (0x[0-9a-fA-F]+)", output)
    if m:
        return ("verify failed: %s byte %s reads back %s but the image has %s (bad cell, noisy ISP cable or "
                "too fast an ISP clock?)" % (mem, m.group(3), m.group(1), m.group(2)))
    if re.search(r"verification (error|mismatch)", output):
        return "verify failed: the %s read back differs from the image" % mem
    m = re.search(r"device signature = (0x[0-9a-fA-F]+)", output, re.I)
    sig = m.group(1) if m else None
    if sig and re.search(r"expected signature|Yikes|invalid device signature", output, re.I):
        if sig.lower() in ("0x000000", "0xffffff"):
            return ("no answer from the ATmega128 (signature %s): is the robot powered and the ISP cable "
                    "plugged in the right way round?" % sig)
        return ("wrong part: signature %s is not an ATmega128 (1E 97 02): is this the right board, and "
                "-p %s right?" % (sig, PART))
    if re.search(r"no device|initialization failed|unable to enter programming mode|target doesn't answer",
                 output, re.I):
        return ("the programmer answers but the target does not enter programming mode: check the robot's "
                "power and the ISP cable")
    if re.search(r"can't open device|cannot connect|connection refused|did not find any usb device|"
                 r"programmer is not responding|not in sync|cannot communicate|no such file|"
                 r"can't get into sync|unable to open", output, re.I):
        return "no programmer '%s' answering on %s: is it plugged in, and is the port right?" % (programmer, port)
    if re.search(r"programmer .* not found|can't find programmer|invalid programmer", output, re.I):
        return "avrdude does not know the programmer '%s' (see avrdude -c ?)" % programmer
    last = [l for l in output.strip().splitlines() if l.strip()]
    return "avrdude failed: " + (last[-1].strip() if last else "no output")


class Avrdude:
    def __init__(self, args, port=None):
        port = port or args.port
        self.exe = args.avrdude
        self.base = [self.exe, "-c", args.programmer, "-P", port, "-p", PART]
        if args.programmer == "mib510":
            # avrdude 7.1 sends the MIB510 256-byte blocks into buffers sized for the part's page:
            # the stock m128's 8-byte EEPROM pages crash it. avrdude-mib510.conf: 256-byte pages.
            self.base[-1] = "m128mib"
            self.base[1:1] = ["-C", "+" + MIB510_CONF]
        if args.bitclock:
            self.base += ["-B", args.bitclock]
        if args.baud:
            self.base += ["-b", str(args.baud)]
        self.dry_run = args.dry_run
        self.verbose = args.verbose
        self.port = port
        self.programmer = args.programmer

    def command(self, ops):
        cmd = list(self.base)
        for op in ops:
            cmd += ["-U", op]
        return cmd

    def run(self, ops, what):
        cmd = self.command(ops)
        if self.dry_run:
            print(" ".join(shlex.quote(c) for c in cmd), flush=True)
            return ""
        if self.verbose:
            say("running " + " ".join(shlex.quote(c) for c in cmd))
        try:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
        except FileNotFoundError:
            raise FlashError("avrdude not found ('%s'): install it with ./alley setup" % self.exe, 4)
        except subprocess.TimeoutExpired:
            raise FlashError("%s: avrdude did not finish within 10 minutes" % what)
        if self.verbose:
            sys.stderr.write(p.stdout)
        if p.returncode != 0:
            raise FlashError("%s: %s" % (what, explain_avrdude_failure(p.stdout, self.port, self.programmer)))
        return p.stdout

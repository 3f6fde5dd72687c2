"""The robot board's fuses in alley flash: checked for lock-out before the part is touched,
read back, and only the bytes that differ written (tools/flash/robot_fuses.py defines them)."""
import os
import re

import robot_fuses
from avrdude_run import FlashError, say


def parse_byte(text, name):
    try:
        v = int(text, 0)
    except ValueError:
        raise FlashError("--%s '%s' is not a number" % (name, text), 2)
    if not 0 <= v <= 0xFF:
        raise FlashError("--%s 0x%X is not a byte" % (name, v), 2)
    return v


def wanted_fuses(args):
    f = dict(robot_fuses.ROBOT_FUSES)
    for name in ("lfuse", "hfuse", "efuse"):
        if getattr(args, name) is not None:
            f[name] = parse_byte(getattr(args, name), name)
    return f


def check_fuses(f):
    reasons = robot_fuses.lockout_reasons(f["lfuse"], f["hfuse"], f["efuse"])
    if reasons:
        raise FlashError("refusing to write fuses lfuse=0x%02X hfuse=0x%02X efuse=0x%02X:\n  - %s" %
                         (f["lfuse"], f["hfuse"], f["efuse"], "\n  - ".join(reasons)), 3)
    for w in robot_fuses.deviations(f["lfuse"], f["hfuse"], f["efuse"]):
        say("warning: " + w)


def read_fuses(avrdude, workdir):
    files = {n: os.path.join(workdir, n + ".txt") for n in ("lfuse", "hfuse", "efuse")}
    for path in files.values():  # never mistake an old read-back for this part's fuses
        if os.path.exists(path):
            os.remove(path)
    avrdude.run(["%s:r:%s:h" % (n, path) for n, path in files.items()], "reading fuses")
    if avrdude.dry_run:
        return None
    out = {}
    for n, path in files.items():
        try:
            with open(path) as fh:
                text = fh.read().strip()
        except OSError:
            raise FlashError("reading fuses: avrdude wrote no %s value" % n)
        try:
            out[n] = int(text, 16) if text.lower().startswith("0x") else int(text, 0)
        except ValueError:
            raise FlashError("reading fuses: avrdude wrote '%s' for %s" % (text, n))
    return out


def program_fuses(avrdude, args, workdir):
    want = wanted_fuses(args)
    check_fuses(want)  # before touching the part at all
    have = read_fuses(avrdude, workdir)
    fmt = lambda f: "lfuse=0x%02X hfuse=0x%02X efuse=0x%02X" % (f["lfuse"], f["hfuse"], f["efuse"])
    if have is not None:
        say("fuses read back: " + fmt(have))
        changes = [n for n in ("lfuse", "hfuse", "efuse") if have[n] != want[n]]
        if not changes:
            say("fuses already set: " + fmt(want))
            return
    else:
        changes = ["lfuse", "hfuse", "efuse"]
    # avrdude reads every fuse back after writing it ("N byte of lfuse verified").
    out = avrdude.run(["%s:w:0x%02X:m" % (n, want[n]) for n in changes], "writing fuses")
    if avrdude.dry_run:
        return
    for n in changes:
        if not re.search(r"\d+ bytes? of %s verified" % n, out):
            raise FlashError("writing fuses: avrdude did not report %s verified" % n)
    say("fuses written and verified: " + fmt(want))

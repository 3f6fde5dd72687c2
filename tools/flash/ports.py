#!/usr/bin/env python3
"""alley ports: the serial ports a programmer or a robot's UART can be on, as PlatformIO's
`pio device list` shows them: path, USB VID:PID, serial number, description, and the stable
/dev/serial/by-id name. Read from /sys/class/tty and /dev/serial/by-id (stdlib only).

Internal UARTs with no device behind them (the ttyS* the kernel always creates) are left out,
as PlatformIO and pyserial leave them out.
"""
import argparse
import json
import os
import sys
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

# USB-serial chips seen on programmers and on the MicaZ's boards (the MIB520 is an FTDI FT2232).
KNOWN = {"0403:6001": "FTDI FT232R", "0403:6010": "FTDI FT2232 (e.g. Crossbow MIB520)", "0403:6015": "FTDI FT230X",
         "067b:2303": "Prolific PL2303", "10c4:ea60": "Silicon Labs CP210x", "1a86:7523": "WCH CH340",
         "03eb:2104": "Atmel AVRISP mkII", "03eb:2141": "Atmel-ICE", "2341:0043": "Arduino Uno"}


def read(path):
    try:
        with open(path) as f:
            return f.read().strip()
    except OSError:
        return ""


def usb_device_dir(dev_dir):
    """The USB device (the directory with idVendor) above a tty's device directory."""
    d = os.path.realpath(dev_dir)
    for _ in range(6):
        if os.path.exists(os.path.join(d, "idVendor")):
            return d
        d = os.path.dirname(d)
    return None


def list_ports(root="/"):
    sys_tty = os.path.join(root, "sys", "class", "tty")
    by_id_dir = os.path.join(root, "dev", "serial", "by-id")
    by_id = {}
    if os.path.isdir(by_id_dir):
        for name in sorted(os.listdir(by_id_dir)):
            by_id[os.path.basename(os.path.realpath(os.path.join(by_id_dir, name)))] = os.path.join("/dev/serial/by-id", name)
    ports = []
    names = sorted(os.listdir(sys_tty)) if os.path.isdir(sys_tty) else []
    for name in names:
        dev_dir = os.path.join(sys_tty, name, "device")
        if not os.path.exists(dev_dir):
            continue  # virtual terminals, ptys
        subsystem = os.path.basename(os.path.realpath(os.path.join(dev_dir, "subsystem")))
        if subsystem == "platform":
            continue  # an internal UART the kernel lists whether or not one is there
        port = {"port": "/dev/" + name, "vid_pid": "", "serial": "", "description": name, "by_id": by_id.get(name, "")}
        usb = usb_device_dir(dev_dir)
        if usb:
            vid, pid = read(os.path.join(usb, "idVendor")), read(os.path.join(usb, "idProduct"))
            port["vid_pid"] = "%s:%s" % (vid, pid)
            port["serial"] = read(os.path.join(usb, "serial"))
            words = [read(os.path.join(usb, "manufacturer")), read(os.path.join(usb, "product"))]
            desc = " ".join(w for w in words if w) or KNOWN.get(port["vid_pid"], "USB serial")
            port["description"] = desc
        ports.append(port)
    return ports


def serial_ports_text(ports):
    if not ports:
        return "no serial ports found (is the programmer plugged in? `dmesg | tail` shows what the kernel saw)"
    lines = []
    for p in ports:
        lines.append(p["port"])
        lines.append("-" * len(p["port"]))
        lines.append("Hardware ID: %s" % ("USB VID:PID=%s SER=%s" % (p["vid_pid"], p["serial"] or "-")
                                          if p["vid_pid"] else "n/a"))
        lines.append("Description: %s" % p["description"])
        if p["by_id"]:
            lines.append("Stable name: %s" % p["by_id"])
        lines.append("")
    return "\n".join(lines).rstrip()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="alley ports", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="Exit status: 0 ok (also when no port is found); 2 usage error.")
    ap.add_argument("--json", action="store_true", help="print a JSON list")
    ap.add_argument("--root", default=os.environ.get("ALLEY_PORTS_ROOT", "/"),
                    help="read sys/ and dev/ under this directory instead of / (for tests)")
    version.add_argument(ap, "alley ports")
    args = ap.parse_args(argv)
    ports = list_ports(args.root)
    print(json.dumps(ports, indent=2) if args.json else serial_ports_text(ports))
    return 0


if __name__ == "__main__":
    sys.exit(main())

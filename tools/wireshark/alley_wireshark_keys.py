#!/usr/bin/env python3
"""Gives Wireshark/tshark the fleet key, so it decrypts a secured alley capture (docs/security.md).

Wireshark's 802.15.4 dissector decrypts with the keys of its `ieee802154_keys` table, and builds the
CCM* nonce from the sender's EUI-64, which an alley frame does not carry (its source is a short
address): the `802154_addresses` table maps each short address on the PAN to A1:00:00:00:00:00:HH:LL.
This writes both tables into a Wireshark configuration profile (default `alley`, in the personal
configuration directory: $WIRESHARK_CONFIG_DIR, else $XDG_CONFIG_HOME/wireshark, else
~/.config/wireshark), the key table mode 0600; then `tshark -C alley -r run.pcap`. The key is never
printed, unless `--tshark-options` asks for tshark's options instead, for
`eval "tshark $(alley wireshark-keys --keys K --tshark-options) -r run.pcap"` (they hold the key:
anyone who sees that command line, e.g. in `ps`, sees the key).

Exit status: 0 written, 2 usage error or a bad key file or scenario (naming file, line, field),
1 the profile cannot be written.
"""
import argparse
import os
import re
import sys
import tempfile
import tomllib
from pathlib import Path
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
import version  # noqa: E402  (tools/version.py: --version)

DEFAULT_PAN = 0xA11E
DEFAULT_BEACON = 254
KEY_TABLE = "ieee802154_keys"
ADDRESS_TABLE = "802154_addresses"
# An alley message is no 6LoWPAN, LwMesh or ZigBee: those heuristic dissectors would claim some.
NO_HEURISTICS = ["--disable-heuristic %s" % h for h in ("6lowpan_wlan", "lwm_wlan", "zbee_nwk_gp_wlan", "zbee_nwk_wpan")]


class InputError(Exception):
    """A bad key file or scenario: exit 2 with this message."""


def line_of(text, table, field):
    """The line of `field` in `[table]` of a TOML text (1 if not found), for error messages."""
    in_table = table is None
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if s.startswith("["):
            in_table = s.strip("[] ") == table
        elif in_table and re.match(r"%s\s*=" % re.escape(field), s):
            return n
    return 1


def read_toml(path):
    try:
        text = Path(path).read_text(encoding="utf-8")
        return text, tomllib.loads(text)
    except OSError as e:
        raise InputError("%s: cannot read (%s)" % (path, e.strerror))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise InputError("%s: not TOML (%s)" % (path, e))


def read_key_file(path):
    """[fleet] key (32 hex digits), key_index (1-255), level (1-7): the fleet key file."""
    text, doc = read_toml(path)
    fleet = doc.get("fleet")
    if not isinstance(fleet, dict):
        raise InputError("%s:1: [fleet]: missing (a fleet key file has [fleet] key, key_index, level)" % path)

    def bad(field, why):
        return InputError("%s:%d: fleet.%s: %s" % (path, line_of(text, "fleet", field), field, why))

    key = fleet.get("key")
    if not isinstance(key, str) or not re.fullmatch(r"[0-9a-fA-F]{32}", key):
        raise bad("key", "expected 32 hex digits (a 128-bit AES key)")   # the value is not echoed
    index = fleet.get("key_index")
    if not isinstance(index, int) or isinstance(index, bool) or not 1 <= index <= 255:
        raise bad("key_index", "expected a whole number 1-255")
    level = fleet.get("level", 5)
    if not isinstance(level, int) or isinstance(level, bool) or not 1 <= level <= 7:
        raise bad("level", "expected a security level 1-7")
    return key.lower(), index


def scenario_nodes(path):
    """(PAN id, node ids) of a scenario file: its robots, other [[node]]s, the assistance node."""
    text, doc = read_toml(path)
    net = doc.get("network", {})
    pan = net.get("pan_id", DEFAULT_PAN)
    beacon = net.get("beacon_id", DEFAULT_BEACON)
    for field, value in (("pan_id", pan), ("beacon_id", beacon)):
        if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= 0xFFFE:
            raise InputError("%s:%d: network.%s: expected a whole number 0-65534" %
                             (path, line_of(text, "network", field), field))
    ids = {beacon}
    for table in ("robot", "node"):
        for entry in doc.get(table, []):
            node_id = entry.get("id") if isinstance(entry, dict) else None
            if not isinstance(node_id, int) or isinstance(node_id, bool) or not 1 <= node_id <= 0xFFFD:
                raise InputError("%s:%d: %s.id: expected a node id 1-65533" % (path, line_of(text, None, "id"), table))
            ids.add(node_id)
    return pan, ids


def address_rows(pans_ids):
    """The static address table: each (short address, PAN) with its EUI-64 A1:00:00:00:00:00:HH:LL."""
    return ['"0x%04x","0x%04x",a10000000000%04x' % (i, pan, i) for pan, ids in pans_ids for i in sorted(ids)]


def config_dir():
    if os.environ.get("WIRESHARK_CONFIG_DIR"):
        return Path(os.environ["WIRESHARK_CONFIG_DIR"])
    xdg = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return Path(xdg) / "wireshark"


def write_private(path, text):
    """Writes `text` to `path` through a 0600 temporary file in the same directory, then renames."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix="." + path.name)   # mkstemp: mode 0600
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    ap = argparse.ArgumentParser(prog="alley wireshark-keys", description=__doc__.split("\n\n")[0])
    ap.add_argument("--keys", required=True, help="the fleet key file (scenarios/keys/*.toml)")
    ap.add_argument("--scenario", action="append", default=[],
                    help="map the short addresses of this scenario's nodes (repeatable; default: ids 1-254 on PAN 0xA11E)")
    ap.add_argument("--alleys", type=int, default=1, help="the run had N copies of the scenario (alley-sim --alleys: ids + 1000 k)")
    ap.add_argument("--profile", default="alley", help="Wireshark configuration profile to write (default: alley)")
    ap.add_argument("--tshark-options", action="store_true",
                    help="print tshark's -o options (with the key) on stdout instead of writing a profile")
    version.add_argument(ap, "alley wireshark-keys")
    a = ap.parse_args()
    if not 1 <= a.alleys <= 16 or "/" in a.profile or a.profile in ("", ".", ".."):
        ap.error("--alleys takes 1-16 and --profile a profile name (no '/')")
    try:
        key, index = read_key_file(a.keys)
        pans_ids = [scenario_nodes(s) for s in a.scenario] or [(DEFAULT_PAN, set(range(1, 255)))]
    except InputError as e:
        print("alley wireshark-keys: %s" % e, file=sys.stderr)
        return 2
    pans_ids = [(pan, {i + 1000 * k for i in ids for k in range(a.alleys)}) for pan, ids in pans_ids]
    key_row = '"%s","%d","No hash"' % (key, index)
    rows = address_rows(pans_ids)
    if a.tshark_options:
        print(" ".join(NO_HEURISTICS + ["-o", "'uat:%s:%s'" % (KEY_TABLE, key_row)] +
                       [w for r in rows for w in ("-o", "'uat:%s:%s'" % (ADDRESS_TABLE, r))]))
        return 0
    profile = config_dir() / "profiles" / a.profile
    try:
        profile.mkdir(mode=0o700, parents=True, exist_ok=True)
        header = "# Written by `alley wireshark-keys` from %s.\n" % os.path.basename(a.keys)
        write_private(profile / KEY_TABLE, header + key_row + "\n")
        write_private(profile / ADDRESS_TABLE, header + "\n".join(rows) + "\n")
    except OSError as e:
        print("alley wireshark-keys: cannot write the profile %s (%s)" % (profile, e.strerror), file=sys.stderr)
        return 1
    print("alley wireshark-keys: the fleet key (index %d) and %d short-address mappings are in %s (key table mode 0600);"
          " decrypt with: tshark -C %s %s -r RUN.pcap (or Wireshark: Edit > Configuration Profiles > %s)" %
          (index, len(rows), profile, a.profile, " ".join(NO_HEURISTICS), a.profile), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

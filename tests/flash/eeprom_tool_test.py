#!/usr/bin/env python3
"""alley-eeprom as a user runs it: both blocks decoded (text and JSON), which scenario node an
image is, diff of a read-back against the expected image, fleet all or nothing, and input it
must refuse (a device that never ends, a file too big, usage errors).

usage: eeprom_tool_test.py BUILD_DIR [unittest args]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENARIO = os.path.join(ROOT, "scenarios", "testbed-3.toml")
TOOL = None


def tool(*args):
    return subprocess.run([TOOL] + list(args), capture_output=True, text=True, timeout=30)


class EepromTool(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="alley-eeprom-test-")
        self.addCleanup(shutil.rmtree, self.tmp, True)
        self.fleet = os.path.join(self.tmp, "fleet")
        p = tool("fleet", "--scenario", SCENARIO, "-o", self.fleet)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_fleet_writes_one_image_per_node_and_fleet_json(self):
        self.assertEqual(sorted(os.listdir(self.fleet)),
                         ["fleet.json", "node-1.eeprom.hex", "node-2.eeprom.hex", "node-254.eeprom.hex",
                          "node-3.eeprom.hex"])
        with open(os.path.join(self.fleet, "fleet.json")) as f:
            j = json.load(f)
        self.assertEqual([n["id"] for n in j["nodes"]], [1, 2, 3, 254])
        self.assertEqual(j["nodes"][2]["blocks"]["experiment_block"]["fields"]["game_index"], "2")
        self.assertEqual(j["nodes"][3]["blocks"]["experiment_block"]["status"], "blank")   # the beacon has none

    def test_dump_decodes_both_blocks_and_names_the_scenario_node(self):
        p = tool("dump", os.path.join(self.fleet, "node-2.eeprom.hex"), "--scenario", SCENARIO)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("config: id=2 group=E role=robot ch=26 pan=0xa11e level=STATE", p.stdout)
        self.assertIn("game: L=20 D=2 k=10 tau2=120 w2=80 ", p.stdout)
        self.assertIn("scenario 'testbed-3' run 0: robot 2 (group E, order 1): both blocks match", p.stdout)
        j = json.loads(tool("dump", os.path.join(self.fleet, "node-2.eeprom.hex"), "--json").stdout)
        self.assertEqual(j["node_block"]["fields"]["id"], "2")
        self.assertEqual(j["experiment_block"]["fields"]["queue_order"], "1")
        other = tool("dump", os.path.join(self.fleet, "node-2.eeprom.hex"), "--scenario", SCENARIO, "--run", "3")
        self.assertEqual(other.returncode, 1)
        self.assertIn("experiment.run_seed is", other.stdout)

    def test_diff_names_the_fields_that_differ(self):
        a, b = os.path.join(self.fleet, "node-1.eeprom.hex"), os.path.join(self.fleet, "node-2.eeprom.hex")
        same = tool("diff", a, a)
        self.assertEqual(same.returncode, 0, same.stdout)
        d = tool("diff", a, b)
        self.assertEqual(d.returncode, 1)
        self.assertIn("node.id is 2, expected 1", d.stdout)
        self.assertIn("experiment.game_index is 1, expected 0", d.stdout)
        j = json.loads(tool("diff", a, b, "--json").stdout)
        self.assertFalse(j["same"])
        self.assertIn({"field": "experiment.queue_order", "got": "1", "want": "0"}, j["differences"])

    def test_a_device_that_never_ends_is_refused_not_read_forever(self):
        p = tool("dump", "/dev/zero")
        self.assertEqual(p.returncode, 2)
        self.assertIn("'/dev/zero' is larger than 256 KiB", p.stderr)
        big = os.path.join(self.tmp, "big.bin")
        with open(big, "wb") as f:
            f.write(b"\xff" * 4097)
        p = tool("dump", big)
        self.assertEqual(p.returncode, 2)
        self.assertIn("4097 bytes of raw data, the EEPROM holds 4096", p.stderr)

    def test_fleet_output_is_all_or_nothing(self):
        bad = os.path.join(self.tmp, "bad.csv")
        with open(bad, "w") as f:
            f.write("id\n1\n2\n3\n")
        out = os.path.join(self.tmp, "new")
        p = tool("fleet", "--scenario", SCENARIO, "--roster", bad, "-o", out)
        self.assertEqual(p.returncode, 2)
        self.assertFalse(os.path.exists(out))
        self.assertEqual([x for x in os.listdir(self.tmp) if x.startswith(".")], [])   # no temporary left behind
        keep = os.path.join(self.tmp, "notes")
        os.makedirs(keep)
        open(os.path.join(keep, "mine.txt"), "w").close()
        p = tool("fleet", "--scenario", SCENARIO, "-o", keep)
        self.assertEqual(p.returncode, 2)
        self.assertIn("refusing to replace it", p.stderr)
        self.assertEqual(os.listdir(keep), ["mine.txt"])

    def test_usage_errors_exit_2_with_a_hint(self):
        for args in ((), ("dump",), ("fleet", "--scenario", "/nonexistent.toml"), ("bogus",)):
            p = tool(*args)
            self.assertEqual(p.returncode, 2, args)
            self.assertIn("Run with --help", p.stderr)
        h = tool("--help")
        self.assertEqual(h.returncode, 0)
        self.assertIn("Exit status:", h.stdout)


if __name__ == "__main__":
    TOOL = os.path.join(os.path.abspath(sys.argv.pop(1)), "tools", "eeprom", "alley-eeprom")
    unittest.main()

#!/usr/bin/env python3
"""tools/tidy/tidy.py on a planted tree: a host-sim/ file with known clang-tidy findings, the
repository's .clang-tidy, a compile_commands.json of its own; the baseline decides what is new."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TIDY = ROOT / "tools" / "tidy" / "tidy.py"
SOURCE = """#include <cstdio>
#include <string>
int copies(std::string s) { return int(s.size()); }      // performance-unnecessary-value-param
int twice(std::string s) { return int(s.size()) * 2; }   // performance-unnecessary-value-param
void drop(const char* path) { std::remove(path); }       // cert-err33-c: a failed remove goes unseen
void say() { std::printf("fine\\n"); }                    // printf: not in the checked list
"""


class Tidy(unittest.TestCase):
    def setUp(self):
        self.tmp = Path(tempfile.mkdtemp(prefix="tidy-test-"))
        self.addCleanup(shutil.rmtree, self.tmp)
        shutil.copy(ROOT / ".clang-tidy", self.tmp / ".clang-tidy")
        (self.tmp / "host-sim").mkdir()
        (self.tmp / "host-sim" / "planted.cpp").write_text(SOURCE)
        (self.tmp / "tests").mkdir()
        (self.tmp / "tests" / "ignored.cpp").write_text(SOURCE)   # tests/ are not checked
        build = self.tmp / "build"
        build.mkdir()
        db = [{"directory": str(build), "file": str(self.tmp / f), "command": f"c++ -std=c++17 -c {self.tmp / f}"}
              for f in ("host-sim/planted.cpp", "tests/ignored.cpp")]
        (build / "compile_commands.json").write_text(json.dumps(db))
        self.baseline = self.tmp / "baseline.txt"

    def tidy(self, *args):
        return subprocess.run([sys.executable, str(TIDY), "--build", str(self.tmp / "build"), "--root", str(self.tmp),
                               "--baseline", str(self.baseline), "-j", "1", *args], capture_output=True, text=True)

    def test_new_findings_fail_and_the_baseline_accepts_them(self):
        r = self.tidy()
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("host-sim/planted.cpp:3:", r.stdout)
        self.assertIn("[performance-unnecessary-value-param]", r.stdout)
        self.assertIn("host-sim/planted.cpp:5:", r.stdout)
        self.assertIn("[cert-err33-c]", r.stdout)
        self.assertNotIn("planted.cpp:6:", r.stdout)
        self.assertNotIn("tests/ignored.cpp", r.stdout)
        self.assertIn("1 files", r.stdout)
        self.assertIn("3 findings, 0 in the baseline, 3 new", r.stdout)
        r = self.tidy("--update-baseline")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        lines = [l for l in self.baseline.read_text().splitlines() if not l.startswith("#")]
        self.assertEqual(len(lines), 3)
        self.assertTrue(all(l.startswith("host-sim/planted.cpp\t") and l.count("\t") == 2 for l in lines))
        self.assertFalse(any(c.isdigit() for l in lines for c in l.split("\t")[0]))   # no line numbers
        r = self.tidy()
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("3 findings, 3 in the baseline, 0 new", r.stdout)

    def test_a_second_identical_finding_is_new_and_a_fixed_one_is_reported(self):
        self.tidy("--update-baseline")
        src = self.tmp / "host-sim" / "planted.cpp"
        src.write_text(SOURCE + "int thrice(std::string s) { return int(s.size()) * 3; }\n")
        r = self.tidy()
        self.assertEqual(r.returncode, 1)
        self.assertIn("host-sim/planted.cpp:7:", r.stdout)
        self.assertIn("(found 3 times in this file, listed 2)", r.stdout)
        self.assertIn("1 new", r.stdout)
        src.write_text(SOURCE.replace("void drop(const char* path) { std::remove(path); }", ""))
        r = self.tidy()
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("1 baseline findings are gone", r.stdout)

    def test_usage_errors_exit_2(self):
        os.remove(self.tmp / "build" / "compile_commands.json")
        r = self.tidy()
        self.assertEqual(r.returncode, 2)
        self.assertIn("compile_commands.json: no such file", r.stderr)


if __name__ == "__main__":
    unittest.main()

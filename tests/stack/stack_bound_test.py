#!/usr/bin/env python3
"""tools/stack/stack_bound.py as a user runs it, on programs whose stack is known by hand.

tiny.S (assembled here with avr-gcc and avr-libc's start-up code) has its figures worked out in
its header comment; frames.c checks what avr-gcc's -fstack-usage counts, against the disassembly.
Usage: stack_bound_test.py BUILD_DIR [unittest args]
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
TOOL = ROOT / "tools" / "stack" / "stack_bound.py"
BUILD = Path(sys.argv.pop(1)) if len(sys.argv) > 1 and not sys.argv[1].startswith("StackBound") else ROOT / "build"
TMP = tempfile.TemporaryDirectory(prefix="stack-test-")


def tool(*args):
    return subprocess.run([sys.executable, str(TOOL), *map(str, args)], capture_output=True, text=True)


def build_tiny(variant=None):
    out = Path(TMP.name) / f"tiny-{variant or 'plain'}.elf"
    if not out.exists():
        flags = [f"-D{variant}"] if variant else []
        subprocess.run(["avr-gcc", "-mmcu=atmega128", *flags, str(HERE / "tiny.S"), "-o", str(out)], check=True)
    return out


def report(elf, *args):
    r = tool("--json", *args, elf)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


class StackBound(unittest.TestCase):
    def test_hand_computed_bound(self):
        r = report(build_tiny())
        self.assertEqual((r["reset_depth"], r["interrupts"], r["bound"]), (22, 6, 28))
        self.assertEqual([(p["function"], p["depth"]) for p in r["path"]],
                         [("reset", 0), ("main", 2), ("outer", 5), ("leaf", 19)])
        self.assertEqual(sorted((h["vector"], h["bytes"]) for h in r["handlers"]), [(1, 5), (2, 6)])
        self.assertFalse(r["nesting"])
        self.assertEqual((r["static_ram"], r["total"]), (2, 30))
        text = tool(build_tiny()).stdout
        self.assertIn("stack bound     28 B = 22 B from reset + 6 B for interrupts", text)
        self.assertIn("bound + static  30 B of 4096 B SRAM: 4066 B to spare", text)

    def test_nesting_handlers_are_added(self):
        r = report(build_tiny("NEST"))
        self.assertTrue(r["nesting"])
        self.assertEqual(r["bound"], 22 + 5 + 6)
        self.assertEqual([h["enables_interrupts"] for h in sorted(r["handlers"], key=lambda h: h["vector"])],
                         [True, False])

    def test_recursion_is_an_error(self):
        r = tool(build_tiny("RECURSE"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("recursion, the stack has no bound: outer -> leaf -> outer", r.stderr)
        self.assertEqual(r.stdout, "")

    def test_unknown_icall_is_an_error_and_the_table_resolves_it(self):
        elf = build_tiny("ICALL")
        r = tool(elf)
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"main\+0x[0-9a-f]+ \(0x[0-9a-f]+\): icall whose target is not known")
        table = Path(TMP.name) / "table.toml"
        table.write_text('[[site]]\nin = "main"\ntargets = ["outer"]\nreason = "fptr only ever holds outer"\n')
        r = report(elf, "--indirect", table)
        self.assertEqual((r["reset_depth"], r["bound"]), (23, 29))
        self.assertEqual([p["function"] for p in r["path"]], ["reset", "main", "outer", "leaf"])

    def test_ret_with_bytes_pushed_is_an_error(self):
        r = tool(build_tiny("PUSHRET"))
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"leaf\+0x[0-9a-f]+ \(0x[0-9a-f]+\): ret with 1 bytes still pushed")

    def test_lowered_limit_fails_the_tool(self):
        ok, over = tool("--sram", 30, build_tiny()), tool("--sram", 29, build_tiny())
        self.assertEqual(ok.returncode, 0, ok.stderr)
        self.assertEqual(over.returncode, 1)
        self.assertIn("stack bound 28 B + static RAM 2 B = 30 B exceeds the 29 B of SRAM", over.stderr)
        self.assertIn("EXCEEDS it by 1 B", over.stdout)

    def test_build_check_fails_with_a_lowered_limit(self):
        def check(sram, stamps):
            return subprocess.run(["cmake", f"-DIMAGES={build_tiny()}", f"-DPYTHON={sys.executable}",
                                   f"-DTOOL={TOOL}", f"-DSRAM={sram}", f"-DSTAMP_DIR={stamps}", "-DFIRMWARE_DIR=/none",
                                   "-P", str(ROOT / "tools" / "stack" / "check_stack.cmake")],
                                  capture_output=True, text=True)
        with tempfile.TemporaryDirectory() as stamps:
            bad = check(29, stamps)
            self.assertNotEqual(bad.returncode, 0)
            self.assertIn("the stack check failed", bad.stderr)
            self.assertIn("exceeds the 29 B of SRAM", bad.stderr)
            good = check(4096, stamps)
            self.assertEqual(good.returncode, 0, good.stderr)
            self.assertIn("stack bound 28 B + static RAM 2 B = 30 B of 4096 B SRAM", good.stdout + good.stderr)
            again = check(4096, stamps)   # checked already against 4096 B: skipped
            self.assertEqual(again.returncode, 0, again.stderr)
            self.assertNotIn("stack bound", again.stdout + again.stderr)
            lowered = check(29, stamps)   # a new limit is checked again, though the image did not change
            self.assertNotEqual(lowered.returncode, 0)
            self.assertIn("exceeds the 29 B of SRAM", lowered.stderr)

    def test_su_figures_count_pushes_and_return_address(self):
        d = Path(TMP.name) / "frames"
        d.mkdir(exist_ok=True)
        obj = d / "plain.o"
        subprocess.run(["avr-gcc", "-mmcu=atmega128", "-Os", "-fstack-usage", "-c", str(HERE / "frames.c"),
                        "-o", str(obj)], check=True)
        su = {line.split("\t")[0].rsplit(":", 1)[1]: int(line.split("\t")[1])
              for line in (d / "plain.su").read_text().splitlines()}
        dis = subprocess.run(["avr-objdump", "-d", str(obj)], capture_output=True, text=True, check=True).stdout
        bodies = dict(re.findall(r"<(\w+)>:\n((?:.+\n)+)", dis))
        pushes = {f: len(re.findall(r"\tpush\t", bodies[f])) for f in ("with_array", "with_saved_regs")}
        self.assertIn("sbiw\tr28, 0x0a", bodies["with_array"])
        # the .su figure = the pushed registers + the frame + the function's 2-byte return address
        self.assertEqual(su["with_array"], pushes["with_array"] + 10 + 2)
        self.assertEqual(su["with_saved_regs"], pushes["with_saved_regs"] + 2)
        self.assertGreaterEqual(pushes["with_saved_regs"], 4)
        # with -mcall-prologues (as the firmware) the pushes are in __prologue_saves__: same figures
        cp = d / "cp"
        cp.mkdir(exist_ok=True)
        elf = cp / "frames.elf"
        subprocess.run(["avr-gcc", "-mmcu=atmega128", "-Os", "-mcall-prologues", "-fstack-usage",
                        str(HERE / "frames.c"), "-o", str(elf)], check=True, cwd=cp)
        r = report(elf, "--su-dir", cp)
        self.assertEqual(r["su"]["compiler_higher"], [])
        self.assertEqual(r["su"]["compiler_lower"], [])
        self.assertEqual((r["su"]["matched"], r["su"]["agree"]), (3, 3))

    def test_bad_table_exits_2(self):
        table = Path(TMP.name) / "bad.toml"
        table.write_text('# a comment\n[[site]]\nin = "main"\ntargets = ["outer"]\n')
        r = tool("--indirect", table, build_tiny())
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"{table}:3: [[site]] #1: field 'reason' is missing", r.stderr)

    def test_usage_errors_exit_2(self):
        r = tool(Path(TMP.name) / "none.elf")
        self.assertEqual((r.returncode, r.stdout), (2, ""))
        self.assertIn("none.elf: no such file", r.stderr)
        r = tool("--sram", "0", build_tiny())
        self.assertEqual(r.returncode, 2)
        self.assertIn("--sram 0: give a positive number of bytes", r.stderr)
        r = tool("--help")
        self.assertEqual(r.returncode, 0)
        self.assertIn("usage: stack_bound.py", r.stdout)
        self.assertNotIn("stack bound", r.stdout)

    def test_robot_and_beacon_images(self):
        fw = BUILD / "firmware-avr"
        for image in ("alley-robot.elf", "alley-beacon.elf"):
            dirs = [fw / "CMakeFiles" / f"{image}.dir"] + sorted((fw / "CMakeFiles").glob("alley_avr_*.dir"))
            r = report(fw / image, *[a for d in dirs for a in ("--su-dir", d)])
            self.assertTrue(r["fits"])
            self.assertEqual(r["path"][:2], [{"function": "reset", "depth": 0}, {"function": "main", "depth": 2}])
            self.assertFalse(r["nesting"])   # no ISR re-enables interrupts (hal/src/avr/isr.cpp)
            self.assertEqual(r["su"]["compiler_higher"], [])
            self.assertGreater(r["su"]["agree"], 90)
            self.assertGreaterEqual(r["su"]["agree"], r["su"]["matched"] - 2)

    def test_bound_covers_the_measured_high_water_mark(self):
        r = subprocess.run([sys.executable, str(ROOT / "tools" / "stack" / "stack_bench.py"), "--build", str(BUILD),
                            "--run", "3v3.toml:NOCOMM"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        m = re.search(r"alley-robot.elf +(\d+) B .* (\d+) B \(3v3.toml:NOCOMM\)", r.stdout)
        self.assertIsNotNone(m, r.stdout)
        bound, used = int(m.group(1)), int(m.group(2))
        self.assertGreater(used, 0)
        self.assertGreaterEqual(bound, used)


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/env python3
"""tools/check/layering.py and sizes.py on a temporary copy of this repository's tree (the files
`git ls-files` lists, untracked but not ignored ones too): the clean copy passes, and each
violation planted in the copy fails the check with the planted file and line named.
Run: python3 tests/check/layering_test.py [Class.test_name ...]"""
import re
import shutil
import subprocess
import sys
import tempfile
import textwrap
import tomllib
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

# The host-sim design as the architecture issue states it (independent of layers.toml): what
# each folder may include besides itself and firmware (and hal for native; the timeline includes no
# firmware); cli may include all.
HOST_SIM = {
    "timeline": [], "radio": [], "avr": ["timeline", "radio"], "native": ["timeline", "radio"],
    "world": ["timeline"], "fleet": ["timeline", "avr", "native", "radio"], "scenario": [],
    "report": ["world", "scenario"], "debug": ["timeline", "avr"],
    "programmer": ["timeline", "avr", "fleet"],
    "run": ["timeline", "radio", "avr", "native", "world", "fleet", "scenario", "report"],
}
HOST_SIM["cli"] = list(HOST_SIM)


def tracked_files():
    out = subprocess.run(["git", "-C", str(REPO), "ls-files", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, text=True, check=True).stdout
    return [f for f in out.splitlines() if (REPO / f).is_file()]


def copy_tree(dest, files):
    for f in files:
        (dest / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(REPO / f, dest / f)


class CheckCase(unittest.TestCase):
    script = None
    files = None
    baseline = {}

    @classmethod
    def setUpClass(cls):
        if CheckCase.files is None:
            CheckCase.files = tracked_files()

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="alley-check-")
        self.root = Path(self.tmp.name)
        copy_tree(self.root, self.files)
        self.rules = tomllib.loads((self.root / "tools/check/layers.toml").read_text())
        if self.script not in CheckCase.baseline:   # what the untouched copy reports
            CheckCase.baseline[self.script] = self.check()[1]

    def tearDown(self):
        self.tmp.cleanup()

    def what(self, folder):
        return next(e["what"] for e in self.rules["folder"] if e["path"] == folder)

    def write(self, rel, text):
        path = self.root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text).lstrip("\n"))

    def append(self, rel, line):
        """Appends one line to a copied file; returns its line number."""
        path = self.root / rel
        text = path.read_text()
        text += ("" if text.endswith("\n") else "\n") + line + "\n"
        path.write_text(text)
        return text.count("\n")

    def check(self, root=None):
        res = subprocess.run([sys.executable, str((root or self.root) / "tools/check" / self.script),
                              "--root", str(root or self.root)], capture_output=True, text=True)
        return res.returncode, res.stdout, res.stderr

    def assertFails(self, *expected):
        """The check fails and prints each expected line; the untouched copy printed none of them."""
        rc, out, err = self.check()
        self.assertEqual(rc, 1, out + err)
        for line in expected:
            self.assertIn(line, out.splitlines(), out)
            self.assertNotIn(line, CheckCase.baseline[self.script].splitlines(), "already in the baseline")
        return out


class Layering(CheckCase):
    script = "layering.py"

    def test_clean_copy_passes(self):
        rc, out, err = self.check()
        self.assertEqual(rc, 0, out + err)
        self.assertRegex(out, r"^layering: \d+ includes, \d+ links checked, 0 violations\n$")

    def test_minimal_layered_tree_passes(self):
        with tempfile.TemporaryDirectory() as other:
            root = Path(other)
            copy_tree(root, [f for f in self.files if f.startswith("tools/check/")])
            (root / "hal/include/hal").mkdir(parents=True)
            (root / "hal/include/hal/a.hpp").write_text('#include "hal/b.hpp"\n')
            (root / "hal/include/hal/b.hpp").write_text("#pragma once\n")
            (root / "hal/CMakeLists.txt").write_text(f"# {self.what('hal')}\nadd_library(alley_hal_x STATIC a.cpp)\n")
            (root / "CMakeLists.txt").write_text(f"# {self.what('.')}\nadd_subdirectory(hal)\n")
            rc, out, err = self.check(root)
        self.assertEqual((rc, out), (0, "layering: 1 includes, 0 links checked, 0 violations\n"), err)

    def test_firmware_including_a_host_sim_header(self):
        self.write("host-sim/radio/planted_medium.hpp", "#pragma once\n")
        n = self.append("firmware/core/log.hpp", '#include "radio/planted_medium.hpp"')
        self.assertFails(f"firmware/core/log.hpp:{n}: includes host-sim/radio/planted_medium.hpp "
                         "(folder firmware/core may not include folder host-sim/radio)")

    def test_hal_including_the_app(self):
        n = self.append("hal/include/hal/events.hpp", '#include "app/node_app.hpp"')
        self.assertFails(f"hal/include/hal/events.hpp:{n}: includes firmware/app/node_app.hpp "
                         "(folder hal may not include folder firmware/app)")

    def test_firmware_game_including_core(self):
        n = self.append("firmware/game/world.hpp", '#include "core/log.hpp"')
        self.assertFails(f"firmware/game/world.hpp:{n}: includes firmware/core/log.hpp "
                         "(folder firmware/game may not include folder firmware/core)")

    def test_host_sim_including_tools_headers(self):
        self.write("host-sim/timeline/planted.cpp", """
            #include "tools/model/monte_carlo.hpp"
            #include "monte_carlo.hpp"
            #include "../../tools/nowhere/x.hpp"
            """)
        f, rule = "host-sim/timeline/planted.cpp", "(folder host-sim/timeline may not include folder"
        self.assertFails(f"{f}:1: includes tools/model/monte_carlo.hpp {rule} tools/model)",
                         f"{f}:2: includes tools/model/monte_carlo.hpp {rule} tools/model)",
                         f"{f}:3: includes tools/nowhere/x.hpp {rule} tools/nowhere)")

    def test_lower_host_sim_folder_including_a_higher_one(self):
        self.write("host-sim/timeline/planted_node.hpp", '#pragma once\n#include "fleet/planted_simulation.hpp"\n')
        self.write("host-sim/fleet/planted_simulation.hpp", '#pragma once\n#include "timeline/planted_node.hpp"\n')
        out = self.assertFails("host-sim/timeline/planted_node.hpp:2: includes host-sim/fleet/planted_simulation.hpp "
                               "(folder host-sim/timeline may not include folder host-sim/fleet)")
        self.assertNotIn("host-sim/fleet/planted_simulation.hpp:", out)   # the other way is allowed

    def test_lower_library_linking_a_higher_one(self):
        self.write("host-sim/timeline/planted.cpp", "")
        self.write("host-sim/fleet/planted.cpp", "")
        self.write("host-sim/timeline/CMakeLists.txt", f"""
            # {self.what('host-sim/timeline')}
            add_library(alley_planted_timeline STATIC planted.cpp)
            target_link_libraries(alley_planted_timeline PUBLIC fmt::fmt
                                  alley_planted_fleet)
            """)
        self.write("host-sim/fleet/CMakeLists.txt", f"""
            # {self.what('host-sim/fleet')}
            add_library(alley_planted_fleet STATIC planted.cpp)
            """)
        self.assertFails("host-sim/timeline/CMakeLists.txt:4: target alley_planted_timeline links "
                         "alley_planted_fleet (folder host-sim/timeline may not link folder host-sim/fleet)")

    def test_lower_library_linking_a_higher_one_in_one_cmake_file(self):
        self.write("host-sim/timeline/planted.cpp", "")
        self.write("host-sim/fleet/planted.cpp", "")
        n = self.append("host-sim/CMakeLists.txt", "add_library(alley_planted_t STATIC timeline/planted.cpp)\n"
                        "add_library(alley_planted_f STATIC fleet/planted.cpp)\n"
                        "target_link_libraries(alley_planted_f PUBLIC alley_planted_t)  # allowed\n"
                        "target_link_libraries(alley_planted_t PUBLIC alley_planted_f)")
        out = self.assertFails(f"host-sim/CMakeLists.txt:{n}: target alley_planted_t links alley_planted_f "
                               "(folder host-sim/timeline may not link folder host-sim/fleet)")
        self.assertIn(f"host-sim/CMakeLists.txt:{n - 1}: link cycle: alley_planted_f -> alley_planted_t -> "
                      "alley_planted_f", out.splitlines())

    def test_link_cycle(self):
        self.write("host-sim/fleet/CMakeLists.txt", f"""
            # {self.what('host-sim/fleet')}
            add_library(alley_planted_a STATIC a.cpp)
            add_library(alley_planted_b STATIC b.cpp)
            add_library(alley_planted_c STATIC c.cpp)
            target_link_libraries(alley_planted_a PUBLIC alley_planted_b)
            target_link_libraries(alley_planted_b PRIVATE alley_planted_c)
            target_link_libraries(alley_planted_c PRIVATE alley_planted_a)
            """)
        out = self.assertFails("host-sim/fleet/CMakeLists.txt:5: link cycle: alley_planted_a -> alley_planted_b "
                               "-> alley_planted_c -> alley_planted_a")
        self.assertEqual(out.count("link cycle"), 1, out)   # each cycle once
        self.assertNotIn("may not link", "\n".join(ln for ln in out.splitlines() if "planted" in ln))

    def test_cmakelists_first_line_differs_from_layers_toml(self):
        self.write("host-sim/scenario/CMakeLists.txt", "# TOML scenarios.\nadd_library(alley_planted STATIC x.cpp)\n")
        self.write("host-sim/report/CMakeLists.txt", f"# {self.what('host-sim/report')}\n")
        self.write("host-sim/run/sub/CMakeLists.txt", f"# {self.what('host-sim/run')}\n")
        root = (self.root / "CMakeLists.txt").read_text().split("\n", 1)
        (self.root / "CMakeLists.txt").write_text("# One build.\n" + root[1])
        out = self.assertFails(
            f"host-sim/scenario/CMakeLists.txt:1: first line is '# TOML scenarios.', layers.toml says "
            f"'# {self.what('host-sim/scenario')}'",
            f"CMakeLists.txt:1: first line is '# One build.', layers.toml says '# {self.what('.')}'",
            "host-sim/run/sub/CMakeLists.txt:1: folder host-sim/run/sub has a CMakeLists.txt but no entry "
            "of its own in layers.toml")
        self.assertNotIn("host-sim/report/", out)

    def test_architecture_doc_lacking_a_folder_line(self):
        doc = self.root / "docs/architecture.md"
        what = self.what("host-sim/fleet")
        doc.write_text(doc.read_text().replace(what, "fleet: something else"))
        self.assertFails(f"docs/architecture.md: lacks the line of layers.toml {what!r}")

    def test_unknown_folders_are_errors(self):
        self.write("host-sim/planted_dir/x.cpp", "")
        self.write("host-sim/planted_dir/deeper/y.hpp", "")
        self.write("firmware/planted_dir/z.hpp", "")
        self.assertFails("host-sim/planted_dir/: folder has no entry in layers.toml; its 2 C/C++/CMake files "
                         "are not checked",
                         "firmware/planted_dir/: folder has no entry in layers.toml; its 1 C/C++/CMake files "
                         "are not checked")

    def test_broken_rules_file(self):
        path = self.root / "tools/check/layers.toml"
        good = path.read_text()
        broken = {"cycle": re.sub(r'(path = "hal"\nwhat = "[^"]*"\n)may_include = \[\]',
                                  r'\1may_include = ["firmware/app"]', good),
                  "syntax": good + "\n[[folder]\npath = 1\n",
                  "missing what": good + '\n[[folder]]\npath = "x"\nmay_include = []\n',
                  "unknown folder": good.replace('may_include = ["hal", "firmware/game", "firmware/net"]',
                                                 'may_include = ["hal", "firmware/gmae", "firmware/net"]')}
        self.assertNotIn(good, broken.values())
        for name, text in broken.items():
            with self.subTest(name):
                path.write_text(text)
                rc, out, err = self.check()
                self.assertEqual(rc, 2, out + err)
                self.assertIn("layering: broken rules file", err)

    def test_intended_host_sim_layout(self):
        allowed = {a: set(deps) for a, deps in HOST_SIM.items()}
        for a in HOST_SIM:
            self.write(f"host-sim/{a}/synth.hpp", "#pragma once\n" + "".join(
                f'#include "{b}/synth.hpp"\n' for b in sorted(allowed[a])) +
                ("" if a == "timeline" else '#include "core/log.hpp"\n'))
            self.write(f"host-sim/{a}/synth.cpp", '#include "synth.hpp"\n')
            self.write(f"host-sim/{a}/CMakeLists.txt", f"# {self.what('host-sim/' + a)}\n"
                       f"add_library(alley_synth_{a} STATIC synth.cpp)\ntarget_link_libraries(alley_synth_{a} "
                       f"PUBLIC {'' if a == 'timeline' else 'alley_fw_host '}"
                       f"{' '.join('alley_synth_' + b for b in sorted(allowed[a]))})\n")
        self.append("host-sim/native/synth.hpp", '#include "hal/host/device.hpp"')
        rc, out, err = self.check()
        self.assertEqual([ln for ln in out.splitlines() if "synth" in ln], [], out)
        expected = []
        for a in HOST_SIM:
            for b in sorted(set(HOST_SIM) - allowed[a] - {a}):
                self.write(f"host-sim/{a}/forbidden_{b}.hpp", f'#include "{b}/synth.hpp"\n')
                expected.append(f"host-sim/{a}/forbidden_{b}.hpp:1: includes host-sim/{b}/synth.hpp "
                                f"(folder host-sim/{a} may not include folder host-sim/{b})")
        self.assertGreater(len(expected), 50)
        self.assertFails(*expected)


class Sizes(CheckCase):
    script = "sizes.py"

    def function(self, kind, name, lines):
        """A function of exactly `lines` lines in the given language."""
        body = ["    x += 1;" if kind == "cpp" else "    x += 1"] * (lines - 2)
        head, tail = {"cpp": (f"int {name}() {{", "}"), "py": (f"def {name}():", "    return x"),
                      "sh": (f"{name}() {{", "}"), "cmake": (f"function({name})", "endfunction()")}[kind]
        return "\n".join([head] + body + [tail]) + "\n"

    def test_a_501_line_source_fails_and_500_passes(self):
        self.write("firmware/core/planted_long.hpp", "// x\n" * 501)
        self.write("host-sim/planted_long.py", "x = 1\n" * 500 + "x = 2")   # no newline at the end
        self.write("firmware/core/planted_ok.hpp", "// x\n" * 500)
        out = self.assertFails("firmware/core/planted_long.hpp: 501 lines (limit 500)",
                               "host-sim/planted_long.py: 501 lines (limit 500)")
        self.assertNotIn("planted_ok", out)

    def test_an_81_line_function_fails_and_80_passes(self):
        files = {"cpp": "tools/planted/f.cpp", "py": "tools/planted/f.py", "sh": "tools/planted/f.sh",
                 "cmake": "tools/planted/CMakeLists.txt"}
        for kind, path in files.items():
            self.write(path, self.function(kind, "planted_long", 81) + self.function(kind, "planted_ok", 80))
        out = self.assertFails(*[f"{path}:1: function planted_long: 81 lines (limit 80)" for path in files.values()])
        self.assertNotIn("planted_ok", out)

    def test_tests_are_exempt_from_the_file_rule_not_the_function_rule(self):
        self.write("tests/unit/planted_test.cpp", "// x\n" * 600 + self.function("cpp", "planted_long", 81))
        out = self.assertFails("tests/unit/planted_test.cpp:601: function planted_long: 81 lines (limit 80)")
        self.assertNotIn("tests/unit/planted_test.cpp: ", out)

    def test_listed_generated_tables_are_exempt_with_a_reason(self):
        self.write("firmware/drivers/planted_table.hpp", "// x\n" * 600)
        path = self.root / "tools/check/layers.toml"
        good = path.read_text()
        path.write_text(good.replace("exceptions = []", 'exceptions = [{ path = "firmware/drivers/planted_table.hpp",'
                                                        ' reason = "generated by tools/planted.py" }]'))
        rc, out, err = self.check()
        self.assertNotIn("planted_table", out)
        self.assertIn("firmware/drivers/planted_table.hpp: generated by tools/planted.py", err)
        path.write_text(good.replace("exceptions = []", 'exceptions = [{ path = "firmware/x.hpp" }]'))
        rc, out, err = self.check()
        self.assertEqual(rc, 2, out + err)   # an exception without its reason
        self.assertIn("each [sizes] exception needs a path and a reason", err)

    def test_minimal_tree_passes(self):
        with tempfile.TemporaryDirectory() as other:
            root = Path(other)
            copy_tree(root, [f for f in self.files if f.startswith("tools/check/")])
            (root / "hal").mkdir()
            (root / "hal/a.cpp").write_text(self.function("cpp", "f", 80))
            rc, out, err = self.check(root)
        self.assertEqual(rc, 0, out + err)
        nfiles = 1 + sum(1 for f in self.files if f.startswith("tools/check/") and f.endswith(".py"))
        self.assertRegex(out, rf"^sizes: {nfiles} files, \d+ functions; longest file tools/check/\w+\.py \(\d+ lines\), "
                              r"longest function \S+ at \S+:\d+ \(\d+ lines\)\n$")


if __name__ == "__main__":
    unittest.main()

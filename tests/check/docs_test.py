#!/usr/bin/env python3
"""tools/check/docs_check.py and doc_examples.py on small planted trees: each kind of finding is
reported with its file and line, clean docs pass; a failing example names file, line, command,
exit code and stderr, skipped blocks are listed with their reason, file blocks are written.
Run: python3 tests/check/docs_test.py [Class.test_name ...]"""
import subprocess
import sys
import tempfile
import textwrap
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DOCS_CHECK = REPO / "tools/check/docs_check.py"
EXAMPLES = REPO / "tools/check/doc_examples.py"


class PlantedTree(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="alley-docs-test-")
        self.root = Path(self.tmp.name)
        self.write("tools/check/layers.toml", "")
        self.write("docs/other.md", "# Other\n")
        self.write("scenarios/1v1.toml", "")

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, rel, text):
        (self.root / rel).parent.mkdir(parents=True, exist_ok=True)
        (self.root / rel).write_text(textwrap.dedent(text))

    def run_tool(self, *args):
        p = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=120)
        return p.returncode, p.stdout, p.stderr


class DocsCheck(PlantedTree):
    def check(self):
        return self.run_tool(DOCS_CHECK, "--root", self.root)

    def test_clean_docs_pass(self):
        self.write("README.md", """\
            # alley
            See [other](docs/other.md) and docs/other.md; `scenarios/1v1.toml`; /usr/bin and /dev/ttyUSB0.
            ```sh
            ./alley sim
            ```
            ```
            testbed-3: 3 robots, all escaped
            ```
            """)
        self.write("docs/other.md", "[back](../README.md) `../build/host-sim/alley-sim`\n")
        rc, out, _ = self.check()
        self.assertEqual(rc, 0, out)
        self.assertIn("docs: 2 files checked, 0 findings", out)

    def test_this_repository_passes(self):
        rc, out, _ = self.run_tool(DOCS_CHECK)
        self.assertEqual(rc, 0, out)

    def test_each_kind_of_finding_names_file_and_line(self):
        self.write("README.md", """\
            # alley
            The spec is in ../shared/spec/game-model.md.
            Run /work/main/build/host-sim/alley-sim or /home/alice/alley.
            The decision is not linked into the image yet.
            Last run (2026-01-01): 44/45.
            The loader now uses toml11; the old one was removed.
            See [the model](docs/missing.md) and docs/gone.md.
            ```
            ./alley sim --scenario scenarios/1v1.toml
            ```
            """)
        rc, out, _ = self.check()
        self.assertEqual(rc, 1, out)
        for expected in ("README.md:2: ../shared: a path out of the repository",
                         "README.md:3: /work/...: a path of one machine",
                         'README.md:4: "not linked into the image yet": history',
                         'README.md:5: "Last run": history',
                         'README.md:6: "now uses": history',
                         'README.md:6: "was removed": history',
                         "README.md:7: link docs/missing.md: no such file in the repository",
                         "README.md:7: docs/gone.md: no such file in the repository",
                         "README.md:8: an untagged block of commands"):
            self.assertIn(expected, out)
        self.assertIn("docs: 2 files checked, 9 findings", out)

    def test_history_patterns_spare_present_tense(self):
        self.write("README.md", "The commit rule R2: a vehicle not yet out yields; it is used to route.\n")
        rc, out, _ = self.check()
        self.assertEqual(rc, 0, out)


class DocExamples(PlantedTree):
    def setUp(self):
        super().setUp()
        self.build = self.root / "fake-build"
        (self.build / "host-sim").mkdir(parents=True)
        (self.build / "host-sim/hello").write_text("built\n")

    def examples(self, *files):
        return self.run_tool(EXAMPLES, "--root", self.root, "--build", self.build, "--timeout", "20", *files)

    def test_examples_run_in_a_scratch_copy_with_the_build_linked(self):
        self.write("README.md", """\
            # alley
            <!-- doc-test: file runs/roster.csv -->
            ```csv
            id,port
            1,/dev/ttyUSB0
            ```

            ```sh
            grep -q ttyUSB0 runs/roster.csv && cat build/host-sim/hello
            test "$ALLEY_BUILD_DIR" = "%s"
            echo made > docs/made.txt
            ```

            ```console
            $ test -f docs/made.txt
            this line is output, not run
            $ printf 'a\\
              b'
            ```
            """ % self.build)
        rc, out, err = self.examples()
        self.assertEqual(rc, 0, out + err)
        self.assertIn("doc examples: 2 of 2 blocks ran, 0 failed, 0 skipped", out)
        self.assertFalse((self.root / "docs/made.txt").exists(), "an example wrote into the checkout")
        self.assertFalse((self.root / "runs").exists())

    def test_a_failing_command_names_file_line_command_exit_and_stderr(self):
        self.write("docs/other.md", """\
            # Other

            ```sh
            true
            ls no-such-file   # the broken example
            echo never
            ```
            """)
        rc, out, err = self.examples("docs/other.md")
        self.assertEqual(rc, 1, out + err)
        self.assertIn("docs/other.md:5: exit 2: ls no-such-file   # the broken example", err)
        self.assertIn("No such file or directory", err)
        self.assertIn("1 failed", out)

    def test_skipped_blocks_are_listed_with_their_reason_and_timeouts_fail(self):
        self.write("README.md", """\
            <!-- doc-test: skip: needs a robot on a serial port -->
            ```sh
            false
            ```
            <!-- doc-test: timeout 1 -->
            ```sh
            sleep 30 &
            sleep 30
            ```
            """)
        rc, out, err = self.examples()
        self.assertEqual(rc, 1, out + err)
        self.assertIn("README.md:2: skipped: needs a robot on a serial port", out)
        self.assertIn("README.md:6: timed out after 1 s", err)

    def test_an_example_that_rewrites_a_doc_must_write_what_the_checkout_has(self):
        self.write("docs/figure.txt", "old figure\n")
        self.write("README.md", "```sh\necho 'old figure' > docs/figure.txt\n```\n")
        rc, out, err = self.examples()
        self.assertEqual(rc, 0, out + err)
        self.write("README.md", "```sh\necho 'new figure' > docs/figure.txt\n```\n")
        rc, out, err = self.examples()
        self.assertEqual(rc, 1, out + err)
        self.assertIn("README.md: its examples rewrote docs/figure.txt, and it differs from the checkout's", err)

    def test_usage_errors_exit_2(self):
        rc, _, err = self.run_tool(EXAMPLES, "--root", self.root, "--build", self.root / "nowhere")
        self.assertEqual(rc, 2)
        self.assertIn("not a built alley tree", err)
        rc, _, err = self.examples("docs/absent.md")
        self.assertEqual(rc, 2)
        self.assertIn("docs/absent.md: no such file", err)
        self.write("README.md", "<!-- doc-test: timeout soon -->\n```sh\ntrue\n```\n")
        rc, _, err = self.examples()
        self.assertEqual(rc, 2)
        self.assertIn("README.md:1: doc-test: timeout takes seconds, not 'soon'", err)


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/env python3
"""The version every alley program prints with --version: the CMake project VERSION (the one
place it is set, the top CMakeLists.txt) and the git revision of the checkout: the short hash,
"-dirty" when tracked files differ from it, "unknown" outside git (cmake/version.cmake gives the
C++ programs the same line).

  python3 tools/version.py [PROGRAM]      prints "PROGRAM 0.1.0 (git 1fab740)"
  from a tool: version.add_argument(argparse_parser, "alley compare")
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def project_version(root=ROOT):
    """The VERSION of project(alley VERSION x.y.z ...) in root/CMakeLists.txt."""
    try:
        with open(os.path.join(root, "CMakeLists.txt")) as f:
            m = re.search(r"^\s*project\(\s*alley\s+VERSION\s+([0-9][0-9.]*)", f.read(), re.M | re.I)
    except OSError:
        m = None
    return m.group(1) if m else "unknown"


def git_revision(root=ROOT):
    """The short hash of HEAD, with "-dirty" if a tracked file differs from it; "unknown" outside git."""
    def git(*args):
        return subprocess.run(["git", "-C", root] + list(args), stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True, check=False)
    try:
        head = git("rev-parse", "--short", "HEAD")
        if head.returncode != 0 or not head.stdout.strip():
            return "unknown"
        dirty = git("diff-index", "--quiet", "HEAD", "--").returncode != 0
    except OSError:   # no git installed
        return "unknown"
    return head.stdout.strip() + ("-dirty" if dirty else "")


def line(program):
    return "%s %s (git %s)" % (program, project_version(), git_revision())


class _VersionAction(argparse.Action):
    """--version: prints the line and exits 0; the revision is asked of git only then."""
    def __init__(self, option_strings, program, dest=argparse.SUPPRESS, **kwargs):
        super().__init__(option_strings, dest=dest, nargs=0, default=argparse.SUPPRESS, **kwargs)
        self.program = program

    def __call__(self, parser, namespace, values, option_string=None):
        print(line(self.program))
        parser.exit(0)


def add_argument(parser, program):
    parser.add_argument("--version", action=_VersionAction, program=program,
                        help="print the version and git revision, and exit")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("program", nargs="?", default="alley", help="the name to print first (default: alley)")
    print(line(ap.parse_args(argv).program))
    return 0


if __name__ == "__main__":
    sys.exit(main())

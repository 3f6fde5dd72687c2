#!/usr/bin/env python3
"""Runs the shell examples of README.md and docs/**/*.md, so a documented command cannot rot.

Which blocks run (the convention, also in README.md's "Adding a test"):
- a fenced block tagged `sh`, `bash`, `shell` or `console` is an example to run. If some of its
  lines start with `$ `, only those (and their `\\` continuation lines) are commands and the
  other lines are their output, shown, not compared; otherwise every line is a command.
- untagged blocks and other languages (`text`, `toml`, `csv`, ...) are output or file contents
  and do not run.
- an HTML comment on the line before a block (blank lines between are allowed) changes that:
    <!-- doc-test: skip: REASON -->   the block does not run; the report lists it with REASON
    <!-- doc-test: file PATH -->      the block (any language) is written to PATH first, so the
                                      examples after it can read it (a roster, a scenario)
    <!-- doc-test: timeout SECONDS --> a longer limit than the default for this block
Each Markdown file's blocks run in order, in one bash each (set -e: the first failing command
ends the block), in a scratch copy of the checkout made for that file (git ls-files into a
temporary folder; build/ there holds links to the entries of the build tree, and
ALLEY_BUILD_DIR points at it, ALLEY_COPY_OF at the checkout, so ./alley takes that tree as this
copy's and nothing rebuilds; the checkout's docs/ and runs/ are not touched); HOME is a folder of
the scratch copy. Background jobs (`cmd &`) are ended with the block.
A failure names the file, line, command, exit code and the tail of its stderr. An example that
rewrites a file of docs/ (./alley figures: the figures and docs/reproduction.md) must write the
bytes the checkout holds, so the committed figures are the ones the commands give today.

Usage: doc_examples.py --build DIR [--root DIR] [--timeout S] [--keep DIR FILE.md | FILE.md ...]
Exit 0: every example ran; 1: an example failed (or timed out); 2: usage error.
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

RUN_LANGS = {"sh", "bash", "shell", "console"}
FENCE = re.compile(r"^(\s*)(```+|~~~+)\s*([\w+-]*)")
MARKER = re.compile(r"^\s*<!--\s*doc-test:\s*(skip|file|timeout)\s*:?\s*(.*?)\s*-->\s*$")


@dataclass
class Block:
    path: str                 # the Markdown file, relative to the root
    line: int                 # the line of the opening fence (1-based)
    lang: str
    body: list                # the block's lines, its indentation removed
    skip: str = None
    write_to: str = None
    timeout: float = None
    commands: list = field(default_factory=list)   # (doc line, command text)


def dedent(lines, indent):
    return [ln[len(indent):] if ln.startswith(indent) else ln.lstrip() for ln in lines]


def commands_of(body, first_line):
    """(doc line, command) pairs: console style when some line starts with '$ '."""
    console = any(ln.startswith("$ ") for ln in body)
    out, i = [], 0
    while i < len(body):
        ln, start = body[i], i
        if console and not ln.startswith("$ "):
            i += 1
            continue
        text = [ln[2:] if console else ln]
        while text[-1].endswith("\\") and i + 1 < len(body):
            i += 1
            text.append(body[i])
        out.append((first_line + 1 + start, "\n".join(text)))
        i += 1
    return out


def parse_markdown(root, rel):
    """The fenced blocks of one file with their markers."""
    lines = (root / rel).read_text(encoding="utf-8").split("\n")
    blocks, pending, i = [], {}, 0
    while i < len(lines):
        marker, fence = MARKER.match(lines[i]), FENCE.match(lines[i])
        if marker:
            pending[marker.group(1)] = marker.group(2)
            if marker.group(1) == "timeout" and not re.fullmatch(r"\d+(\.\d+)?", marker.group(2)):
                print(f"doc_examples: {rel}:{i + 1}: doc-test: timeout takes seconds, not '{marker.group(2)}'",
                      file=sys.stderr)
                sys.exit(2)
        elif fence:
            indent, ticks, lang = fence.groups()
            j = i + 1
            while j < len(lines) and not re.match(rf"^\s*{ticks[0]}{{{len(ticks)},}}\s*$", lines[j]):
                j += 1
            block = Block(rel, i + 1, lang.lower(), dedent(lines[i + 1:j], indent),
                          skip=pending.get("skip"), write_to=pending.get("file"),
                          timeout=float(pending["timeout"]) if "timeout" in pending else None)
            if block.lang in RUN_LANGS and block.write_to is None:
                block.commands = commands_of(block.body, block.line)
            blocks.append(block)
            pending, i = {}, j
        elif lines[i].strip():
            pending = {}
        i += 1
    return blocks


def source_files(root):
    """The files git lists (untracked, not ignored ones too); without git, every file outside
    build*/ and runs/."""
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, text=True, check=True).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        out = [str(p.relative_to(root)) for p in root.rglob("*")
               if p.is_file() and not p.relative_to(root).parts[0].startswith(("build", "runs", ".git"))]
    return [f for f in out if (root / f).is_file()]


def make_scratch(root, files, build, keep=None):
    if keep:
        shutil.rmtree(keep, ignore_errors=True)
        keep.mkdir(parents=True)
    scratch = keep or Path(tempfile.mkdtemp(prefix="alley-doc-examples-"))
    for f in files:
        (scratch / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / f, scratch / f, follow_symlinks=False)
    (scratch / "build").mkdir(exist_ok=True)
    for entry in build.iterdir():
        (scratch / "build" / entry.name).symlink_to(entry)
    (scratch / "home").mkdir()
    return scratch


def block_script(block, fail_file):
    """The bash script of one block, and the map from its lines to the Markdown's lines."""
    head = ["set -eE", f"trap 'rc=$?; echo \"$LINENO $rc\" > {fail_file}' ERR",
            "trap 'kill $(jobs -p) 2>/dev/null || true' EXIT"]
    lines, where = list(head), {}
    for doc_line, cmd in block.commands:
        for k, part in enumerate(cmd.split("\n")):
            lines.append(part)
            where[len(lines)] = (doc_line, cmd)
    return "\n".join(lines) + "\n", where


def tail(path, n=15):
    text = Path(path).read_text(errors="replace").rstrip("\n").split("\n") if Path(path).exists() else []
    return "\n".join("    " + ln for ln in text[-n:] if ln.strip())


def run_block(block, scratch, env, timeout):
    """None if the block ran; else the failure's message."""
    work = scratch / ".doc-test"
    work.mkdir(exist_ok=True)
    fail_file, out, err = work / "failed", work / "stdout", work / "stderr"
    fail_file.unlink(missing_ok=True)
    script, where = block_script(block, fail_file)
    with open(out, "w") as o, open(err, "w") as e:
        proc = subprocess.Popen(["bash", "-c", script], cwd=scratch, env=env, stdout=o, stderr=e,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            rc = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            rc = None
        finally:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            proc.wait()
    if rc == 0:
        return None
    if rc is None:
        head = f"{block.path}:{block.line}: timed out after {timeout:g} s"
    else:
        line, code = (fail_file.read_text().split() + ["0", str(rc)])[:2] if fail_file.exists() else ("0", rc)
        # no ERR trap when the failing command ends the block inside an && list: its last command
        doc_line, cmd = where.get(int(line), block.commands[-1])
        head = f"{block.path}:{doc_line}: exit {code}: {cmd}"
    stderr = tail(err) or tail(out)
    return head + ("\n  stderr:\n" + stderr if stderr else "")


def run_file(root, rel, files, build, default_timeout, log, keep=None):
    """Runs one Markdown file's examples in a fresh scratch copy (kept if `keep` names its
    folder, for a test to look at what the examples made): (ran, skipped, failures)."""
    blocks = parse_markdown(root, rel)
    if not any(b.commands or b.write_to for b in blocks):
        return 0, [], []
    scratch = make_scratch(root, files, build, keep)
    env = dict(os.environ, ALLEY_BUILD_DIR=str(build), ALLEY_COPY_OF=str(root), HOME=str(scratch / "home"))
    ran, skipped, failures = 0, [], []
    try:
        for block in blocks:
            if block.skip is not None:
                if block.commands or block.write_to:
                    skipped.append(f"{rel}:{block.line}: skipped: {block.skip}")
                continue
            if block.write_to:
                dest = scratch / block.write_to
                dest.parent.mkdir(parents=True, exist_ok=True)
                dest.write_text("\n".join(block.body) + "\n")
                continue
            if not block.commands:
                continue
            start = time.monotonic()
            failure = run_block(block, scratch, env, block.timeout or default_timeout)
            ran += 1
            log(f"{rel}:{block.line}: {'FAILED' if failure else 'ok'} ({time.monotonic() - start:.1f} s)")
            if failure:
                failures.append(failure)
        failures += rewritten_docs(root, scratch, files, rel)
    finally:
        if not keep:
            shutil.rmtree(scratch, ignore_errors=True)
    return ran, skipped, failures


def rewritten_docs(root, scratch, files, rel):
    """An example that writes a page or figure of docs/ (./alley figures) must write what the
    checkout holds: otherwise the checkout's figures are not today's."""
    out = []
    for f in files:
        if (f == "README.md" or f.startswith("docs/")) and (scratch / f).is_file():
            if (scratch / f).read_bytes() != (root / f).read_bytes():
                out.append(f"{rel}: its examples rewrote {f}, and it differs from the checkout's: "
                           "the checkout's is not today's (run the example in the checkout and commit it)")
    return out


def markdown_files(root):
    docs = sorted(str(p.relative_to(root)) for p in (root / "docs").rglob("*.md"))
    return (["README.md"] if (root / "README.md").exists() else []) + docs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="Exit 0: every example ran; 1: one failed; 2: usage error.")
    ap.add_argument("--build", required=True, type=Path, help="the configured and built tree (ALLEY_BUILD_DIR)")
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parents[2], help="the checkout")
    ap.add_argument("--timeout", type=float, default=120, help="seconds per block (default 120)")
    ap.add_argument("--keep", type=Path, help="one FILE's scratch copy in this folder (emptied first), kept")
    ap.add_argument("files", nargs="*", help="Markdown files relative to the root (default: README.md, docs/**/*.md)")
    args = ap.parse_args(argv)
    root, build = args.root.resolve(), args.build.resolve()
    if not (build / "host-sim").is_dir():
        ap.error(f"--build {build}: not a built alley tree (no host-sim/); hint: cmake --build build")
    if args.keep and len(args.files) != 1:
        ap.error("--keep needs exactly one FILE")
    for f in args.files:
        if not (root / f).is_file():
            ap.error(f"{f}: no such file under {root}")
    files, start = source_files(root), time.monotonic()
    total, skipped, failures = 0, [], []
    for rel in args.files or markdown_files(root):
        ran, skip, fail = run_file(root, rel, files, build, args.timeout, lambda m: print(m, flush=True),
                                   args.keep and args.keep.resolve())
        total, skipped, failures = total + ran, skipped + skip, failures + fail
    for s in skipped:
        print(s)
    for f in failures:
        print(f, file=sys.stderr)
    print(f"doc examples: {total - len(failures)} of {total} blocks ran, {len(failures)} failed, "
          f"{len(skipped)} skipped ({time.monotonic() - start:.0f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

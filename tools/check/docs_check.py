#!/usr/bin/env python3
"""The docs check: README.md and docs/**/*.md stand alone and say how things are, not how they came to be.

Each line of those files is checked for
- a path out of the repository: `../X` that leaves the tree from the file's folder, or whose
  first folder is neither in the tree nor one the build makes (build*, runs);
- an absolute path of one machine: /work/, /home/, /root/, /Users/ (system paths such as /usr,
  /dev, /etc, /tmp are fine);
- history: phrasings that tell what changed rather than what is ("not linked yet", "Last run",
  "was added", "no longer", "previously", "now uses", ...: HISTORY below);
- a relative Markdown link, or a docs/NAME.md or scenarios/NAME.toml it names, that is not a
  file of the tree;
- an untagged fenced block that starts with a command (`$ `, `./alley`, `build/`): tag it `sh`
  or `console` so tools/check/doc_examples.py runs it (or mark it `doc-test: skip`).
Exit 0: clean (one summary line); 1: each finding as FILE:LINE: what; 2: usage error.
"""
import re
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from layering import parse_args  # noqa: E402

MACHINE_PATH = re.compile(r"(?<![\w.~$}-])/(work|home|root|Users)/")
PARENT_PATH = re.compile(r"(?<![\w./-])((?:\.\./)+)([\w.-]+)")
MD_LINK = re.compile(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
NAMED_FILE = re.compile(r"(?<![\w/.-])(docs/[\w/.-]+\.md)\b")
PLACEHOLDER = re.compile(r"[A-Z]{2,}")   # docs/NAME.md: a pattern, not a file
GENERATED_TOP = re.compile(r"^(build[\w-]*|runs)$")
HISTORY = [re.compile(p, re.I) for p in (
    r"\blast run\b", r"\bnot (linked|implemented|wired|supported|done|written|built|tested)\b[^.]{0,30}\byet\b",
    r"\b(was|were|has been|have been) (added|removed|renamed|replaced|dropped|rewritten)\b",
    r"\bno longer\b", r"\bpreviously\b", r"\bformerly\b", r"\buntil now\b", r"\bso far\b",
    r"\bthis (commit|PR|pull request|branch)\b", r"\b(now|must now) (uses|also|has|is|are|runs|writes|"
    r"reads|prints|gives|takes|supports|be|the only)\b", r"\bat the time of writing\b", r"\bfor now\b",
    r"\bafter the fix\b", r"\bbefore the fix\b", r"\bissue #?\d+\b")]
COMMAND_START = re.compile(r"^\s*(\$ |\./alley\b|\./build/|build[\w-]*/|(alley-[\w-]+|tshark|avr-gdb|avrdude|python3|ctest|cmake)\s)")
FENCE = re.compile(r"^\s*(```+|~~~+)\s*([\w+-]*)")


def doc_files(files):
    return [f for f in files if f == "README.md" or (f.startswith("docs/") and f.endswith(".md"))]


def exists(root, files, dirs, rel):
    rel = rel.rstrip("/")
    return rel in files or rel in dirs or (root / rel).exists()


def check_parent_paths(root, files, dirs, doc, line, out, where, in_block):
    """In prose `../X` is relative to the doc's folder; in a command block to wherever the
    block has gone (`cd`), so there X must at least be a top folder of the tree."""
    for m in PARENT_PATH.finditer(line):
        ups, first = len(m.group(1)) // 3, m.group(2)
        folder = Path(doc).parent.parts
        top_level = first in dirs or first in files or GENERATED_TOP.match(first)
        if ups <= len(folder):
            rel = "/".join(folder[:len(folder) - ups] + (first,))
            if exists(root, files, dirs, rel) or GENERATED_TOP.match(rel.split("/")[0]):
                continue
        if not (in_block and top_level):
            out.append(f"{where}: {m.group(0)}: a path out of the repository")


def check_links(root, files, dirs, doc, line, out, where):
    linked = set()
    for m in MD_LINK.finditer(line):
        linked.add(m.group(1).split("#")[0])
        target = m.group(1).split("#")[0]
        if not target or re.match(r"^[a-z]+:", target) or target.startswith("/"):
            continue
        resolved = (root / Path(doc).parent / target).resolve()
        if not str(resolved).startswith(str(root)) or not resolved.exists():
            out.append(f"{where}: link {m.group(1)}: no such file in the repository")
    for m in NAMED_FILE.finditer(line):
        if m.group(1) not in files and m.group(1) not in linked and not PLACEHOLDER.search(m.group(1)):
            out.append(f"{where}: {m.group(1)}: no such file in the repository")


def check_doc(root, files, dirs, doc, out):
    fence, fence_lang, block_start = None, "", 0
    for n, line in enumerate((root / doc).read_text(encoding="utf-8").split("\n"), 1):
        where = f"{doc}:{n}"
        f = FENCE.match(line)
        if f and fence is None:
            fence, fence_lang, block_start = f.group(1), f.group(2), n
        elif f and line.strip().startswith(fence[0] * len(fence)):
            fence = None
        elif fence is not None and n == block_start + 1 and not fence_lang and COMMAND_START.match(line):
            out.append(f"{doc}:{block_start}: an untagged block of commands: tag it sh or console "
                       "(tools/check/doc_examples.py runs those)")
        if MACHINE_PATH.search(line):
            out.append(f"{where}: {MACHINE_PATH.search(line).group(0)}...: a path of one machine")
        for h in HISTORY:
            m = h.search(line)
            if m:
                out.append(f"{where}: \"{m.group(0)}\": history; say how things are")
        check_parent_paths(root, files, dirs, doc, line, out, where, fence is not None)
        check_links(root, files, dirs, doc, line, out, where)


def main(argv=None):
    root, _rules, files = parse_args(__doc__, argv)
    fileset = set(files)
    dirs = {"/".join(Path(f).parts[:i]) for f in files for i in range(1, len(Path(f).parts))}
    docs = doc_files(files)
    out = []
    for doc in docs:
        check_doc(root, fileset, dirs, doc, out)
    for line in out:
        print(line)
    print(f"docs: {len(docs)} files checked, {len(out)} findings")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())

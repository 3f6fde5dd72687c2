#!/usr/bin/env python3
"""The layering check: every `#include "..."` and every CMake link against tools/check/layers.toml.

Reports includes and links that cross a forbidden boundary, link cycles among the project's
libraries, CMake files that name a tools/ path their folder may not use, sources in folders the
rules do not know, CMakeLists.txt files whose first line is not "# " + their folder's `what`, and a
docs/architecture.md that lacks one of those lines.
Exit 0: clean (one summary line); 1: violations (one per line); 2: a broken rules file.
"""
import argparse
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path
sys.path.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
try:
    import version  # noqa: E402  (tools/version.py: --version)
except ImportError:   # a tree that has tools/check/ only (the checks' own tests copy such trees)
    version = None

CPP_EXT = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".inl")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
CMAKE_CMD_RE = re.compile(r"\b([A-Za-z_][A-Za-z0-9_]*)\s*\(")
CMAKE_ARG_RE = re.compile(r'"([^"]*)"|([^\s()"]+)')
TOOLS_REF_RE = re.compile(r'(?:/|(?<![\w.${}-]))tools/([A-Za-z0-9_.+-]+)')
LINK_KEYWORDS = {"PUBLIC", "PRIVATE", "INTERFACE", "LINK_PUBLIC", "LINK_PRIVATE",
                 "LINK_INTERFACE_LIBRARIES", "debug", "optimized", "general"}
LIB_KEYWORDS = {"STATIC", "SHARED", "MODULE", "OBJECT", "INTERFACE", "EXCLUDE_FROM_ALL",
                "WIN32", "MACOSX_BUNDLE", "GLOBAL"}


class RulesError(Exception):
    pass


def project_files(root, use_git):
    """Relative POSIX paths: git's tracked and untracked-but-not-ignored files, or every file."""
    if use_git:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others",
                              "--exclude-standard"], capture_output=True, text=True, check=True)
        return sorted(p for p in set(out.stdout.splitlines()) if (root / p).is_file())
    files = []
    for d, dirs, names in os.walk(root):
        dirs[:] = [x for x in dirs if x != ".git" and not (Path(d) / x / "CMakeCache.txt").exists()]
        files += [os.path.relpath(os.path.join(d, n), root).replace(os.sep, "/") for n in names]
    return sorted(files)


def parent_of(path):
    return "." if "/" not in path else path.rsplit("/", 1)[0]


def under(path, folder):
    return folder == "." or path == folder or path.startswith(folder + "/")


class Rules:
    def __init__(self, data, files):
        try:
            raw = data["folder"]
            self.roots = list(data.get("layering", {}).get("include_roots", []))
            assert isinstance(raw, list) and all(isinstance(r, str) for r in self.roots)
        except (KeyError, TypeError, AttributeError, AssertionError):
            raise RulesError("needs [[folder]] entries and [layering] include_roots, a list of strings")
        self.entries, globs = {}, {}
        for i, e in enumerate(raw):
            if not isinstance(e, dict) or set(e) != {"path", "what", "may_include"}:
                raise RulesError(f"[[folder]] #{i + 1} needs exactly path, what and may_include")
            path, what, may = e["path"], e["what"], e["may_include"]
            if not (isinstance(path, str) and isinstance(what, str) and what.strip() and "\n" not in what
                    and isinstance(may, list) and all(isinstance(m, str) for m in may)):
                raise RulesError(f"[[folder]] #{i + 1}: path and what are one-line strings, "
                                 "may_include a list of strings")
            if path in self.entries or path in globs or path.endswith("/") or path.startswith("./"):
                raise RulesError(f"folder {path!r}: duplicate or badly written path")
            if path.endswith("/*"):
                globs[path[:-2]] = (what, may)
            else:
                self.entries[path] = (what, set(may), False)
        for g, (what, may) in globs.items():
            depth = g.count("/") + 2
            for d in sorted({"/".join(f.split("/")[:depth]) for f in files
                             if f.startswith(g + "/") and f.count("/") >= depth}):
                self.entries.setdefault(d, (what, set(may), True))
        for path, (_, may, _) in self.entries.items():
            for m in may:
                if m != "." and not any(under(p, m) for p in self.entries):
                    raise RulesError(f"folder {path}: may_include names {m!r}, no folder of the rules")
        self.containers = {p for p in self.entries if any(q != p and under(q, p) for q in self.entries)}
        self.check_acyclic()

    def folder(self, relpath):
        """(entry, None) for a file's folder entry, or (None, unknown folder) if the rules miss it."""
        best = max((p for p in self.entries if under(relpath, p)), key=len, default=None)
        if best is None:
            return None, relpath.split("/")[0]
        if best in self.containers and parent_of(relpath) != best:
            rest = relpath if best == "." else relpath[len(best) + 1:]
            return None, (rest.split("/")[0] if best == "." else f"{best}/{rest.split('/')[0]}")
        return best, None

    def name(self, relpath):
        """The folder a path belongs to: its entry, or the folder the rules miss."""
        folder, missing = self.folder(relpath)
        return folder or missing

    def allowed(self, src, dst):
        return src == dst or any(under(dst, m) for m in self.entries[src][1])

    def check_acyclic(self):
        deps = {p: {q for q in self.entries if q != p and self.allowed(p, q)} for p in self.entries}
        state = {}

        def visit(p, stack):
            state[p] = 1
            for q in sorted(deps[p]):
                if state.get(q) == 1:
                    cycle = stack[stack.index(q):] + [q]
                    raise RulesError("may_include has a cycle: " + " -> ".join(cycle))
                if q not in state:
                    visit(q, stack + [q])
            state[p] = 2
        for p in sorted(deps):
            if p not in state:
                visit(p, [p])


def check_includes(root, files, rules, out):
    fileset, count = set(files), 0
    tools_dirs = [p for p in rules.entries if p.startswith("tools/")]
    for f in files:
        if not f.endswith(CPP_EXT):
            continue
        src, _ = rules.folder(f)
        if src is None:
            continue
        own = [src] if src.startswith("tools/") else []
        lines = (root / f).read_text(errors="replace").splitlines()
        for n, line in enumerate(lines, 1):
            m = INCLUDE_RE.match(line)
            if not m:
                continue
            inc = m.group(1)
            cands = [os.path.normpath(os.path.join(d, inc)).replace(os.sep, "/")
                     for d in [parent_of(f)] + rules.roots + own]
            hit = next((c for c in cands if c in fileset), None)
            if hit is None:   # not found: a path naming tools/, or a tool's header found by name
                hit = next((c for c in cands + [os.path.normpath(inc)] if under(c, "tools")
                            and c != "tools"), None)
                hit = hit or next((f"{t}/{inc}" for t in tools_dirs if f"{t}/{inc}" in fileset), None)
                if hit is None:
                    continue
            dst = rules.name(hit)   # a folder the rules miss is judged as a folder of its parent
            count += 1
            if not rules.allowed(src, dst):
                out.append(f"{f}:{n}: includes {hit} (folder {src} may not include folder {dst})")
    return count


def strip_cmake_comments(text):
    text = re.sub(r"#\[(=*)\[.*?\]\1\]", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    lines = []
    for line in text.split("\n"):
        quoted = False
        for i, ch in enumerate(line):
            if ch == '"' and line[i - 1:i] != "\\":
                quoted = not quoted
            elif ch == "#" and not quoted:
                line = line[:i]
                break
        lines.append(line)
    return "\n".join(lines)


def cmake_commands(text):
    """(name, args, the line of each arg) of each command of comment-free CMake text."""
    pos = 0
    while m := CMAKE_CMD_RE.search(text, pos):
        depth, quoted, i = 1, False, m.end()
        while i < len(text) and depth:
            ch = text[i]
            quoted = quoted != (ch == '"')
            depth += 0 if quoted else {"(": 1, ")": -1}.get(ch, 0)
            i += 1
        line = text.count("\n", 0, m.start()) + 1
        args = [(a.group(2) if a.group(1) is None else a.group(1), line + text.count("\n", m.start(), a.start()))
                for a in CMAKE_ARG_RE.finditer(text, m.end(), i - 1)]
        yield m.group(1).lower(), [a for a, _ in args], [n for _, n in args] or [line]
        pos = i


def cmake_path(d, arg):
    """A CMake path argument as a root-relative path, or None if it needs a variable we lack."""
    for var, base in (("${CMAKE_CURRENT_SOURCE_DIR}", d), ("${CMAKE_CURRENT_LIST_DIR}", d),
                      ("${CMAKE_SOURCE_DIR}", ".")):
        if arg.startswith(var):
            arg = base + arg[len(var):]
            break
    else:
        arg = os.path.join(d, arg)
    return None if "$" in arg else os.path.normpath(arg).replace(os.sep, "/")


def target_folder(rules, fileset, d, folder, sources):
    """A target belongs to the folder of its sources if they agree, else to its CMake file's."""
    owners = {rules.folder(p)[0] for p in (cmake_path(d, a) for a in sources if a not in LIB_KEYWORDS)
              if p in fileset}
    return owners.pop() if len(owners) == 1 and None not in owners else folder


def check_cmake(root, files, rules, out):
    fileset, targets, links, nlinks = set(files), {}, [], 0
    for f in (f for f in files if f.endswith((".cmake", "CMakeLists.txt"))):
        folder, d = rules.folder(f)[0], parent_of(f)
        if folder is None:
            continue
        text = strip_cmake_comments((root / f).read_text(errors="replace"))
        for name, args, lines in cmake_commands(text):
            if name in ("add_library", "add_executable") and args and "$" not in args[0]:
                if "IMPORTED" not in args and "ALIAS" not in args:
                    targets[args[0]] = (target_folder(rules, fileset, d, folder, args[1:]),
                                        name == "add_library")
            elif name == "target_link_libraries" and args:
                links += [(f, n, folder, args[0], a) for a, n in zip(args[1:], lines[1:])
                          if a not in LINK_KEYWORDS]
        for n, ln in enumerate(text.split("\n"), 1):
            for m in TOOLS_REF_RE.finditer(ln):
                ref = f"tools/{m.group(1)}"
                dst = "tools" if ref in fileset else rules.name(ref + "/x")
                if not rules.allowed(folder, dst):
                    out.append(f"{f}:{n}: refers to {ref} (folder {folder} may not use folder {dst})")
    graph = {}
    for f, line, folder, t, lib in links:
        if lib not in targets or not targets[lib][1]:
            continue   # not a library of the project (an imported or system one)
        nlinks += 1
        src = targets[t][0] if t in targets else folder
        if not rules.allowed(src, targets[lib][0]):
            out.append(f"{f}:{line}: target {t} links {lib} (folder {src} may not link folder {targets[lib][0]})")
        if t in targets and targets[t][1]:
            graph.setdefault(t, {}).setdefault(lib, f"{f}:{line}")
    report_cycles(graph, out)
    return nlinks


def report_cycles(graph, out):
    """One line per cycle of libraries linking each other: the shortest one through each library."""
    seen = set()
    for start in sorted(graph):
        came, todo = {}, [start]
        while todo and start not in came:   # breadth first, back to start
            v = todo.pop(0)
            for w in sorted(graph.get(v, {})):
                if w not in came:
                    came[w] = v
                    todo.append(w)
        if start not in came:
            continue
        path = [start]
        while len(path) == 1 or path[-1] != start:
            path.append(came[path[-1]])
        path.reverse()
        if frozenset(path) not in seen:
            seen.add(frozenset(path))
            out.append(f"{graph[path[0]][path[1]]}: link cycle: {' -> '.join(path)}")


def check_first_lines(root, files, rules, out):
    for f in (f for f in files if f.split("/")[-1] == "CMakeLists.txt"):
        d = parent_of(f)
        entry = rules.entries.get(d)
        if entry is None or entry[2]:
            if rules.folder(f)[0] is not None:
                out.append(f"{f}:1: folder {d} has a CMakeLists.txt but no entry of its own in layers.toml")
            continue
        first = ((root / f).read_text(errors="replace").splitlines() or [""])[0]
        if first != "# " + entry[0]:
            out.append(f"{f}:1: first line is {first!r}, layers.toml says {'# ' + entry[0]!r}")


def check_docs(root, rules, out):
    """docs/architecture.md, where the tree has it, carries every folder's line word for word."""
    doc = root / "docs/architecture.md"
    if not doc.is_file():
        return
    text = doc.read_text(errors="replace")
    for what in sorted({entry[0] for entry in rules.entries.values()}):
        if what not in text:
            out.append(f"docs/architecture.md: lacks the line of layers.toml {what!r}")


def check_known_folders(files, rules, out):
    unknown = {}
    for f in files:
        if f.endswith(CPP_EXT + (".cmake", "CMakeLists.txt")):
            folder, missing = rules.folder(f)
            if folder is None:
                unknown[missing] = unknown.get(missing, 0) + 1
    for d, n in sorted(unknown.items()):
        out.append(f"{d}/: folder has no entry in layers.toml; its {n} C/C++/CMake files are not checked")


def parse_args(doc, argv):
    """Both checks' command line: (tree root, rules file, the tree's files)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--root", type=Path, help="check this tree (every file) instead of this repository's")
    ap.add_argument("--rules", type=Path, help="rules file (default ROOT/tools/check/layers.toml)")
    if version:
        version.add_argument(ap, "alley check")
    args = ap.parse_args(argv)
    root = (args.root or Path(__file__).resolve().parents[2]).resolve()
    return root, args.rules or root / "tools/check/layers.toml", project_files(root, use_git=args.root is None)


def main(argv=None):
    root, rules_path, files = parse_args(__doc__, argv)
    try:
        rules = Rules(tomllib.loads(rules_path.read_text()), files)
    except (OSError, tomllib.TOMLDecodeError, RulesError) as e:
        print(f"layering: broken rules file {rules_path}: {e}", file=sys.stderr)
        return 2
    out = []
    check_known_folders(files, rules, out)
    nincludes = check_includes(root, files, rules, out)
    nlinks = check_cmake(root, files, rules, out)
    check_first_lines(root, files, rules, out)
    check_docs(root, rules, out)
    for line in out:
        print(line)
    print(f"layering: {nincludes} includes, {nlinks} links checked, {len(out)} violations")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())

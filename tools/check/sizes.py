#!/usr/bin/env python3
"""The size check: source files over 500 lines, functions over 80 (limits: tools/check/layers.toml).

Files: the C/C++, Python, shell and CMake sources git lists (tracked, or untracked and not
ignored; with --root: every file of the tree), outside [sizes] exempt_dirs (tests/) and the
generated tables in [sizes] exceptions. Lines as `wc -l` counts them (a last line without a
newline counts too).
Functions, tests included: C/C++ by pmccabe (5th column: the lines from the function's first to
its last line), Python by ast (end_lineno - lineno + 1, from `def` to the last line of the body),
shell from `name() {` at column 0 to the next `}` at column 0, CMake from function()/macro() to
endfunction()/endmacro().
Exit 0: within the limits (one summary line); 1: each offender with its figure; 2: no pmccabe or
a broken rules file.
"""
import ast
import re
import subprocess
import sys
import tomllib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from layering import CPP_EXT, parse_args, under  # noqa: E402

SHELL_SHEBANG = re.compile(r"^#!.*\b(ba|da|k|z)?sh\b")
PYTHON_SHEBANG = re.compile(r"^#!.*\bpython")
SHELL_FUNC = re.compile(r"^(?:function\s+)?([A-Za-z_][\w:.-]*)\s*\(\)\s*\{")
CMAKE_FUNC = re.compile(r"^\s*(function|macro)\s*\(\s*([\w-]+)", re.I)
PMCCABE_LINE = re.compile(r"^\d+\t\d+\t\d+\t\d+\t(\d+)\t(.*)\((\d+)\): (.*)$")


def kind(root, path):
    name = path.rsplit("/", 1)[-1]
    if name.endswith(CPP_EXT):
        return "cpp"
    if name.endswith(".py"):
        return "py"
    if name == "CMakeLists.txt" or name.endswith(".cmake"):
        return "cmake"
    if name.endswith(".sh"):
        return "sh"
    if "." not in name:
        with open(root / path, "rb") as f:
            first = f.readline(200).decode(errors="replace")
        return "sh" if SHELL_SHEBANG.match(first) else "py" if PYTHON_SHEBANG.match(first) else None
    return None


def scan_functions(lines, opening, closing):
    """(line, name, length) of each block from a line matching `opening` to one matching `closing`."""
    found, i = [], 0
    while i < len(lines):
        m = opening.match(lines[i])
        if not m:
            i += 1
            continue
        name = m.group(m.lastindex)
        if lines[i].rstrip().endswith("}") and opening is SHELL_FUNC:
            found.append((i + 1, name, 1))   # a one-line function
            i += 1
            continue
        end = next((j for j in range(i + 1, len(lines)) if closing.match(lines[j])), len(lines) - 1)
        found.append((i + 1, name, end - i + 1))
        i = end + 1
    return found


def python_functions(text, path):
    try:
        tree = ast.parse(text, path)
    except SyntaxError as e:
        raise ValueError(f"{path}:{e.lineno}: cannot parse: {e.msg}")
    return [(n.lineno, n.name, n.end_lineno - n.lineno + 1) for n in ast.walk(tree)
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]


def cpp_functions(root, paths, notes):
    """{path: [(line, name, length)]} from one pmccabe run over all C/C++ files."""
    found = {p: [] for p in paths}
    if not paths:
        return found
    try:
        res = subprocess.run(["pmccabe", *paths], cwd=root, capture_output=True, text=True)
    except FileNotFoundError:
        raise ValueError("pmccabe not found: `./alley setup` installs it (tools/deps.txt)")
    for line in res.stdout.splitlines():
        m = PMCCABE_LINE.match(line)
        if m and m.group(2) in found:
            found[m.group(2)].append((int(m.group(3)), m.group(4), int(m.group(1))))
    notes += [f"pmccabe: {ln}" for ln in res.stderr.splitlines() if ln.strip()]
    return found


def measure(root, files, notes):
    """{path: lines} of the sources and [(path, line, name, length)] of their functions."""
    sizes, functions, cpp = {}, [], []
    for path in files:
        k = kind(root, path)
        if k is None:
            continue
        text = (root / path).read_text(errors="replace")
        lines = text.splitlines()
        sizes[path] = len(lines)
        if k == "cpp":
            cpp.append(path)
        elif k == "py":
            functions += [(path, *f) for f in python_functions(text, path)]
        elif k == "sh":
            functions += [(path, *f) for f in scan_functions(lines, SHELL_FUNC, re.compile(r"^\}"))]
        else:
            functions += [(path, *f) for f in scan_functions(
                lines, CMAKE_FUNC, re.compile(r"^\s*end(function|macro)\s*\(", re.I))]
    for path, found in cpp_functions(root, cpp, notes).items():
        functions += [(path, *f) for f in found]
    return sizes, functions


def load_limits(path):
    data = tomllib.loads(path.read_text())["sizes"]
    limits = (int(data["max_file_lines"]), int(data["max_function_lines"]), list(data["exempt_dirs"]))
    exceptions = {}
    for e in data["exceptions"]:
        if not (isinstance(e, dict) and set(e) == {"path", "reason"} and str(e["reason"]).strip()):
            raise ValueError("each [sizes] exception needs a path and a reason")
        exceptions[e["path"]] = e["reason"]
    return limits, exceptions


def main(argv=None):
    root, rules_path, files = parse_args(__doc__, argv)
    notes, out = [], []
    try:
        (max_file, max_func, exempt), exceptions = load_limits(rules_path)
        sizes, functions = measure(root, files, notes)
    except (OSError, KeyError, TypeError, tomllib.TOMLDecodeError) as e:
        print(f"sizes: broken rules file {rules_path}: {e!r}", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"sizes: {e}", file=sys.stderr)
        return 2
    ruled = {p: n for p, n in sizes.items() if p not in exceptions and not any(under(p, d) for d in exempt)}
    out += [f"{p}: {n} lines (limit {max_file})" for p, n in sorted(ruled.items()) if n > max_file]
    out += [f"{p}:{line}: function {name}: {n} lines (limit {max_func})"
            for p, line, name, n in sorted(functions) if n > max_func]
    print("\n".join(out + [summary(ruled, functions, len(out))]), flush=True)
    for line in notes + [f"exempt (generated): {p}: {r}" for p, r in sorted(exceptions.items())]:
        print(f"sizes: note: {line}", file=sys.stderr)
    return 1 if out else 0


def summary(ruled, functions, offenders):
    longest = max(ruled.items(), key=lambda kv: kv[1], default=("-", 0))
    f = max(functions, key=lambda f: f[3], default=("-", 0, "-", 0))
    text = (f"sizes: {len(ruled)} files, {len(functions)} functions; longest file {longest[0]} "
            f"({longest[1]} lines), longest function {f[2]} at {f[0]}:{f[1]} ({f[3]} lines)")
    return text + (f"; {offenders} over the limits" if offenders else "")


if __name__ == "__main__":
    sys.exit(main())

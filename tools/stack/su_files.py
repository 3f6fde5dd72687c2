"""avr-gcc's -fstack-usage figures (.su files), matched to the image's functions by name.

A .su line is `file:line:col:NAME<TAB>BYTES<TAB>KIND`, NAME as the compiler prints it
(`void app::NodeApp<Board>::boot() [with Board = board::Robot]`), not the symbol's mangled name.
For avr-gcc 5.4 BYTES counts the function's frame, the registers its prologue pushes (also when
-mcall-prologues pushes them in __prologue_saves__) and its own return address (2 B): checked on a
small function in tests/stack/stack_bound_test.py. Both names are reduced to a key (the qualified
name without template arguments, parameters and return type; a lambda as its enclosing function
+ "::lambda"), so overloads and instances share a key: where one key has several figures the
comparison says so and does not count as a match.
"""
import re
from pathlib import Path

OPERATORS = [("operator<<=", "operator_shl_eq"), ("operator>>=", "operator_shr_eq"),
             ("operator<<", "operator_shl"), ("operator>>", "operator_shr"), ("operator<=", "operator_le"),
             ("operator>=", "operator_ge"), ("operator<", "operator_lt"), ("operator>", "operator_gt"),
             ("operator()", "operator_call"), ("operator->", "operator_arrow")]


def strip_templates(text):
    out, depth = [], 0
    for ch in text:
        if ch == "<":
            depth += 1
        elif ch == ">" and depth:
            depth -= 1
        elif not depth:
            out.append(ch)
    return "".join(out)


def key(name):
    """The matching key of a .su name or a demangled symbol name."""
    name = re.sub(r" \[with .*\]$", "", name)
    name = re.sub(r" ?\[clone [^\]]*\]", "", name)
    name = re.sub(r"\.(constprop|isra|part|lto_priv|cold)\.\d+", "", name)
    name = name.replace("(anonymous namespace)", "anon").replace("{anonymous}", "anon")
    lam = "<lambda" in name or "{lambda" in name
    if lam:
        name = re.split(r"::(<lambda|\{lambda)", name)[0]
    for op, word in OPERATORS:
        name = name.replace(op, word)
    name = strip_templates(name)
    depth, cut = 0, len(name)
    for i, ch in enumerate(name):
        if ch == "(" and depth == 0:
            cut = i
            break
    head = name[:cut].strip()
    head = head.split()[-1] if head else head
    head = head.lstrip("*&")
    return head + ("::lambda" if lam else "")


def read(dirs):
    """key -> [(bytes, kind, where)] from every .su file under the given folders."""
    figures = {}
    for d in dirs:
        for path in sorted(Path(d).rglob("*.su")):
            for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                parts = line.split("\t")
                if len(parts) != 3 or not parts[1].isdigit():
                    raise ValueError(f"{path}:{n}: not a stack-usage line (file:line:col:name TAB bytes TAB kind)")
                loc = parts[0].split(":", 3)
                if len(loc) != 4:
                    raise ValueError(f"{path}:{n}: not a stack-usage line (file:line:col:name TAB bytes TAB kind)")
                figures.setdefault(key(loc[3]), []).append((int(parts[1]), parts[2], Path(loc[0]).name))
    return figures


def lookup(figures, demangled):
    """(bytes, kind) when the key has one figure (or several equal ones), else None; and the count."""
    found = figures.get(key(demangled), [])
    values = {(b, k) for b, k, _ in found}
    if len(values) == 1:
        return next(iter(values)), len(found)
    return None, len(found)

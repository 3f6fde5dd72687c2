#!/usr/bin/env python3
"""stack_bound.py: a proven worst-case stack depth of AVR firmware images, against the SRAM.

Usage: stack_bound.py [--su-dir DIR]... [--sram BYTES] [--indirect FILE] [--json] IMAGE.elf...

For each image: the deepest the stack can grow, from the reset vector (the start-up code, main and
everything they call) plus the interrupt handlers on top (the deepest one; all of them, each once,
when a handler may re-enable interrupts), read from the instructions (avr_flow.py, callgraph.py);
the call chain to the deepest point; static RAM (.data + .bss + .noinit, avr-size); and bound +
static RAM against the SRAM. With --su-dir, every function's figure is compared with avr-gcc's
-fstack-usage (.su files under DIR); where the compiler's is higher, the bound takes it.
Exit 0: every image fits; 1: an image does not fit, or has no bound (recursion, an indirect call
the table does not cover); 2: usage error or a bad input file.
"""
import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import su_files  # noqa: E402
from avr_image import ImageError, load  # noqa: E402
from callgraph import RETURN_ADDRESS, BoundError, Graph, InputError, load_table  # noqa: E402

HERE = Path(__file__).resolve().parent
VECTOR_SIZE = 4   # bytes per interrupt vector slot (a jmp) on the ATmega128


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="stack_bound.py", description=__doc__.split("\n\n")[1],
        epilog="example: tools/stack/stack_bound.py --su-dir build/firmware-avr build/firmware-avr/alley-robot.elf")
    p.add_argument("images", nargs="+", metavar="IMAGE.elf")
    p.add_argument("--su-dir", action="append", default=[], metavar="DIR",
                   help="a folder with the images' .su files (avr-gcc -fstack-usage), searched recursively")
    p.add_argument("--sram", type=int, default=4096, metavar="BYTES",
                   help="the SRAM the stack and the static data share (default 4096, the ATmega128's)")
    p.add_argument("--indirect", default=str(HERE / "indirect.toml"), metavar="FILE",
                   help="the table of indirect calls and jumps and their targets (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="one JSON object per image instead of the report")
    p.add_argument("--tools-prefix", default="avr-", metavar="PREFIX", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.sram <= 0:
        p.error(f"--sram {args.sram}: give a positive number of bytes")
    for d in args.su_dir:
        if not os.path.isdir(d):
            p.error(f"--su-dir {d}: no such folder")
    return args


def vectors(img):
    """The interrupt vector numbers 1..N-1 (N from the __vector_N symbols)."""
    nums = [int(n[9:]) for n in img.symbols if n.startswith("__vector_") and n[9:].isdigit()]
    return range(1, max(nums) + 1) if nums else range(0)


def compare_su(img, graph, figures, isr_names):
    """Each analysed function's frame against -fstack-usage; returns the comparison and the raises."""
    out = {"matched": 0, "agree": 0, "ambiguous": 0, "unmatched": 0, "tail_jumps": 0, "compiler_higher": [],
           "compiler_lower": []}
    raises = {}
    for (entry, ctx), res in sorted(graph.results.items()):
        if ctx == "root":
            continue
        raw = isr_names.get(entry) if ctx == "isr" else (img.raw_at(entry) if entry in img.by_addr else None)
        if raw is None:
            out["unmatched"] += 1
            continue
        name = img.names.get(raw, raw)
        fig, count = su_files.lookup(figures, name)
        if fig is None:
            out["ambiguous" if count else "unmatched"] += 1
            continue
        mine = res.frame + RETURN_ADDRESS
        if res.tail_jumps and fig[0] <= mine:
            out["tail_jumps"] += 1   # its frame here includes the callee's, -fstack-usage's does not
            continue
        out["matched"] += 1
        if fig[0] == mine:
            out["agree"] += 1
        elif fig[0] > mine:
            out["compiler_higher"].append(f"{name}: {fig[0]} B, read {mine} B")
            raises[(entry, ctx)] = fig[0] - mine
        else:
            out["compiler_lower"].append(f"{name}: {fig[0]} B ({fig[1]}), read {mine} B")
    return out, raises


def analyse(path, args, table, figures):
    img = load(path, args.tools_prefix)
    top = img.symbols.get("__stack")
    if top is None:
        raise ImageError(f"{path}: no __stack symbol (not an avr-libc image?)")
    graph = Graph(img, table, top)
    isr_names, handlers, unused = {}, [], []
    reset = graph.depth(0, "root")
    for n in vectors(img):
        slot = VECTOR_SIZE * n
        d = graph.depth(slot, "isr")
        res = graph.results[(slot, "isr")]
        if res.restarts and not res.calls and res.frame == 0:
            unused.append(n)
            continue
        isr_names[slot] = f"__vector_{n}"
        enables = any(graph.results[k].enables for k in graph.reachable(slot, "isr"))
        handlers.append({"vector": n, "bytes": RETURN_ADDRESS + d, "enables_interrupts": enables})
    graph.check_callers()
    if graph.errors:
        raise BoundError("\n".join(graph.errors))
    su, raises = compare_su(img, graph, figures, isr_names) if figures is not None else (None, {})
    if raises:   # the compiler saw more than the instructions show: take its figure (never seen so far)
        graph.depths.clear()
        for key, extra in raises.items():
            graph.results[key].frame += extra
        reset = graph.depth(0, "root")
        for h in handlers:
            h["bytes"] = RETURN_ADDRESS + graph.depth(VECTOR_SIZE * h["vector"], "isr")
    return summarise(img, graph, args, reset, handlers, unused, su)


def summarise(img, graph, args, reset, handlers, unused, su):
    nesting = [h for h in handlers if h["enables_interrupts"]]
    deepest = max(handlers, key=lambda h: h["bytes"], default=None)
    irq = sum(h["bytes"] for h in handlers) if nesting else (deepest["bytes"] if deepest else 0)
    secs = img.sections
    static = secs.get(".data", 0) + secs.get(".bss", 0) + secs.get(".noinit", 0)
    path = chain(img, graph, 0, "root", "reset", 0)
    isr_path = chain(img, graph, VECTOR_SIZE * deepest["vector"], "isr", f"__vector_{deepest['vector']}",
                     RETURN_ADDRESS) if deepest else []
    bound = reset + irq
    end = img.symbols.get("_end", 0) & 0xFFFF
    return {"free_ram": graph.top - end + 1 if end else None,
            "image": os.path.basename(img.path), "bound": bound, "reset_depth": reset, "interrupts": irq,
            "deepest_handler": deepest and f"__vector_{deepest['vector']}", "nesting": bool(nesting),
            "handlers": handlers, "unused_vectors": len(unused), "path": path, "handler_path": isr_path,
            "static_ram": static, "data": secs.get(".data", 0), "bss": secs.get(".bss", 0),
            "noinit": secs.get(".noinit", 0), "total": bound + static, "sram": args.sram,
            "fits": bound + static <= args.sram, "functions": len(graph.results), "su": su}


def short(name):
    """A demangled name without its parameter list (the last one, at the top level)."""
    name = name.removesuffix(" const")
    if not name.endswith(")"):
        return name
    depth = 0
    for i in range(len(name) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(name[i], 0)
        if depth == 0:
            return name[:i] if i else name
    return name


def chain(img, graph, entry, ctx, first, base):
    """[{function, depth}]: the calls to the deepest point, each with the stack's depth at its entry."""
    out = []
    for i, (e, via) in enumerate(graph.path(entry, ctx)):
        out.append({"function": first if i == 0 else short(img.name_at(e)), "depth": base})
        if via is not None:
            base += via[1] + RETURN_ADDRESS
    return out


def path_lines(title, path, deepest):
    lines = [f"  {title} (bytes on the stack where each function is entered; {deepest} B at the deepest)"]
    lines += [f"    {p['depth']:5d}  {p['function']}" for p in path]
    return lines


def report(r):
    lines = [f"{r['image']}:"]
    how = ("a handler may re-enable interrupts: every handler counted once, nested"
           if r["nesting"] else "no handler re-enables interrupts, so they do not nest")
    irq = (f" + {r['interrupts']} B for interrupts ({r['deepest_handler']} the deepest of "
           f"{len(r['handlers'])}; {how})") if r["handlers"] else " (no interrupt handlers)"
    lines.append(f"  stack bound     {r['bound']} B = {r['reset_depth']} B from reset{irq}")
    lines += path_lines("deepest path from reset", r["path"], r["reset_depth"])
    if r["handler_path"]:
        lines += path_lines("deepest interrupt handler", r["handler_path"], r["interrupts"])
    lines.append(f"  static RAM      {r['static_ram']} B (.data {r['data']} + .bss {r['bss']} + .noinit {r['noinit']})")
    spare = r["sram"] - r["total"]
    verdict = f"{spare} B to spare" if r["fits"] else f"EXCEEDS it by {-spare} B"
    lines.append(f"  bound + static  {r['total']} B of {r['sram']} B SRAM: {verdict}")
    su = r["su"]
    checked = f"{r['functions']} entry points analysed"
    if su:
        checked += (f"; avr-gcc -fstack-usage: {su['matched']} matched by name, {su['agree']} agree"
                    f" ({su['ambiguous']} names with several figures, {su['unmatched']} without a .su figure:"
                    f" library code and lambdas; {su['tail_jumps']} that jump on into another function,"
                    f" whose frame they include)")
    lines.append(f"  functions       {checked}")
    for s in (su or {}).get("compiler_higher", []):
        lines.append(f"    compiler higher, its figure is used: {s}")
    for s in (su or {}).get("compiler_lower", []):
        lines.append(f"    compiler lower: {s}")
    return "\n".join(lines)


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        table = load_table(args.indirect)
        figures = su_files.read(args.su_dir) if args.su_dir else None
    except (OSError, InputError, ValueError) as e:
        print(f"stack_bound.py: {e}", file=sys.stderr)
        return 2
    rc = 0
    for path in args.images:
        try:
            r = analyse(path, args, table, figures)
        except ImageError as e:
            print(f"stack_bound.py: {e}", file=sys.stderr)
            return 2
        except BoundError as e:
            print(f"stack_bound.py: {path}: no bound:\n{e}", file=sys.stderr)
            rc = 1
            continue
        print(json.dumps(r) if args.json else report(r))
        if not r["fits"]:
            print(f"stack_bound.py: {r['image']}: stack bound {r['bound']} B + static RAM {r['static_ram']} B "
                  f"= {r['total']} B exceeds the {r['sram']} B of SRAM", file=sys.stderr)
            rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())

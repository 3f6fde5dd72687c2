#!/usr/bin/env python3
"""The flash and static RAM each component of a firmware image takes, from its ELF's symbols.

  tools/size/size_table.py build/firmware-avr/alley-robot.elf [--json]

Every byte of the image's flash (.text + .data, as avr-size counts it) and static RAM (.data +
.bss + .noinit) is given to one component, so the totals equal avr-size's:
  - a symbol with a size (avr-nm -S) owns its bytes; its component comes from the source file
    DWARF names for it (avr-nm -l), else from its C++ name (the namespace or class: flash
    strings have no line), else libc/libgcc (names from avr-libc and libgcc: __mulsi3, memcpy);
  - a symbol without a size (the vector table, the startup code, assembler labels) owns the
    bytes up to the next symbol;
  - bytes no symbol covers (alignment, the tail of a section) are "padding";
  - .data counts twice, as avr-size does: its initial values in flash, the variables in RAM.
The components are the rows of COMPONENTS (first match wins); a file or name none of them
matches is "other" (the table shows it, so a new folder is noticed). The log text (HAL_FLASH_STR,
the section LOG_SECTION: cmake/log_section.ld) is in the ELF only, not in flash: a line after the
total says how much there is (what the chip would hold without the log tokens).
Exit status: 0 the table; 1 avr-nm or avr-size failed; 2 usage (no such ELF)."""
import argparse
import json
import os
import re
import subprocess
import sys

# (component, source path regex (relative to the repository), C++ name regex)
COMPONENTS = [
    # Security (docs/security.md, "Cost"): what only secured frames use; the code inlined into
    # the radio link's receive and send paths stays in those rows.
    ("security: CCM*, counters", r"firmware/(net/security|drivers/cc2420_security|app/link_security|"
     r"core/(key_store|frame_counter|replay_guard))",
     r"(^|\s)(net::(encode|decode)_secured|net::make_nonce|cc2420::InlineSecurity|app::LinkSecurity|app::SecuredRxHook|"
     r"core::(FrameCounter|ReplayGuard|decode_key_store|encode_key_store|key_store|key_status))|"
     r"^app::RadioLink<[^>]*>::(before_tx|log_security|report_security|slot_origin_ok|state_origin_ok)"),
    ("game", r"firmware/game/", r"(^|\s)game::"),
    ("net: frames, flooding, messages", r"firmware/net/", r"(^|\s)net::"),
    ("CC2420 driver", r"firmware/drivers/cc2420", r"(^|\s)cc2420::"),
    ("drivers: IR ranger, motors, odometry", r"firmware/drivers/", r"(^|\s)drivers::"),
    ("radio link", r"firmware/app/radio_link", r"^app::RadioLink"),
    ("robot app: motion", r"firmware/app/robot/(motion|bumpers)", r"^app::RobotBehavior<[^>]*>::(finish|move|settle|drive|bump)"),
    ("robot app: sensing", r"firmware/app/robot/sensing", r"^app::RobotBehavior<[^>]*>::(sens|range|ir)"),
    ("robot app: game step", r"firmware/app/robot/game_step", r"^app::RobotBehavior<[^>]*>::(decide|game)"),
    ("robot app: messages", r"firmware/app/robot/messages", r"^app::RobotBehavior<[^>]*>::(on_state|state)"),
    ("robot app: boot, slot sync", r"firmware/app/(robot/|robot_behavior|stack_paint)", r"^app::RobotBehavior"),
    ("node app: boot, slot clock, console", r"firmware/app/", r"^app::"),
    ("core: log, config, journal, timers", r"firmware/core/", r"(^|\s)core::"),
    ("boards", r"firmware/boards/", r"(^|\s)board::"),
    ("hal", r"hal/", r"^hal::|^__vector_\d+$"),
]
LIBC = re.compile(r"^(__[a-z_]*(mul|div|mod|neg|cmp|sub|add|fix|float|fp_|addsf|subsf|lshr|ashl|ashr|clz|ctz|"
                  r"popcount|parity|tablejump|prologue|epilogue|umul|usmul|mulsh|muluh|load|xload|eerd|eewr|"
                  r"eeprom)[a-z0-9_]*|mem[a-z]*|str[a-z_]*|abort|exit|_exit|__do_global_dtors|eeprom_[a-z_]+|"
                  r"[a-z]*printf|atoi|itoa|ltoa|utoa|ultoa|__ultoa_invert|__itoa_ncheck|__utoa_ncheck|"
                  r"__ltoa_ncheck|__ultoa_ncheck|__epilogue_restores__|__prologue_saves__|__cmpdi2|__udivmod.*|"
                  r"__divmod.*|_div)$")
STARTUP = re.compile(r"^(\.do_[a-z_]+|__vectors|__bad_interrupt|__vector_default|__trampolines_(start|end)|__ctors_(start|end)|"
                     r"__dtors_(start|end)|__init|__do_copy_data|__do_clear_bss|__do_global_ctors|__stop_program|"
                     r"_etext|__ctors|__dtors|__dtors_end|main|__jumpMain|__RAMPZ__)$")
FLASH_END = 0x800000          # AVR: flash addresses below, RAM at 0x800000 + address, EEPROM at 0x810000
RAM_END = 0x810000
LOG_SECTION = ".alley_log"
LOG_TEXT = "::alley_log_text_"   # the name of every log string (hal/include/hal/flash_string.hpp)
NM_LINE = re.compile(r"^([0-9a-f]+) (?:([0-9a-f]+) )?([A-Za-z]) (.*?)(?:\t(.*):\d+)?$")


def tool(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise SystemExit(f"size_table: {' '.join(cmd)} failed: {getattr(e, 'stderr', '') or e}") from None


def sections(elf):
    """{name: (size, address)} from avr-size -A."""
    out = {}
    for line in tool("avr-size", "-A", elf).splitlines():
        f = line.split()
        if len(f) == 3 and f[0].startswith(".") and f[1].isdigit():
            out[f[0]] = (int(f[1]), int(f[2]))
    return out


def symbols(elf):
    """[(address, size or None, type, name, file or '')] of the defined symbols, by address. Code
    without a line from avr-nm -l (template instances, weak symbols) gets the file of its first
    instruction from avr-addr2line."""
    out = []
    for line in tool("avr-nm", "-n", "-S", "-C", "-l", "--defined-only", elf).splitlines():
        m = NM_LINE.match(line)
        if not m or m.group(3) in "aAN":   # absolute values (register names, region sizes), debug
            continue
        if m.group(4).endswith(LOG_TEXT):   # in LOG_SECTION at offsets from 0, not in .text
            continue
        out.append([int(m.group(1), 16), int(m.group(2), 16) if m.group(2) else None, m.group(3), m.group(4),
                    m.group(5) or ""])
    ask = [s for s in out if not s[4] and s[2] in "TtWw" and s[0] < FLASH_END and s[1]]
    if ask:
        lines = tool("avr-addr2line", "-e", elf, *[hex(s[0]) for s in ask]).splitlines()
        for s, where in zip(ask, lines):
            f = where.rsplit(":", 1)[0]
            s[4] = "" if f.startswith("??") else f
    return [tuple(s) for s in out]


def component(name, path, root, by_function=None):
    """The component of a symbol: by its source file, else its name (a flash string by the
    function it is in), else libc/libgcc or the startup code."""
    rel = (os.path.relpath(path, root) if path.startswith(root + os.sep) else path) if path else ""
    if rel:
        for comp, pattern, _ in COMPONENTS:
            if re.search("(^|/)" + pattern, rel):
                return comp
    if "::{lambda" in name and by_function:   # HAL_FLASH_STR's string in a function
        owner = by_function.get(name.split("::{lambda", 1)[0])
        if owner:
            return owner
    if STARTUP.match(name):
        return "vectors, startup"
    if LIBC.match(name) or (name.startswith("__") and not rel):
        return "libc, libgcc"
    if name.startswith("CSWTCH."):   # a switch statement's lookup table (GCC names no function)
        return "switch tables"
    if name.startswith(("main::", "guard variable for main::")):   # main()'s statics: the NodeApp object
        return "node app: boot, slot clock, console"
    for comp, _, pattern in COMPONENTS:
        if re.search(pattern, name):
            return comp
    return "other"


def attribute(span, syms, root, into, by_function):
    """Gives every byte of [lo, hi) to a component of `into` ({component: bytes})."""
    lo, hi = span
    inside = [s for s in syms if lo <= s[0] < hi]
    pos = lo
    for i, (addr, size, _, name, path) in enumerate(inside):
        nxt = inside[i + 1][0] if i + 1 < len(inside) else hi
        if addr > pos:
            into["padding"] = into.get("padding", 0) + addr - pos
            pos = addr
        if size is None and nxt == addr:
            continue   # a label at the same address as the next symbol: that one owns the bytes
        end = min(hi, max(pos, addr + size if size is not None else nxt))
        if end > pos:
            comp = component(name, path, root, by_function)
            into[comp] = into.get(comp, 0) + end - pos
            pos = end
    if hi > pos:
        into["padding"] = into.get("padding", 0) + hi - pos


def table(elf, root):
    sec = sections(elf)
    syms = symbols(elf)
    size = lambda s: sec.get(s, (0, 0))[0]
    addr = lambda s: sec.get(s, (0, 0))[1]
    by_function = {s[3]: component(s[3], s[4], root)
                   for s in syms if s[2] in "TtWw" and s[1]}
    text, data, ram_rest = {}, {}, {}
    attribute((addr(".text"), addr(".text") + size(".text")), syms, root, text, by_function)
    ram = [s for s in syms if FLASH_END <= s[0] < RAM_END]
    attribute((addr(".data"), addr(".data") + size(".data")), ram, root, data, by_function)
    for s in (".bss", ".noinit"):
        attribute((addr(s), addr(s) + size(s)), ram, root, ram_rest, by_function)
    comps = sorted(set(text) | set(data) | set(ram_rest))
    rows = []
    for c in comps:
        flash = text.get(c, 0) + data.get(c, 0)
        static_ram = data.get(c, 0) + ram_rest.get(c, 0)
        rows.append({"component": c, "flash": flash, "ram": static_ram})
    rows.sort(key=lambda r: (-r["flash"], r["component"]))
    totals = {"flash": size(".text") + size(".data"), "ram": size(".data") + size(".bss") + size(".noinit")}
    for k in ("flash", "ram"):
        if sum(r[k] for r in rows) != totals[k]:
            raise SystemExit(f"size_table: {elf}: the components' {k} adds up to {sum(r[k] for r in rows)} B, "
                             f"avr-size says {totals[k]} B")
    totals["log_text"] = size(LOG_SECTION)
    return rows, totals


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("elf", help="a firmware ELF (e.g. build/firmware-avr/alley-robot.elf)")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                    help="the source tree the ELF was built from (default: this checkout)")
    ap.add_argument("--json", action="store_true", help="the rows and totals as JSON")
    a = ap.parse_args()
    if not os.path.isfile(a.elf):
        print(f"size_table: {a.elf}: no such file (build first: ./alley build)", file=sys.stderr)
        return 2
    rows, totals = table(a.elf, a.root)
    if a.json:
        print(json.dumps({"elf": a.elf, "rows": rows, "total": totals}, indent=2))
        return 0
    print(f"{'component':<38} {'flash':>8} {'':>6}  {'static RAM':>10} {'':>6}")
    for r in rows:
        print(f"{r['component']:<38} {r['flash']:>6} B {100 * r['flash'] / max(1, totals['flash']):>5.1f}%  "
              f"{r['ram']:>8} B {100 * r['ram'] / max(1, totals['ram']):>5.1f}%")
    print(f"{'total':<38} {totals['flash']:>6} B {'':>6}  {totals['ram']:>8} B")
    if totals["log_text"]:
        print(f"{'log text, in the ELF only':<38} {totals['log_text']:>6} B  not in flash: sent as 3-byte tokens")
    print(f"(avr-size: flash = .text + .data, static RAM = .data + .bss + .noinit; code is counted where "
          f"DWARF puts its first instruction, so inlined code counts for its caller)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

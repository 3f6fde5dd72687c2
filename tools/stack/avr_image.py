"""An AVR ELF image as the stack analysis needs it: instructions by address, symbols, section sizes.

Everything comes from binutils-avr: `avr-objdump -d` (instructions), `avr-objdump -t` (symbols),
`avr-size -A` (sections), `avr-objdump -s` (flash words of a table), `avr-c++filt` (names).
"""
import bisect
import os
import re
import subprocess
from dataclasses import dataclass, field

INSN_LINE = re.compile(r"^\s*([0-9a-f]+):\t([0-9a-f]{2}(?: [0-9a-f]{2})*)\s*\t(\S+)(?:\t([^;]*))?")
SYM_LINE = re.compile(r"^([0-9a-f]{8}) (.{7}) (\S+)\t([0-9a-f]{8}) (?:\.hidden )?(\S+)$")
DATA_MNEMONICS = (".word", ".byte")


class ImageError(Exception):
    """The image cannot be read (missing file, not an AVR ELF, a tool failed)."""


@dataclass
class Insn:
    addr: int
    size: int
    op: str
    args: list

    @property
    def next(self):
        return self.addr + self.size


@dataclass
class Image:
    path: str
    insns: dict = field(default_factory=dict)      # address -> Insn
    symbols: dict = field(default_factory=dict)    # name -> value (every section)
    by_addr: dict = field(default_factory=dict)    # .text address -> [raw names]
    func_names: set = field(default_factory=set)   # raw names of STT_FUNC symbols in .text
    sections: dict = field(default_factory=dict)   # section name -> size in bytes
    names: dict = field(default_factory=dict)      # raw name -> demangled
    starts: list = field(default_factory=list)     # sorted .text symbol addresses

    def raw_at(self, start):
        """The most telling raw name of the symbols at start: a function, a global, the shortest."""
        return sorted(self.by_addr[start],
                      key=lambda n: (n not in self.func_names, n.startswith("."), len(n), n))[0]

    def containing(self, addr):
        """Raw name of the symbol whose code holds addr (the nearest symbol at or before it)."""
        i = bisect.bisect_right(self.starts, addr) - 1
        return self.raw_at(self.starts[i]) if i >= 0 else None

    def name_at(self, addr):
        """Demangled name of addr: the symbol there, or the nearest one before as name+0xN."""
        i = bisect.bisect_right(self.starts, addr) - 1
        if i < 0:
            return f"0x{addr:x}"
        raw = self.raw_at(self.starts[i])
        name = self.names.get(raw, raw)
        return name if self.starts[i] == addr else f"{name}+0x{addr - self.starts[i]:x}"


def run(cmd):
    try:
        return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except FileNotFoundError as e:
        raise ImageError(f"{cmd[0]} not found (Debian package binutils-avr)") from e
    except subprocess.CalledProcessError as e:
        raise ImageError(f"{' '.join(cmd)} failed: {e.stderr.strip()}") from e


def load(path, tools="avr-"):
    """Reads the ELF at path with the binutils whose names start with `tools`."""
    if not os.path.isfile(path):
        raise ImageError(f"{path}: no such file")
    img = Image(path)
    read_symbols(img, run([tools + "objdump", "-t", path]))
    read_insns(img, run([tools + "objdump", "-d", "-j", ".text", path]))
    read_sections(img, run([tools + "size", "-A", path]))
    raw = sorted({n for names in img.by_addr.values() for n in names})
    out = run([tools + "c++filt"] + raw).splitlines() if raw else []
    img.names = dict(zip(raw, out))
    if 0 not in img.insns:
        raise ImageError(f"{path}: no code at address 0 (not an AVR firmware image?)")
    return img


def read_symbols(img, text):
    for line in text.splitlines():
        m = SYM_LINE.match(line)
        if not m:
            continue
        value, flags, section, name = int(m.group(1), 16), m.group(2), m.group(3), m.group(5)
        if section == ".text" and "f" not in flags and "d" not in flags:
            img.by_addr.setdefault(value, []).append(name)
            if "F" in flags:
                img.func_names.add(name)
        if name not in img.symbols or "g" in flags:
            img.symbols[name] = value
    img.starts = sorted(img.by_addr)


def read_insns(img, text):
    for line in text.splitlines():
        m = INSN_LINE.match(line)
        if not m or m.group(3) in DATA_MNEMONICS:
            continue
        addr, raw, op, args = int(m.group(1), 16), m.group(2).split(), m.group(3), (m.group(4) or "").strip()
        img.insns[addr] = Insn(addr, len(raw), op, [a.strip() for a in args.split(",")] if args else [])


def read_sections(img, text):
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            img.sections[parts[0]] = int(parts[1])


def flash_words(img, start, stop, tools="avr-"):
    """The 16-bit little-endian words of flash in [start, stop) (a table of word addresses)."""
    if stop <= start:
        return []
    out = run([tools + "objdump", "-s", "-j", ".text", f"--start-address={start}",
               f"--stop-address={stop}", img.path])
    data = bytearray()
    for line in out.splitlines():
        m = re.match(r"^ ([0-9a-f]{4,}) ((?:[0-9a-f]{2,8} ?){1,4})", line)
        if m:
            data += bytes.fromhex(m.group(2).replace(" ", ""))
    return [data[i] | data[i + 1] << 8 for i in range(0, len(data) - 1, 2)]

"""The stack effect of one AVR function, read from its instructions (abstract interpretation).

From an entry address every instruction reachable without a call is followed (branches, skips,
jumps, and the jumps into avr-gcc's __prologue_saves__ / __epilogue_restores__, which are code
shared by many functions), and at each one the stack offset is known: the bytes pushed since the
entry, not counting the entry's return address. What moves the stack pointer:
  push/pop                     +1 / -1
  rcall .+0                    +2 (avr-gcc's way to make 2 bytes of room)
  in r28,SPL / in r29,SPH, arithmetic on r28:r29 (sbiw, adiw, subi+sbci, sub+sbc, add+adc with
  known constants), out SPH / out SPL      the frame set-up and tear-down, followed exactly
  out SPL/SPH with a constant   only the start-up code may do it, and only to the top of RAM
Anything else that writes the stack pointer is an error, as is a `ret` with bytes still pushed (a
computed jump through the stack), a loop that pushes without bound, or a jump to an address that
holds no instruction. Registers are followed as constants where the code loads them with ldi, so
the `ijmp` that returns from __prologue_saves__ (Z = the word address the caller loaded) resolves
by itself; any other icall/eicall/ijmp/eijmp needs Z known or an entry of the indirect table.
Across a call the ABI holds: the callee returns with the stack as it found it (checked for every
function analysed, by the `ret` rule above) and keeps r28:r29 (the frame pointer) and r1 = 0.
"""
from dataclasses import dataclass, field

SPL, SPH, SREG = 0x3D, 0x3E, 0x3F
PAIRS = {"X": 26, "Y": 28, "Z": 30}
BRANCHES = {"brbs", "brbc", "breq", "brne", "brcs", "brcc", "brsh", "brlo", "brmi", "brpl", "brge",
            "brlt", "brhs", "brhc", "brts", "brtc", "brvs", "brvc", "brie", "brid"}
SKIPS = {"cpse", "sbrc", "sbrs", "sbic", "sbis"}
NO_WRITE = {"cp", "cpc", "cpi", "tst", "st", "std", "sts", "out", "push", "sbi", "cbi", "nop",
            "sleep", "wdr", "cli", "sei", "break", "spm", "bst", "bset", "bclr", "sec", "clc",
            "sen", "cln", "sez", "clz", "ses", "cls", "sev", "clv", "set", "clt", "seh", "clh"}
MUL = {"mul", "muls", "mulsu", "fmul", "fmuls", "fmulsu"}
PAIR_CARRY = {"subi": "sbci", "sub": "sbc", "add": "adc"}
INDIRECT = {"icall", "eicall", "ijmp", "eijmp"}
MAX_OFFSET = 4096


@dataclass(frozen=True)
class State:
    off: int                 # bytes pushed since the entry
    regs: tuple              # r0..r31: None (unknown), an int 0..255, ("spl"|"sph", a), ("sreg",)
    stk: tuple = ()          # what the pushes since the entry hold, as register values
    sph: object = None       # the value last written to SPH
    spinit: bool = True      # the stack pointer has been set (the start-up code sets it)


@dataclass
class Result:
    entry: int
    frame: int = 0           # the deepest offset reached in the function's own code
    calls: list = field(default_factory=list)      # (site, offset, target, kind): "call" or "tail"
    enables: list = field(default_factory=list)    # sites that may set the I flag
    errors: list = field(default_factory=list)
    indirect: list = field(default_factory=list)   # sites resolved by the indirect table
    restarts: bool = False                         # jumps to the reset vector
    returns: bool = False                          # reaches a ret (else it never returns)
    tail_jumps: bool = False                       # jumps into another function (its frame counts here)


def reg(text):
    return int(text[1:]) if text.startswith("r") and text[1:].isdigit() else None


def pointer(text):
    """The pair a pointer operand post-increments or pre-decrements (X+, -Y, Z+), else None."""
    t = text.strip()
    if t.endswith("+") and t[:-1] in PAIRS:
        return PAIRS[t[:-1]]
    if t.startswith("-") and t[1:] in PAIRS:
        return PAIRS[t[1:]]
    return None


def number(text):
    return int(text, 0)


def target(insn):
    """Absolute byte address of a jump, call or branch."""
    a = insn.args[-1]
    if a.startswith("."):
        return insn.next + number(a[1:])
    return number(a)


def merge(a, b):
    if a is None:
        return b
    if a == b:
        return a
    regs = tuple(x if x == y else None for x, y in zip(a.regs, b.regs))
    stk = a.stk if a.stk == b.stk else ()
    return State(max(a.off, b.off), regs, stk, a.sph if a.sph == b.sph else None, a.spinit and b.spinit)


def setregs(state, **kw):
    regs = list(state.regs)
    for r, v in kw.get("w", {}).items():
        regs[r] = v
    kw.pop("w", None)
    return State(kw.get("off", state.off), tuple(regs), kw.get("stk", state.stk),
                 kw.get("sph", state.sph), kw.get("spinit", state.spinit))


def sp_add(state, lo, delta, nxt):
    """r(lo):r(lo+1) += delta (16-bit), for the stack pointer's copy; unknown otherwise."""
    vl, vh = state.regs[lo], state.regs[lo + 1]
    if isinstance(vl, tuple) and vl[0] == "spl" and vh == ("sph", vl[1]):
        a = vl[1] - delta   # the pointer moves up by delta: fewer bytes below the entry's SP
        return [(nxt, setregs(state, w={lo: ("spl", a), lo + 1: ("sph", a)}))]
    if isinstance(vl, int) and isinstance(vh, int):
        v = ((vh << 8 | vl) + delta) & 0xFFFF
        return [(nxt, setregs(state, w={lo: v & 0xFF, lo + 1: v >> 8}))]
    return [(nxt, setregs(state, w={lo: None, lo + 1: None}))]


class Analysis:
    """The stack effect of the function at `entry`; ctx "root" (reset), "call" or "isr"."""

    def __init__(self, img, entry, ctx, stack_top, table, returns):
        self.img, self.entry, self.ctx, self.top, self.table = img, entry, ctx, stack_top, table
        self.returns = returns   # returns(target): the callee can return (analyses it first)
        self.res = Result(entry)

    def run(self):
        regs = [None] * 32
        if self.ctx == "call":
            regs[1] = 0
        states = {self.entry: State(0, tuple(regs), spinit=self.ctx != "root")}
        work = [self.entry]
        while work and not self.res.errors:
            addr = work.pop()
            insn = self.img.insns.get(addr)
            if insn is None:
                self.error(addr, "control reaches an address that holds no instruction")
                break
            for nxt, st in self.step(insn, states[addr]):
                if st.off > MAX_OFFSET:
                    self.error(addr, "the stack grows without bound in a loop")
                    break
                self.res.frame = max(self.res.frame, st.off)
                m = merge(states.get(nxt), st)
                if m != states.get(nxt):
                    states[nxt] = m
                    work.append(nxt)
        return self.res

    def error(self, addr, what):
        self.res.errors.append(f"{self.img.name_at(addr)} (0x{addr:x}): {what}")

    def step(self, i, s):
        op, a = i.op, i.args
        if op in BRANCHES:
            return [(i.next, s), (target(i), s)]
        if op in SKIPS:
            nxt = self.img.insns.get(i.next)
            return [(i.next, s)] + ([(nxt.next, s)] if nxt else [])
        if op in ("ret", "reti"):
            self.res.returns = True
            if s.off != 0:
                self.error(i.addr, f"{op} with {s.off} bytes still pushed (a computed jump?)")
            return []
        if op in ("jmp", "rjmp"):
            return self.jump(i, s)
        if op in ("call", "rcall"):
            return self.call(i, s)
        if op in INDIRECT:
            return self.indirect(i, s)
        if op == "push":
            if not s.spinit:
                self.error(i.addr, "push before the stack pointer is set")
            return [(i.next, setregs(s, off=s.off + 1, stk=s.stk + (s.regs[reg(a[0])],)))]
        if op == "pop":
            v = s.stk[-1] if s.stk else None
            return [(i.next, setregs(s, off=s.off - 1, stk=s.stk[:-1], w={reg(a[0]): v}))]
        if op in ("in", "out"):
            return self.io(i, s)
        if op in PAIR_CARRY and a[0] != a[1]:
            pair = self.pair_op(i, s)
            if pair is not None:
                return pair
        if op == "sei":
            self.res.enables.append(i.addr)
        return [(i.next, self.alu(i, s))]

    def pair_op(self, i, s):
        """subi+sbci, sub+sbc, add+adc on a register pair: one 16-bit step, as one instruction."""
        nxt, d = self.img.insns.get(i.next), reg(i.args[0])
        if nxt is None or nxt.op != PAIR_CARRY[i.op] or reg(nxt.args[0]) != d + 1:
            return None
        if i.op == "subi":
            lo, hi = number(i.args[1]) & 0xFF, number(nxt.args[1]) & 0xFF
        else:
            lo, hi = s.regs[reg(i.args[1])], s.regs[reg(nxt.args[1])]
            if not (isinstance(lo, int) and isinstance(hi, int)):
                return None
        c = hi << 8 | lo
        delta = (c if i.op == "add" else -c) & 0xFFFF
        return sp_add(s, d, delta - 0x10000 if delta >= 0x8000 else delta, nxt.next)

    def jump(self, i, s):
        t = target(i)
        if t == 0 and self.ctx != "root":
            self.res.restarts = True   # to the reset vector: the start-up code sets SP again
            return []
        if t != self.res.entry and t in self.img.by_addr:
            self.res.tail_jumps = True   # a tail call flows on into the callee's code
        return [(t, s)]

    def call(self, i, s):
        t = target(i)
        if t == i.next:   # rcall .+0: two bytes of room
            return [(i.next, setregs(s, off=s.off + 2, stk=s.stk + (None, None)))]
        if not s.spinit:
            self.error(i.addr, "call before the stack pointer is set")
        self.res.calls.append((i.addr, s.off, t, "call"))
        return [(i.next, after_call(s))] if self.returns(t) else []

    def indirect(self, i, s):
        z = s.regs[30], s.regs[31]
        if isinstance(z[0], int) and isinstance(z[1], int):
            t = 2 * (z[1] << 8 | z[0])
            if i.op.endswith("jmp"):
                return [(t, s)]
            self.res.calls.append((i.addr, s.off, t, "call"))
            return [(i.next, after_call(s))] if self.returns(t) else []
        targets = self.table(self.img, i.addr)
        if targets is None:
            self.error(i.addr, f"{i.op} whose target is not known: add it to the indirect table")
            return []
        self.res.indirect.append(i.addr)
        kind = "tail" if i.op.endswith("jmp") else "call"
        back = False
        for t in targets:
            self.res.calls.append((i.addr, s.off, t, kind))
            back = self.returns(t) or back
        if kind == "tail":
            self.res.returns = self.res.returns or back
            return []
        return [(i.next, after_call(s))] if back else []

    def io(self, i, s):
        if i.op == "in":
            port, r = number(i.args[1]), reg(i.args[0])
            v = ("spl", s.off) if port == SPL else ("sph", s.off) if port == SPH else ("sreg",) if port == SREG else None
            return [(i.next, setregs(s, w={r: v}))]
        port, v = number(i.args[0]), s.regs[reg(i.args[1])]
        if port == SPH:
            return [(i.next, setregs(s, sph=v))]
        if port == SREG:
            if v != ("sreg",) and not (isinstance(v, int) and not v & 0x80):
                self.res.enables.append(i.addr)   # may set I: not a restore of a saved SREG
            return [(i.next, s)]
        if port != SPL:
            return [(i.next, s)]
        if isinstance(v, tuple) and v[0] == "spl" and s.sph == ("sph", v[1]):
            return [(i.next, setregs(s, off=v[1], stk=fit(s.stk, v[1] - s.off)))]
        if isinstance(v, int) and isinstance(s.sph, int) and self.ctx == "root":
            sp = s.sph << 8 | v
            if sp == self.top:
                return [(i.next, State(0, s.regs, (), s.sph, True))]
            self.error(i.addr, f"the stack pointer is set to 0x{sp:x}, not to the top of RAM 0x{self.top:x}")
            return []
        self.error(i.addr, "writes the stack pointer with a value the analysis does not follow")
        return []

    def alu(self, i, s):
        op, a = i.op, i.args
        if op in MUL:
            return setregs(s, w={0: None, 1: None})
        if op in ("lpm", "elpm") and not a:
            return setregs(s, w={0: None})
        w = {p: None for x in a for p in ([pointer(x)] if pointer(x) is not None else [])}
        w.update({p + 1: None for p in list(w)})
        if op in NO_WRITE or not a or reg(a[0]) is None:
            return setregs(s, w=w)
        d = reg(a[0])
        if op == "ldi":
            w[d] = number(a[1]) & 0xFF
        elif op in ("eor", "sub") and a[0] == a[1]:
            w[d] = 0
        elif op == "mov":
            w[d] = s.regs[reg(a[1])]
        elif op == "movw":
            w[d], w[d + 1] = s.regs[reg(a[1])], s.regs[reg(a[1]) + 1]
        elif op in ("adiw", "sbiw"):
            k = number(a[1])
            return sp_add(s, d, k if op == "adiw" else -k, None)[0][1]
        else:
            w[d] = None
        return setregs(s, w=w)


def after_call(s):
    """The state after a call returns: only r1 = 0, r28:r29, the stack and SPH survive (ABI)."""
    regs = [None] * 32
    regs[1], regs[28], regs[29] = 0, s.regs[28], s.regs[29]
    return State(s.off, tuple(regs), s.stk, s.sph, s.spinit)


def fit(stk, delta):
    """The pushed values after the stack pointer moved down by delta bytes (up if negative)."""
    if delta >= 0:
        return stk + (None,) * delta
    return stk[:len(stk) + delta] if len(stk) + delta >= 0 else ()

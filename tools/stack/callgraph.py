"""The call graph of an AVR image and the worst-case stack depth along it.

Roots: the reset vector (address 0, depth counted from the stack pointer the start-up code sets)
and every interrupt vector (slot N at 4*N on the ATmega128; the hardware pushes a 2-byte return
address before the handler runs). A call adds its 2-byte return address and the callee's depth;
a tail jump resolved by the indirect table adds the callee's depth. A cycle is recursion: an
error, the depth would have no bound.
"""
import tomllib

from avr_flow import Analysis
from avr_image import flash_words

RETURN_ADDRESS = 2   # bytes a call or an interrupt pushes on a part with <= 128 KiB of flash


class BoundError(Exception):
    """The image has no bound this analysis can prove (recursion, unknown indirect call, ...)."""


class InputError(Exception):
    """A bad input file (the indirect table)."""


def load_table(path):
    """The indirect table: [[site]] in = SYMBOL, targets = [...] or targets_between = [A, B], reason."""
    text = open(path, encoding="utf-8").read()
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(f"{path}: {e}") from e
    sites = {}
    for n, site in enumerate(data.get("site", []), 1):
        name = site.get("in")
        line = next((k + 1 for k, l in enumerate(text.splitlines()) if name and f'"{name}"' in l), 0)
        where = f"{path}:{line}: [[site]] #{n}"
        if not isinstance(name, str):
            raise InputError(f"{where}: field 'in' (the symbol that holds the indirect jump or call) is missing")
        if not isinstance(site.get("reason"), str) or not site["reason"].strip():
            raise InputError(f"{where}: field 'reason' is missing: say why these are all the targets")
        if ("targets" in site) == ("targets_between" in site):
            raise InputError(f"{where}: give exactly one of 'targets' and 'targets_between'")
        if "targets_between" in site and len(site["targets_between"]) != 2:
            raise InputError(f"{where}: field 'targets_between' takes two symbols [START, END]")
        sites[name] = site
    return sites


class Graph:
    def __init__(self, img, table, stack_top):
        self.img, self.table, self.top = img, table, stack_top
        self.results, self.depths, self.best = {}, {}, {}
        self.callers, self.errors, self.active = {}, [], []

    def resolve(self, img, addr):
        site = self.table.get(img.containing(addr))
        if site is None:
            return None
        if "targets" in site:
            names = site["targets"]
            missing = [n for n in names if n not in img.symbols]
            if missing:
                raise BoundError(f"indirect table: {', '.join(missing)} not in {img.path}")
            return [img.symbols[n] for n in names]
        a, b = (img.symbols.get(n) for n in site["targets_between"])
        if a is None or b is None:
            raise BoundError(f"indirect table: {site['targets_between']} not both in {img.path}")
        return [2 * w for w in flash_words(img, a, b)]

    def analyse(self, entry, ctx):
        if (entry, ctx) not in self.results:
            res = Analysis(self.img, entry, ctx, self.top, self.resolve, self.returns).run()
            self.results[(entry, ctx)] = res
            self.errors += res.errors
            self.check_indirect(entry, res)
        return self.results[(entry, ctx)]

    def check_indirect(self, entry, res):
        for site in res.indirect:
            holder = self.img.containing(site)
            if self.img.symbols.get(holder) != entry:
                self.errors.append(f"{self.img.name_at(site)}: the indirect table covers {holder} when it is "
                                   f"called, not reached by a jump from {self.img.name_at(entry)}")

    def returns(self, entry):
        """The function at entry can return to its caller (its depth is computed on the way)."""
        self.depth(entry)
        return self.results[(entry, "call")].returns

    def depth(self, entry, ctx="call"):
        """Bytes below the entry's stack pointer at its deepest (its return address not counted)."""
        key = (entry, ctx)
        if key in self.depths:
            return self.depths[key]
        if key in self.active:
            cycle = [self.img.name_at(e) for e, _ in self.active[self.active.index(key):]] + [self.img.name_at(entry)]
            raise BoundError("recursion, the stack has no bound: " + " -> ".join(cycle))
        self.active.append(key)
        res = self.analyse(entry, ctx)
        best, via = res.frame, None
        for site, off, callee, kind in res.calls:
            self.callers.setdefault(callee, set()).add(self.img.containing(site))
            d = off + (RETURN_ADDRESS if kind == "call" else 0) + self.depth(callee)
            if d > best:
                best, via = d, (site, off, callee)
        self.active.pop()
        self.depths[key], self.best[key] = best, via
        return best

    def path(self, entry, ctx):
        """[(entry, site, offset)]: the chain of calls to the deepest point."""
        chain, key = [], (entry, ctx)
        while True:
            via = self.best.get(key)
            chain.append((key[0], via))
            if via is None:
                return chain
            key = (via[2], "call")

    def reachable(self, entry, ctx):
        seen, todo = set(), [(entry, ctx)]
        while todo:
            key = todo.pop()
            if key in seen:
                continue
            seen.add(key)
            todo += [(c, "call") for _, _, c, _ in self.results[key].calls]
        return seen

    def check_callers(self):
        for name, site in self.table.items():
            if "called_from" not in site or name not in self.img.symbols:
                continue
            entry = self.img.symbols[name]
            callers = self.callers.get(entry, set())
            extra = sorted(callers - set(site["called_from"]))
            if extra:
                self.errors.append(f"indirect table: {name} is called from {', '.join(extra)}, its entry "
                                   f"lists only {', '.join(site['called_from'])}")

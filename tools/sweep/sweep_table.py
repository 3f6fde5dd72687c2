"""The [sweep] table of alley sweep: the grid of a sweep written in TOML, in the scenario file
itself or in a file of its own (--sweep FILE), read with tomllib (docs/sweep.md).

    [sweep]
    seeds = "1-20"                   # or [1, 2, 3], or 7
    runs = [0, 1]                    # the model's run indices (default 0)
    levels = ["NOCOMM", "STATE"]     # or "NOCOMM,STATE"
    "game.k" = [2, 5, 10]            # any other key: a scenario key and its values (game.k = [...]
    "robot.*.runner" = ["native"]    #   as a dotted key works too); one value alone: [value]

Every other key is a scenario key (as alley-sim --set KEY=VALUE takes it) and its list of values;
the grid is the product of the lists, in the table's order. A problem is a UsageError
"FILE:LINE: sweep.KEY: what" (LINE where the key's line is found)."""
import json
import re
import tomllib

OWN_KEYS = ("seeds", "runs", "levels")


class UsageError(Exception):
    """Bad input from the user (a flag or a file): alley sweep prints it and exits 2."""


def read_sweep_table(path):
    """The [sweep] table of a TOML file as {"seeds": text, "runs": text, "levels": [..], "grid":
    [(key, [value text, ...])]} (only the keys the table has), or {} without a [sweep] table."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
        doc = tomllib.loads(raw.decode("utf-8"))
    except OSError as e:
        raise UsageError(f"{path}: cannot read it ({e.strerror})")
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as e:
        raise UsageError(f"{path}: not valid TOML: {e}")
    if "sweep" not in doc:
        return {}
    text = raw.decode("utf-8")
    table = doc["sweep"]
    if not isinstance(table, dict):
        raise UsageError(f"{path}:{key_line(text, 'sweep', table=True)}: sweep: must be a table ([sweep])")
    out = {"grid": []}
    for key, value in flatten(table):
        where = f"{path}:{key_line(text, key)}: sweep.{key}"
        if key in ("seeds", "runs"):
            out[key] = int_list_text(value, where)
        elif key == "levels":
            out[key] = level_list(value, where)
        else:
            out["grid"].append((key, [set_text(v, where) for v in value_list(value, where)]))
    return out


def flatten(table, prefix=""):
    """("game.k", [2, 5]) for "game.k" = [...], game.k = [...] and [sweep.game] k = [...] alike."""
    for k, v in table.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from flatten(v, key + ".")
        else:
            yield key, v


def value_list(value, where):
    values = value if isinstance(value, list) else [value]
    if not values:
        raise UsageError(f"{where}: an empty list (give at least one value, e.g. [2, 5, 10])")
    return values


def int_list_text(value, where):
    """seeds/runs as the flags' text ("1-20", "1,2,3"): a range string, a number or a list of numbers."""
    if isinstance(value, str):
        if not re.fullmatch(r"\s*\d+(\s*-\s*\d+)?(\s*,\s*\d+(\s*-\s*\d+)?)*\s*", value):
            raise UsageError(f"{where}: '{value}' is not a number, a range A-B or a list of them (e.g. \"1-20\")")
        return value
    for v in value_list(value, where):
        if not isinstance(v, int) or isinstance(v, bool) or v < 0:
            raise UsageError(f"{where}: {json.dumps(v)} is not a whole number >= 0 (e.g. [1, 2, 3] or \"1-20\")")
    return ",".join(str(v) for v in value_list(value, where))


def level_list(value, where):
    values = value.split(",") if isinstance(value, str) else value_list(value, where)
    if not all(isinstance(v, str) for v in values):
        raise UsageError(f"{where}: a list of level names (e.g. [\"NOCOMM\", \"STATE\"])")
    levels = [v.strip() for v in values]
    if not levels or "" in levels:
        raise UsageError(f"{where}: an empty level name")
    return levels


def set_text(v, where):
    """A TOML value as alley-sim --set's VALUE text (a string bare, as on the command line, unless
    bare it would read as another TOML value: "5" stays a string)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        if not v or any(c.isspace() for c in v):
            raise UsageError(f"{where}: '{v}': a value must be non-empty and without spaces")
        try:
            tomllib.loads(f"v = {v}")
            return json.dumps(v)   # a TOML basic string: JSON's escapes are TOML's
        except tomllib.TOMLDecodeError:
            return v
    raise UsageError(f"{where}: {json.dumps(v, default=str)}: each value must be a number, a string or a boolean")


def key_line(text, key, table=False):
    """The line of `key` (sweep.KEY) in the file, best effort: '?' if not found."""
    lines = text.splitlines()
    if table:
        pat = re.compile(r"^\s*(\[\s*sweep\s*\]|sweep\s*=)")
        return next((i + 1 for i, l in enumerate(lines) if pat.match(l)), "?")
    start = next((i for i, l in enumerate(lines) if re.match(r"^\s*\[\s*sweep\s*\]", l)), None)
    if start is None:
        return "?"
    last = key.split(".")[-1]
    for i in range(start + 1, len(lines)):
        l = lines[i].strip()
        if re.match(r"^\[\s*[^\[]", l) and not l.startswith("[sweep"):
            break
        lhs = l.split("=", 1)[0].replace('"', "").replace("'", "").replace(" ", "")
        if "=" in l and (lhs == key or lhs.endswith("." + last) or lhs == last):
            return i + 1
    return "?"

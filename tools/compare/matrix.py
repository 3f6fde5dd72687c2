"""alley compare --matrix: the slot-by-slot comparison over group shapes x levels x seeds x runners.

The shapes are n against n (1v1 .. 5v5) and n against one (2v1 .. 5v1); each gets a scenario of
its own (ideal radio, noise-free sensors, every robot at the level of the case) written into the
work directory, and every case is one alley-sim run against alley-model's trace of the same game,
seed and run. The runners are the firmware under simavr and the same firmware built for the
host HAL (native). The report ends with a table per shape and runner and the overall share of
byte-identical traces."""
import os

SHAPES = ["1v1", "2v2", "3v3", "4v4", "5v5", "2v1", "3v1", "4v1", "5v1"]
RUNNERS = ["simavr", "native"]


def parse_shape(text):
    """'3v1' -> (3, 1); ValueError on anything else."""
    east, sep, west = text.strip().lower().partition("v")
    if not sep or not east.isdigit() or not west.isdigit() or not (1 <= int(east) <= 10 and 1 <= int(west) <= 10):
        raise ValueError(f"'{text}' is not a shape like 3v3 or 4v1 (1 to 10 a side)")
    return int(east), int(west)


def write_scenario(work, shape):
    """The scenario file of one shape: robots 1..n, E first, then W; returns its path."""
    east, west = parse_shape(shape)
    lines = [f'# alley compare --matrix: {east} against {west}, ideal radio, noise-free sensors.',
             f'name = "matrix-{shape}"', "seed = 1", "", "[game]", "k = 10", ""]
    for i in range(east + west):
        lines += ["[[robot]]", f"id = {i + 1}", f'group = "{"E" if i < east else "W"}"', 'level = "STATE"', ""]
    os.makedirs(os.path.join(work, "scenarios"), exist_ok=True)
    path = os.path.join(work, "scenarios", f"{shape}.toml")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def plan(a, seeds, work):
    """(scenario, level, seed, runner) for every case of the matrix, shape by shape."""
    shapes = [s.strip() for s in (a.shapes or ",".join(SHAPES)).split(",") if s.strip()]
    runners = [r.strip() for r in (a.runners or ",".join(RUNNERS)).split(",") if r.strip()]
    for r in runners:
        if r not in RUNNERS:
            raise ValueError(f"--runners: unknown runner '{r}' (simavr, native)")
    cases = []
    for shape in shapes:
        scen = write_scenario(work, shape)
        cases += [(scen, level, int(seed), runner) for runner in runners
                  for level in a.levels.split(",") for seed in seeds]
    return cases


def report(results):
    """The table per shape and runner (matches / cases) and the overall line; results are
    ((scenario, level, seed, runner), ok, msg) in case order."""
    table = {}
    for (scen, level, _seed, runner), ok, _msg in results:
        key = (os.path.basename(scen)[:-5], runner)
        row = table.setdefault(key, {})
        m, n = row.get(level, (0, 0))
        row[level] = (m + (1 if ok else 0), n + 1)
    levels = []
    for row in table.values():
        levels += [lv for lv in row if lv not in levels]
    out = [f"{'shape':6} {'runner':7} " + " ".join(f"{lv:>9}" for lv in levels) + f" {'all':>9}"]
    for (shape, runner), row in table.items():
        m = sum(v[0] for v in row.values())
        n = sum(v[1] for v in row.values())
        cells = " ".join(f"{row[lv][0]:>4}/{row[lv][1]:<4}" if lv in row else f"{'':9}" for lv in levels)
        out.append(f"{shape:6} {runner:7} {cells} {m:>4}/{n:<4}".rstrip())
    total = len(results)
    same = sum(1 for _c, ok, _m in results if ok)
    share = 100.0 * same / total if total else 0.0
    out.append(f"matrix: {same}/{total} cases byte-identical ({share:.1f} %)")
    return out

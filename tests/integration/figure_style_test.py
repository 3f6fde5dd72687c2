#!/usr/bin/env python3
"""One figure style: the C++ SVGs (alley-plot, the same code as alley-sim's space-time.svg) and the
matplotlib figures (tools/figures/make_figures.py) take E's and W's colours, the font and the
width rule from host-sim/report/figure_style.json; the figure scripts hold no colour of their own;
a PNG comes out byte for byte the same twice and within the maximum width."""
import argparse
import os
import re
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "common"))
sys.path.insert(0, os.path.join(ROOT, "tools", "figures"))
import figure_style as style  # noqa: E402
import make_figures  # noqa: E402

TRACE = """# alley trace v2: policy=nocomm L=4 k=10 D=2 tau=12 w=8 east=2 west=1 seed=3 run=0 run_seed=1 cap=50
slot,robot,group,x,action,collision,t_e
0,1,E,-1,0,0,0
0,2,E,-2,0,0,0
0,3,W,-1,0,0,0
1,1,E,0,1,0,1
1,2,E,-1,1,0,1
1,3,W,0,1,0,1
2,1,E,0,1,1,12
2,2,E,-1,0,0,2
2,3,W,0,1,1,12
3,1,E,2,1,0,13
3,2,E,0,1,0,3
3,3,W,-1,-1,0,13
4,1,E,4,1,0,14
4,2,E,2,1,0,4
4,3,W,-1,0,0,14
"""


def fail(msg):
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plot", required=True, help="alley-plot")
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    if os.path.realpath(style.STYLE_FILE) != os.path.join(ROOT, "host-sim", "report", "figure_style.json"):
        fail(f"figure_style.py reads {style.STYLE_FILE}, not host-sim/report/figure_style.json")
    trace = os.path.join(a.work, "trace.csv")
    with open(trace, "w") as f:
        f.write(TRACE)

    svg_path = os.path.join(a.work, "cpp.svg")
    subprocess.run([a.plot, trace, "-o", svg_path], check=True, stdout=subprocess.DEVNULL)
    cpp = open(svg_path).read()
    tracks = re.findall(r'<path class="track ([EW])" data-robot="(\d+)" fill="none" stroke="(#[0-9a-f]{6})"', cpp)
    first = {}
    for g, _, colour in tracks:
        first.setdefault(g, colour)
    if first != style.GROUP:
        fail(f"alley-plot's first E and W tracks are {first}, figure_style.GROUP is {style.GROUP}")
    if tracks[1][2] != style.group_colour("E", 1):
        fail(f"alley-plot's second E robot is {tracks[1][2]}, the style's second E shade {style.group_colour('E', 1)}")
    if f'font-family="{style.FONT["family"]}, ' not in cpp:
        fail(f"alley-plot's SVG is not in the style's font {style.FONT['family']}")

    mpl_svg = os.path.join(a.work, "mpl.svg")
    make_figures.spacetime(trace, mpl_svg)
    mpl = open(mpl_svg).read().lower()
    for g in "EW":
        if f"stroke: {style.GROUP[g]}" not in mpl:
            fail(f"make_figures' space-time diagram has no line in {g}'s colour {style.GROUP[g]}")
    used = set(re.findall(r"stroke: (#[0-9a-f]{6})", mpl))
    foreign = {c for c in used if c in set(style.GROUP_SHADES["E"] + style.GROUP_SHADES["W"])} - \
        {style.group_colour("E", 0), style.group_colour("E", 1), style.group_colour("W", 0)}
    if foreign:
        fail(f"make_figures' space-time diagram uses group shades beyond its three robots: {foreign}")

    pngs = []
    for k in (1, 2):
        p = os.path.join(a.work, f"mpl-{k}.png")
        make_figures.spacetime(trace, p)
        pngs.append(open(p, "rb").read())
    if pngs[0] != pngs[1]:
        fail("the same figure saved twice as PNG differs (metadata or fonts not fixed)")
    width = struct.unpack(">I", pngs[0][16:20])[0]
    if width > style.STYLE["width"]["max_px"]:
        fail(f"the PNG is {width} px wide, the width rule's maximum is {style.STYLE['width']['max_px']}")

    for script in ("tools/figures/make_figures.py", "tools/faults/faults_report.py"):
        literals = re.findall(r"#[0-9a-fA-F]{6}\b", open(os.path.join(ROOT, script)).read())
        if literals:
            fail(f"{script} has colours of its own: {literals} (take them from tools/common/figure_style.py)")
    print(f"ok: E {style.GROUP['E']}, W {style.GROUP['W']} in alley-plot's SVG and make_figures' figures; "
          f"font {style.FONT['family']}; PNG {width} px wide, the same bytes twice")


if __name__ == "__main__":
    main()

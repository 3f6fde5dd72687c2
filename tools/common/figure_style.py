"""The one figure style of alley (matplotlib side): palette, font and size rule for every picture.

The values live in host-sim/report/figure_style.json, which the C++ SVGs (alley-sim's
space-time.svg and positions.svg, alley-plot) are built with too, so E and W are the same two
colours everywhere, each information level and baseline has one colour, marker and line style,
and text and lines are as large in a PNG (saved at DPI) as in an SVG (one pixel = 1/DPI inch).
"""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                          "host-sim", "report", "figure_style.json")
with open(STYLE_FILE) as _f:
    STYLE = json.load(_f)

GROUP = dict(STYLE["group"])                                       # {"E": colour, "W": colour}
GROUP_SHADES = {g: list(STYLE["group_shades"][g]) for g in "EW"}   # robots of a group in order
LEVEL = {name: v["colour"] for name, v in STYLE["level"].items()}  # level or baseline -> colour
LEVEL_MARKER = {name: v["marker"] for name, v in STYLE["level"].items()}
LEVEL_LINE = {name: v["line"] for name, v in STYLE["level"].items()}
SERIES = list(STYLE["series"])                                     # any other series, in order
NEUTRAL = dict(STYLE["neutral"])                                   # text, axis, grid, alley, marker, ...
FONT = {"family": STYLE["font"]["family"], "size": STYLE["font"]["size_pt"],
        "title": STYLE["font"]["title_pt"], "small": STYLE["font"]["small_pt"]}
LINE = dict(STYLE["line_pt"])                                      # line widths (pt)
WEST_DASH = (0, tuple(STYLE["west_dash_pt"]))                      # W's line style (pt)
DPI = STYLE["dpi"]
MAX_WIDTH_IN = STYLE["width"]["max_px"] / DPI
WIDTH_IN = {int(k): v for k, v in STYLE["width"]["panel_in"].items()}
HEIGHT_IN = STYLE["width"]["height_in"]


def use():
    """Applies the style to matplotlib; call once before drawing."""
    plt.rcParams.update({"font.family": FONT["family"], "font.size": FONT["size"],
                         "axes.titlesize": FONT["title"], "figure.titlesize": FONT["title"],
                         "axes.labelsize": FONT["size"], "xtick.labelsize": FONT["size"],
                         "ytick.labelsize": FONT["size"], "legend.fontsize": FONT["size"],
                         "text.color": NEUTRAL["text"], "axes.labelcolor": NEUTRAL["text"],
                         "axes.edgecolor": NEUTRAL["axis"], "xtick.color": NEUTRAL["axis"],
                         "ytick.color": NEUTRAL["axis"], "axes.linewidth": LINE["axis"],
                         "grid.color": NEUTRAL["grid"], "lines.linewidth": LINE["track"],
                         "lines.markeredgewidth": LINE["marker"], "lines.scale_dashes": False,
                         "axes.prop_cycle": matplotlib.cycler(color=SERIES),
                         "axes.spines.top": False, "axes.spines.right": False,
                         "legend.frameon": False, "savefig.dpi": DPI,
                         "svg.hashsalt": "alley", "svg.fonttype": "path"})
    return plt


def figsize(cols=1, height=HEIGHT_IN):
    """The figure size for a row of `cols` panels (never wider than the width rule's maximum)."""
    return (min(MAX_WIDTH_IN, WIDTH_IN.get(cols, 4.5 * cols)), height)


def group_colour(group, index=0):
    """The colour of the index-th robot of group 'E' or 'W' (the first is the group's colour)."""
    shades = GROUP_SHADES[group]
    return shades[index % len(shades)]


def level_style(name):
    """matplotlib keyword arguments for a level's or baseline's series: colour, marker, line."""
    return {"color": LEVEL[name], "marker": LEVEL_MARKER[name], "linestyle": LEVEL_LINE[name]}


def save(fig, path):
    """Writes the figure (PNG or SVG by the path's suffix), byte for byte the same on every run, and
    closes it."""
    svg = str(path).endswith(".svg")
    fig.savefig(path, dpi=DPI, bbox_inches="tight",
                metadata={"Date": None, "Creator": None} if svg else {"Software": None})
    plt.close(fig)

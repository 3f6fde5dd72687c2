"""The one figure style of alley (matplotlib side): palette, font and size rule for every picture.

E and W are always the same two colours; each information level and baseline has one colour.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

GROUP = {"E": "#2166ac", "W": "#b2182b"}
LEVEL = {"nocomm": "#e08214", "types": "#7b3294", "state": "#1b7837",
         "random": "#888888", "random-c": "#444444"}
SERIES = ["#1b7837", "#7b3294", "#e08214", "#2166ac", "#b2182b", "#444444", "#888888"]
FONT = {"family": "DejaVu Sans", "size": 9}
WIDTH_IN = {1: 5.0, 2: 10.0, 3: 13.0}
HEIGHT_IN = 4.0
DPI = 110


def use():
    """Applies the style to matplotlib; call once before drawing."""
    plt.rcParams.update({"font.family": FONT["family"], "font.size": FONT["size"],
                         "axes.prop_cycle": matplotlib.cycler(color=SERIES),
                         "axes.spines.top": False, "axes.spines.right": False,
                         "legend.fontsize": FONT["size"] - 1, "legend.frameon": False,
                         "savefig.dpi": DPI})
    return plt


def figsize(cols=1, height=HEIGHT_IN):
    """The figure size for a row of `cols` panels."""
    return (WIDTH_IN.get(cols, 4.5 * cols), height)


def save(fig, path):
    """Writes the figure (PNG or SVG by the path's suffix) and closes it."""
    fig.savefig(path, dpi=DPI, bbox_inches="tight", metadata={"Software": None} if str(path).endswith(".png") else None)
    plt.close(fig)

#!/usr/bin/env python3
"""Re-plot Fig. 5 (sedimentation-sliding transition) from the data softlub wrote.

    softlub figures --out figures
    python3 examples/replot_fig5.py figures/fig5.csv fig5-replot.png

The CSV is tidy: one row per drawn point, columns figure, panel, series,
model, t, value (panel a: the gap Delta, panel b: the tangential velocity
X_G'). Only the standard library and matplotlib are needed.
"""

import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"asymptotic": "-", "order-reduced": "--", "rigid": ":", "full": "-."}
YLABEL = {"a": r"$\Delta$", "b": r"$X_G'$"}


def read(path):
    """{panel: {(series, model): ([t], [value])}} in file order."""
    data = defaultdict(dict)
    with open(path, newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            key = (row["series"], row["model"])
            ts, vs = data[row["panel"]].setdefault(key, ([], []))
            ts.append(float(row["t"]))
            vs.append(float(row["value"]))
    return data


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    data = read(argv[1])
    panels = sorted(data)
    fig, axes = plt.subplots(1, len(panels), figsize=(7.2, 2.8), squeeze=False)
    for ax, panel in zip(axes[0], panels):
        for (series, model), (ts, vs) in data[panel].items():
            ax.plot(ts, vs, STYLE.get(model, "-"), lw=1.4, label=f"{series} ({model})")
            ax.plot(ts[-1:], vs[-1:], "o", ms=4, mec="black", color=ax.lines[-1].get_color())
        ax.set_xlabel("$T$")
        ax.set_ylabel(YLABEL.get(panel, panel))
        ax.set_title(f"({panel})", loc="left")
        ax.legend(fontsize=7, frameon=False)
    fig.suptitle("Fig. 5 re-plotted from fig5.csv")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=150)
    n = sum(len(ts) for p in data.values() for ts, _ in p.values())
    print(f"wrote {argv[2]} ({n} points, {sum(len(p) for p in data.values())} curves)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

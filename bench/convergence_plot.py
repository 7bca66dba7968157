#!/usr/bin/python3
"""Draws the convergence study (bench/convergence_study.cpp, docs/convergence.md).

    bench/convergence_plot.py CSV_DIR IMAGE_DIR [NAME]

Reads CSV_DIR/{tanh,layer,corner}.csv (those present) and writes IMAGE_DIR/NAME.png (NAME:
convergence by default):
one panel per function, the L2 (solid) and L-infinity (dashed) errors of the P1 interpolant
against the vertex count, log-log, for the adapted meshes (one colour per Lp norm of the
metric) and the uniform ones, with the optimal slope N^-1 for reference.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FUNCTIONS = [
    ("tanh", "tanh front: tanh(50 (y - 0.5 - 0.25 sin 2\u03c0x))"),
    ("layer", "boundary layer: exp(-x / 0.01)"),
    ("corner", "L-shape corner: r^(2/3) sin(2\u03b8/3)"),
]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series_of(rows):
    """{(kind, p): [(vertices, l2, linf)]}, sorted by vertices."""
    series = {}
    for r in rows:
        key = (r["kind"], r.get("p", ""))
        series.setdefault(key, []).append(
            (int(r["vertices"]), float(r["l2"]), float(r["linf"])))
    for points in series.values():
        points.sort()
    return series


def label_of(kind, p):
    if kind == "uniform":
        return "uniform"
    return "adapted, p = \u221e" if p == "inf" else "adapted, p = " + p


def colour_of(kind, p):
    if kind == "uniform":
        return "0.45"
    return "tab:orange" if p == "inf" else "tab:blue"


def draw(ax, title, rows):
    series = series_of(rows)
    order = sorted(series, key=lambda k: (k[0] == "uniform", k[1]))
    for kind, p in order:
        points = series[(kind, p)]
        v = [q[0] for q in points]
        marker = "s" if kind == "uniform" else ("^" if p == "inf" else "o")
        colour = colour_of(kind, p)
        ax.loglog(v, [q[1] for q in points], "-", marker=marker, color=colour, ms=4,
                  label=label_of(kind, p) + ", L2")
        ax.loglog(v, [q[2] for q in points], "--", marker=marker, color=colour, ms=4,
                  mfc="white", label=label_of(kind, p) + ", L\u221e")
    # N^-1 through the middle point of the first adapted L2 series.
    adapted = [k for k in order if k[0] == "adapted"]
    if adapted:
        points = series[adapted[0]]
        v0, e0 = points[len(points) // 2][0], points[len(points) // 2][1]
        vmin, vmax = points[0][0], points[-1][0]
        ax.loglog([vmin, vmax], [0.5 * e0 * v0 / vmin, 0.5 * e0 * v0 / vmax], ":", color="k",
                  lw=1.2, label="N\u207b\u00b9")
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("vertices")
    ax.grid(True, which="major", alpha=0.3)
    ax.grid(True, which="minor", alpha=0.1)


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    csv_dir, image_dir = sys.argv[1], sys.argv[2]
    image_name = sys.argv[3] if len(sys.argv) == 4 else "convergence"
    present = [(name, title) for name, title in FUNCTIONS
               if os.path.exists(os.path.join(csv_dir, name + ".csv"))]
    if not present:
        sys.exit("convergence_plot.py: no {tanh,layer,corner}.csv in " + csv_dir)
    fig, axes = plt.subplots(1, len(present), figsize=(5.2 * len(present), 4.8), squeeze=False)
    for ax, (name, title) in zip(axes[0], present):
        draw(ax, title, read_rows(os.path.join(csv_dir, name + ".csv")))
    axes[0][0].set_ylabel("interpolation error |u - \u03a0\u2081u|")
    handles, labels = [], []  # every series of every panel, once
    for ax in axes[0]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels:
                handles.append(h)
                labels.append(label)
    fig.legend(handles, labels, loc="lower center", ncol=math.ceil(len(labels) / 2),
               fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    os.makedirs(image_dir, exist_ok=True)
    out = os.path.join(image_dir, image_name + ".png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()

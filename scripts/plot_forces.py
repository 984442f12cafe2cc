#!/usr/bin/python3
"""Figures of a `contacto solve` output directory, like the paper's Figs. 4-7.

Usage: /usr/bin/python3 scripts/plot_forces.py OUTPUT_DIR

Reads OUTPUT_DIR/report.json (contacts, mu, interval list) and OUTPUT_DIR/surface_forces.csv
(per contact point, the force in its contact surface frame: tangential t1, t2 and normal n, N) and
writes
  cone_ratio.png      each point's |f_t| / (mu f_n) over time, limit 1 (Figs. 4-5)
  contact_forces.png  each contact's point forces in its surface frame over time (Figs. 6-7)
Interval boundaries are drawn as thin vertical lines.
Exit codes: 0 figures written, 2 bad or missing input files, 3 matplotlib is not available.
"""
import csv
import json
import math
import os
import sys


def fail(code, message):
    sys.stderr.write("plot_forces.py: " + message + "\n")
    sys.exit(code)


def read_table(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(2, "cannot read %s: %s" % (path, e))
    if not rows:
        fail(2, "%s: empty file" % path)
    header = rows[0]
    columns = {name: [] for name in header}
    for line_number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            fail(2, "%s:%d: expected %d fields, got %d" % (path, line_number, len(header), len(row)))
        for name, value in zip(header, row):
            try:
                columns[name].append(float(value))
            except ValueError:
                fail(2, "%s:%d: column %s: not a number: %r" % (path, line_number, name, value))
    return header, columns


def main(argv):
    if len(argv) != 2:
        fail(2, "usage: plot_forces.py OUTPUT_DIR")
    out_dir = argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(3, "matplotlib is not available for %s (%s): install python3-matplotlib" % (sys.executable, e))

    report_path = os.path.join(out_dir, "report.json")
    try:
        with open(report_path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        fail(2, "cannot read %s: %s" % (report_path, e))
    try:
        contacts = [(c["name"], float(c["mu"]), len(c["points"])) for c in report["contacts"]]
        intervals = report.get("interval_list", [])
        boundaries = sorted({float(a) for a, b in intervals} | {float(b) for a, b in intervals})
    except (KeyError, TypeError, ValueError) as e:
        fail(2, "%s: missing or bad field: %s" % (report_path, e))

    header, table = read_table(os.path.join(out_dir, "surface_forces.csv"))
    if "t" not in table:
        fail(2, "surface_forces.csv: missing column t")
    t = table["t"]

    def column(name):
        if name not in table:
            fail(2, "surface_forces.csv: missing column " + name)
        return table[name]

    def draw_intervals(ax):
        for b in boundaries:
            ax.axvline(b, color="0.7", linestyle=":", linewidth=0.8, zorder=0)

    title = "%s (%s, %s)" % (report.get("scenario_name", os.path.basename(os.path.normpath(out_dir))),
                             report.get("method", "?"), report.get("status", "?"))

    # Cone ratio |f_t| / (mu f_n) per point (< 1 inside the cone).
    fig, axes = plt.subplots(len(contacts), 1, figsize=(8, 2.8 * len(contacts)), squeeze=False, sharex=True)
    worst = 0.0
    for ax, (name, mu, count) in zip(axes[:, 0], contacts):
        draw_intervals(ax)
        for i in range(count):
            p = "%s.%d." % (name, i)
            ft1, ft2, fn = column(p + "ft1"), column(p + "ft2"), column(p + "fn")
            ratio = [math.hypot(a, b) / (mu * n) if n > 0 else float("inf") for a, b, n in zip(ft1, ft2, fn)]
            finite = [r for r in ratio if math.isfinite(r)]
            worst = max([worst] + finite)
            ax.plot(t, [r if math.isfinite(r) else float("nan") for r in ratio], linewidth=1.0, label="point %d" % i)
        ax.axhline(1.0, color="red", linestyle="--", linewidth=1.0, label="limit")
        ax.set_ylabel("|f_t| / (mu f_n)")
        ax.set_title("%s (mu = %g)" % (name, mu))
        ax.set_ylim(bottom=0.0)
        ax.legend(loc="upper right", fontsize=7, ncol=5)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("Cone ratio: " + title + ", max %.4f" % worst, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "cone_ratio.png"), dpi=120)
    plt.close(fig)

    # Forces in the contact surface frame (t1, t2 tangential, n normal into the robot).
    fig, axes = plt.subplots(len(contacts), 3, figsize=(12, 2.8 * len(contacts)), squeeze=False, sharex=True)
    for row, (name, mu, count) in enumerate(contacts):
        for col, (suffix, label) in enumerate((("ft1", "f_t1"), ("ft2", "f_t2"), ("fn", "f_n"))):
            ax = axes[row, col]
            draw_intervals(ax)
            for i in range(count):
                ax.plot(t, column("%s.%d.%s" % (name, i, suffix)), linewidth=1.0, label="point %d" % i)
            if suffix == "fn":
                ax.axhline(0.0, color="red", linestyle="--", linewidth=0.8)
            ax.set_title("%s: %s [N]" % (name, label), fontsize=9)
            if row == len(contacts) - 1:
                ax.set_xlabel("t [s]")
        axes[row, 0].legend(loc="upper right", fontsize=7)
    fig.suptitle("Contact forces in the surface frames: " + title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "contact_forces.png"), dpi=120)
    plt.close(fig)
    print(os.path.join(out_dir, "cone_ratio.png"))
    print(os.path.join(out_dir, "contact_forces.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""What the figure scripts of a `contacto solve` output directory share (plot_forces.py,
plot_trajectory.py): error exits, the CSV tables, report.json, matplotlib and the interval lines.

Imported from the scripts' own folder (Python puts a script's folder first on sys.path), so the
module is installed next to them. Every error exits: 2 bad or missing input, 3 no matplotlib.
"""
import csv
import json
import os
import sys


def fail(code, message):
    """Writes '<script>: message' to stderr and exits with code."""
    sys.stderr.write(os.path.basename(sys.argv[0] or "plot") + ": " + message + "\n")
    sys.exit(code)


def read_table(path):
    """A CSV file with a header row and numbers below: (header, {column name: [values]})."""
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


def column(table, name, path):
    """Column `name` of a table read from `path` (exit 2 naming the file when it is missing)."""
    if name not in table:
        fail(2, "%s: missing column %s" % (path, name))
    return table[name]


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display), or exit 3."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail(3, "matplotlib is not available for %s (%s): install python3-matplotlib" % (sys.executable, e))
    return plt


def read_report(out_dir):
    """(report.json of out_dir as a dict, its path)."""
    report_path = os.path.join(out_dir, "report.json")
    try:
        with open(report_path) as f:
            return json.load(f), report_path
    except (OSError, ValueError) as e:
        fail(2, "cannot read %s: %s" % (report_path, e))


def interval_boundaries(report):
    """The sorted interval end points of report.json's interval_list ([[t_a, t_b], ...])."""
    intervals = report.get("interval_list", [])
    return sorted({float(a) for a, b in intervals} | {float(b) for a, b in intervals})


def draw_intervals(ax, boundaries):
    """Thin dotted vertical lines at the interval boundaries, behind the curves."""
    for b in boundaries:
        ax.axvline(b, color="0.7", linestyle=":", linewidth=0.8, zorder=0)

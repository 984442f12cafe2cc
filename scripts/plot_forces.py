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
import math
import os
import sys

from plot_common import column, draw_intervals, fail, interval_boundaries, pyplot, read_report, read_table


def main(argv):
    if len(argv) != 2:
        fail(2, "usage: plot_forces.py OUTPUT_DIR")
    out_dir = argv[1]
    plt = pyplot()

    report, report_path = read_report(out_dir)
    try:
        contacts = [(c["name"], float(c["mu"]), len(c["points"])) for c in report["contacts"]]
        boundaries = interval_boundaries(report)
    except (KeyError, TypeError, ValueError) as e:
        fail(2, "%s: missing or bad field: %s" % (report_path, e))

    forces_path = os.path.join(out_dir, "surface_forces.csv")
    _, table = read_table(forces_path)
    t = column(table, "t", forces_path)

    title = "%s (%s, %s)" % (report.get("scenario_name", os.path.basename(os.path.normpath(out_dir))),
                             report.get("method", "?"), report.get("status", "?"))

    # Cone ratio |f_t| / (mu f_n) per point (< 1 inside the cone).
    fig, axes = plt.subplots(len(contacts), 1, figsize=(8, 2.8 * len(contacts)), squeeze=False, sharex=True)
    worst = 0.0
    for ax, (name, mu, count) in zip(axes[:, 0], contacts):
        draw_intervals(ax, boundaries)
        for i in range(count):
            p = "%s.%d." % (name, i)
            ft1, ft2, fn = (column(table, p + suffix, forces_path) for suffix in ("ft1", "ft2", "fn"))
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
            draw_intervals(ax, boundaries)
            for i in range(count):
                ax.plot(t, column(table, "%s.%d.%s" % (name, i, suffix), forces_path), linewidth=1.0, label="point %d" % i)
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

#!/usr/bin/python3
"""Figures of a `contacto solve` output directory of an optimized motion (motion.optimized, issue 12).

Usage: /usr/bin/python3 scripts/plot_trajectory.py OUTPUT_DIR

Reads OUTPUT_DIR/report.json (contacts and which is the root, interval list,
trajectory.torque_limits_nm, trajectory.com_target, dense_check.contact_drift_limit_m),
torques.csv (t, one column per joint, URDF convention), com.csv (t, com.x, com.y, com.z) and
forces.csv (t, per contact point its world position, force and normal) and writes
  torque_ratio.png  |tau_j| / limit_j over time for every joint with a torque limit (top panel, the
                    five largest named), and the largest ratio over the joints (bottom panel), limit 1
  com_drift.png     the CoM's change since t = 0 per axis with the goal box at the end (top panel),
                    and for every non-root contact surface the drift max_axis |p(t) - p(0)| of each
                    of its points against the bound (one panel per surface)
Interval boundaries are drawn as thin vertical lines. Prints one line per figure with its panels.
Exit codes: 0 figures written, 2 bad or missing input files, 3 matplotlib is not available.
"""
import math
import os
import sys

from plot_common import column, draw_intervals, fail, interval_boundaries, pyplot, read_report, read_table


def main(argv):
    if len(argv) != 2:
        fail(2, "usage: plot_trajectory.py OUTPUT_DIR")
    out_dir = argv[1]
    plt = pyplot()

    report, report_path = read_report(out_dir)
    try:
        contacts = [(c["name"], bool(c["root"]), len(c["points"])) for c in report["contacts"]]
        limits = {str(k): float(v) for k, v in report["trajectory"]["torque_limits_nm"].items()}
        com_target = [float(v) for v in report["trajectory"]["com_target"]]
        drift_limit = float(report["dense_check"]["contact_drift_limit_m"])
        held_points = {str(k): [int(i) for i in v] for k, v in report["trajectory"].get("held_points", {}).items()}
        boundaries = interval_boundaries(report)
    except (KeyError, TypeError, ValueError, AttributeError) as e:
        fail(2, "%s: missing or bad field: %s" % (report_path, e))
    if len(com_target) != 3:
        fail(2, "%s: trajectory.com_target: expected 3 numbers" % report_path)

    title = "%s (%s)" % (report.get("scenario_name", os.path.basename(os.path.normpath(out_dir))),
                         report.get("status", "?"))

    # ---- torques against their limits ----
    torques_path = os.path.join(out_dir, "torques.csv")
    header, torques = read_table(torques_path)
    t = column(torques, "t", torques_path)
    ratios = {}
    for joint, limit in limits.items():
        if not limit > 0 or not math.isfinite(limit):
            fail(2, "%s: trajectory.torque_limits_nm.%s: expected a positive number" % (report_path, joint))
        ratios[joint] = [abs(v) / limit for v in column(torques, joint, torques_path)]
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ranked = sorted(ratios, key=lambda j: -max(ratios[j]))
    ax = axes[0]
    draw_intervals(ax, boundaries)
    for rank, joint in enumerate(ranked):
        if rank < 5:
            ax.plot(t, ratios[joint], linewidth=1.3, label="%s (max %.3f)" % (joint, max(ratios[joint])))
        else:
            ax.plot(t, ratios[joint], color="0.75", linewidth=0.6)
    ax.axhline(1.0, color="red", linestyle="--", linewidth=1.0, label="limit")
    ax.set_ylabel("|tau_j| / limit_j")
    ax.set_title("every joint with a torque limit (%d; grey: the others)" % len(ratios), fontsize=9)
    ax.set_ylim(bottom=0.0)
    ax.legend(loc="upper right", fontsize=7)
    ax = axes[1]
    draw_intervals(ax, boundaries)
    envelope = [max(ratios[j][i] for j in ratios) if ratios else 0.0 for i in range(len(t))]
    ax.plot(t, envelope, color="black", linewidth=1.2, label="max over joints")
    ax.axhline(1.0, color="red", linestyle="--", linewidth=1.0, label="limit")
    ax.set_ylabel("max_j |tau_j| / limit_j")
    ax.set_xlabel("t [s]")
    ax.set_ylim(bottom=0.0)
    ax.set_title("largest ratio: %.4f" % (max(envelope) if envelope else 0.0), fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    fig.suptitle("Joint torques against their limits: " + title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "torque_ratio.png"), dpi=110)
    plt.close(fig)
    print("torque_ratio.png: 2 panels (per joint, max over joints)")

    # ---- CoM and the drift of the non-root surfaces ----
    com_path = os.path.join(out_dir, "com.csv")
    _, com = read_table(com_path)
    tc = column(com, "t", com_path)
    forces_path = os.path.join(out_dir, "forces.csv")
    _, forces = read_table(forces_path)
    tf = column(forces, "t", forces_path)
    held = [(name, count) for name, root, count in contacts if not root]
    fig, axes = plt.subplots(1 + len(held), 1, figsize=(9, 3.0 * (1 + len(held))), squeeze=False, sharex=True)
    ax = axes[0, 0]
    draw_intervals(ax, boundaries)
    panels = ["CoM"]
    for i, axis in enumerate("xyz"):
        values = column(com, "com." + axis, com_path)
        if not values:
            fail(2, "%s: no rows" % com_path)
        start = values[0]
        line, = ax.plot(tc, [v - start for v in values], linewidth=1.2, label="CoM %s - CoM %s(0)" % (axis, axis))
        ax.plot([tc[-1]], [com_target[i] - start], marker="o", color=line.get_color(), linestyle="none")
    ax.set_ylabel("[m]")
    ax.set_title("CoM change since t = 0 (dots: the goal at the end)", fontsize=9)
    ax.legend(loc="lower left", fontsize=7)
    for row, (name, count) in enumerate(held, start=1):
        ax = axes[row, 0]
        draw_intervals(ax, boundaries)
        worst = 0.0
        for i in range(count):
            p = ["%s.%d.p%s" % (name, i, a) for a in "xyz"]
            cols = [column(forces, c, forces_path) for c in p]
            drift = [max(abs(cols[a][r] - cols[a][0]) for a in range(3)) for r in range(len(tf))]
            worst = max([worst] + drift)
            held = i in held_points.get(name, [])
            ax.plot(tf, [1e3 * d for d in drift], linewidth=1.0 if held else 1.6, linestyle="-" if held else "--",
                    label="point %d%s" % (i, " (held)" if held else ""))
        ax.axhline(1e3 * drift_limit, color="red", linestyle="--", linewidth=1.0, label="bound")
        ax.set_ylabel("max_axis |p - p(0)| [mm]")
        ax.set_ylim(bottom=0.0)
        ax.set_title("%s drift (max %.3g m; bound %.3g m on the held points, the others follow rigidly)"
                     % (name, worst, drift_limit), fontsize=9)
        ax.legend(loc="upper left", fontsize=7, ncol=5)
        panels.append(name + " drift")
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("Centre of mass and contact drift: " + title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "com_drift.png"), dpi=110)
    plt.close(fig)
    print("com_drift.png: %d panels (%s)" % (len(panels), ", ".join(panels)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

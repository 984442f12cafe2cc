#!/usr/bin/env python3
"""Figures of docs/results.md from the tables in docs/results/ (written by scripts/results.sh).

usage: plot_results.py RESULTS_DIR FIGURES_DIR
Writes scaling_intervals.png, scaling_points.png, frontier_mu.png, frontier_scale.png, sec2_band.png.
Each figure is written to a temporary name and renamed when complete.
"""
import csv
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["continuous-min", "continuous-critical", "sampled-x1", "sampled-x4", "hull"]
MARK = {"continuous-min": "o-", "continuous-critical": "s-", "sampled-x1": "v--", "sampled-x4": "^--", "hull": "d-."}


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def solved(row):
    return row["status"] in ("solved", "solved_to_acceptable_level")


def scaling(results, figures):
    path = os.path.join(results, "scaling", "scaling.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    counts = {}
    for r in rows:
        counts.setdefault(r["problem"], set()).add(int(r["intervals"]))
    problem = max(counts, key=lambda p: len(counts[p]))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for label in ORDER:
        pts = sorted((int(r["intervals"]), float(r["solve_time_s"]), solved(r)) for r in rows
                     if r["problem"] == problem and r["formulation"] == label)
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], MARK[label], label=label)
        bad = [p for p in pts if not p[2]]
        if bad:
            ax.plot([p[0] for p in bad], [p[1] for p in bad], "kx", ms=9)
    ax.set_xlabel("constraint intervals N")
    ax.set_ylabel("IPOPT solve time [s]")
    ax.set_title("%s: solve time vs intervals (x: not solved)" % problem, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(figures, "scaling_intervals.png"))

    freq = {}
    for r in rows:
        freq[int(r["intervals"])] = freq.get(int(r["intervals"]), 0) + 1
    n_common = max(freq, key=freq.get)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for label in ORDER:
        pts = sorted((int(r["contact_points"]), float(r["solve_time_s"])) for r in rows
                     if int(r["intervals"]) == n_common and r["formulation"] == label)
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], MARK[label], label=label)
    ax.set_xlabel("contact points k (f~ has 3k - 6 components)")
    ax.set_ylabel("IPOPT solve time [s]")
    ax.set_title("solve time vs contact points (%d intervals)" % n_common, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(figures, "scaling_points.png"))


def frontier(results, figures, parameter):
    path = os.path.join(results, "frontier", "frontier_%s.csv" % parameter)
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    problems = []
    for r in rows:
        if r["problem"] not in problems:
            problems.append(r["problem"])
    labels = [l for l in ORDER if any(r["formulation"] == l for r in rows)]
    width = 0.8 / max(len(labels), 1)
    fig, ax = plt.subplots(figsize=(8.0, 4.2))
    for i, label in enumerate(labels):
        xs, ys, hatch = [], [], []
        for j, p in enumerate(problems):
            for r in rows:
                if r["problem"] == p and r["formulation"] == label and r["found"] == "true":
                    xs.append(j + (i - (len(labels) - 1) / 2) * width)
                    ys.append(float(r["value"]))
                    hatch.append(r["densely_feasible"] != "true")
        bars = ax.bar(xs, ys, width, label=label)
        for b, h in zip(bars, hatch):
            if h:
                b.set_hatch("xx")
                b.set_edgecolor("k")
    ax.set_xticks(range(len(problems)))
    ax.set_xticklabels(problems, rotation=20, fontsize=8)
    ax.set_ylabel("smallest %s solved" % ("friction coefficient mu" if parameter == "mu" else "sole scale"))
    ax.set_title("feasibility frontier (hatched: the solution found violates the cone when checked densely)",
                 fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, os.path.join(figures, "frontier_%s.png" % parameter))


def sec2(results, figures):
    path = os.path.join(results, "sec2_two_link.txt")
    if not os.path.exists(path):
        return
    eps, rise = [], []
    for line in open(path):
        m = re.match(r"\s*eps = (\S+)\s.*rise ([+-][0-9.]+) of", line)
        if m:
            eps.append(float(m.group(1)))
            rise.append(float(m.group(2)))
    if not eps:
        return
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    xs = [e if e > 0 else 1e-10 for e in eps]
    ax.semilogx(xs, rise, "o-")
    ax.axhline(0.3, color="k", ls=":", lw=1)
    ax.set_xlabel("band eps [m] (eps = 0 drawn at 1e-10)")
    ax.set_ylabel("end-effector rise reached [m] (asked 0.3)")
    ax.set_title("Sec. II: -eps <= h <= eps held over every interval (hull)", fontsize=10)
    ax.grid(True, alpha=0.3)
    save(fig, os.path.join(figures, "sec2_band.png"))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    results, figures = sys.argv[1], sys.argv[2]
    os.makedirs(figures, exist_ok=True)
    scaling(results, figures)
    frontier(results, figures, "mu")
    frontier(results, figures, "scale")
    sec2(results, figures)


if __name__ == "__main__":
    main()

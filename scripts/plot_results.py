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


def fit_exponent(xs, ys):
    """Least-squares slope of log y against log x (the study's fitPowerLaw)."""
    import math
    lx = [math.log(x) for x in xs]
    ly = [math.log(max(y, 1e-9)) for y in ys]
    n = len(lx)
    mx, my = sum(lx) / n, sum(ly) / n
    sxx = sum((a - mx) ** 2 for a in lx)
    if sxx == 0:
        return None, None
    p = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx
    return p, my - p * mx


def scaling_panel(rows, key, select, xlabel, title, path):
    import math
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2))
    for ax, (col, ylabel) in zip(axes, (("solve_time_s", "IPOPT solve time [s]"),
                                        ("time_per_iteration_s", "time per iteration [s]"))):
        for label in ORDER:
            pts = sorted((int(r[key]), float(r[col]), solved(r)) for r in rows if select(r) and r["formulation"] == label)
            if not pts:
                continue
            ok = [p for p in pts if p[2]]
            line, = ax.loglog([p[0] for p in pts], [max(p[1], 1e-6) for p in pts], MARK[label], label=label)
            bad = [p for p in pts if not p[2]]
            if bad:
                ax.loglog([p[0] for p in bad], [max(p[1], 1e-6) for p in bad], "kx", ms=9)
            if len(set(p[0] for p in ok)) >= 2:
                e, c = fit_exponent([p[0] for p in ok], [p[1] for p in ok])
                line.set_label("%s (p = %.2f)" % (label, e))
        ref = sorted(set(int(r[key]) for r in rows if select(r)))
        if len(ref) >= 2:
            ys = [float(r[col]) for r in rows if select(r) and int(r[key]) == ref[0]]
            y0 = min(ys) if ys else 1e-3
            ax.loglog(ref, [max(y0, 1e-6) * x / ref[0] for x in ref], "k:", lw=1, label="linear reference")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title + " (log-log; x: not solved; p: fitted exponent of solved runs)", fontsize=10)
    save(fig, path)


def scaling(results, figures):
    path = os.path.join(results, "scaling", "scaling.csv")
    if not os.path.exists(path):
        return
    rows = read_csv(path)
    counts = {}
    for r in rows:
        counts.setdefault(r["problem"], set()).add(int(r["intervals"]))
    problem = max(counts, key=lambda p: len(counts[p]))
    scaling_panel(rows, "intervals", lambda r: r["problem"] == problem, "constraint intervals N",
                  "%s: time vs intervals" % problem, os.path.join(figures, "scaling_intervals.png"))
    at = {}
    for r in rows:
        at.setdefault(int(r["intervals"]), set()).add(r["problem"])
    n_common = max(at, key=lambda n: len(at[n]))
    scaling_panel(rows, "contact_points", lambda r: int(r["intervals"]) == n_common,
                  "contact points k (f~ has 3k - 6 components)", "time vs contact points (%d intervals)" % n_common,
                  os.path.join(figures, "scaling_points.png"))


def frontier(results, figures, parameter):
    path = os.path.join(results, "frontier_%s" % parameter, "frontier_%s.csv" % parameter)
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
    if parameter == "mu":
        ax.set_yscale("log")
    ax.set_ylabel("smallest %s solved" % ("friction coefficient mu" if parameter == "mu" else "sole scale"))
    missing = ["%s/%s" % (p, l) for p in problems for l in labels
               if not any(r["problem"] == p and r["formulation"] == l and r["found"] == "true" for r in rows)]
    ax.set_title("feasibility frontier (hatched: violates the cone when checked densely; no bar: none solved)",
                 fontsize=9)
    if missing:
        import textwrap
        fig.text(0.01, -0.08, textwrap.fill("none solved: " + ", ".join(missing), 150), fontsize=7, va="top")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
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

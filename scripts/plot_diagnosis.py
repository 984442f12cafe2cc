#!/usr/bin/python3
"""Figure of a `contacto diagnose` output directory: the friction the motion needs at each instant.

Usage: /usr/bin/python3 scripts/plot_diagnosis.py OUTPUT_DIR

Reads OUTPUT_DIR/diagnosis.json (scenario_mu, max_instant_mu, worst_instants) and
OUTPUT_DIR/diagnosis.csv (t, mu_star, mu_lower, status: 0 bounded, 1 no forces at all, 2 not
converged; refined: 1 for a refined local maximum) and writes
  friction_needed.png   mu*(t), the smallest friction coefficient for which contact forces balancing
                        the motion exist at t, against the scenario's mu (dashed); instants where no
                        forces exist at all are marked at the top.
Exit codes: 0 figure written, 2 bad or missing input files, 3 matplotlib is not available.
"""
import csv
import json
import math
import os
import sys


def fail(code, message):
    sys.stderr.write("plot_diagnosis.py: " + message + "\n")
    sys.exit(code)


def main():
    if len(sys.argv) != 2:
        fail(2, "usage: plot_diagnosis.py OUTPUT_DIR")
    folder = sys.argv[1]
    try:
        with open(os.path.join(folder, "diagnosis.json")) as f:
            report = json.load(f)
        with open(os.path.join(folder, "diagnosis.csv"), newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, ValueError) as e:
        fail(2, "cannot read the diagnosis files: %s" % e)
    if len(rows) < 2 or rows[0][:5] != ["t", "mu_star", "mu_lower", "status", "refined"]:
        fail(2, "diagnosis.csv: unexpected header")
    try:
        data = [[float(x) for x in r] for r in rows[1:]]
        mu = float(report["scenario_mu"])
    except (ValueError, KeyError, TypeError) as e:
        fail(2, "malformed diagnosis files: %s" % e)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.stdout.write("matplotlib: %s\n" % e)
        sys.exit(3)

    t = [r[0] for r in data if r[3] != 1 and r[4] == 0]
    m = [r[1] for r in data if r[3] != 1 and r[4] == 0]
    tr = [r[0] for r in data if r[3] != 1 and r[4] == 1]
    mr = [r[1] for r in data if r[3] != 1 and r[4] == 1]
    none = [r[0] for r in data if r[3] == 1]
    finite = [x for x in m + mr if math.isfinite(x)]
    top = max([mu] + finite) * 1.15 if finite else mu * 1.5
    fig, ax = plt.subplots(figsize=(9, 4.2))
    ax.plot(t, m, lw=1.2, color="tab:blue", label="mu*(t): friction needed at each instant")
    if tr:
        ax.plot(tr, mr, "o", ms=3, color="tab:blue", label="refined local maxima")
    ax.axhline(mu, ls="--", color="tab:red", label="scenario mu = %.3g" % mu)
    if none:
        ax.plot(none, [top * 0.98] * len(none), "|", ms=10, color="black",
                label="no contact forces at all (%d instants)" % len(none))
    ax.set_ylim(0, top)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("friction coefficient")
    verdict = "every instant feasible" if report.get("per_instant_feasible") else "motion infeasible"
    ax.set_title("%s: %s (max mu* = %s)" % (report.get("scenario_name", ""), verdict,
                                              "inf" if report.get("max_instant_mu") is None
                                              else "%.4g" % report["max_instant_mu"]))
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "friction_needed.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())

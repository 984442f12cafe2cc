#!/usr/bin/env python3
"""Assembles docs/results.md from the study outputs in docs/results/ (scripts/results.sh).

usage: make_results_md.py RESULTS_DIR OUTPUT_MD
The claims paragraph is computed from the tables, so a regenerated report cannot keep a claim the
new numbers no longer support. Written to a temporary file and renamed.
"""
import csv
import json
import os
import platform
import subprocess
import sys
import time

TOL = 1e-6  # N, dense feasibility tolerance (study::kFeasibilityTolerance)


def read(path):
    with open(path) as f:
        return f.read()


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def git_commit(root):
    try:
        return subprocess.check_output(["git", "-C", root, "rev-parse", "--short", "HEAD"], text=True).strip()
    except Exception:
        return "unknown"


def frontier_claims(rows, parameter):
    out = []
    by = {}
    for r in rows:
        by.setdefault(r["problem"], {})[r["formulation"]] = r
    for problem, f in by.items():
        cm, hull = f.get("continuous-min"), f.get("hull")
        if cm and hull and cm["found"] == "true" and hull["found"] == "true":
            c, h = float(cm["value"]), float(hull["value"])
            out.append("- %s: hull needs %s >= %.4g, continuous-min %.4g (%s)." % (
                problem, parameter, h, c, "hull more conservative or equal" if h >= c - 1e-12 else
                "**hull less demanding: the claim does not hold here**"))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    res, out_md = sys.argv[1], sys.argv[2]
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
    L = []
    L.append("# Results: continuous vs. sampled vs. convex-hull constraints\n")
    L.append("Regenerate everything on this page (tables, figures, raw data in `docs/results/`) with\n\n"
             "    ./scripts/results.sh            # QUICK=1 ./scripts/results.sh for coarse tolerances\n")
    L.append("Generated %s from commit %s on %s (%s, 2 cores shared with other jobs: timings are noisy, "
             "the minimum of the repeats is kept in the scaling study).\n" % (
                 time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), git_commit(root), platform.node(),
                 platform.machine()))
    L.append("Dense checks evaluate the exact functions (no Taylor series) at 1 kHz plus every interval's "
             "critical points; a solution is *densely feasible* when every cone margin "
             "mu f_n - |f_t| and normal force is >= -%g N.\n" % TOL)

    # ---- Sec. II
    L.append("## 1. Sec. II: equality constraints and polynomial parametrizations\n")
    L.append("Planar arm, two unit links, absolute angles; the end effector must stay on x = 1, "
             "h = cos q1 + cos q2 - 1 = 0, while it is asked to rise by 0.3 m in 1 s from q1 = -0.5 "
             "(cubic B-splines on 5 intervals, Taylor order 5, `examples/sec2_two_link`, "
             "`include/contacto/study/two_link_arm.hpp`). Output of the example program:\n")
    sec2 = os.path.join(res, "sec2_two_link.txt")
    if os.path.exists(sec2):
        L.append("```\n" + read(sec2).rstrip() + "\n```\n")
    L.append("![Sec. II band sweep](figures/sec2_band.png)\n")

    # ---- comparison
    L.append("## 2. One problem, every formulation (`contacto compare`)\n")
    L.append("sampled-x1 has one sample per interval (as many constraints as continuous-min), sampled-x4 "
             "four. For the sampled runs the last-but-one column is the worst violation between the "
             "samples found by the dense check.\n")
    cdir = os.path.join(res, "compare")
    claims_cont, worst_sampled = [], []
    if os.path.isdir(cdir):
        for s in sorted(os.listdir(cdir)):
            md = os.path.join(cdir, s, "compare.md")
            if os.path.exists(md):
                L.append(read(md))
            js = os.path.join(cdir, s, "compare.json")
            if os.path.exists(js):
                j = json.load(open(js))
                for r in j["rows"]:
                    if r["formulation"].startswith("continuous") and r["status"].startswith("solved"):
                        m = r["dense"]["min_cone_margin"]
                        claims_cont.append((s, r["formulation"], m))
                    if r["formulation"].startswith("sampled") and r["violation_between_samples"]:
                        worst_sampled.append((s, r["formulation"], r["violation_between_samples"]))

    # ---- frontiers
    L.append("## 3. Feasibility frontiers (`contacto frontier`)\n")
    L.append("Bisection on the friction coefficient mu (every surface), then on the scale of every sole "
             "about its centroid; each step is a fresh solve, the table gives the smallest value IPOPT "
             "solved and whether that solution holds densely.\n")
    fr = {}
    for par in ("mu", "scale"):
        md = os.path.join(res, "frontier", "frontier_%s.md" % par)
        if os.path.exists(md):
            L.append("### %s\n" % ("friction coefficient mu" if par == "mu" else "sole scale"))
            L.append(read(md))
            L.append("![frontier %s](figures/frontier_%s.png)\n" % (par, par))
            fr[par] = read_csv(os.path.join(res, "frontier", "frontier_%s.csv" % par))

    # ---- scaling
    L.append("## 4. Scaling (`contacto scaling`)\n")
    L.append("Intervals: the motion is refitted on 5 uniform quintic spans and the force spline has 5 "
             "cubic spans, each span cut into N/5 intervals, so the number of variables stays fixed and "
             "only the constraints grow. Contact points: HRP-2 single support (4 points, its own motion), "
             "double support (8) and double support with the right hand on a table (12, "
             "`data/study/hrp2_double_support_hand.yaml`; the hand surface is a documented "
             "simplification: a 6 cm square patch under RARM_LINK6, held fixed by the motion generator).\n")
    md = os.path.join(res, "scaling", "scaling.md")
    if os.path.exists(md):
        L.append(read(md))
    L.append("![scaling vs intervals](figures/scaling_intervals.png)\n")
    L.append("![scaling vs points](figures/scaling_points.png)\n")

    # ---- claims
    L.append("## 5. What the numbers say\n")
    if claims_cont:
        worst = min(claims_cont, key=lambda c: c[2])
        L.append("- Continuous formulations, solved runs of section 2: worst dense cone margin %.3e N "
                 "(%s, %s): %s.\n" % (worst[2], worst[0], worst[1],
                                     "holds densely (>= -1e-6 N)" if worst[2] >= -TOL else
                                     "**violated densely**"))
    if worst_sampled:
        w = max(worst_sampled, key=lambda c: c[2])
        L.append("- Sampled formulations at the scenario's own mu: worst violation between samples %.3e N "
                 "(%s, %s).\n" % (w[2], w[0], w[1]))
    else:
        L.append("- Sampled formulations at the scenarios' own mu: no violation between samples was found.\n")
    for par in ("mu", "scale"):
        if par in fr:
            L.extend(x + "\n" for x in frontier_claims(fr[par], par))
            viol = [r for r in fr[par] if r["formulation"].startswith("sampled") and r["found"] == "true"
                    and r["densely_feasible"] != "true"]
            if viol:
                L.append("- At its smallest %s the sampled formulation returns forces that violate the cone "
                         "between samples on: %s.\n" % (par, ", ".join(
                             "%s (%s, margin %.3g N)" % (r["problem"], r["formulation"], float(r["min_cone_margin"]))
                             for r in viol)))
            else:
                L.append("- At its smallest %s the sampled formulation never returned forces violating the "
                         "cone densely on these motions.\n" % par)
    text = "\n".join(L)
    tmp = out_md + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out_md)


if __name__ == "__main__":
    main()

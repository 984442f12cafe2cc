#!/usr/bin/env python3
"""Assembles docs/results.md from the study outputs in docs/results/ (scripts/results.sh).

usage: make_results_md.py RESULTS_DIR OUTPUT_MD
Every finding is computed from the tables, so a regenerated report cannot keep a claim the new
numbers no longer support. Written to a temporary file and renamed.
"""
import csv
import json
import os
import platform
import subprocess
import sys
import time

TOL = 1e-6  # N, dense feasibility tolerance (study::kFeasibilityTolerance)
ORDER = ["continuous-min", "continuous-critical", "sampled-x1", "sampled-x4", "hull"]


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


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def solved(status):
    return status in ("solved", "solved_to_acceptable_level")


def g(v, fmt="%.4g"):
    return fmt % float(v)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    res, out_md = sys.argv[1], sys.argv[2]
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
    run = {}
    if os.path.exists(os.path.join(res, "run.json")):
        run = json.load(open(os.path.join(res, "run.json")))
    rel = float(run.get("relative_tolerance", 0.05))

    # ---- load everything
    compare = {}
    cdir = os.path.join(res, "compare")
    if os.path.isdir(cdir):
        for s in sorted(os.listdir(cdir)):
            js = os.path.join(cdir, s, "compare.json")
            if os.path.exists(js):
                compare[s] = json.load(open(js))
    frontier, steps = {}, {}
    for par in ("mu", "scale"):
        p = os.path.join(res, "frontier_%s" % par, "frontier_%s.json" % par)
        if os.path.exists(p):
            frontier[par] = json.load(open(p))["rows"]
    scaling = None
    if os.path.exists(os.path.join(res, "scaling", "scaling.json")):
        scaling = json.load(open(os.path.join(res, "scaling", "scaling.json")))

    # ---- findings
    F = []
    # (1) continuous formulations: every solved solve we have (compare rows, every bisection step)
    cont = []  # (where, margin, normal)
    for s, c in compare.items():
        for r in c["rows"]:
            if r["formulation"].startswith("continuous") and solved(r["status"]):
                cont.append(("%s, %s, compare (mu %s)" % (s, r["formulation"], g(c["mu"])),
                             r["dense"]["min_cone_margin"], r["dense"]["min_normal_force"]))
    for par, rows in frontier.items():
        for r in rows:
            if r["formulation"].startswith("continuous"):
                for st in r["steps"]:
                    if solved(st["status"]):
                        cont.append(("%s, %s, %s = %s" % (r["problem"], r["formulation"], par, g(st["value"])),
                                     st["min_cone_margin"], st["min_normal_force"]))
    bad = [c for c in cont if min(c[1], c[2]) < -TOL]
    if cont:
        if bad:
            worst = min(bad, key=lambda c: min(c[1], c[2]))
            F.append("**Continuous formulations are NOT always densely feasible where IPOPT reports solved**: "
                     "%d of %d solved continuous solves violate the exact cone or normal force by more than "
                     "1e-6 N when checked densely; worst %s N (%s). All violations: %s." % (
                         len(bad), len(cont), g(min(worst[1], worst[2]), "%.3g"), worst[0],
                         "; ".join("%s: %s N" % (c[0], g(min(c[1], c[2]), "%.3g")) for c in bad)))
        else:
            F.append("Continuous formulations hold densely wherever IPOPT reports solved: %d solved "
                     "continuous solves (compare and every bisection step), worst dense margin %s N." % (
                         len(cont), g(min(min(c[1], c[2]) for c in cont), "%.3g")))
    # (2) sampled at its smallest parameter
    for par, rows in frontier.items():
        viol, ok = [], []
        for r in rows:
            if r["formulation"].startswith("sampled") and r["found"]:
                m = min(r["min_cone_margin"], r["min_normal_force"])
                (viol if m < -TOL else ok).append("%s %s (%s = %s, %s N)" % (
                    r["problem"], r["formulation"], par, g(r["value"]), g(m, "%.3g")))
        if viol:
            F.append("Sampled constraints at their smallest %s violate the cone between the samples on %d of "
                     "%d motion/formulation pairs: %s.%s" % (
                         par, len(viol), len(viol) + len(ok), "; ".join(viol),
                         (" They hold densely on: %s." % "; ".join(ok)) if ok else ""))
        elif ok:
            F.append("**Sampled constraints at their smallest %s do NOT violate the cone between samples on "
                     "any motion**: %s." % (par, "; ".join(ok)))
    # (3) hull vs continuous-min
    for par, rows in frontier.items():
        by = {}
        for r in rows:
            by.setdefault(r["problem"], {})[r["formulation"]] = r
        holds, fails, undecided = [], [], []
        for problem, f in by.items():
            cm, hull = f.get("continuous-min"), f.get("hull")
            if not cm or not hull:
                continue
            if not cm["found"] or not hull["found"]:
                undecided.append("%s (%s)" % (problem, ", ".join(
                    "%s found nothing: %s at %s" % (x["formulation"], x["status"], g(x["steps"][0]["value"]))
                    for x in (cm, hull) if not x["found"])))
                continue
            c, h = cm["value"], hull["value"]
            both_at_lower = cm["infeasible_below"] is None and hull["infeasible_below"] is None
            text = "%s (hull %s, continuous-min %s%s)" % (problem, g(h), g(c),
                                                         ", both at the bracket's lower end" if both_at_lower else "")
            if h >= c * (1 - rel):
                holds.append(text)
            else:
                # What continuous-min did where the hull solved and it did not.
                between = ["%s at %s" % (st["status"], g(st["value"])) for st in cm["steps"]
                           if h * (1 - 1e-12) <= st["value"] < c and not solved(st["status"])]
                fails.append("%s; continuous-min between the two: %s; hull's solution there %s" % (
                    text[:-1] + ")", ", ".join(between) if between else "no solve tried",
                    "densely feasible (margin %s N)" % g(hull["min_cone_margin"], "%.3g") if hull["densely_feasible"]
                    else "NOT densely feasible (margin %s N)" % g(min(hull["min_cone_margin"],
                                                                      hull["min_normal_force"]), "%.3g")))
        if holds:
            F.append("Hull at least as demanding as continuous-min in %s (to the bisection's %g %%): %s." % (
                par, 100 * rel, "; ".join(holds)))
        if fails:
            F.append("**Hull LESS demanding than continuous-min in %s, contrary to the paper's claim,** on: %s. "
                     "An iteration_limit / time_limit there means IPOPT did not converge with continuous-min near "
                     "its frontier (docs/forces.md, known problems), not that the problem is infeasible; every "
                     "solve is in `docs/results/frontier_%s/frontier_%s_steps.csv`." % (par, " | ".join(fails), par, par))
        if undecided:
            F.append("No %s frontier to compare (a formulation solved at no value tried) on: %s." % (
                par, "; ".join(undecided)))
    # (4) hull densely feasible at its frontier
    for par, rows in frontier.items():
        hv = ["%s (%s = %s, %s N)" % (r["problem"], par, g(r["value"]), g(min(r["min_cone_margin"],
                                                                             r["min_normal_force"]), "%.3g"))
              for r in rows if r["formulation"] == "hull" and r["found"] and not r["densely_feasible"]]
        if hv:
            F.append("The hull's own solution at its smallest %s is not densely feasible on: %s (the hull "
                     "bounds the Taylor model, not the exact function: the truncation error shows)." % (
                         par, "; ".join(hv)))
    # (5) convergence at the scenarios' own parameters
    fails = {}
    for s, c in compare.items():
        for r in c["rows"]:
            if not solved(r["status"]):
                fails.setdefault(r["formulation"], []).append("%s: %s after %d it" % (s, r["status"], r["iterations"]))
    for label in ORDER:
        if label in fails:
            F.append("**%s does not converge** at the scenario's own mu on %s." % (label, "; ".join(fails[label])))
    # (6) non-monotone
    for par, rows in frontier.items():
        nm = ["%s %s" % (r["problem"], r["formulation"]) for r in rows if r.get("non_monotone")]
        if nm:
            F.append("Solver success is not monotone in %s (not solved at a larger value, solved at a smaller "
                     "one) for: %s." % (par, "; ".join(nm)))
    # (7) scaling exponents
    if scaling:
        for key, what in (("fit_vs_intervals", "intervals"), ("fit_vs_contact_points", "contact points")):
            fits = scaling[key]["fits"]
            if fits:
                parts = ["%s %.2f (per iteration %.2f)" % (l, fits[l]["exponent"], fits[l]["exponent_time_per_iteration"])
                         for l in ORDER if l in fits]
                lin = [l for l in ORDER if l in fits and abs(fits[l]["exponent"] - 1.0) <= 0.25]
                F.append("Solve time against %s, fitted exponent p of time ~ n^p (solved runs): %s; "
                         "roughly linear (|p - 1| <= 0.25): %s." % (
                             what, "; ".join(parts), ", ".join(lin) if lin else "none"))

    # ---- the page
    L = []
    L.append("# Results: continuous vs. sampled vs. convex-hull constraints\n")
    L.append("Regenerate everything on this page (tables, figures, raw tables in `docs/results/`) with one "
             "command:\n\n    ./scripts/results.sh            # QUICK=1 ./scripts/results.sh: coarse, ~10 min\n")
    stage = run.get("stage_time_s", {})
    L.append("Generated %s from commit %s (%s run). Machine: %s, %s cores **shared with other jobs** "
             "(another engineer was compiling during the run), so timings are noisy. Every solve is bounded: "
             "at most %s IPOPT iterations and %s s (CPU and wall clock); a solve reaching either is *not "
             "solved*, with its status (iteration_limit / time_limit). `contacto compare` keeps the "
             "scenarios' own cap (500 iterations). IPOPT runs with MUMPS and `mumps_mem_percent=10` "
             "(same iterates as the default, half the time on these problems). Run time per stage [s]: %s "
             "(total %s s).\n" % (
                 time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), run.get("commit") or git_commit(root),
                 run.get("mode", "?"),
                 cpu_model(), run.get("cores", os.cpu_count()), run.get("max_iterations", "?"),
                 run.get("time_limit_s", "?"), ", ".join("%s %s" % kv for kv in stage.items()) or "?",
                 sum(stage.values()) if stage else "?"))
    strategies = sorted(set(c.get("strategy", "?") for c in compare.values()))
    margins = sorted(set(c.get("constraint_margin_N", "?") for c in compare.values()), key=str)
    if compare:
        L.append("Forces-layer settings of the shipped scenarios (docs/forces.md): continuous formulations use "
                 "the **%s** strategy; every formulation asks mu f_n - |f_t| >= delta with the safety margin "
                 "**delta = %s N**. The frontier and scaling studies use the same settings.\n" % (
                     ", ".join(strategies), ", ".join(str(m) for m in margins)))
    L.append("Dense checks evaluate the exact functions (no Taylor series) at 1 kHz plus every interval's "
             "critical points; a solution is *densely feasible* when every cone margin mu f_n - |f_t| and "
             "every normal force is >= -%g N.\n" % TOL)
    # ---- addendum: continuous-min mu frontier with a 3000-iteration cap (full mode)
    addendum = []
    rerun = os.path.join(res, "frontier_rerun", "frontier_mu.json")
    if os.path.exists(rerun):
        addendum.append("## Addendum: continuous-min mu frontier with a 3000-iteration cap\n")
        addendum.append("Near its frontier the exchange loop of continuous-min (docs/forces.md) needs more IPOPT "
                        "iterations than the common cap above; the same bisection for continuous-min alone with "
                        "3000 iterations and 150 s per solve (`scripts/results.sh`, full mode; every step in "
                        "`docs/results/frontier_rerun/frontier_mu_steps.csv`):\n")
        addendum.append(read(os.path.join(res, "frontier_rerun", "frontier_mu.md")))
        hull = {r["problem"]: r for r in frontier.get("mu", []) if r["formulation"] == "hull"}
        verdicts = []
        for r in json.load(open(rerun))["rows"]:
            h = hull.get(r["problem"])
            if not h or not r.get("found") or not h.get("found"):
                continue
            cm, hv = float(r["value"]), float(h["value"])
            verdict = ("holds" if hv >= cm else
                       "holds within the bisection's %g %%" % (100 * rel) if hv >= cm / (1 + rel) else "FAILS")
            line = ("%s: continuous-min %.4g (densely feasible: %s), hull %.4g (densely feasible: %s, margin "
                    "%.3g N): hull >= continuous-min %s" % (
                        r["problem"], cm, "yes" if r.get("densely_feasible") else "no", hv,
                        "yes" if h.get("densely_feasible") else "no", float(h.get("min_cone_margin", "nan")),
                        verdict))
            addendum.append("- " + line + ".")
            verdicts.append(line)
        addendum.append("")
        if verdicts:
            F.append("**With a 3000-iteration cap for continuous-min** (Addendum), hull vs continuous-min in mu: " +
                     "; ".join(verdicts) + ". Where the hull accepts a smaller mu than continuous-min, check its "
                     "dense feasibility: the hull bounds the Taylor model, not the exact cone.")
    L.append("## Findings\n")
    L.extend("- %s" % f for f in F)
    L.append("")

    L.append("## 1. Sec. II: equality constraints and polynomial parametrizations\n")
    L.append("Planar arm, two unit links, absolute angles; the end effector must stay on x = 1, "
             "h = cos q1 + cos q2 - 1 = 0, while it is asked to rise by 0.3 m in 1 s from q1 = -0.5 "
             "(cubic B-splines on 5 intervals, Taylor order 5, `examples/sec2_two_link`, "
             "`include/contacto/study/two_link_arm.hpp`). Output of the example program:\n")
    sec2 = os.path.join(res, "sec2_two_link.txt")
    if os.path.exists(sec2):
        L.append("```\n" + read(sec2).rstrip() + "\n```\n")
    L.append("![Sec. II band sweep](figures/sec2_band.png)\n")

    L.append("## 2. One problem, every formulation (`contacto compare`)\n")
    L.append("Each shipped scenario at its own mu. sampled-x1 has one sample per interval (as many "
             "constraints as continuous-min), sampled-x4 four. For the sampled runs the last-but-one "
             "column is the worst violation between the samples found by the dense check.\n")
    for s in compare:
        L.append(read(os.path.join(cdir, s, "compare.md")))

    L.append("## 3. Feasibility frontiers (`contacto frontier`)\n")
    L.append("Geometric bisection (relative tolerance %g) on the friction coefficient mu of every surface in "
             "[0.0005, 0.7] (0.7 is the scenarios' mu), then on the scale of every sole about its centroid in "
             "[0.02, 1]. Each step is a fresh bounded solve; the table gives the smallest value IPOPT solved, "
             "whether that solution holds densely, and its dense minima. If the upper end is not solved, two "
             "values halfway down are tried before reporting *none*; *non-monotone* marks a formulation "
             "that failed above the value it finally solved. Every solve is listed in "
             "`docs/results/frontier_<parameter>/frontier_<parameter>_steps.csv`.\n" % rel)
    for par in ("mu", "scale"):
        md = os.path.join(res, "frontier_%s" % par, "frontier_%s.md" % par)
        if os.path.exists(md):
            L.append("### %s\n" % ("Friction coefficient mu" if par == "mu" else "Sole scale"))
            L.append(read(md))
            L.append("![frontier %s](figures/frontier_%s.png)\n" % (par, par))

    L.append("## 4. Scaling (`contacto scaling`)\n")
    L.append("Intervals: `hrp2_double_support` refitted on 5 uniform quintic spans with a force spline of 5 "
             "cubic spans, each span cut into N/5 intervals (N = 5, 10, 20, 40, 80), so the variables stay "
             "fixed and only the constraints grow. Contact points: HRP-2 single support (4 points, its own "
             "motion), double support (8) and double support with the right hand on a table (12, "
             "`data/study/hrp2_double_support_hand.yaml`; a 6 cm square hand patch under RARM_LINK6 held "
             "fixed by the motion generator), all at 20 intervals. Times are IPOPT wall times, the minimum "
             "of %s repeat(s); these problems converge in a handful of iterations, so the times are small "
             "and noisy, and the time per iteration is given too. The exponent is the slope of a "
             "least-squares fit of log time against log size (1 = linear).\n" % run.get("repeats", "?"))
    if scaling:
        n_at = scaling["fit_vs_contact_points"].get("intervals")
        sizes = sorted(set((p["contact_points"], p["variables"], p["problem"]) for p in scaling["points"]
                           if p["intervals"] == n_at))
        if sizes:
            L.append("Against contact points the x axis hides two other changes: the variables grow with the 3k - 6 "
                     "components of f~ (%s), and the three problems are different motions needing different "
                     "iteration counts; the exponent of the time per iteration is the fairer measure there.\n" % (
                         ", ".join("k = %d: %d variables (%s)" % sz for sz in sizes)))
    md = os.path.join(res, "scaling", "scaling.md")
    if os.path.exists(md):
        L.append(read(md))
    L.append("![scaling vs intervals](figures/scaling_intervals.png)\n")
    L.append("![scaling vs points](figures/scaling_points.png)\n")
    L.extend(addendum)
    text = "\n".join(L)
    tmp = out_md + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out_md)


if __name__ == "__main__":
    main()

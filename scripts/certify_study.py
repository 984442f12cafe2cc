#!/usr/bin/env python3
"""The certificate's evidence (issue 15, docs/certificate.md), for scripts/results.sh.

  certify_study.py CLI EXAMPLES_DIR OUT_DIR [FRONTIER_CSV]

For every shipped scenario: solve it (contacto solve --out OUT/<name>/solve), certify it with
K = 3, 5, 7 and, at K = 5, with every interval cut into 2 and 4 pieces first (tightness against
the piece length), with bisection only where a bound is below 0 (the default) and with
--tightness 0.9 (bisect until every proven bound reaches 0.9 x its smallest sample, depth 6).
At continuous-min's smallest solved mu of the frontier study (FRONTIER_CSV), every scenario is
solved again with constraint margins 1e-3 (the default), 3e-4, 1e-4 and 0 and certified: does
the certificate hold at the frontier, and which margin does it need? Writes OUT/summary.json.
Output goes only under OUT: a new or empty folder, or one this script wrote before (marker
.certify-study); the solve folders inside are contacto's own (it replaces only what it wrote).
"""
import csv
import datetime
import json
import os
import re
import subprocess
import sys
import time

MARKER = ".certify-study"


def run(cmd):
    t = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr, time.time() - t


def certify(cli, solve_dir, json_path, extra):
    t = time.time()
    p = subprocess.run([cli, "certify", solve_dir, "--json", "-"] + extra, capture_output=True, text=True)
    secs = time.time() - t
    code = p.returncode
    if code not in (0, 6):
        text = (p.stdout + p.stderr).strip()
        return {"error": text.splitlines()[-1] if text else "exit %d" % code}
    c = json.loads(p.stdout)
    with open(json_path, "w") as f:  # this script's own folder
        json.dump(c, f, indent=1)
    c.pop("per_interval", None)
    c["exit_code"] = code
    c["wall_s"] = secs
    return c


def scenario_with_margin(src, dst, margin, mu):
    """A copy of a shipped scenario with absolute paths, constraints.margin and contacts.mu set."""
    text = open(src).read()
    base = os.path.dirname(os.path.abspath(src))
    text = re.sub(r"(\s)(\.\./[^\s,\]]+)", lambda m: m.group(1) + os.path.normpath(os.path.join(base, m.group(2))), text)
    text = re.sub(r"^(\s*mu:\s*)[0-9.eE+-]+", lambda m: m.group(1) + repr(mu), text, count=1, flags=re.M)
    if re.search(r"^constraints:\s*$", text, flags=re.M):
        text = re.sub(r"^constraints:\s*$", "constraints:\n  margin: %r" % margin, text, count=1, flags=re.M)
    else:
        text += "\nconstraints:\n  margin: %r\n" % margin
    with open(dst, "w") as f:
        f.write(text)


def main():
    cli, examples, out = sys.argv[1], sys.argv[2], sys.argv[3]
    frontier_csv = sys.argv[4] if len(sys.argv) > 4 else None
    marker = os.path.join(out, MARKER)
    if os.path.isdir(out) and os.listdir(out) and not os.path.isfile(marker):
        sys.exit("certify_study.py: %s exists, is not empty and was not written by this script; "
                 "delete it yourself" % out)
    os.makedirs(out, exist_ok=True)
    with open(marker, "w") as f:
        f.write("written by scripts/certify_study.py\n")
    with open(os.path.join(out, ".gitignore"), "w") as f:  # the solve folders (~200 MB) stay local
        f.write("solve/\n")
    names = ["hrp2_double_support", "hrp2_single_support", "hrp2_sway", "jvrc1_double_support",
             "jvrc1_single_support", "jvrc1_sway"]
    root = os.path.dirname(os.path.abspath(__file__))
    commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    summary = {"commit": commit or "unknown", "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
               "scenarios": [], "frontier": []}
    # CERTIFY_STUDY_ONLY=trajectory: only the trajectory runs, merged into an existing summary.json.
    only_trajectory = os.environ.get("CERTIFY_STUDY_ONLY") == "trajectory"
    summary_path = os.path.join(out, "summary.json")
    if only_trajectory and os.path.exists(summary_path):
        with open(summary_path) as f:
            kept = json.load(f)
        kept["trajectory_commit"], kept["trajectory_date"] = summary["commit"], summary["date"]
        summary = kept
    for name in ([] if only_trajectory else names):
        d = os.path.join(out, name)
        os.makedirs(d, exist_ok=True)
        solve_dir = os.path.join(d, "solve")
        code, text, secs = run([cli, "solve", os.path.join(examples, name + ".yaml"), "--out", solve_dir, "--quiet",
                                "--no-figures"])
        entry = {"name": name, "solve_exit_code": code, "solve_wall_s": secs, "certificates": {}}
        if code == 0:
            with open(os.path.join(solve_dir, "report.json")) as f:
                rep = json.load(f)
            entry["dense_min_cone_margin"] = rep["dense_check"]["min_cone_margin"]
            entry["dense_min_normal_force"] = rep["dense_check"]["min_normal_force"]
            entry["intervals"] = rep["intervals"]
            entry["taylor_order"] = rep["taylor_order"]
            for k in (3, 5, 7):
                entry["certificates"]["K%d" % k] = certify(cli, solve_dir, os.path.join(d, "certificate_K%d.json" % k),
                                                           ["--order", str(k)])
            for split in (2, 4):
                entry["certificates"]["K5_split%d" % split] = certify(
                    cli, solve_dir, os.path.join(d, "certificate_K5_split%d.json" % split), ["--order", "5", "--split", str(split)])
            entry["certificates"]["K5_depth0"] = certify(cli, solve_dir, os.path.join(d, "certificate_K5_depth0.json"),
                                                         ["--order", "5", "--max-depth", "0"])
            for k in (5, 7):
                entry["certificates"]["K%d_tight" % k] = certify(
                    cli, solve_dir, os.path.join(d, "certificate_K%d_tightness0.9.json" % k),
                    ["--order", str(k), "--tightness", "0.9"])
        summary["scenarios"].append(entry)
        print("certify study: %s done" % name, flush=True)

    # motion.optimized scenarios: the contact certificate and the trajectory families (joint
    # position / velocity / torque limits, contact drift), K = 5 and 7.
    summary["trajectory"] = []
    for name in ["hrp2_squat_trajopt"]:
        d = os.path.join(out, name)
        os.makedirs(d, exist_ok=True)
        solve_dir = os.path.join(d, "solve")
        code, text, secs = run([cli, "solve", os.path.join(examples, name + ".yaml"), "--out", solve_dir, "--quiet",
                                "--no-figures"])
        entry = {"name": name, "solve_exit_code": code, "solve_wall_s": secs, "certificates": {}}
        if os.path.exists(os.path.join(solve_dir, "report.json")):
            with open(os.path.join(solve_dir, "report.json")) as f:
                rep = json.load(f)
            dc = rep["dense_check"]
            entry["dense"] = {k: dc.get(k) for k in ("min_cone_margin", "max_joint_limit_violation", "max_velocity_limit_ratio",
                                                      "max_torque_limit_ratio", "max_contact_drift_m", "contact_drift_limit_m")}
            entry["intervals"] = rep["intervals"]
            for k in (5, 7):
                c = certify(cli, solve_dir, os.path.join(d, "certificate_K%d.json" % k), ["--order", str(k)])
                for fam in c.get("trajectory", {}).get("families", []):
                    fam.pop("per_interval", None)
                entry["certificates"]["K%d" % k] = c
        summary["trajectory"].append(entry)
        print("certify study: %s done" % name, flush=True)

    if frontier_csv and os.path.exists(frontier_csv) and not only_trajectory:
        smallest = {}
        with open(frontier_csv) as f:
            for row in csv.DictReader(f):
                if row["formulation"] == "continuous-min" and row["found"] == "true" and row["status"] == "solved":
                    smallest[row["problem"]] = float(row["value"])
        for name in names:
            if name not in smallest:
                continue
            mu = smallest[name]
            for margin in (1e-3, 3e-4, 1e-4, 0.0):
                d = os.path.join(out, "frontier", "%s_margin_%g" % (name, margin))
                os.makedirs(d, exist_ok=True)
                yaml_path = os.path.join(d, "scenario.yaml")
                scenario_with_margin(os.path.join(examples, name + ".yaml"), yaml_path, margin, mu)
                solve_dir = os.path.join(d, "solve")
                code, text, secs = run([cli, "solve", yaml_path, "--out", solve_dir, "--quiet", "--no-figures"])
                e = {"name": name, "mu": mu, "margin": margin, "solve_exit_code": code, "solve_wall_s": secs}
                if code == 0:
                    with open(os.path.join(solve_dir, "report.json")) as f:
                        rep = json.load(f)
                    e["dense_min_cone_margin"] = rep["dense_check"]["min_cone_margin"]
                    e["certificate"] = certify(cli, solve_dir, os.path.join(d, "certificate.json"), [])
                summary["frontier"].append(e)
                print("certify study: frontier %s margin %g done" % (name, margin), flush=True)
    with open(summary_path, "w") as f:
        json.dump(summary, f, indent=1)


if __name__ == "__main__":
    main()

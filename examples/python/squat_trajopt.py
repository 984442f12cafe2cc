#!/usr/bin/env python3
"""HRP-2 squat whose motion is optimized with its contact forces (motion.optimized): solve it,
print the trajectory's dense check and how close each joint's torque comes to its limit, plot
|tau| / limit over time for the joints that come closest.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/squat_trajopt.py            # ~20 s, shows the figure
    PYTHONPATH=build/python /usr/bin/python3 examples/python/squat_trajopt.py --save ratio.png [SCENARIO.yaml]

Exits 1 unless the solve succeeded and the dense check (friction, Newton-Euler, limits, drift,
CoM goal) passed. python/tests/test_trajectory.py runs it on a small copy of the scenario and
compares what it prints with the CLI's report.json.
"""
import argparse
import os
import sys

import numpy as np

import contacto

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("scenario", nargs="?", default=os.path.join(here, "..", "hrp2_squat_trajopt.yaml"))
parser.add_argument("--save", help="write the figure to this PNG file instead of showing it")
args = parser.parse_args()

scenario = contacto.load_scenario(args.scenario)
result = contacto.solve(scenario)
report, dc = result.report, result.dense_check
print(f"{scenario.name}: {result.status}, {report['iterations']} iterations, "
      f"{report['trajectory']['exchange_rounds']} exchange rounds, T = {result.optimized_duration:g} s")
print(f"trajectory check: max torque ratio {dc['max_torque_limit_ratio']:.4f} ({dc['torque_joint']}, "
      f"t = {dc['torque_time_s']:.3f} s), max velocity ratio {dc['max_velocity_limit_ratio']:.4f}, "
      f"contact drift {dc['max_contact_drift_m']:.3g} m, CoM goal error {dc['com_goal_error_m']:.3g} m: "
      f"{'passed' if result.trajectory_check_passed else 'FAILED'}")

# |tau_j(t)| / limit_j from the torques array and the enforced limits (scale * URDF effort).
limits = report["trajectory"]["torque_limits_nm"]
joints = list(limits)
columns = [result.torque_joint_names.index(j) for j in joints]
ratio = np.abs(result.torques[:, columns]) / np.array([limits[j] for j in joints])
worst = np.argsort(ratio.max(axis=0))[::-1][:5]
for j in worst:
    print(f"  {joints[j]:14s} max |tau| / limit {ratio[:, j].max():.4f} "
          f"(|tau| {np.abs(result.torques[:, columns[j]]).max():.4g} N m of {limits[joints[j]]:.4g})")

import matplotlib.pyplot as plt  # noqa: E402  (only once the numbers are printed)

fig, ax = plt.subplots(figsize=(8, 4))
for j in worst:
    ax.plot(result.t, ratio[:, j], label=joints[j])
ax.axhline(1.0, color="k", linestyle="--", linewidth=1)
ax.set_xlabel("t [s]")
ax.set_ylabel("|tau| / limit")
ax.legend(fontsize=8)
ax.set_title(f"{scenario.name}: the five joints closest to their torque limits")
fig.tight_layout()
if args.save:
    fig.savefig(args.save, dpi=100)
    print("figure", args.save)
else:
    plt.show()
sys.exit(0 if result.solved and dc["passed"] else 1)

#!/usr/bin/env python3
"""HRP-2 lowers its centre of mass by 10 cm on both feet (the paper's Fig. 3 example): solve it,
print the dense check, plot every sole corner's force in its surface frame.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/squat.py            # shows the figure
    PYTHONPATH=build/python /usr/bin/python3 examples/python/squat.py --save squat.png

Exits 1 unless the solve succeeded and the dense check passed (python/tests/test_example.py runs
it and compares what it prints and draws with the CLI's run of the same scenario).
"""
import argparse
import os
import sys

import matplotlib.pyplot as plt

import contacto

here = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--save", help="write the figure to this PNG file instead of showing it")
args = parser.parse_args()

scenario = contacto.load_scenario(os.path.join(here, "..", "hrp2_double_support.yaml"))
result = contacto.solve(scenario)
dc = result.dense_check
print(f"{scenario.name}: {result.status}, {result.report['iterations']} iterations")
print(f"dense check over {dc['samples']} samples: max Newton-Euler residual {dc['max_fed_residual']:.3g} N, "
      f"min normal force {dc['min_normal_force']:.4g} N, min cone margin {dc['min_cone_margin']:.4g} N "
      f"(t = {dc['t_min_cone_margin']:.3f} s), max cone ratio {dc['max_cone_ratio']:.4g}: "
      f"{'passed' if result.dense_check_passed else 'FAILED'}")

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
for c, label in enumerate(("$f_{t1}$", "$f_{t2}$", "$f_n$")):  # surface frame: tangents, normal
    for k, name in enumerate(result.point_names):
        axes[c].plot(result.t, result.surface_forces[:, k, c], label=name)
    axes[c].set_ylabel(label + " [N]")
axes[0].legend(ncol=4, fontsize=7)
axes[-1].set_xlabel("t [s]")
fig.suptitle(f"{scenario.name}: contact forces in the sole frames")
fig.tight_layout()

if args.save:
    fig.savefig(args.save, dpi=100)
    print("figure", args.save)
else:
    plt.show()
sys.exit(0 if result.solved and result.dense_check_passed else 1)

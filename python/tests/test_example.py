"""examples/python/squat.py, run as a user runs it: exit code 0, the status and dense check it
prints equal the CLI's report.json for the same scenario (a separate process, formatted the
same way), and the figure it saves has three panels with curves in them."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import example

SQUAT = Path(os.environ.get("CONTACTO_PYTHON_EXAMPLES_DIR", Path(__file__).resolve().parents[2] / "examples" / "python")) / "squat.py"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("squat")
    png = folder / "squat.png"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(folder / "mpl"))
    r = subprocess.run([sys.executable, str(SQUAT), "--save", str(png)], capture_output=True, text=True, env=env)
    return r, png


def test_prints_what_the_cli_reports(run, cli, tmp_path):
    r, png = run
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cli"
    c = cli("solve", example("hrp2_double_support"), "--out", out, "--quiet", "--no-figures")
    assert c.returncode == 0, c.stderr
    report = json.load(open(out / "report.json"))
    dc = report["dense_check"]
    assert report["status"] == "solved" and dc["passed"]
    lines = r.stdout.splitlines()
    assert lines[0] == f"{report['scenario_name']}: solved, {report['iterations']} iterations"
    assert lines[1] == (
        f"dense check over {dc['samples']} samples: max Newton-Euler residual {dc['max_fed_residual']:.3g} N, "
        f"min normal force {dc['min_normal_force']:.4g} N, min cone margin {dc['min_cone_margin']:.4g} N "
        f"(t = {dc['t_min_cone_margin']:.3f} s), max cone ratio {dc['max_cone_ratio']:.4g}: passed")
    assert lines[2] == f"figure {png}"


def test_the_figure_has_three_panels_of_curves(run):
    import matplotlib.image

    r, png = run
    assert r.returncode == 0, r.stderr
    image = matplotlib.image.imread(str(png))[:, :, :3]
    assert image.shape[:2] == (700, 800)  # figsize (8, 7) at 100 dpi
    # Curve pixels: saturated colors (axes, text and background are grey levels).
    saturated = image.max(axis=2) - image.min(axis=2) > 0.3
    # The default colour cycle: one curve per sole corner, 8 colours, all in the normal-force panel.
    cycle = np.array([[0x1f, 0x77, 0xb4], [0xff, 0x7f, 0x0e], [0x2c, 0xa0, 0x2c], [0xd6, 0x27, 0x28],
                      [0x94, 0x67, 0xbd], [0x8c, 0x56, 0x4b], [0xe3, 0x77, 0xc2], [0x7f, 0x7f, 0x7f]]) / 255
    # Vertical bands of the three panels (tight_layout; the suptitle takes the top ~ 5 %).
    rows = [slice(int(700 * a), int(700 * b)) for a, b in ((0.05, 0.36), (0.36, 0.66), (0.66, 0.95))]
    for k, band in enumerate(rows):
        assert saturated[band].sum() > 300, f"panel {k}: {saturated[band].sum()} curve pixels"
    normal_panel = image[rows[2]]
    present = [bool(np.any(np.abs(normal_panel - c).max(axis=2) < 0.02)) for c in cycle[:7]]  # grey C7 is not saturated
    assert sum(present) >= 4, present

"""contacto.solve on a motion.optimized scenario (trajectory optimization) against the CLI's run of
the same file: q, forces, torques and com equal trajectory.csv, forces.csv, torques.csv and com.csv
to the last digit, the report its report.json (but timings); and against physics: the CoM goal by
forward kinematics of the returned joints, Newton's law between the forces and the CoM, the
report's torque ratio from the torques and the limits. Bad optimized fields raise ValueError
naming the file and the field, with the CLI's message.

The scenario is examples/hrp2_squat_trajopt.yaml made small (3 intervals, 1.2 s, CoM -3 cm,
100 Hz): ~1.3 s of CPU per solve instead of ~18 s."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import contacto
from conftest import DATA, csv, example, without_timings

EXAMPLE = Path(os.environ.get("CONTACTO_PYTHON_EXAMPLES_DIR", Path(__file__).resolve().parents[2] / "examples" / "python"))

SMALL = {"intervals: 11": "intervals: 3", "duration: 2.2": "duration: 1.2",
         "com_offset: [0.0, 0.0, -0.10]": "com_offset: [0.0, 0.0, -0.03]", "rate: 1000": "rate: 100"}


def squat_text(replacements):
    """hrp2_squat_trajopt.yaml with its data paths made absolute (it lives in tmp_path) and edits."""
    text = open(example("hrp2_squat_trajopt")).read().replace("../data/", str(DATA) + "/")
    for old, new in replacements.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    folder = tmp_path_factory.mktemp("squat")
    path = folder / "small_squat.yaml"
    path.write_text(squat_text(SMALL))
    return path


@pytest.fixture(scope="module")
def result(small):
    return contacto.solve(contacto.load_scenario(str(small)))


@pytest.fixture(scope="module")
def cli_out(small, tmp_path_factory):
    """The CLI's output folder for the small squat (one run for the module)."""
    path = os.environ.get("CONTACTO_CLI")
    if not path:
        pytest.skip("the contacto CLI is not built (CONTACTO_CLI unset)")
    out = tmp_path_factory.mktemp("cli") / "out"
    r = subprocess.run([path, "solve", str(small), "--out", str(out), "--quiet", "--no-figures"], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


def test_solved_with_torques_and_the_trajectory_report(result):
    assert result.status == "solved" and result.solved and result.optimized
    assert result.dense_check_passed and result.trajectory_check_passed
    report = result.report
    assert report["motion"]["source"] == "optimized"
    assert result.optimized_duration == report["motion"]["optimized_duration_s"] == 1.2
    assert report["dense_check"]["trajectory_passed"] and report["dense_check"]["passed"]
    assert report["trajectory"]["exchange_rounds"] >= 1
    n, nq = len(result.t), len(result.torque_joint_names)
    assert result.torques.shape == (n, nq) and result.com.shape == (n, 3)
    assert result.torque_joint_names == result.joint_names  # HRP-2: no mimic joints
    assert {"torques", "com"} <= set(result.array_names)
    for name in ("torques", "com"):
        a = getattr(result, name)
        assert not a.flags.owndata and not a.flags.writeable, name
    assert set(result.timings) == {"problem_s", "solve_s", "check_s", "certify_s", "tables_s", "total_s"}
    assert result.timings["total_s"] >= result.timings["solve_s"] > 0


def test_equal_to_the_cli_files_to_the_last_digit(result, cli_out, tmp_path):
    out = cli_out
    # The CSV files hold 17 significant digits: parsed back, the same doubles.
    header, torques = csv(out / "torques.csv")
    assert header[1:] == result.torque_joint_names
    assert np.array_equal(torques[:, 0], result.t)
    assert np.array_equal(torques[:, 1:], result.torques)
    header, trajectory = csv(out / "trajectory.csv")
    assert header[8:] == result.joint_names
    assert np.array_equal(trajectory[:, 0], result.t)
    assert np.array_equal(trajectory[:, 1:8], result.base_pose)
    assert np.array_equal(trajectory[:, 8:], result.q)
    _, forces = csv(out / "forces.csv")
    block = forces[:, 1:].reshape(len(result.t), len(result.point_names), 9)
    assert np.array_equal(block[:, :, 3:6], result.forces)
    assert np.array_equal(block[:, :, 0:3], result.points)
    _, com = csv(out / "com.csv")
    assert np.array_equal(com[:, 1:], result.com)
    report = json.load(open(out / "report.json"))
    report.pop("figures")
    assert without_timings(report) == without_timings(result.report)
    # The folder SolveResult.write makes is the CLI's: the same files, byte for byte.
    mine = tmp_path / "py"
    written = result.write(str(mine), figures=False)
    assert not written["figures_made"]
    for f in ("trajectory.csv", "forces.csv", "surface_forces.csv", "torques.csv", "com.csv", "solution.json"):
        assert (mine / f).read_bytes() == (out / f).read_bytes(), f


def test_the_com_goal_and_newtons_law_hold_on_the_arrays(result):
    model = contacto.Model.from_urdf(str(DATA / "robots" / "hrp2" / "hrp2.urdf"))
    assert model.joint_names == result.joint_names
    # com: forward kinematics of the returned joints and base pose (contacto.Model, another route).
    for i in (0, len(result.t) // 2, -1):
        np.testing.assert_allclose(model.com(result.q[i], result.base_pose[i]), result.com[i], atol=1e-12)
    goal = result.report["trajectory"]["com_target"]
    np.testing.assert_allclose(result.com[-1], goal, atol=1e-3 + 1e-7)  # goals.com_tolerance (+ IPOPT's relaxation)
    np.testing.assert_allclose(result.com[-1] - result.com[0], [0, 0, -0.03], atol=1e-3 + 1e-7)
    # Newton: sum of the contact forces = m (c'' - g), c'' by central differences of com (100 Hz).
    h = result.t[1] - result.t[0]
    c_dd = (result.com[2:] - 2 * result.com[1:-1] + result.com[:-2]) / h ** 2
    net = result.forces.sum(axis=1)[1:-1]
    np.testing.assert_allclose(net, model.mass * (c_dd - model.gravity), atol=1e-4 * model.weight)  # measured: 2.6e-3 N of 550 N
    assert abs(result.report["weight_n"] - model.weight) <= 1e-12 * model.weight


def test_the_reported_torque_ratio_is_the_torques_over_their_limits(result):
    limits = result.report["trajectory"]["torque_limits_nm"]
    names = result.torque_joint_names
    cols = [names.index(j) for j in limits]
    ratio = np.abs(result.torques[:, cols]) / np.array(list(limits.values()))
    dc = result.report["dense_check"]
    # The report's maximum is over the output times and the interval cuts: at least the arrays'.
    assert ratio.max() <= dc["max_torque_limit_ratio"]
    k, j = np.unravel_index(ratio.argmax(), ratio.shape)
    if np.any(result.t == dc["torque_time_s"]):  # its maximum at an output time: the same number
        assert ratio.max() == dc["max_torque_limit_ratio"]
        assert list(limits)[j] == dc["torque_joint"] and result.t[k] == dc["torque_time_s"]


def test_a_given_motion_has_no_torques():
    r = contacto.solve(contacto.load_scenario(example("hrp2_double_support")))
    assert not r.optimized and r.torques is None and r.com is None
    assert r.optimized_duration is None and r.trajectory_check_passed is None and r.torque_joint_names is None
    assert "torques" not in r.array_names and "com" not in r.array_names


@pytest.mark.parametrize("old, new, field", [
    ("intervals: 11", "intervals: 0", "motion.optimized.intervals"),
    ("contact_drift: 1.0e-4", "contact_drift: -1", "motion.optimized.contact_drift"),
    ("com_offset: [0.0, 0.0, -0.10]", "com_offset: [0.0, -0.10]", "motion.optimized.goals.com_offset"),
    ("degree: 5", "degree: fast", "motion.optimized.degree"),
])
def test_a_bad_optimized_field_raises_with_file_and_field(tmp_path, cli, old, new, field):
    bad = tmp_path / "bad.yaml"
    bad.write_text(squat_text({old: new}))
    with pytest.raises(ValueError) as e:
        contacto.load_scenario(str(bad))
    assert isinstance(e.value, contacto.InputError)
    assert str(bad) in str(e.value) and field in str(e.value), str(e.value)
    r = cli("solve", bad, "--out", tmp_path / "out")
    assert r.returncode == 2 and str(e.value) in r.stderr
    assert not (tmp_path / "out").exists()


def test_the_example_prints_what_the_cli_reports(small, cli_out, tmp_path):
    """examples/python/squat_trajopt.py on the small squat, as a user runs it."""
    png = tmp_path / "ratio.png"
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    r = subprocess.run([sys.executable, str(EXAMPLE / "squat_trajopt.py"), str(small), "--save", str(png)],
                       capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    report = json.load(open(cli_out / "report.json"))
    dc = report["dense_check"]
    lines = r.stdout.splitlines()
    assert lines[0] == (f"{report['scenario_name']}: solved, {report['iterations']} iterations, "
                        f"{report['trajectory']['exchange_rounds']} exchange rounds, T = 1.2 s")
    assert lines[1] == (
        f"trajectory check: max torque ratio {dc['max_torque_limit_ratio']:.4f} ({dc['torque_joint']}, "
        f"t = {dc['torque_time_s']:.3f} s), max velocity ratio {dc['max_velocity_limit_ratio']:.4f}, "
        f"contact drift {dc['max_contact_drift_m']:.3g} m, CoM goal error {dc['com_goal_error_m']:.3g} m: passed")
    # Its five joints, from the CLI's torques.csv and the report's limits: the same ratios.
    header, torques = csv(cli_out / "torques.csv")
    limits = report["trajectory"]["torque_limits_nm"]
    best = sorted(((np.abs(torques[:, header.index(j)]).max() / lim, j) for j, lim in limits.items()), reverse=True)[:5]
    assert [l.split()[0] for l in lines[2:7]] == [j for _, j in best]
    for line, (ratio, _) in zip(lines[2:7], best):
        assert f"max |tau| / limit {ratio:.4f}" in line
    # The largest torque ratio at the output times is the report's (its maximum falls on one here).
    assert f"{best[0][0]:.4f}" == f"{dc['max_torque_limit_ratio']:.4f}"
    assert lines[7] == f"figure {png}" and png.stat().st_size > 10000

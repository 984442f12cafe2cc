"""contacto.load_scenario / solve / SolveResult.write / check against the CLI: the arrays equal the
CLI's CSV files to the last digit, the report its report.json (but timings), the check its table;
errors carry the CLI's messages. The force parametrization satisfies Newton-Euler exactly."""
import json

import numpy as np
import pytest

import contacto
from conftest import DATA, csv, example, without_timings

@pytest.fixture(scope="module")
def flagship():
    return contacto.solve(contacto.load_scenario(example("hrp2_double_support")))


def test_flagship_is_solved_and_densely_valid(flagship):
    assert flagship.status == "solved" and flagship.solved
    assert flagship.dense_check_passed and flagship.dense_check["passed"]
    n, p = len(flagship.t), len(flagship.point_names)
    assert flagship.forces.shape == flagship.points.shape == flagship.normals.shape == (n, p, 3)
    assert flagship.surface_forces.shape == (n, p, 3)
    assert flagship.base_pose.shape == (n, 7)
    assert flagship.q.shape == (n, len(flagship.joint_names))
    # Newton's law on the arrays themselves: the net force minus the weight is m c'' (nearly static here).
    weight = flagship.report["weight_n"]
    assert np.allclose(flagship.forces.sum(axis=1)[:, 2], weight, rtol=0.05)


def test_arrays_are_read_only_views(flagship):
    for name in flagship.array_names:
        a = getattr(flagship, name)
        assert not a.flags.owndata, name
        assert not a.flags.writeable, name
    assert np.may_share_memory(flagship.points, flagship.forces)  # columns of one table
    with pytest.raises(ValueError):
        flagship.forces[0, 0, 0] = 1.0


def test_equal_to_the_cli_files_to_the_last_digit(flagship, cli, tmp_path):
    out = tmp_path / "cli"
    r = cli("solve", example("hrp2_double_support"), "--out", out, "--quiet", "--no-figures")
    assert r.returncode == 0, r.stderr
    header, trajectory = csv(out / "trajectory.csv")
    assert header[8:] == flagship.joint_names
    assert np.array_equal(trajectory[:, 0], flagship.t)
    assert np.array_equal(trajectory[:, 1:8], flagship.base_pose)
    assert np.array_equal(trajectory[:, 8:], flagship.q)
    header, forces = csv(out / "forces.csv")
    p = len(flagship.point_names)
    assert header[1::9] == [n + ".px" for n in flagship.point_names]
    block = forces[:, 1:].reshape(len(flagship.t), p, 9)
    assert np.array_equal(block[:, :, 0:3], flagship.points)
    assert np.array_equal(block[:, :, 3:6], flagship.forces)
    assert np.array_equal(block[:, :, 6:9], flagship.normals)
    _, surface = csv(out / "surface_forces.csv")
    assert np.array_equal(surface[:, 1:].reshape(len(flagship.t), p, 3), flagship.surface_forces)
    report = json.load(open(out / "report.json"))
    report.pop("figures")
    assert without_timings(report) == without_timings(flagship.report)


def test_write_then_check_as_the_cli(flagship, cli, tmp_path):
    out = tmp_path / "py"
    flagship.write(str(out), figures=False, view=True)
    for f in ("report.json", "solution.json", "trajectory.csv", "forces.csv", "surface_forces.csv", "view.html"):
        assert (out / f).is_file(), f
    c = contacto.check(str(out))
    assert c["passed"] and c["agrees"] and c["valid"], c["problems"]
    r = cli("check", out)
    assert r.returncode == 0
    # The same recomputation: the CLI prints the same table.
    assert c["table"] in r.stdout
    # Written over only if contacto wrote it: a user's folder is refused, untouched.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    with pytest.raises(contacto.InputError, match="choose a new folder"):
        flagship.write(str(mine))
    assert (mine / "notes.txt").read_text() == "mine"


def test_overrides_and_their_errors(cli, tmp_path):
    s = contacto.load_scenario(example("hrp2_double_support"), mu=0.5, formulation="sampled")
    assert s.overrides == {"mu": 0.5, "formulation": "sampled"}
    assert s.formulation == "sampled"
    with pytest.raises(contacto.InputError, match="unknown override 'max_iteration'"):
        contacto.load_scenario(example("hrp2_double_support"), max_iteration=3)
    # Values of the wrong Python type: InputError naming the override, not a cast error.
    for bad, message in (({"mu": True}, "mu: expected a number.*got a bool"), ({"mu": "0.5"}, "mu: expected a number.*got a str"),
                         ({"formulation": 3}, "formulation: expected a formulation name.*got a int")):
        with pytest.raises(contacto.InputError, match=message):
            contacto.load_scenario(example("hrp2_double_support"), **bad)
    # The CLI's message for the same bad value, word for word.
    with pytest.raises(contacto.InputError) as e:
        contacto.load_scenario(example("hrp2_double_support"), mu=-0.3)
    r = cli("solve", example("hrp2_double_support"), "--out", tmp_path / "out", "--mu", "-0.3")
    assert r.returncode == 2
    assert not (tmp_path / "out").exists()
    assert str(e.value) in r.stderr


def test_bad_scenario_file_names_file_and_field(tmp_path, cli):
    # The flagship with mu = -0.3, its data paths made absolute so that it can live in tmp_path.
    text = open(example("hrp2_double_support")).read().replace("mu: 0.7", "mu: -0.3")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("../data/", str(DATA) + "/"))
    with pytest.raises(ValueError) as e:
        contacto.load_scenario(str(bad))
    assert str(bad) in str(e.value) and "contacts.mu" in str(e.value)
    r = cli("solve", bad, "--out", tmp_path / "out")
    assert r.returncode == 2 and str(e.value) in r.stderr


def test_infeasible_is_a_status_not_an_exception():
    r = contacto.solve(contacto.load_scenario(example("hrp2_sway_infeasible")))
    assert r.status == "infeasible" and not r.solved
    assert not r.dense_check_passed
    assert r.forces.shape[0] == len(r.t)


def test_progress_callback_and_stop():
    seen = []
    s = contacto.load_scenario(example("hrp2_double_support"))
    r = contacto.solve(s, progress=lambda it: seen.append(it["iteration"]))  # returns None: goes on
    # One call per iteration: the flagship's one exchange round is one active-set QP solve, so one or more.
    assert r.solved and seen[0] == 0 and len(seen) >= 1
    stopped = contacto.solve(s, progress=lambda it: False)
    assert not stopped.solved and stopped.status != "solved"
    # A callback that raises: its exception reaches the caller, and the module stays usable.
    with pytest.raises(ZeroDivisionError):
        contacto.solve(s, progress=lambda it: 1 / 0)
    assert contacto.solve(s).solved


@pytest.mark.parametrize("name", ["hrp2_double_support", "hrp2_single_support", "jvrc1_single_support"])
def test_force_parametrization_balances_any_wrench(name):
    s = contacto.load_scenario(example(name))
    fp = contacto.ForceParametrization(s)
    rng = np.random.default_rng(4)
    k = len(fp.point_names)
    Y = fp.Y
    for q in (fp.reference_posture, fp.reference_posture + 0.05 * rng.normal(size=fp.model.nq)):
        Z = fp.Z(q)
        assert Y.shape == (3 * k, 6) and Z.shape == (3 * k, 3 * k - 6)
        p = fp.points(q)
        # The wrench map A(p): f -> [sum f_k; sum p_k x f_k] (about the world origin).
        A = np.zeros((6, 3 * k))
        for i in range(k):
            A[:3, 3 * i:3 * i + 3] = np.eye(3)
            x, y, z = p[i]
            A[3:, 3 * i:3 * i + 3] = [[0, -z, y], [z, 0, -x], [-y, x, 0]]
        np.testing.assert_allclose(A @ Y, np.eye(6), atol=1e-9)
        np.testing.assert_allclose(A @ Z, 0, atol=1e-9)
        assert np.linalg.matrix_rank(Z) == 3 * k - 6
        d, ft = rng.normal(size=6) * 100, rng.normal(size=3 * k - 6) * 50
        np.testing.assert_allclose(A @ (Y @ d + Z @ ft), d, atol=1e-8)

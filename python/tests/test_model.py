"""contacto.Model against independent references: the URDF text itself (masses, joints), rigid
motion of the CoM, and Newton's law for the Newton-Euler wrench d_f (static: weight through the
CoM; moving: m (c'' + g) with c'' by finite differences of the CoM)."""
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import contacto
from conftest import robot_file

ROBOTS = ["hrp2", "jvrc1"]
G = 9.81


def urdf(robot):
    return robot_file(robot, robot + ".urdf")


@pytest.mark.parametrize("robot", ROBOTS)
def test_mass_and_joints_are_the_urdfs(robot):
    model = contacto.Model.from_urdf(urdf(robot))
    root = ET.parse(urdf(robot)).getroot()
    masses = [float(m.get("value")) for m in root.iter("mass")]
    assert model.mass == pytest.approx(sum(masses), rel=1e-12)
    independent = [j.get("name") for j in root.findall("joint")
                   if j.get("type") != "fixed" and j.find("mimic") is None]
    assert model.joint_names == independent
    assert model.nq == len(independent)
    assert set(model.link_names) == {l.get("name") for l in root.findall("link")}
    # Gravity as Pinocchio's model.gravity; the weight is the URDF's total mass times |g|.
    np.testing.assert_array_equal(model.gravity, [0.0, 0.0, -G])
    assert model.weight == pytest.approx(sum(masses) * G, rel=1e-12)


def random_posture(model, rng):
    lo, hi = np.clip(model.lower_limits, -1, 1), np.clip(model.upper_limits, -1, 1)
    return lo + (hi - lo) * rng.random(model.nq)


@pytest.mark.parametrize("robot", ROBOTS)
def test_com_moves_rigidly_with_the_base(robot):
    model = contacto.Model.from_urdf(urdf(robot))
    rng = np.random.default_rng(1)
    q = random_posture(model, rng)
    c0 = model.com(q)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = 0.7
    w, xyz = np.cos(angle / 2), np.sin(angle / 2) * axis
    t = np.array([0.3, -0.2, 0.9])
    # Rotation matrix of the quaternion, written out (Rodrigues).
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    c = model.com(q, [*t, w, *xyz])
    np.testing.assert_allclose(c, R @ c0 + t, atol=1e-12)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    np.testing.assert_allclose(model.com(q, T), c, atol=1e-12)


@pytest.mark.parametrize("robot", ROBOTS)
def test_static_wrench_is_the_weight_through_the_com(robot):
    model = contacto.Model.from_urdf(urdf(robot))
    q = random_posture(model, np.random.default_rng(2))
    zero = np.zeros(model.nq)
    d = model.d_f(q, zero, zero)
    F = np.array([0, 0, model.mass * G])
    np.testing.assert_allclose(d[:3], F, atol=1e-9)
    np.testing.assert_allclose(d[3:], np.cross(model.com(q), F), atol=1e-9)


@pytest.mark.parametrize("robot", ROBOTS)
def test_force_part_of_d_f_is_newtons_law(robot):
    """F = m (c'' + g) along q(t) = q0 + v t + a t^2 / 2, c'' by central differences of com()."""
    model = contacto.Model.from_urdf(urdf(robot))
    rng = np.random.default_rng(3)
    q0, v, a = random_posture(model, rng), rng.normal(size=model.nq), rng.normal(size=model.nq)
    foot = model.link_names[-1]
    pose = model.link_pose(foot, q0)  # any fixed root: here the URDF root stays at identity
    h = 1e-4

    def q(t):
        return q0 + v * t + 0.5 * a * t * t

    c_dd = (model.com(q(h)) - 2 * model.com(q(0)) + model.com(q(-h))) / h ** 2
    d = model.d_f(q0, v, a)
    np.testing.assert_allclose(d[:3], model.mass * (c_dd + [0, 0, G]), rtol=1e-5, atol=1e-5 * model.mass * G)
    # Another fixed root at its own pose: the same state seen from it gives the same weight.
    d_foot = model.d_f(q0, np.zeros(model.nq), np.zeros(model.nq), root_link=foot, root_pose=pose)
    np.testing.assert_allclose(d_foot[:3], [0, 0, model.mass * G], atol=1e-9)


def test_errors_are_input_errors_with_the_cli_message(tmp_path):
    missing = tmp_path / "missing.urdf"
    with pytest.raises(contacto.InputError) as e:
        contacto.Model.from_urdf(str(missing))
    assert isinstance(e.value, ValueError)
    assert str(missing) in str(e.value)
    model = contacto.Model.from_urdf(urdf("hrp2"))
    with pytest.raises(ValueError, match=r"q: expected %d numbers, got 3" % model.nq):
        model.com([0, 0, 0])
    with pytest.raises(ValueError, match=r"q\[2\]: expected a finite number"):
        model.com([0, 0, np.nan] + [0] * (model.nq - 3))
    with pytest.raises(ValueError, match="unknown"):
        model.link_pose("NO_SUCH_LINK", model.neutral())
    with pytest.raises(ValueError, match="rigid transform"):
        model.com(model.neutral(), 2 * np.eye(4))


def test_posture_file():
    model = contacto.Model.from_urdf(urdf("hrp2"))
    q = model.load_posture(robot_file("hrp2", "halfsitting.yaml"))
    assert q.shape == (model.nq,)
    text = open(robot_file("hrp2", "halfsitting.yaml")).read()
    name = model.joint_names[3]
    line = next(l for l in text.splitlines() if l.split(":")[0].strip() == name)
    assert q[3] == float(line.split(":")[1].split("#")[0])

// CSV motions: a round trip reproduces the motion; every malformed input names file, line, column.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/motion_csv.hpp"
#include "contacto/motion/min_jerk.hpp"
#include "robot_fixture.hpp"
#include "testing/temp_dir.hpp"

using namespace contacto;
using contacto::motion_testing::robot;
using contacto::motion_testing::RobotSetup;
using contacto::motion_testing::shippedMotion;

namespace {

/// A file name in this test program's own temporary folder.
std::filesystem::path tempPath(const std::string& name) {
  static const contacto::testing::TempDir dir("motion_csv");
  return dir / name;
}

/// Max joint difference of two motions over a dense grid (2 kHz).
double maxDifference(const JointMotion& a, const JointMotion& b) {
  double e = 0;
  const double T = a.duration();
  const int n = static_cast<int>(T * 2000);
  for (int i = 0; i <= n; ++i) e = std::max(e, (a.position(T * i / n) - b.position(T * i / n)).cwiseAbs().maxCoeff());
  return e;
}

MotionCsvLoadOptions optionsLike(const JointMotion& m) {
  MotionCsvLoadOptions o;
  o.root_link = m.root_link;
  o.spline.degree = m.trajectory.degree();
  o.spline.control_points = m.trajectory.numControlPoints();
  return o;
}

/// A small valid CSV on HRP-2: every joint at half-sitting, three rows.
std::string validCsv(const RobotSetup& r, int rows = 8) {
  std::ostringstream os;
  os << "t";
  for (const auto& n : r.model.jointNames()) os << "," << n;
  os << "\n";
  for (int i = 0; i < rows; ++i) {
    os << 0.1 * i;
    for (int j = 0; j < r.model.nq(); ++j) os << "," << r.half_sitting[j];
    os << "\n";
  }
  return os.str();
}

void expectCsvError(const RobotSetup& r, const std::string& text, const std::string& needle,
                    const MotionCsvReadOptions& options = {}) {
  try {
    parseMotionCsv(r.model, text, "motion.csv", options);
    FAIL() << "expected InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string replaceCell(const std::string& text, int line, int column, const std::string& value) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string l;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i == line) {
      std::vector<std::string> cells;
      std::stringstream ss(l);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      cells[static_cast<std::size_t>(column - 1)] = value;
      l.clear();
      for (std::size_t k = 0; k < cells.size(); ++k) l += (k ? "," : "") + cells[k];
    }
    out << l << "\n";
  }
  return out.str();
}

}  // namespace

TEST(MotionCsv, RoundTripOfEveryShippedMotionReproducesIt) {
  // Sampling every 10 ms and refitting on the same knots reproduces the spline: the samples
  // determine it (least squares of a spline in the same space), up to the 17-digit rounding.
  for (const auto& name : shippedMotionNames()) {
    const GeneratedMotion& g = shippedMotion(name);
    const RobotSetup& r = robot(name.substr(0, name.find('_')));
    const auto path = tempPath(name + ".csv");
    writeMotionCsv(path.string(), r.model, g.motion, 0.01);
    const JointMotion back = loadMotionCsv(r.model, path.string(), optionsLike(g.motion));
    std::filesystem::remove(path);
    EXPECT_LT(maxDifference(g.motion, back), 1e-9) << name;
    // The base columns placed the root where the motion has it.
    EXPECT_LT((back.root_pose.matrix() - g.motion.root_pose.matrix()).cwiseAbs().maxCoeff(), 1e-12) << name;
    EXPECT_EQ(back.trajectory.breakpoints().size(), g.motion.trajectory.breakpoints().size());
  }
}

TEST(MotionCsv, ShippedCsvFilesMatchTheGenerator) {
  for (const auto& name : shippedMotionNames()) {
    const GeneratedMotion& g = shippedMotion(name);
    const RobotSetup& r = robot(name.substr(0, name.find('_')));
    const std::string path = contacto::testing::dataDir() + "/motions/" + name + ".csv";
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const JointMotion m = loadMotionCsv(r.model, path, optionsLike(g.motion));
    // The keyframe IK stops when its step is below 1e-8 rad, so another compiler or flag set may
    // land a few 1e-9 rad elsewhere: 1e-6 rad still tells a stale file from a current one.
    EXPECT_LT(maxDifference(g.motion, m), 1e-6) << name;
    // What a scenario loading the file gets still meets the paper's band at 1 kHz (the same
    // held targets and CoM profile as the generator; the wrist is held in orientation only).
    std::vector<std::string> orientation_only;
    if (!g.spec.wrist_link.empty()) orientation_only.push_back(g.spec.wrist_link);
    const MotionCheck c = checkMotion(r.model, m, g.held_targets, orientation_only, g.com, 1000.0);
    EXPECT_LE(c.max_position_drift, 1e-4) << name;
    EXPECT_LE(c.max_orientation_drift, 1e-3) << name;
    EXPECT_LE(c.max_com_error, 5e-5) << name;
    EXPECT_LE(c.max_joint_limit_violation, 0.0) << name;
  }
}

TEST(MotionCsv, WriterUsesSeventeenDigitsAndTheBaseOfTheUrdfRoot) {
  const GeneratedMotion& g = shippedMotion("hrp2_lower_com");
  const RobotSetup& r = robot("hrp2");
  const std::string text = formatMotionCsv(r.model, g.motion, 0.5);
  const MotionCsvData d = parseMotionCsv(r.model, text, "x.csv");
  ASSERT_TRUE(d.has_base);
  ASSERT_EQ(d.times.size(), 6u);  // 0, 0.5, ..., 2.0 and T = 2.2
  EXPECT_DOUBLE_EQ(d.times.back(), 2.2);
  // 17 significant digits: the parsed values are the written doubles, bit for bit.
  Eigen::VectorXd q(r.model.nq());
  for (std::size_t i = 0; i < d.times.size(); ++i) {
    g.motion.trajectory.evaluate(d.times[i], 0, q);  // the evaluation the writer uses
    EXPECT_EQ((d.q.col(static_cast<Eigen::Index>(i)) - q).cwiseAbs().maxCoeff(), 0.0);
  }
  // At t = 0 (half-sitting) the base is where halfsitting.yaml puts it: (0, 0, base_height), identity.
  EXPECT_LT((d.base_poses[0].translation() - Eigen::Vector3d(0, 0, r.info.base_height)).norm(), 1e-6);
  EXPECT_LT((d.base_poses[0].linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  // Lowering the CoM by 0.10 m lowers the waist too.
  EXPECT_LT(d.base_poses.back().translation().z(), r.info.base_height - 0.05);
}

TEST(MotionCsv, ErrorsNameFileLineAndColumn) {
  const RobotSetup& r = robot("hrp2");
  const std::string ok = validCsv(r);
  ASSERT_NO_THROW(parseMotionCsv(r.model, ok, "motion.csv"));
  const int nq = r.model.nq();
  // Unknown joint in the header (column 3).
  expectCsvError(r, replaceCell(ok, 1, 3, "KNEE_OF_ANOTHER_ROBOT"), "motion.csv:1:3: unknown joint 'KNEE_OF_ANOTHER_ROBOT'");
  // Duplicate joint column.
  expectCsvError(r, replaceCell(ok, 1, 3, r.model.jointNames()[0]), "motion.csv:1:3: duplicate column");
  // Time column missing.
  expectCsvError(r, replaceCell(ok, 1, 1, "time"), "motion.csv:1:1: first column must be `t`");
  // Non-increasing time on line 5 (4th data row): equal to the previous.
  expectCsvError(r, replaceCell(ok, 5, 1, "0.2"), "motion.csv:5:1: time 0.2 is not greater");
  // Value outside the joint limits: RLEG_JOINT3 (knee, column 5) below its lower limit.
  expectCsvError(r, replaceCell(ok, 4, 5, "-0.5"), "motion.csv:4:5: joint 'RLEG_JOINT3' = -0.5 is outside its limits");
  // Non-numeric and non-finite cells.
  expectCsvError(r, replaceCell(ok, 3, 7, "abc"), "motion.csv:3:7: column 'RLEG_JOINT5': not a number: 'abc'");
  expectCsvError(r, replaceCell(ok, 3, 7, "0.1x"), "motion.csv:3:7:");
  expectCsvError(r, replaceCell(ok, 6, 2, "nan"), "motion.csv:6:2: column 'RLEG_JOINT0': non-finite");
  expectCsvError(r, replaceCell(ok, 6, 2, ""), "motion.csv:6:2: column 'RLEG_JOINT0': not a number");
  // Wrong column count.
  {
    std::string bad = ok;
    bad.insert(bad.find('\n', bad.find('\n') + 1), ",0.0");  // extra cell on line 2
    expectCsvError(r, bad, "motion.csv:2: expected " + std::to_string(nq + 1) + " columns (as the header), got " +
                               std::to_string(nq + 2));
  }
  // Too few samples.
  expectCsvError(r, validCsv(r, 1), "too few samples: 1 data rows");
  MotionCsvReadOptions need10;
  need10.min_samples = 10;
  expectCsvError(r, ok, "too few samples: 8 data rows, need at least 10", need10);
  // Missing joint without a default posture; accepted with one.
  {
    std::string header_only_some = "t,RLEG_JOINT0\n0,0\n0.1,0\n";
    expectCsvError(r, header_only_some, "motion.csv:1: no column for joint 'RLEG_JOINT1'");
    MotionCsvReadOptions o;
    o.default_posture = r.half_sitting;
    const MotionCsvData d = parseMotionCsv(r.model, header_only_some, "m.csv", o);
    EXPECT_EQ(d.missing_joints.size(), static_cast<std::size_t>(nq - 1));
    EXPECT_EQ(d.q(3, 1), r.half_sitting[3]);
  }
  // Incomplete base columns.
  expectCsvError(r, replaceCell(ok, 1, 2, "base.x"), "incomplete base columns: missing base.y");
  expectCsvError(r, "", "empty file");
}

TEST(MotionCsv, BaseColumnsMustKeepTheRootFixedAndBeUnitQuaternions) {
  const GeneratedMotion& g = shippedMotion("jvrc1_lower_com");
  const RobotSetup& r = robot("jvrc1");
  const std::string text = formatMotionCsv(r.model, g.motion, 0.1);
  const int nq = r.model.nq();
  // Move the base 1 cm on line 10 without changing the joints: the right sole would move.
  std::istringstream in(text);
  std::string l;
  for (int i = 1; i <= 10; ++i) std::getline(in, l);
  std::stringstream ss(l);
  std::vector<std::string> cells;
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  const double bx = std::stod(cells[static_cast<std::size_t>(nq + 1)]);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", bx + 0.01);
  const std::string moved = replaceCell(text, 10, nq + 2, buf);
  MotionCsvLoadOptions o = optionsLike(g.motion);
  try {
    motionFromCsvData(r.model, parseMotionCsv(r.model, moved, "sway.csv"), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // Line 10 of the file (header = line 1): the 9th data row.
    EXPECT_NE(std::string(e.what()).find("sway.csv:10: (t = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("data row 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("root link 'R_ANKLE_P_S' moved by 0.01"), std::string::npos) << e.what();
  }
  // Non-unit quaternion (qw column).
  expectCsvError(r, replaceCell(text, 3, nq + 5, "0.5"), ":3:" + std::to_string(nq + 5) + ": base quaternion");
  // No base columns and no root pose: cannot place the root.
  const std::string no_base = formatMotionCsv(r.model, g.motion, 0.1, false);
  EXPECT_THROW(motionFromCsvData(r.model, parseMotionCsv(r.model, no_base, "nb.csv"), o), InputError);
  o.has_root_pose = true;
  o.root_pose = g.motion.root_pose;
  EXPECT_LT(maxDifference(g.motion, motionFromCsvData(r.model, parseMotionCsv(r.model, no_base, "nb.csv"), o)), 1e-6);
  // More control points than samples: the fit is ill-posed, the message names the file.
  o.spline.control_points = 40;
  try {
    motionFromCsvData(r.model, parseMotionCsv(r.model, no_base, "nb.csv"), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nb.csv: "), std::string::npos) << e.what();
  }
  EXPECT_THROW(readMotionCsv(r.model, "/nonexistent/motion.csv"), InputError);
}

// ---- Issue 10 §3: CSV motions are reproduced, not approximated silently.

namespace {

/// The motion, built here: HRP-2, 2 s at 1 kHz, the waist swaying laterally +-4 cm at
/// 1.5 Hz (both legs as a parallelogram: hip roll -a, ankle roll +a, so the feet stay flat),
/// started smoothly from rest by a minimum-jerk window (0.5 s ramps). 17-digit CSV text.
struct SwayCsv {
  std::string text;
  double amplitude = 0.0;  // roll amplitude [rad]
};

SwayCsv waistSwayCsv(const RobotSetup& r, double step_joint_jump = 0.0) {
  SwayCsv out;
  out.amplitude = 0.04 / 0.6;  // ~4 cm of waist motion for a ~0.6 m leg
  std::ostringstream os;
  os.precision(17);
  os << "t";
  for (const auto& n : r.model.jointNames()) os << "," << n;
  os << "\n";
  const double T = 2.0, f = 1.5;
  for (int i = 0; i <= 2000; ++i) {
    const double t = T * i / 2000.0;
    const double a = out.amplitude * minimumJerkWindow(t, T, 0.5)[0] * std::sin(2 * M_PI * f * t);
    Eigen::VectorXd q = r.half_sitting;
    for (const char* leg : {"RLEG", "LLEG"}) {
      q[r.model.jointIndex(std::string(leg) + "_JOINT1")] -= a;
      q[r.model.jointIndex(std::string(leg) + "_JOINT5")] += a;
    }
    if (step_joint_jump != 0.0 && t >= 1.0) q[r.model.jointIndex("RLEG_JOINT3")] += step_joint_jump;
    os << t;
    for (int j = 0; j < r.model.nq(); ++j) os << "," << q[j];
    os << "\n";
  }
  out.text = os.str();
  return out;
}

MotionCsvLoadOptions swayOptions(const RobotSetup& r) {
  MotionCsvLoadOptions o;
  o.root_link = r.info.right_sole;
  o.has_root_pose = true;
  o.root_pose = r.right_sole_pose;
  return o;  // default spline: degree 5, one span per 0.2 s; default tolerance 1e-4 rad / m
}

}  // namespace

TEST(MotionCsvFit, RefinesTheKnotsUntilTheSamplesAreReproduced) {
  const RobotSetup& r = robot("hrp2");
  const MotionCsvData data = parseMotionCsv(r.model, waistSwayCsv(r).text, "sway.csv");
  MotionCsvLoadOptions o = swayOptions(r);

  // The waist really sways +-4 cm (so the fit problem is the issue's).
  {
    const FixedRoot root(r.model, o.root_link, o.root_pose);
    Data<double> d(r.model);
    double y_min = 1e9, y_max = -1e9;
    for (Eigen::Index i = 0; i < data.q.cols(); ++i) {
      forwardKinematics(r.model, root, d, data.q.col(i));
      const double y = urdfRootPose(r.model, d).translation.y();
      y_min = std::min(y_min, y);
      y_max = std::max(y_max, y);
    }
    EXPECT_NEAR(0.5 * (y_max - y_min), 0.04, 0.008);
  }

  // Without refinement, the default 0.2 s spans do not reproduce it (the silent error).
  o.fit.refine = false;
  const FittedCsvMotion coarse = fitCsvMotion(r.model, data, o);
  std::printf("default knots (%d control points): joint %.3g rad (%s, t = %.3f s), base %.3g m / %.3g rad, "
              "acceleration error %.3g rad/s^2 (data max %.3g)\n",
              coarse.motion.trajectory.numControlPoints(), coarse.fit.error.max_joint_rad, coarse.fit.error.joint.c_str(),
              coarse.fit.error.t_joint, coarse.fit.error.max_base_m, coarse.fit.error.max_base_rad,
              coarse.fit.error.max_acceleration_error, coarse.fit.error.max_data_acceleration);
  EXPECT_GT(coarse.fit.error.max_joint_rad, 1e-3);

  // With refinement (the default): every sample within 1e-4 rad / 1e-4 m, measured here again
  // independently of the loader's own figures.
  o.fit.refine = true;
  const FittedCsvMotion fine = fitCsvMotion(r.model, data, o);
  std::printf("refined (%d rounds, %d control points): joint %.3g rad (%s), base %.3g m / %.3g rad, "
              "acceleration error %.3g rad/s^2 on %d samples\n",
              fine.fit.refinements, fine.motion.trajectory.numControlPoints(), fine.fit.error.max_joint_rad,
              fine.fit.error.joint.c_str(), fine.fit.error.max_base_m, fine.fit.error.max_base_rad,
              fine.fit.error.max_acceleration_error, fine.fit.error.acceleration_samples);
  EXPECT_GT(fine.fit.refinements, 0);
  EXPECT_EQ(fine.fit.initial_error.max_joint_rad, coarse.fit.error.max_joint_rad);
  double max_err = 0;
  for (Eigen::Index i = 0; i < data.q.cols(); ++i)
    max_err = std::max(max_err, (fine.motion.position(data.times[static_cast<std::size_t>(i)]) - data.q.col(i))
                                    .cwiseAbs()
                                    .maxCoeff());
  EXPECT_LE(max_err, 1e-4);
  EXPECT_NEAR(max_err, fine.fit.error.max_joint_rad, 1e-15);
  EXPECT_LE(fine.fit.error.max_base_m, 1e-4);
  EXPECT_LE(fine.fit.error.max_base_rad, 1e-4);

  // Boundary behaviour: the refined fit starts with the data's acceleration (second differences
  // of the samples, step 1 ms), the coarse one does not.
  const Eigen::Index hip = r.model.jointIndex("RLEG_JOINT1");
  double data_scale = 0, fine_start = 0, coarse_start = 0;
  for (std::size_t i = 1; i + 1 < data.times.size(); ++i) {
    const double h = data.times[i + 1] - data.times[i];
    const double fd = (data.q(hip, static_cast<Eigen::Index>(i + 1)) - 2 * data.q(hip, static_cast<Eigen::Index>(i)) +
                       data.q(hip, static_cast<Eigen::Index>(i - 1))) / (h * h);
    data_scale = std::max(data_scale, std::abs(fd));
    if (data.times[i] > 0.05) continue;  // the first 50 ms
    fine_start = std::max(fine_start, std::abs(fine.motion.acceleration(data.times[i])[hip] - fd));
    coarse_start = std::max(coarse_start, std::abs(coarse.motion.acceleration(data.times[i])[hip] - fd));
  }
  std::printf("hip roll acceleration error in the first 50 ms: coarse %.3g, refined %.3g rad/s^2 (max |q''| %.3g)\n",
              coarse_start, fine_start, data_scale);
  EXPECT_LE(fine_start, 0.02 * data_scale);
  EXPECT_GT(coarse_start, 5 * fine_start);
}

TEST(MotionCsvFit, FailsNamingTheJointAndTimeWhenTheSamplesCannotBeReproduced) {
  const RobotSetup& r = robot("hrp2");
  // A 2 mrad jump of the right knee at t = 1 s: no spline reproduces a discontinuity.
  const MotionCsvData data = parseMotionCsv(r.model, waistSwayCsv(r, 2e-3).text, "jump.csv");
  try {
    fitCsvMotion(r.model, data, swayOptions(r));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    std::printf("%s\n", what.c_str());
    EXPECT_NE(what.find("jump.csv: "), std::string::npos) << what;
    EXPECT_NE(what.find("RLEG_JOINT3"), std::string::npos) << what;
    // The worst sample is next to the jump (the last samples before t = 1 s).
    EXPECT_TRUE(what.find("t = 0.99") != std::string::npos || what.find("t = 1.00") != std::string::npos) << what;
  }
  // The cap bounds the work, with its own message.
  MotionCsvLoadOptions o = swayOptions(r);
  o.fit.max_control_points = 20;
  try {
    fitCsvMotion(r.model, data, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cap of 20"), std::string::npos) << e.what();
  }
}

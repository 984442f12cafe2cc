// The sway repair (examples/hrp2_sway_repair.yaml, issue 12), in the style of
// test_shipped_scenarios.cpp: the imposed sway (examples/hrp2_sway_wide_infeasible.yaml) is
// infeasible per instant (the diagnosis: no forces exist at the crests, the CoP outside the feet),
// and the repaired motion, optimized as close to it as it can in int |q - q_ref|^2, is solved and
// holds densely: the force layer's dense check, the trajectory's (limits, torques, drift, the CoM
// goal), and a second method, the per-instant diagnosis of the repaired motion itself (forces exist
// at every instant at the scenario's mu). The repair is a repair: the motion still sways, by less
// than the imposed amplitude.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/forces/friction_diagnosis.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/trajectory_run.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "io_test_paths.hpp"

namespace contacto::testing {
namespace {

std::vector<double> denseTimes(double t0, double t1, double rate) {
  const int n = static_cast<int>(std::ceil((t1 - t0) * rate));
  std::vector<double> t(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) t[static_cast<std::size_t>(i)] = t0 + (t1 - t0) * i / n;
  return t;
}

/// max_t |CoM_y(t) - CoM_y(0)| of a joint motion (real time) on the given times.
double lateralAmplitude(const Model& model, const FixedRoot& root, const BSpline& motion, const std::vector<double>& times) {
  Data<double> d(model);
  forwardKinematics(model, root, d, motion.evaluate(times.front()));
  const double y0 = centerOfMass(model, d).y();
  double a = 0.0;
  for (double t : times) {
    forwardKinematics(model, root, d, motion.evaluate(t));
    a = std::max(a, std::abs(centerOfMass(model, d).y() - y0));
  }
  return a;
}

TEST(SwayRepair, TheImposedSwayIsInfeasibleAndTheRepairedOneHoldsDensely) {
  // The imposed motion: no contact forces at all at some instants (CoP outside the support polygon).
  const io::Scenario imposed = io::loadScenario(examplesDir() / "hrp2_sway_wide_infeasible.yaml");
  const io::ScenarioProblem pb = io::buildScenarioProblem(imposed);
  const FrictionDiagnosis bad = diagnoseFriction(pb.input, denseTimes(pb.input.motion.t0(), pb.input.motion.t1(), 100.0));
  std::cout << "[ imposed ] per-instant feasible " << bad.per_instant_feasible << ", forces exist " << bad.forces_exist
            << ", first infeasible t " << bad.first_infeasible_t << " s\n";
  EXPECT_FALSE(bad.per_instant_feasible);
  EXPECT_FALSE(bad.forces_exist);
  const FixedRoot root(*pb.input.model, pb.input.root_link, pb.input.root_pose);
  const double imposedAmplitude =
      lateralAmplitude(*pb.input.model, root, pb.input.motion, denseTimes(pb.input.motion.t0(), pb.input.motion.t1(), 200.0));

  // The repair, as shipped (~18 s CPU, 21 exchange rounds; 119 s before the session-6 exchange
  // settings, docs/benchmarks.md "Whole trajectory solves"). No reduced variant: with 12 intervals
  // instead of 16 the solve hit the 300 s CPU limit, and without velocity / torque limits it still
  // took 86 s (measured before those settings; docs/trajectory.md "Sway repair").
  const io::Scenario sc = io::loadScenario(examplesDir() / "hrp2_sway_repair.yaml");
  ASSERT_EQ(sc.motion.source, io::MotionSource::Optimized);
  const io::TrajectoryRun run = io::solveOptimizedMotion(sc);
  const ForceOptimizationInput& in = run.problem->input;
  const ForceOptimizationResult& r = *run.result;
  ASSERT_EQ(r.solver.status, nlp::SolverStatus::Solved) << r.solver.message;
  ForceEvaluator ev(in, r.force_spline);
  std::vector<double> times = denseTimes(in.motion.t0(), in.motion.t1(), 1000.0);
  const DenseCheck dc = denseCheck(ev, in, r, times);
  const TrajectorySetup& st = *run.setup;
  for (double c : st.cuts) times.push_back(c * run.trajectory.duration);
  const TrajectoryCheck tc = checkTrajectory(st.model, st.root, st.contact_set, st.contacts, *run.trajectory.q,
                                             *run.trajectory.ftilde, run.trajectory.duration, times, st.settings.limits);
  const double repairedAmplitude = lateralAmplitude(st.model, st.root, in.motion, denseTimes(in.motion.t0(), in.motion.t1(), 200.0));
  std::cout << "[ repaired, " << st.intervalCount() << " intervals ] " << r.exchange_rounds << " rounds, "
            << r.solver.iterations << " iterations, objective " << r.solver.objective << ", solve " << r.solve_time_s
            << " s; min cone margin " << dc.min_cone_margin << " N, min f_n " << dc.min_normal_force
            << " N; joint limit violation " << tc.max_joint_limit_violation << ", velocity ratio "
            << tc.max_velocity_limit_ratio << ", torque ratio " << tc.max_torque_limit_ratio << ", drift "
            << tc.max_contact_drift_m << " m; CoM lateral amplitude " << repairedAmplitude << " m (imposed "
            << imposedAmplitude << " m)\n";
  EXPECT_LE(dc.max_fed_residual, 1e-9 * in.model->weight());
  EXPECT_GE(dc.min_cone_margin, -1e-6);
  EXPECT_GE(dc.min_normal_force, -1e-6);
  EXPECT_LE(tc.max_joint_limit_violation, st.settings.exchange_tolerance + 1e-8);
  EXPECT_LE(tc.max_velocity_limit_ratio, 1.0 + 1e-6);
  EXPECT_LE(tc.max_torque_limit_ratio, 1.0 + 1e-4);
  EXPECT_LE(tc.max_contact_drift_m, st.settings.drift_tolerance * (1.0 + 1e-3));

  // Second method: the per-instant diagnosis of the repaired motion (its own LPs, no splines of f).
  const FrictionDiagnosis good = diagnoseFriction(in, denseTimes(in.motion.t0(), in.motion.t1(), 100.0));
  std::cout << "[ repaired ] per-instant feasible " << good.per_instant_feasible << ", max mu*(t) "
            << good.max_instant_mu << " (scenario mu " << good.scenario_mu << ")\n";
  EXPECT_TRUE(good.forces_exist);
  EXPECT_TRUE(good.per_instant_feasible);

  // A repair, not a standstill: it still sways, less than imposed.
  EXPECT_LT(repairedAmplitude, imposedAmplitude);
  EXPECT_GT(repairedAmplitude, 0.5 * imposedAmplitude);
}

io::Scenario parseText(const std::string& text) {
  return io::parseScenario(text, (examplesDir() / "bad.yaml").string(), examplesDir());
}

std::string replacedOnce(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << "test setup: '" << from << "' not found";
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

// constraints.formulation of a motion.optimized scenario reaches the trajectory problem (no silent
// continuous-min): sampled with its sample count, hull; the friction margin; the initial guess.
TEST(SwayRepair, FormulationMarginAndInitialGuessReachTheTrajectorySettings) {
  const std::string text = readText(examplesDir() / "hrp2_sway_repair.yaml");
  const TrajectorySettings shipped = io::trajectorySettings(parseText(text));
  EXPECT_EQ(shipped.formulation, ConstraintFormulation::ContinuousMin);
  EXPECT_TRUE(shipped.start_from_reference);
  EXPECT_EQ(shipped.friction, FrictionModel::Pyramid);
  EXPECT_DOUBLE_EQ(shipped.friction_margin, 1e-3);  // constraints.margin's default
  const TrajectorySettings sampled = io::trajectorySettings(parseText(replacedOnce(
      text, "  friction: pyramid", "  formulation: sampled\n  samples_per_interval: 3\n  margin: 0.002\n  friction: pyramid")));
  EXPECT_EQ(sampled.formulation, ConstraintFormulation::Sampled);
  EXPECT_EQ(sampled.samples_per_interval, 3);
  EXPECT_DOUBLE_EQ(sampled.friction_margin, 0.002);
  const TrajectorySettings hull =
      io::trajectorySettings(parseText(replacedOnce(text, "  friction: pyramid", "  formulation: hull\n  friction: pyramid")));
  EXPECT_EQ(hull.formulation, ConstraintFormulation::Hull);
  // initial_guess: reference without a reference motion: an input error naming the field.
  const std::string noRef = replacedOnce(readText(examplesDir() / "hrp2_squat_trajopt.yaml"), "initial_guess: posture",
                                         "initial_guess: reference");
  try {
    parseText(noRef);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("initial_guess"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace contacto::testing

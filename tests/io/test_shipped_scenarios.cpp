// Every shipped scenario (examples/*.yaml) end to end, as `contacto solve` runs it: solved,
// Newton-Euler residual <= 1e-9 of the weight at every dense sample, and, for the continuous
// formulations, dense cone margin and normal force >= -1e-6 N (exact functions at 1 kHz plus
// every interval's critical points). The infeasible example is reported infeasible, with its
// own formulation and with continuous-min.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/forces/force_evaluation.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/trajectory_run.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "io_test_paths.hpp"

namespace contacto::testing {
namespace {

std::vector<double> denseTimes(const ForceOptimizationInput& in, double rate = 1000.0) {
  const double T = in.motion.t1() - in.motion.t0();
  const int n = static_cast<int>(std::ceil(T * rate));
  std::vector<double> t(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) t[static_cast<std::size_t>(i)] = in.motion.t0() + T * i / n;
  t.back() = in.motion.t1();  // T n / n is not always T (an optimized duration: measured 1 ulp beyond)
  return t;
}

std::vector<std::filesystem::path> shippedScenarios() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(examplesDir()))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool continuous(ConstraintFormulation f) {
  return f == ConstraintFormulation::ContinuousMin || f == ConstraintFormulation::ContinuousCritical;
}

TEST(ShippedScenarios, AreSolvedAndHoldDensely) {
  const auto files = shippedScenarios();
  ASSERT_GE(files.size(), 6u);
  int checked = 0;
  for (const auto& file : files) {
    const std::string name = file.stem().string();
    if (name.find("infeasible") != std::string::npos) continue;
    SCOPED_TRACE(name);
    const io::Scenario sc = io::loadScenario(file);
    if (sc.motion.source == io::MotionSource::Optimized) continue;  // the next test
    const io::ScenarioProblem pb = io::buildScenarioProblem(sc);
    const ForceOptimizationInput& in = pb.input;
    const ForceOptimizationResult r = optimizeForces(in);
    ASSERT_TRUE(nlp::isSolved(r.solver.status)) << nlp::toString(r.solver.status) << " " << r.solver.message;
    ForceEvaluator ev(in, r.force_spline);
    const DenseCheck dc = denseCheck(ev, in, r, denseTimes(in));
    const double weight = in.model->weight();
    std::cout << "[ " << name << " ] " << toString(in.settings.formulation) << ", " << r.exchange_rounds
              << " rounds, " << r.solver.iterations << " iterations, " << r.constraints << " rows, setup "
              << r.setup_time_s << " s, solve " << r.solve_time_s << " s; max FED residual " << dc.max_fed_residual
              << " N (" << dc.max_fed_residual / weight << " of the weight), min f_n " << dc.min_normal_force
              << " N, min cone margin " << dc.min_cone_margin << " N\n";
    EXPECT_LE(dc.max_fed_residual, 1e-9 * weight);
    EXPECT_GT(dc.samples, 1000);
    if (continuous(in.settings.formulation)) {
      EXPECT_GE(dc.min_cone_margin, -1e-6);
      EXPECT_GE(dc.min_normal_force, -1e-6);
    }
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

// The exchange rounds are strictly convex QPs solved by the dual active-set method; the same
// loop with IPOPT per round (the earlier path) is a second method: same status, objectives
// within 1e-6 relative (both meet the exchange tolerance; the cut sets may differ slightly).
TEST(ShippedScenarios, ActiveSetRoundsAgreeWithIpoptRounds) {
  int compared = 0;
  for (const auto& file : shippedScenarios()) {
    const std::string name = file.stem().string();
    const io::Scenario sc = io::loadScenario(file);
    if (sc.motion.source == io::MotionSource::Optimized) continue;  // trajectory optimization: its own test
    const io::ScenarioProblem pb = io::buildScenarioProblem(sc);
    if (!continuous(pb.input.settings.formulation) || pb.input.settings.strategy != ContinuousStrategy::Exchange)
      continue;
    SCOPED_TRACE(name);
    ForceOptimizationInput by_ipopt = pb.input;
    by_ipopt.settings.exchange_by_ipopt = true;
    const ForceOptimizationResult a = optimizeForces(pb.input), b = optimizeForces(by_ipopt);
    std::cout << "[ " << name << " ] active set: " << a.exchange_rounds << " rounds, " << a.solver.iterations
              << " changes, objective " << a.solver.objective << "; IPOPT: " << b.exchange_rounds << " rounds, "
              << b.solver.iterations << " iterations, objective " << b.solver.objective << "\n";
    EXPECT_EQ(a.solver.status, b.solver.status);
    if (nlp::isSolved(b.solver.status)) {
      EXPECT_NEAR(a.solver.objective, b.solver.objective, 1e-6 * std::abs(b.solver.objective));
    }
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

// motion.optimized examples (trajectory optimization): solved; the force layer's dense check of
// the optimized splines (friction, Newton-Euler) and the trajectory's (limits exact per piece,
// torques and drift densely, the CoM goal by forward kinematics).
TEST(ShippedScenarios, OptimizedMotionsAreSolvedAndHoldDensely) {
  int checked = 0;
  for (const auto& file : shippedScenarios()) {
    const io::Scenario sc = io::loadScenario(file);
    if (sc.motion.source != io::MotionSource::Optimized) continue;
    const std::string name = file.stem().string();
    if (name == "hrp2_sway_repair") continue;  // ~2 min: solved and checked once, by test_sway_repair.cpp
    SCOPED_TRACE(name);
    const io::TrajectoryRun run = io::solveOptimizedMotion(sc);
    const ForceOptimizationInput& in = run.problem->input;
    const ForceOptimizationResult& r = *run.result;
    ASSERT_EQ(r.solver.status, nlp::SolverStatus::Solved) << r.solver.message;
    ForceEvaluator ev(in, r.force_spline);
    std::vector<double> times = denseTimes(in);
    const DenseCheck dc = denseCheck(ev, in, r, times);
    const double weight = in.model->weight();
    const TrajectorySetup& st = *run.setup;
    for (double c : st.cuts) times.push_back(c * run.trajectory.duration);
    const TrajectoryCheck tc = checkTrajectory(st.model, st.root, st.contact_set, st.contacts, *run.trajectory.q,
                                               *run.trajectory.ftilde, run.trajectory.duration, times, st.settings.limits);
    std::cout << "[ " << name << " ] " << r.exchange_rounds << " rounds, " << r.solver.iterations << " iterations, "
              << r.solve_time_s << " s; max FED residual " << dc.max_fed_residual << " N, min cone margin "
              << dc.min_cone_margin << " N; joint limit violation " << tc.max_joint_limit_violation
              << ", velocity ratio " << tc.max_velocity_limit_ratio << ", torque ratio " << tc.max_torque_limit_ratio
              << ", drift " << tc.max_contact_drift_m << " m\n";
    EXPECT_LE(dc.max_fed_residual, 1e-9 * weight);
    EXPECT_GE(dc.min_cone_margin, -1e-6);
    EXPECT_GE(dc.min_normal_force, -1e-6);
    // Exact joint limits: held to the exchange's tolerance (1e-6 rad) plus IPOPT's bound relaxation.
    EXPECT_LE(tc.max_joint_limit_violation, st.settings.exchange_tolerance + 1e-8);
    EXPECT_LE(tc.max_velocity_limit_ratio, 1.0 + 1e-6);
    EXPECT_LE(tc.max_torque_limit_ratio, 1.0 + 1e-4);
    // The drift rows hold (1 - drift_margin) eps on their Taylor model: the exact drift stays within eps.
    EXPECT_LE(tc.max_contact_drift_m, st.settings.drift_tolerance);
    if (st.settings.duration_free) {  // hrp2_fast_squat_trajopt: shortened until a limit binds
      std::cout << "  duration " << run.trajectory.duration << " s in [" << st.settings.duration_min << ", "
                << st.settings.duration_max << "] from " << st.settings.duration << " s\n";
      EXPECT_GE(run.trajectory.duration, st.settings.duration_min * (1.0 - 1e-8));
      EXPECT_LE(run.trajectory.duration, st.settings.duration_max * (1.0 + 1e-8));
      EXPECT_LT(run.trajectory.duration, st.settings.duration);
      EXPECT_GE(std::max(tc.max_torque_limit_ratio, tc.max_velocity_limit_ratio), 0.99);  // a limit is active
    }
    // Rest at both ends, the start posture, and the CoM goal by forward kinematics of the end posture.
    const BSpline& Q = *run.trajectory.q;
    for (double sEnd : {0.0, 1.0})
      for (int order : {1, 2}) EXPECT_LT(Q.evaluate(sEnd, order).cwiseAbs().maxCoeff(), 1e-9) << sEnd << " " << order;
    EXPECT_LT((Q.evaluate(0.0) - st.q0).cwiseAbs().maxCoeff(), 1e-12);
    Data<double> d(st.model);
    forwardKinematics(st.model, st.root, d, st.q0);
    const Eigen::Vector3d com0 = centerOfMass(st.model, d);
    forwardKinematics(st.model, st.root, d, Q.evaluate(1.0));
    const Eigen::Vector3d com1 = centerOfMass(st.model, d);
    // IPOPT relaxes bounds by 1e-8 relative (bound_relax_factor): the goal box holds to that.
    EXPECT_LE((com1 - com0 - st.settings.com_offset).cwiseAbs().maxCoeff(), st.settings.com_tolerance + 1e-7);
    for (const PoseGoal& g : st.settings.tracking.poses) {  // goals.poses, by forward kinematics
      const PoseGoalError e = poseGoalErrorAt(st.model, st.root, *run.trajectory.q, g);
      std::cout << "  pose goal " << g.link << ": position error " << e.position << " m (tolerance "
                << g.position_tolerance << "), orientation error " << e.orientation << " rad\n";
      EXPECT_LE(e.position, g.position_tolerance + 1e-7) << g.link;
      if (g.orientation) {
        EXPECT_LE(e.orientation, g.orientation_tolerance + 1e-7) << g.link;
      }
    }
    ++checked;
  }
  EXPECT_GE(checked, 4);  // hrp2_squat_trajopt, hrp2_squat_reach_trajopt, jvrc1_squat_trajopt, hrp2_fast_squat_trajopt
}

TEST(ShippedScenarios, TheInfeasibleExampleIsReportedInfeasible) {
  const io::Scenario sc = io::loadScenario(examplesDir() / "hrp2_sway_infeasible.yaml");
  const io::ScenarioProblem pb = io::buildScenarioProblem(sc);
  for (const auto f : {pb.input.settings.formulation, ConstraintFormulation::ContinuousMin}) {
    ForceOptimizationInput in = pb.input;
    in.settings.formulation = f;
    const ForceOptimizationResult r = optimizeForces(in);
    std::cout << "[ infeasible, " << toString(f) << " ] " << nlp::toString(r.solver.status) << " after "
              << r.solver.iterations << " iterations\n";
    EXPECT_EQ(r.solver.status, nlp::SolverStatus::Infeasible) << toString(f);
  }
}

}  // namespace
}  // namespace contacto::testing

// The trajectory NLP (trajectory_problem.hpp): exact first derivatives of every row kind and of the
// cost against central differences, and the HRP-2 squat solved end to end, checked densely with the
// exact functions (no Taylor series): friction cones, Newton–Euler, joint / velocity / torque
// limits, the held foot's drift, the CoM goal, rest at both ends.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "contacto/nlp/variable_layout.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/spline/gauss_legendre.hpp"
#include "contacto/trajectory/tracking.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"
#include "testing/allocation_counter.hpp"
#include "testing/data.hpp"
#include "testing/standing_robot.hpp"

using namespace contacto;
using contacto::testing::robotFile;

namespace {

using Robot = contacto::testing::StandingRobot;

TrajectorySettings squatSettings() {
  TrajectorySettings s;
  s.duration = 2.2;
  s.com_offset = Eigen::Vector3d(0, 0, -0.10);
  s.weight_torque = 0.1;
  return s;
}

/// The tracking terms of examples/hrp2_sway_repair.yaml's kind (tracking.hpp): w_ref int |q - q_ref|^2
/// on a reference away from q0 (degree 3, 7 control points, its own knots) and, with a fixed
/// duration (a free one excludes pose goals), a left-wrist pose goal with orientation mid-motion
/// and a position-only chest goal at the end.
void addTracking(TrajectorySettings& s, const Eigen::VectorXd& q0) {
  const int n = 7;
  Eigen::MatrixXd P(q0.size(), n);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index c = 0; c < q0.size(); ++c)
      P(c, i) = q0[c] + 0.1 * std::sin(0.9 * i + 0.4 * static_cast<double>(c));
  s.tracking.weight_reference = 2.5;
  s.tracking.reference = BSpline(3, BSpline::clampedUniformKnots(3, n, 0.0, 1.0), P);
  if (s.duration_free) return;
  PoseGoal hand;
  hand.link = "LARM_LINK6";
  hand.point = Eigen::Vector3d(0.02, -0.01, -0.1);
  hand.s = 0.55;
  hand.position = Eigen::Vector3d(0.3, 0.25, 0.9);
  hand.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  PoseGoal chest;
  chest.link = "CHEST_LINK1";
  chest.s = 1.0;
  chest.position = Eigen::Vector3d(0.0, 0.1, 1.0);
  s.tracking.poses = {hand, chest};
}

}  // namespace

TEST(TrajectoryProblem, FirstDerivativesOfEveryRowKindAndTheCostMatchCentralDifferences) {
  const Robot hrp2("hrp2");
  TrajectorySettings s = squatSettings();
  s.intervals = 3;  // keeps the n finite differences cheap; the structure is the same
  s.weight_jerk = 1e-3;
  const auto setup = hrp2.setup(s);
  TrajectoryEvaluation e(setup);
  const auto families = makeTrajectoryFamilies(e);
  ASSERT_EQ(families.size(), 5u);  // friction, torque, drift, joint position, joint velocity (exact)
  const Eigen::VectorXd x = contacto::testing::perturbedStart(e);
  for (const auto& family : families) {
    // Two cuts per slot, away from the midpoint; cone cuts in an arbitrary direction.
    sip::CutSet cuts({family->slotCount()});
    for (std::size_t slot = 0; slot < family->slotCount(); ++slot) {
      const double h = family->halfWidth(slot);
      cuts.add(0, slot, sip::Cut{-0.7 * h, 0.4}, h);
      cuts.add(0, slot, sip::Cut{0.45 * h, -2.0}, h);
    }
    TrajectorySubproblem sub(e, {family.get()});
    nlp::Problem& problem = sub.assemble(cuts, x);
    const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
    const nlp::DerivativeCheckResult r = nlp::checkDerivatives(problem, x, lambda, 1.0, 1e-6);
    std::printf("%s: rows %ld, jacobian max abs %.3g rel %.3g (row %ld col %ld), gradient abs %.3g rel %.3g\n",
                std::string(family->name()).c_str(), static_cast<long>(problem.numConstraints()), r.jacobian.max_abs,
                r.jacobian.max_rel, static_cast<long>(r.jacobian.worst_row), static_cast<long>(r.jacobian.worst_col),
                r.gradient.max_abs, r.gradient.max_rel);
    EXPECT_LT(r.jacobian.max_rel, 1e-5) << family->name();
    EXPECT_LT(r.gradient.max_rel, 1e-5) << family->name();
  }
}

// The round NLP's callbacks (what IPOPT calls every iteration) once the problem is assembled (team
// rule: no allocation in solver callbacks): every row kind with cuts, the effort cost's grouped
// rank-k Hessian (forces and torques weighted), fixed and free duration, each without and with the
// tracking terms (the reference cost; pose goals with the fixed duration only, as a free one excludes
// them). A new x each repetition, so the models are recomputed, not a cache hit.
TEST(TrajectoryProblem, RoundCallbacksAllocateNothing) {
  const Robot hrp2("hrp2");
  for (const bool free_duration : {false, true})
    for (const bool tracking : {false, true}) {
      TrajectorySettings s = squatSettings();
      s.intervals = 3;
      s.weight_jerk = 1e-3;
      if (free_duration) {
        s.duration_free = true;
        s.duration_min = 0.5;
        s.duration_max = 4.0;
        s.weight_duration = 0.3;
      }
      if (tracking) addTracking(s, hrp2.q0);
      const std::string label = std::string(free_duration ? "free" : "fixed") + " duration" +
                                (tracking ? (free_duration ? ", reference" : ", reference + pose goals") : "");
      const auto setup = hrp2.setup(s);
      TrajectoryEvaluation e(setup);
      const auto families = makeTrajectoryFamilies(e);
      std::vector<const TrajectoryFamily*> all;
      std::vector<std::size_t> slots;
      for (const auto& f : families) all.push_back(f.get()), slots.push_back(f->slotCount());
      sip::CutSet cuts(slots);
      for (std::size_t k = 0; k < families.size(); ++k)
        for (std::size_t slot = 0; slot < families[k]->slotCount(); ++slot) {
          const double h = families[k]->halfWidth(slot);
          cuts.add(k, slot, sip::Cut{-0.7 * h, 0.4}, h);
          cuts.add(k, slot, sip::Cut{0.45 * h, -2.0}, h);
        }
      Eigen::VectorXd x = contacto::testing::perturbedStart(e);
      TrajectorySubproblem sub(e, all);
      nlp::Problem& problem = sub.assemble(cuts, x);
      if (tracking) {  // the terms this case is about are in the round's problem
        bool reference = false, poses = false;
        for (std::size_t k = 0; k < problem.numCostTerms(); ++k) reference |= problem.costTerm(k).name() == "reference";
        for (std::size_t k = 0; k < problem.numConstraintSets(); ++k)
          poses |= problem.constraintSet(k).name() == "pose_goals";
        ASSERT_TRUE(reference) << label;
        ASSERT_EQ(poses, !free_duration) << label;
      }
      const Eigen::Index n = problem.numVariables(), m = problem.numConstraints();
      Eigen::VectorXd grad(n), g(m), jv(problem.jacobianNonZeros()), hv(problem.hessianNonZeros());
      const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(m, -1.0, 0.5);
      // Allocations of each callback: setVariables, objective, gradient, constraints, Jacobian, Hessian.
      std::size_t counts[6] = {};
      auto round = [&] {
        std::size_t c0 = contacto::testing::allocationCount();
        auto tick = [&](int k) {
          const std::size_t c1 = contacto::testing::allocationCount();
          counts[k] += c1 - c0;
          c0 = c1;
        };
        problem.setVariables(x);
        tick(0);
        const double f = problem.objective();
        tick(1);
        problem.gradient(grad);
        tick(2);
        problem.constraints(g);
        tick(3);
        problem.jacobianValues(jv);
        tick(4);
        problem.hessianValues(0.7, lambda, hv);
        tick(5);
        return f;
      };
      round();  // the first call may size lazily built scratch
      for (std::size_t& c : counts) c = 0;
      double f = 0.0;
      for (int rep = 0; rep < 3; ++rep) {
        x *= 1.0 + 1e-4;  // a new point: every model recomputed
        f += round();
      }
      const char* names[6] = {"setVariables", "objective",      "gradient",
                              "constraints",  "jacobianValues", "hessianValues"};
      for (int k = 0; k < 6; ++k) {
        std::printf("%s: %s %zu allocations in 3 calls\n", label.c_str(), names[k], counts[k]);
        EXPECT_EQ(counts[k], 0u) << names[k] << ", " << label;
      }
      EXPECT_TRUE(std::isfinite(f) && hv.allFinite() && jv.allFinite() && g.allFinite());
    }
}

// TrajectoryEvaluation::link keeps the models only while the offsets of C_q, C_f (and T) stay put.
// Layouts of one size 2n read one vector y = [xa; xb] (xa, xb two points of the default layout
// [C_q, C_f, (T)], n variables) at different columns: A reads xa; the others move every offset
// (reading xb) or only one of them (reading xa's blocks but that one from xb). After A, linking to
// another layout and update(y) (the same vector: a cache hit if link kept the models) must
// recompute and give the models and rows of a fresh evaluation at the point read; linking to the
// same layout again keeps them (no recomputation). Fixed and free duration.
TEST(TrajectoryProblem, LinkingToALayoutWithMovedOffsetsRecomputesTheModels) {
  const Robot hrp2("hrp2");
  for (const bool free_duration : {false, true}) {
    TrajectorySettings s = squatSettings();
    s.intervals = 3;
    if (free_duration) {
      s.duration_free = true;
      s.duration_min = 0.5;
      s.duration_max = 4.0;
      s.weight_duration = 0.3;
    }
    const auto setup = hrp2.setup(s);
    const Eigen::Index nQ = setup->jointVariables(), nF = setup->forceVariables(), nT = setup->durationVariables();
    const Eigen::Index n = nQ + nF + nT;
    TrajectoryEvaluation e(setup);
    const Eigen::VectorXd xa = contacto::testing::perturbedStart(e);
    Eigen::VectorXd xb = e.initialPoint();  // another point near the start, moved differently
    for (Eigen::Index i = 0; i < n; ++i) xb[i] += (i < nQ ? 0.03 : 0.04) * std::cos(0.8 * static_cast<double>(i) + 1.1);
    if (free_duration) {
      xb[n - 1] = 1.9;
      ASSERT_NE(xa[n - 1], xb[n - 1]);
    }
    Eigen::VectorXd y(2 * n);
    y << xa, xb;

    // A layout: blocks in order ("pad" blocks take the columns no block reads).
    auto layout = [](std::initializer_list<std::pair<std::string, Eigen::Index>> blocks) {
      nlp::VariableLayout l;
      int pads = 0;
      for (const auto& [name, size] : blocks)
        if (size > 0) l.append(name == "pad" ? "pad" + std::to_string(pads++) : name, size);
      return l;
    };
    const nlp::VariableLayout a = layout({{"C_q", nQ}, {"C_f", nF}, {"T", nT}, {"pad", n}});
    struct Case {
      std::string name;
      nlp::VariableLayout vars;
      bool q_from_b, f_from_b, t_from_b;
    };
    std::vector<Case> cases;
    cases.push_back({"every offset", layout({{"pad", n}, {"C_q", nQ}, {"C_f", nF}, {"T", nT}}), true, true, true});
    cases.push_back(
        {"C_q only", layout({{"pad", nQ}, {"C_f", nF}, {"T", nT}, {"C_q", nQ}, {"pad", nF + nT}}), true, false, false});
    cases.push_back({"C_f only", layout({{"C_q", nQ}, {"pad", nF}, {"T", nT}, {"pad", nQ}, {"C_f", nF}, {"pad", nT}}),
                     false, true, false});
    if (free_duration)
      cases.push_back({"T only", layout({{"C_q", nQ}, {"C_f", nF}, {"pad", n}, {"T", nT}}), false, false, true});

    for (const Case& c : cases) {
      const std::string label = std::string(free_duration ? "free" : "fixed") + " duration, " + c.name + " moved";
      ASSERT_EQ(c.vars.size(), a.size()) << label;
      e.link(a);
      e.update(y);  // the models at xa
      e.link(c.vars);
      const int before = e.updates();
      e.update(y);
      EXPECT_EQ(e.updates(), before + 1) << label << ": the update must recompute";
      e.link(c.vars);
      e.update(y);
      EXPECT_EQ(e.updates(), before + 1) << label << ": same offsets, the models stay (cache hit)";
      EXPECT_EQ(e.qOffset(), c.vars.offset("C_q")) << label;
      EXPECT_EQ(e.fOffset(), c.vars.offset("C_f")) << label;
      EXPECT_EQ(e.tColumn(), free_duration ? c.vars.offset("T") : -1) << label;

      Eigen::VectorXd x = xa;  // the point the layout reads, in the default layout
      if (c.q_from_b) x.head(nQ) = xb.head(nQ);
      if (c.f_from_b) x.segment(nQ, nF) = xb.segment(nQ, nF);
      if (c.t_from_b && free_duration) x[n - 1] = xb[n - 1];
      TrajectoryEvaluation fresh(setup);
      fresh.update(x);
      EXPECT_EQ(e.duration(), fresh.duration()) << label;
      // The interval models: every block the rows, the cost and their derivatives read.
      double model_diff = 0.0, model_scale = 0.0;
      auto compare = [&](const auto& u, const auto& v) {
        ASSERT_EQ(u.rows(), v.rows());
        ASSERT_EQ(u.cols(), v.cols());
        if (u.size() == 0) return;
        model_diff = std::max(model_diff, (u - v).cwiseAbs().maxCoeff());
        model_scale = std::max(model_scale, v.cwiseAbs().maxCoeff());
      };
      for (int i = 0; i < setup->intervalCount(); ++i) {
        compare(e.kin(i).wrench_x, fresh.kin(i).wrench_x);
        compare(e.kin(i).wrench_T, fresh.kin(i).wrench_T);
        compare(e.kin(i).com_x, fresh.kin(i).com_x);
        compare(e.kin(i).torque_x, fresh.kin(i).torque_x);
        compare(e.kin(i).torque_T, fresh.kin(i).torque_T);
        for (std::size_t p = 0; p < e.kin(i).points_x.size(); ++p)
          compare(e.kin(i).points_x[p], fresh.kin(i).points_x[p]);
        for (std::size_t p = 0; p < e.forces(i).world_q.size(); ++p) {
          compare(e.forces(i).world_q[p], fresh.forces(i).world_q[p]);
          compare(e.forces(i).world_f[p], fresh.forces(i).world_f[p]);
          compare(e.forces(i).local_q[p], fresh.forces(i).local_q[p]);
          compare(e.forces(i).local_f[p], fresh.forces(i).local_f[p]);
        }
      }
      // Every family's rows at two cuts per slot (their values read the jets, not only the matrices).
      const auto families = makeTrajectoryFamilies(e), fresh_families = makeTrajectoryFamilies(fresh);
      ASSERT_EQ(families.size(), fresh_families.size());
      double row_diff = 0.0, row_scale = 0.0;
      for (std::size_t k = 0; k < families.size(); ++k)
        for (std::size_t slot = 0; slot < families[k]->slotCount(); ++slot) {
          const double h = families[k]->halfWidth(slot);
          for (const sip::Cut& cut : {sip::Cut{-0.7 * h, 0.4}, sip::Cut{0.45 * h, -2.0}}) {
            double u = 0.0, v = 0.0;
            families[k]->rowValue(families[k]->slots()[slot], cut, u);
            fresh_families[k]->rowValue(fresh_families[k]->slots()[slot], cut, v);
            row_diff = std::max(row_diff, std::abs(u - v));
            row_scale = std::max(row_scale, std::abs(v));
          }
        }
      std::printf("%s: models max |diff| %.3g (scale %.3g), rows max |diff| %.3g (scale %.3g)\n", label.c_str(),
                  model_diff, model_scale, row_diff, row_scale);
      EXPECT_LE(model_diff, 1e-12 * model_scale) << label;
      EXPECT_LE(row_diff, 1e-12 * row_scale) << label;
      EXPECT_GT(row_scale, 0.0) << label;
    }
  }
}

// The solve's defaults that TrajectorySettings passes to IPOPT and the exchange: a bad value is an
// InputError at setup naming the TrajectorySettings field (not the SolverSettings / ExchangeSettings
// field the caller never set, and not only once a round runs).
TEST(TrajectoryProblem, BadSolveDefaultsAreInputErrorsNamingTheField) {
  const Robot hrp2("hrp2");
  auto expectError = [&](const TrajectorySettings& s, const std::string& field) {
    try {
      hrp2.setup(s);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  const struct {
    double TrajectorySettings::*field;
    const char* name;
    std::vector<double> bad;
  } cases[] = {
      {&TrajectorySettings::default_warm_start_bound_push, "default_warm_start_bound_push", {0.0, -1e-5, 0.5, nan}},
      {&TrajectorySettings::default_intermediate_tolerance, "default_intermediate_tolerance", {0.0, -1e-3, inf, nan}},
      {&TrajectorySettings::default_tail_mu, "default_tail_mu", {0.0, -1e-9, inf, nan}},
      {&TrajectorySettings::default_new_cut_multiplier, "default_new_cut_multiplier", {0.0, -3e-4, inf, nan}},
  };
  for (const auto& c : cases)
    for (const double bad : c.bad) {
      TrajectorySettings s = squatSettings();
      s.*c.field = bad;
      expectError(s, c.name);
    }
  TrajectorySettings s = squatSettings();  // the shipped defaults pass
  EXPECT_NO_THROW(hrp2.setup(s));
}

// A joint whose URDF range is narrower than the limit margin on both sides: no posture can hold the
// position rows (exact) or the control-point bounds (hull), so setup names the joint.
TEST(TrajectoryProblem, AJointRangeNarrowerThanTwiceTheLimitMarginIsAnInputErrorNamingTheJoint) {
  const Robot hrp2("hrp2");
  std::ifstream in(robotFile("hrp2", "hrp2.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string limit = R"(<limit lower="-0.7853981634" upper="0.7853981634" effort="10" velocity="3"/>)";
  const std::size_t at = urdf.find(limit, urdf.find(R"(name="HEAD_JOINT0")"));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, limit.size(), R"(<limit lower="0" upper="1e-6" effort="10" velocity="3"/>)");  // half-sitting: 0
  const Model narrow = Model::fromUrdfString(urdf);
  for (const TrajectoryLimitMethod method : {TrajectoryLimitMethod::Exact, TrajectoryLimitMethod::ConvexHull}) {
    TrajectorySettings s = squatSettings();
    s.limit_method = method;
    try {
      TrajectorySetup(narrow, FixedRoot(narrow, hrp2.root_link, hrp2.root_pose), *hrp2.contacts, hrp2.q0, s);
      ADD_FAILURE() << "no error for a 1e-6 rad range";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("HEAD_JOINT0"), std::string::npos) << e.what();
    }
    s.limits.positions = false;  // without position limits the same model is accepted
    EXPECT_NO_THROW(TrajectorySetup(narrow, FixedRoot(narrow, hrp2.root_link, hrp2.root_pose), *hrp2.contacts, hrp2.q0, s));
  }
}

// The cost's Gauss–Newton Hessian (what IPOPT gets) against a plain reference sum over the
// quadrature nodes, 2 w g g^T with g each integrand's gradient from the interval models (world
// forces of every point, torques of every limited joint), accumulated densely in global columns.
// The implementation groups the terms (joint-free force integrands in a force-block update, torques
// by their joint support); this reference does none of that. Jerk off, so the effort cost is the
// only Hessian term; free T as well, so the T row is covered.
TEST(TrajectoryProblem, GaussNewtonHessianEqualsTheSumOverQuadratureNodes) {
  const Robot hrp2("hrp2");
  for (const bool freeT : {false, true}) {
    TrajectorySettings s = squatSettings();
    s.intervals = 3;
    s.weight_jerk = 0.0;
    if (freeT) s.duration_free = true, s.duration_min = 1.0, s.duration_max = 3.0;
    const auto setup = hrp2.setup(s);
    TrajectoryEvaluation e(setup);
    const auto families = makeTrajectoryFamilies(e);
    std::vector<const TrajectoryFamily*> fam;
    std::vector<std::size_t> slots;
    for (const auto& f : families) fam.push_back(f.get()), slots.push_back(f->slotCount());
    const Eigen::VectorXd x = contacto::testing::perturbedStart(e);
    sip::CutSet cuts(slots);
    std::vector<sip::Cut> initial;
    for (std::size_t f = 0; f < families.size(); ++f) {  // rows have no Gauss–Newton Hessian
      families[f]->initialCuts(x, initial);
      for (std::size_t k = 0; k < initial.size(); ++k) cuts.add(f, k, initial[k], families[f]->halfWidth(k));
    }
    TrajectorySubproblem sub(e, fam);
    nlp::Problem& problem = sub.assemble(cuts, x);
    problem.setVariables(x);
    Eigen::VectorXd values(problem.hessianNonZeros());
    problem.hessianValues(1.0, Eigen::VectorXd::Zero(problem.numConstraints()), values);

    const Eigen::Index n = problem.numVariables();
    Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd nodes, weights;
    gaussLegendre(4, nodes, weights);
    const int R = kTrajectoryOrder + 1;
    const double W = setup->force_scale, T = e.duration();
    const double force_factor = s.weight_force / (W * W * static_cast<double>(setup->contacts.points.size()));
    for (int i = 0; i < setup->intervalCount(); ++i) {
      const auto& kin = e.kin(i);
      const auto& F = e.forces(i);
      const Eigen::Index qc = kin.torque_x.cols(), fc = F.torque_f.cols();
      std::vector<Eigen::Index> global(static_cast<std::size_t>(qc + fc + 1));
      for (Eigen::Index l = 0; l < qc; ++l) global[static_cast<std::size_t>(l)] = e.qColumn(i, static_cast<int>(l));
      for (Eigen::Index l = 0; l < fc; ++l) global[static_cast<std::size_t>(qc + l)] = e.fColumn(i, static_cast<int>(l));
      global.back() = e.tColumn();
      const double h = kin.basis.half_width;
      for (Eigen::Index g = 0; g < nodes.size(); ++g) {
        const double sig = h * nodes[g], dt = weights[g] * h * T;
        Eigen::VectorXd pw(R);
        for (int m = 0; m < R; ++m) pw[m] = std::pow(sig, m);
        auto add = [&](double w, const Eigen::MatrixXd& Jq, const Eigen::MatrixXd& Jf, const Eigen::VectorXd& JT,
                       Eigen::Index row0, double y) {
          Eigen::VectorXd grad(qc + fc + 1);
          grad.head(qc) = Jq.middleRows(row0, R).transpose() * pw;
          grad.segment(qc, fc) = W * (Jf.middleRows(row0, R).transpose() * pw);
          grad[qc + fc] = pw.dot(JT.segment(row0, R)) + 0.5 * y / T;  // d(sqrt(w) y)/dT / sqrt(w), w ~ T
          for (Eigen::Index a = 0; a < grad.size(); ++a)
            for (Eigen::Index b = 0; b < grad.size(); ++b) {
              const Eigen::Index ga = global[static_cast<std::size_t>(a)], gb = global[static_cast<std::size_t>(b)];
              if (ga >= 0 && gb >= 0) ref(ga, gb) += 2.0 * w * grad[a] * grad[b];
            }
        };
        for (std::size_t p = 0; p < F.world.size(); ++p)
          for (int a = 0; a < 3; ++a)
            add(dt * force_factor, F.world_q[p], F.world_f[p], F.world_T[p], a * R, F.world[p][a].eval(sig));
        for (int c : setup->torque_joints) {
          const double lim = setup->model.effortLimits()[c];
          const double wt = s.weight_torque / (lim * lim * static_cast<double>(setup->torque_joints.size()));
          add(dt * wt, kin.torque_x, F.torque_f, kin.torque_T, c * R, kin.torque[c].eval(sig));
        }
      }
    }
    const auto& structure = problem.hessianStructure();
    double worst = 0.0, scale = ref.cwiseAbs().maxCoeff();
    Eigen::MatrixXd got = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t k = 0; k < structure.size(); ++k) got(structure[k].row, structure[k].col) = values[static_cast<Eigen::Index>(k)];
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c <= r; ++c) worst = std::max(worst, std::abs(got(r, c) - ref(r, c)));
    std::printf("free T %d: %ld variables, %zu Hessian entries, max |H - reference| %.3g of max |H| %.3g\n",
                freeT ? 1 : 0, static_cast<long>(n), structure.size(), worst, scale);
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(worst, 1e-12 * scale);
  }
}

// The exact joint-limit families: their rows are the limit polynomials themselves (q is one
// polynomial per knot span), so the scan's minimum is the true minimum of q_max - q(t), q - q_min,
// 1 -+ q'(t) / v_max over the interval, between knots too: checked against dense sampling of the
// spline itself (BSpline::evaluate), for a motion that crosses a limit inside an interval, where the
// convex hull of the control points would report a different (conservative) margin.
TEST(TrajectoryProblem, ExactJointLimitFamiliesFindTheTrueMinimumBetweenKnots) {
  const Robot hrp2("hrp2");
  TrajectorySettings s = squatSettings();
  s.intervals = 5;
  const auto setup = hrp2.setup(s);
  TrajectoryEvaluation e(setup);
  const auto families = makeTrajectoryFamilies(e);
  const TrajectoryFamily* position = nullptr;
  const TrajectoryFamily* velocity = nullptr;
  for (const auto& f : families) {
    if (f->kind() == TrajectoryFamilyKind::Position) position = f.get();
    if (f->kind() == TrajectoryFamilyKind::Velocity) velocity = f.get();
  }
  ASSERT_NE(position, nullptr);
  ASSERT_NE(velocity, nullptr);
  // Joint 3 (RLEG_JOINT3, the right knee): two control points pushed 1 rad past the upper limit, so
  // q rises over the limit inside a span and comes back (a B-spline stays below its control points).
  const int joint = 3;
  const double upper = hrp2.model.upperLimits()[joint];
  ASSERT_TRUE(std::isfinite(upper));
  Eigen::VectorXd x = e.initialPoint();
  const int nq = setup->nq;
  for (int cp : {5, 6})  // free control points (C_q column block cp - 3)
    x[static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * nq + joint] = upper + 1.0;
  e.update(x);
  const BSpline& Q = e.jointSpline();
  const double T = s.duration;
  double worstScan = 1e300, worstSampled = 1e300, argScan = 0.0, worstVelocityScan = 1e300, worstVelocitySampled = 1e300;
  for (const TrajectoryFamily* fam : {position, velocity}) {
    fam->scan(x, sip::ExchangeRule::WorstPoint, [&](std::size_t slot, std::span<const sip::Candidate> cands) {
      const TrajectoryFamily::Slot& sl = fam->slots()[slot];
      if (sl.item != joint || sl.function != +1) return;
      const auto& basis = e.kin(sl.interval).basis;
      for (const sip::Candidate& c : cands) {
        // The row at the candidate equals its margin (the row is the exact function).
        double row = 0.0;
        fam->rowValue(sl, c.cut, row);
        EXPECT_NEAR(row, c.margin, 1e-12);
        if (fam == position && c.margin < worstScan) worstScan = c.margin, argScan = basis.s_mid + c.cut.tau;
        if (fam == velocity) worstVelocityScan = std::min(worstVelocityScan, c.margin);
      }
      // Dense sampling of the spline on this interval.
      for (int k = 0; k <= 20000; ++k) {
        const double sig = -basis.half_width + 2.0 * basis.half_width * k / 20000.0;
        const double sv = basis.s_mid + sig;
        if (fam == position) worstSampled = std::min(worstSampled, upper - Q.evaluate(sv)[joint]);
        if (fam == velocity) {
          const double v = s.limits.velocity_scale * hrp2.model.velocityLimits()[joint];
          worstVelocitySampled = std::min(worstVelocitySampled, 1.0 - Q.evaluate(sv, 1)[joint] / (v * T));
        }
      }
    });
  }
  std::printf("position: scan min %.12f at s = %.6f, sampled %.12f; velocity: scan %.12f sampled %.12f\n", worstScan,
              argScan, worstSampled, worstVelocityScan, worstVelocitySampled);
  EXPECT_LT(worstScan, 0.0);                      // the limit is crossed
  EXPECT_LE(worstScan, worstSampled + 1e-12);      // exact: never above a sample
  // and the samples reach it (spacing 5e-6 in s); the rows hold the limit less limit_margin
  EXPECT_NEAR(worstScan + s.limit_margin, worstSampled, 1e-8);
  EXPECT_NEAR(worstVelocityScan + s.limit_margin, worstVelocitySampled, 1e-8);
  // Between knots: the minimum is strictly inside a knot span.
  const std::vector<double>& knots = setup->knots_q;
  for (double k : knots) EXPECT_GT(std::abs(argScan - k), 1e-3) << k;
  // The convex hull (control points) reports a lower margin than the true one: conservative.
  EXPECT_LT(upper - (upper + 1.0), worstScan - 0.05);
}

TEST(TrajectoryProblem, Hrp2SquatSolvesAndHoldsEveryConstraintDensely) {
  const Robot hrp2("hrp2");
  TrajectorySettings s = squatSettings();
  s.solver.print_level = 0;
  s.solver.tolerance = 1e-6;
  s.solver.acceptable_tolerance = 1e-4;
  s.solver.mu_strategy = nlp::MuStrategy::Adaptive;
  // CONTACTO_TRAJ_HESSIAN=limited-memory: the L-BFGS alternative (measured in docs/trajectory.md).
  if (const char* h = std::getenv("CONTACTO_TRAJ_HESSIAN"); h && std::string(h) == "limited-memory")
    s.hessian = TrajectoryHessian::LimitedMemory;
  const auto setup = hrp2.setup(s);
  const TrajectoryResult r = optimizeTrajectory(setup, [](const nlp::IterationInfo& it) {
    if (it.iteration % 25 == 0)
      std::fprintf(stderr, "  it %4d round %d rows %ld objective %.6g inf_pr %.2e inf_du %.2e\n", it.iteration, it.round,
                   static_cast<long>(it.constraints), it.objective, it.inf_pr, it.inf_du);
    return true;
  });
  std::printf("status %s (%s) iterations %d rounds %d rows %ld objective %.6g time %.2f s\n",
              std::string(toString(r.exchange.solver.status)).c_str(), r.exchange.solver.message.c_str(), r.exchange.solver.iterations,
              r.exchange.rounds, static_cast<long>(r.exchange.constraints), r.exchange.solver.objective,
              r.exchange.solve_time_s);
  ASSERT_EQ(r.exchange.solver.status, nlp::SolverStatus::Solved);
  const BSpline& Q = *r.q;
  const BSpline& F = *r.ftilde;
  const double T = r.duration;
  const TrajectorySetup& st = *setup;

  // Rest at both ends and the start posture: exact properties of the spline.
  for (double sEnd : {0.0, 1.0})
    for (int order : {1, 2}) EXPECT_LT(Q.evaluate(sEnd, order).cwiseAbs().maxCoeff(), 1e-9) << sEnd << " " << order;
  EXPECT_LT((Q.evaluate(0.0) - hrp2.q0).cwiseAbs().maxCoeff(), 1e-12);

  // The CoM goal, by forward kinematics of the end posture.
  Data<double> d(hrp2.model);
  forwardKinematics(hrp2.model, st.root, d, hrp2.q0);
  const Eigen::Vector3d com0 = centerOfMass(hrp2.model, d);
  forwardKinematics(hrp2.model, st.root, d, Q.evaluate(1.0));
  const Eigen::Vector3d com1 = centerOfMass(hrp2.model, d);
  std::printf("CoM change %.5f %.5f %.5f m\n", com1.x() - com0.x(), com1.y() - com0.y(), com1.z() - com0.z());
  // IPOPT relaxes bounds by 1e-8 relative (bound_relax_factor): the goal box holds to that.
  EXPECT_LE((com1 - com0 - s.com_offset).cwiseAbs().maxCoeff(), s.com_tolerance + 1e-7);
  EXPECT_LE(com1.z() - com0.z(), -0.099 + 1e-7);  // lowered by 10 cm within the goal's 1 mm tolerance

  // Limits and drift with the exact functions: 1 kHz plus the interval boundaries.
  std::vector<double> times;
  for (int i = 0; i <= 2200; ++i) times.push_back(std::min(T, i * 1e-3));
  for (double c : st.cuts) times.push_back(c * T);
  const TrajectoryCheck c = checkTrajectory(hrp2.model, st.root, st.contact_set, st.contacts, Q, F, T, times, s.limits);
  std::printf("dense: joint limit violation %.3g, velocity ratio %.6f (%s), torque ratio %.6f (%s at %.3f s), drift %.3g m\n",
              c.max_joint_limit_violation, c.max_velocity_limit_ratio, c.velocity_joint.c_str(), c.max_torque_limit_ratio,
              c.torque_joint.c_str(), c.torque_time, c.max_contact_drift_m);
  // Exact joint-limit families: held to the exchange's tolerance (1e-6 rad) plus IPOPT's bound relaxation.
  EXPECT_LE(c.max_joint_limit_violation, s.exchange_tolerance + 1e-8);
  EXPECT_LE(c.max_velocity_limit_ratio, 1.0 + 1e-6);
  EXPECT_LE(c.max_torque_limit_ratio, 1.0 + 1e-4);
  EXPECT_LE(c.max_contact_drift_m, s.drift_tolerance * (1.0 + 1e-3));

  // Friction cones and momentum balance, from the force layer's exact evaluator on the real-time
  // splines (a second route to f = Y d_f + Z f~) and the CoM acceleration by central differences
  // of forward kinematics (independent of d_f): sum_k f_k = M (c'' - g).
  ForceOptimizationInput input{std::make_shared<Model>(hrp2.model), hrp2.root_link, hrp2.root_pose, *hrp2.contacts,
                               realTimeSpline(Q, T), ForceProblemSettings{}, nlp::SolverSettings{}};
  ForceEvaluator evaluator(input, realTimeSpline(F, T));
  ForceSample fs;
  double minMargin = 1e300, maxRouteGap = 0.0, maxMomentumGap = 0.0;
  const double M = hrp2.model.totalMass(), W = hrp2.model.weight();
  auto comAt = [&](double t) {
    forwardKinematics(hrp2.model, st.root, d, Q.evaluate(std::clamp(t / T, 0.0, 1.0)));
    return Eigen::Vector3d(centerOfMass(hrp2.model, d));
  };
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    evaluator.evaluate(t, fs);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const PointSample& p : fs.points) {
      const double fn = p.force.dot(p.normal_inward);
      const double ft = (p.force - fn * p.normal_inward).norm();
      minMargin = std::min(minMargin, p.mu * fn - ft);
      total += p.force;
    }
    if (i % 50 == 0) {
      const TrajectorySample x = evaluateTrajectory(hrp2.model, st.root, st.contacts, Q, F, T, t);
      for (Eigen::Index k = 0; k < x.forces.cols(); ++k) {
        double gap = 1e300;  // the same point in the other route's order: found by position
        for (const PointSample& p : fs.points)
          if ((p.position - x.points.col(k)).norm() < 1e-9) gap = (p.force - x.forces.col(k)).norm();
        maxRouteGap = std::max(maxRouteGap, gap);
      }
      if (t > 0.01 && t < T - 0.01) {
        const double h = 1e-3;
        const Eigen::Vector3d acc = (comAt(t + h) - 2 * comAt(t) + comAt(t - h)) / (h * h);
        maxMomentumGap = std::max(maxMomentumGap, (total - M * (acc - hrp2.model.gravity())).norm());
      }
    }
  }
  std::printf("dense: min cone margin %.6g N, route gap %.3g N, momentum gap %.3g N (weight %.1f N)\n", minMargin,
              maxRouteGap, maxMomentumGap, W);
  EXPECT_GE(minMargin, -1e-6 * W);
  EXPECT_LT(maxRouteGap, 1e-9 * W);
  EXPECT_LT(maxMomentumGap, 1e-4 * W);  // central differences: error ~ h^2 M |fourth derivative of c| / 12
}


// An ACTIVE exact limit in a solve: the HRP-2 squat uses 19 % of the knee's URDF velocity limit
// (previous test); with the limits scaled to 15 % the velocity family must hold |q'| <= v_max at
// every instant and the optimum should press against it. The peak is checked exactly per
// polynomial piece (checkTrajectory), and it lies between knots: at every knot the ratio is lower.
TEST(TrajectoryProblem, Hrp2SquatHoldsAnActiveVelocityLimitBetweenKnots) {
  const Robot hrp2("hrp2");
  TrajectorySettings s = squatSettings();
  s.limits.velocity_scale = 0.15;
  s.solver.tolerance = 1e-6;
  s.solver.acceptable_tolerance = 1e-4;
  s.solver.mu_strategy = nlp::MuStrategy::Adaptive;
  const auto setup = hrp2.setup(s);
  const TrajectoryResult r = optimizeTrajectory(setup);
  std::printf("status %s iterations %d rounds %d rows %ld objective %.6g\n",
              std::string(toString(r.exchange.solver.status)).c_str(), r.exchange.solver.iterations, r.exchange.rounds,
              static_cast<long>(r.exchange.constraints), r.exchange.solver.objective);
  ASSERT_EQ(r.exchange.solver.status, nlp::SolverStatus::Solved) << r.exchange.solver.message;
  const BSpline& Q = *r.q;
  const double T = r.duration;
  std::vector<double> times;
  for (int i = 0; i <= 2200; ++i) times.push_back(std::min(T, i * 1e-3));
  const TrajectoryCheck c =
      checkTrajectory(hrp2.model, setup->root, setup->contact_set, setup->contacts, Q, *r.ftilde, T, times, s.limits);
  double atKnots = 0.0;
  for (double k : setup->knots_q) {
    const Eigen::VectorXd v = Q.evaluate(k, 1) / T;
    for (Eigen::Index j = 0; j < v.size(); ++j)
      atKnots = std::max(atKnots, std::abs(v[j]) / (s.limits.velocity_scale * hrp2.model.velocityLimits()[j]));
  }
  std::printf("max velocity ratio %.9f (%s), at the knots %.6f\n", c.max_velocity_limit_ratio, c.velocity_joint.c_str(),
              atKnots);
  EXPECT_LE(c.max_velocity_limit_ratio, 1.0 + s.exchange_tolerance + 1e-8);  // held (exchange tolerance)
  EXPECT_GE(c.max_velocity_limit_ratio, 1.0 - 1e-4);                         // active: the limit is real
  EXPECT_LT(atKnots, c.max_velocity_limit_ratio - 1e-4);                     // the peak is between knots (measured 1.0e-3 above)
}

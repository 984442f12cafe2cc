// The exchange driver on a problem that is not a force problem, with a closed-form answer: the
// unit disc as the semi-infinite intersection of its tangent half-planes,
//
//   max c . x   s.t.  g(x, t) = 1 - cos(t) x_1 - sin(t) x_2 >= 0   for every t in [0, 2 pi),
//
// whose solution is x = c / |c|. The circle of directions is cut into 8 slots; the family's model
// is the exact margin (its minimum over a slot is at the slot's direction closest to x's).
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "contacto/core/cpu_time.hpp"
#include "contacto/core/error.hpp"
#include "contacto/nlp/constraint_set.hpp"
#include "contacto/nlp/cost_term.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/sip/exchange.hpp"

using namespace contacto;

namespace {

constexpr int kSlots = 8;
constexpr double kHalfWidth = std::numbers::pi / kSlots;  // each slot covers 2 pi / 8
double slotCentre(std::size_t s) { return (2.0 * static_cast<double>(s) + 1.0) * kHalfWidth; }

// Reads the variable set "disc" wherever the layout put it. Family f is the disc of radius
// radii[f]: rows radius - cos(t) x_1 - sin(t) x_2 >= 0.
class DiscRows final : public nlp::ConstraintSet {
 public:
  DiscRows(const sip::CutSet& cuts, const std::vector<double>& radii)
      : nlp::ConstraintSet("disc_rows", Eigen::VectorXd::Zero(cuts.rows()),
                           Eigen::VectorXd::Constant(cuts.rows(), INFINITY)) {
    for (std::size_t f = 0; f < cuts.familyCount(); ++f)
      for (std::size_t s = 0; s < cuts.slotCount(f); ++s)
        for (const sip::Cut& c : cuts.cuts(f, s)) {
          angle_.push_back(slotCentre(s) + c.tau);
          radius_.push_back(radii[f]);
        }
    g_.resize(size());
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override { offset_ = vars.offset("disc"); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    for (Eigen::Index r = 0; r < size(); ++r) {
      const double t = angle_[static_cast<std::size_t>(r)];
      g_[r] = radius_[static_cast<std::size_t>(r)] - std::cos(t) * x[offset_] - std::sin(t) * x[offset_ + 1];
    }
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = g_; }
  void jacobianStructure(const nlp::VariableLayout& vars, nlp::SparsityPattern& p) const override {
    for (Eigen::Index r = 0; r < size(); ++r) {
      p.add(r, vars.offset("disc"));
      p.add(r, vars.offset("disc") + 1);
    }
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    for (Eigen::Index r = 0; r < size(); ++r) {
      v[2 * r] = -std::cos(angle_[static_cast<std::size_t>(r)]);
      v[2 * r + 1] = -std::sin(angle_[static_cast<std::size_t>(r)]);
    }
  }

 private:
  std::vector<double> angle_, radius_;
  Eigen::Index offset_ = 0;
  Eigen::VectorXd g_;
};

// A fixed row after the cut rows: x_2 <= cap.
class CapRow final : public nlp::ConstraintSet {
 public:
  explicit CapRow(double cap)
      : nlp::ConstraintSet("cap", Eigen::VectorXd::Constant(1, -INFINITY), Eigen::VectorXd::Constant(1, cap)) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { column_ = vars.offset("disc") + 1; }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { value_ = x[column_]; }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = value_; }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& p) const override { p.add(0, column_); }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override { v[0] = 1.0; }

 private:
  Eigen::Index column_ = 0;
  double value_ = 0.0;
};

// -c . x plus a small quadratic on the dummy variables (so they are determined).
class LinearCost final : public nlp::CostTerm {
 public:
  explicit LinearCost(Eigen::Vector2d c) : nlp::CostTerm("linear"), c_(c) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { offset_ = vars.offset("disc"); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { value_ = -c_.dot(x.segment<2>(offset_)); }
  double value() const override { return value_; }
  void gradientStructure(const nlp::VariableLayout&, nlp::SparseVectorPattern& p) const override {
    p.add(offset_);
    p.add(offset_ + 1);
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> v) const override { v = -c_; }

 private:
  Eigen::Vector2d c_;
  Eigen::Index offset_ = 0;
  double value_ = 0.0;
};

class DiscFamily final : public sip::SemiInfiniteFamily {
 public:
  explicit DiscFamily(Eigen::Index offset, double radius = 1.0, bool seeds = true)
      : offset_(offset), radius_(radius), seeds_(seeds) {}
  bool seedsInitialCuts() const override { return seeds_; }
  std::string_view name() const override { return "disc"; }
  std::size_t slotCount() const override { return kSlots; }
  double halfWidth(std::size_t) const override { return kHalfWidth; }
  // IPOPT holds the rows to about 1e-9 here (tol 1e-11): the exchange must not chase that.
  double tolerance() const override { return 1e-7; }
  void initialCuts(const Eigen::VectorXd&, std::vector<sip::Cut>& cuts) const override {
    cuts.assign(kSlots, sip::Cut{0.0});
  }
  void scan(const Eigen::VectorXd& x, sip::ExchangeRule rule, const CandidateVisitor& visit) const override {
    const double r = std::hypot(x[offset_], x[offset_ + 1]);
    const double phi = std::atan2(x[offset_ + 1], x[offset_]);
    auto margin = [&](std::size_t s, double tau) { return radius_ - r * std::cos(slotCentre(s) + tau - phi); };
    for (std::size_t s = 0; s < kSlots; ++s) {
      const double d = std::remainder(phi - slotCentre(s), 2.0 * std::numbers::pi);
      const double tau = std::clamp(d, -kHalfWidth, kHalfWidth);
      std::vector<sip::Candidate> c = {{sip::Cut{tau}, margin(s, tau), true}};
      if (rule == sip::ExchangeRule::EveryCriticalPoint)
        for (const double end : {-kHalfWidth, kHalfWidth}) c.push_back({sip::Cut{end}, margin(s, end), true});
      visit(s, c);
    }
  }

 private:
  Eigen::Index offset_;
  double radius_;
  bool seeds_;
};

// The NLP of a round: a dummy variable set first, so that every component must find "disc".
class DiscSubproblem final : public sip::ExchangeSubproblem {
 public:
  DiscSubproblem(Eigen::Vector2d c, std::optional<double> cap, std::vector<double> radii = {1.0})
      : c_(c), cap_(cap), radii_(std::move(radii)) {}
  nlp::Problem& assemble(const sip::CutSet& cuts, const Eigen::VectorXd& x) override {
    if (on_assemble) on_assemble();
    problem_ = std::make_unique<nlp::Problem>();
    problem_->addVariableSet(nlp::VariableSet("dummy", Eigen::VectorXd::Constant(3, 0.25),
                                              Eigen::VectorXd::Constant(3, 0.25), Eigen::VectorXd::Constant(3, 0.25)));
    problem_->addVariableSet(nlp::VariableSet("disc", Eigen::VectorXd::Constant(2, -INFINITY),
                                              Eigen::VectorXd::Constant(2, INFINITY), x.tail<2>()));
    problem_->addConstraintSet(std::make_unique<DiscRows>(cuts, radii_));
    rows_per_round.push_back(cuts.rows());
    if (cap_) problem_->addConstraintSet(std::make_unique<CapRow>(*cap_));
    problem_->addCostTerm(std::make_unique<LinearCost>(c_));
    problem_->finalize();
    ++assembled;
    return *problem_;
  }
  int assembled = 0;
  std::vector<Eigen::Index> rows_per_round;
  std::function<void()> on_assemble;  // run before each round's NLP is built

 private:
  Eigen::Vector2d c_;
  std::optional<double> cap_;
  std::vector<double> radii_;
  std::unique_ptr<nlp::Problem> problem_;
};

nlp::SolverSettings tightSolver() {
  nlp::SolverSettings s;
  s.tolerance = 1e-11;
  s.max_iterations = 3000;
  return s;
}

sip::ExchangeResult solveDisc(const Eigen::Vector2d& c, std::optional<double> cap, sip::ExchangeSettings settings,
                              int* assembled = nullptr, Eigen::Vector2d start = Eigen::Vector2d::Zero(),
                              std::function<void()> on_assemble = {}, double max_cpu_time = 0.0) {
  DiscFamily family(3);
  const sip::SemiInfiniteFamily* families[] = {&family};
  DiscSubproblem sub(c, cap);
  sub.on_assemble = std::move(on_assemble);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(5);
  x0.head<3>().setConstant(0.25);
  x0.tail<2>() = start;
  nlp::SolverSettings solver = tightSolver();
  if (max_cpu_time > 0.0) solver.max_cpu_time = max_cpu_time;
  const sip::ExchangeResult r = sip::solveByExchange(families, sub, x0, settings, solver);
  if (assembled) *assembled = sub.assembled;
  return r;
}

}  // namespace

TEST(SipExchange, FindsTheClosedFormOptimumOfTheDisc) {
  const Eigen::Vector2d c(1.0, 0.5);
  int assembled = 0;
  const sip::ExchangeResult r = solveDisc(c, std::nullopt, {}, &assembled);
  ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
  const Eigen::Vector2d expected = c / c.norm();
  // The polygon of cuts lies outside the disc by at most the tolerance (1e-7): its optimal vertex
  // is within sqrt(2e-7) rad of the optimal direction, its objective within |c| 1e-7.
  EXPECT_LT((r.x.tail<2>() - expected).norm(), 1e-3);
  EXPECT_NEAR(r.solver.objective, -c.norm(), 2e-7);
  EXPECT_GT(r.rounds, 3);  // the octagon alone is far from the disc
  EXPECT_EQ(assembled, r.rounds);
  ASSERT_EQ(r.worst_margins.size(), 1u);
  EXPECT_GE(r.worst_margins[0], -1e-7);
  EXPECT_EQ(r.constraints, r.cuts.rows());
  // KKT of the last round in CutSet row order: c = -sum_r lambda_r n(t_r) (IPOPT's sign: lambda <= 0
  // at an active lower bound), so a multiplier read at the wrong cut's angle fails this.
  Eigen::Vector2d balance = c;
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < r.cuts.slotCount(0); ++s)
    for (const sip::Cut& cut : r.cuts.cuts(0, s)) {
      const double t = slotCentre(s) + cut.tau;
      balance += r.solver.lambda[row++] * Eigen::Vector2d(std::cos(t), std::sin(t));
    }
  EXPECT_LT(balance.norm(), 1e-6);
}

TEST(SipExchange, FixedRowsAfterTheCutRowsAreHonoured) {
  // With x_2 <= 0.2 active: x = (sqrt(1 - 0.04), 0.2).
  const Eigen::Vector2d c(1.0, 0.5);
  const sip::ExchangeResult r = solveDisc(c, 0.2, {});
  ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
  EXPECT_NEAR(r.x[4], 0.2, 1e-8);
  EXPECT_NEAR(r.x[3], std::sqrt(0.96), 1e-3);
  EXPECT_EQ(r.constraints, r.cuts.rows() + 1);
  EXPECT_GT(std::abs(r.solver.lambda[r.constraints - 1]), 0.1);  // the cap is active
}

// From x = (3, 0), far outside, the slots around angle 0 are violated at both ends: the worst-point
// rule adds one cut per violated slot, the critical-point rule also the other violated end; both
// converge to the same optimum.
TEST(SipExchange, EveryCriticalPointRuleAddsEveryViolatedEnd) {
  sip::ExchangeSettings worst, every;
  every.rule = sip::ExchangeRule::EveryCriticalPoint;
  worst.max_rounds = every.max_rounds = 1;
  const Eigen::Vector2d far(3.0, 0.0);
  const sip::ExchangeResult a = solveDisc({1.0, 0.5}, std::nullopt, worst, nullptr, far);
  const sip::ExchangeResult b = solveDisc({1.0, 0.5}, std::nullopt, every, nullptr, far);
  EXPECT_GT(b.cuts.rows(), a.cuts.rows());
  worst.max_rounds = every.max_rounds = 40;
  const sip::ExchangeResult c = solveDisc({1.0, 0.5}, std::nullopt, every, nullptr, far);
  ASSERT_TRUE(nlp::isSolved(c.solver.status)) << c.solver.message;
  EXPECT_NEAR(c.solver.objective, -std::sqrt(1.25), 2e-7);
}

TEST(SipExchange, RoundLimitIsAnIterationLimitAndAnInfeasibleRoundStops) {
  sip::ExchangeSettings s;
  s.max_rounds = 2;
  const sip::ExchangeResult limited = solveDisc({1.0, 0.5}, std::nullopt, s);
  EXPECT_EQ(limited.solver.status, nlp::SolverStatus::IterationLimit) << limited.solver.message;
  EXPECT_EQ(limited.rounds, 2);
  // x_2 <= -2 leaves the disc: IPOPT's verdict ends the loop in the first round.
  const sip::ExchangeResult infeasible = solveDisc({1.0, 0.5}, -2.0, {});
  EXPECT_EQ(infeasible.solver.status, nlp::SolverStatus::Infeasible) << infeasible.solver.message;
  EXPECT_EQ(infeasible.rounds, 1);
}

// A family that starts without rows (seedsInitialCuts false) is still held: the scans add its rows
// where a round violates it. Inside the unit disc, a disc of radius 0.8 that is not seeded is the
// binding one (x = 0.8 c / |c|); one of radius 2 is never violated and never gets a row.
TEST(SipExchange, AnUnseededFamilyGainsRowsOnlyWhereViolated) {
  const Eigen::Vector2d c(1.0, 0.5);
  for (const double radius : {0.8, 2.0}) {
    DiscFamily seeded(3), unseeded(3, radius, false);
    const sip::SemiInfiniteFamily* families[] = {&seeded, &unseeded};
    DiscSubproblem sub(c, std::nullopt, {1.0, radius});
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(5);
    x0.head<3>().setConstant(0.25);
    const sip::ExchangeResult r = sip::solveByExchange(families, sub, x0, {}, tightSolver());
    ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
    ASSERT_FALSE(sub.rows_per_round.empty());
    EXPECT_EQ(sub.rows_per_round.front(), static_cast<Eigen::Index>(kSlots));  // only the seeded family's
    const double bound = std::min(radius, 1.0);
    EXPECT_NEAR(r.solver.objective, -bound * c.norm(), 2e-7);
    EXPECT_LT((r.x.tail<2>() - bound * c / c.norm()).norm(), 1e-3);
    if (radius > 1.0) EXPECT_EQ(r.cuts.rows(1), 0);
    else EXPECT_GT(r.cuts.rows(1), 0);
    EXPECT_GE(r.worst_margins[1], -1e-7);
  }
}

// intermediate_tolerance: rounds are solved loosely until one leaves nothing violated, which is
// then solved again to solver.tolerance with the same rows (later rounds stay tight).
TEST(SipExchange, IntermediateToleranceEndsWithATightRoundOnTheSameRows) {
  const Eigen::Vector2d c(1.0, 0.5);
  sip::ExchangeSettings loose;
  loose.intermediate_tolerance = 1e-2;
  DiscFamily family(3);
  const sip::SemiInfiniteFamily* families[] = {&family};
  DiscSubproblem sub(c, std::nullopt);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(5);
  x0.head<3>().setConstant(0.25);
  const sip::ExchangeResult r = sip::solveByExchange(families, sub, x0, loose, tightSolver());
  ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
  EXPECT_NEAR(r.solver.objective, -c.norm(), 2e-7);
  // Exactly one round repeats its predecessor's rows (the tight re-solve of the first loose round
  // that left nothing violated); every other round adds rows (added == 0 would end the loop).
  int repeats = 0, first_clean = 0;
  for (std::size_t k = 0; k + 1 < sub.rows_per_round.size(); ++k) {
    EXPECT_LE(sub.rows_per_round[k], sub.rows_per_round[k + 1]);
    if (sub.rows_per_round[k] == sub.rows_per_round[k + 1]) ++repeats, first_clean = static_cast<int>(k) + 1;
  }
  ASSERT_EQ(repeats, 1);
  // The round limit falling on the tight re-solve is an iteration limit, not a loose "solved".
  loose.max_rounds = first_clean;  // ends right after the loose round that found nothing violated
  DiscSubproblem sub2(c, std::nullopt);
  const sip::ExchangeResult limited = sip::solveByExchange(families, sub2, x0, loose, tightSolver());
  EXPECT_EQ(limited.solver.status, nlp::SolverStatus::IterationLimit) << limited.solver.message;
  EXPECT_NE(limited.solver.message.find("intermediate"), std::string::npos) << limited.solver.message;
  loose.intermediate_tolerance = -1.0;
  EXPECT_THROW(sip::solveByExchange(families, sub2, x0, loose, tightSolver()), InputError);
}

// tail_mu: warm rounds that start within tail_violation of the models (here every warm round, and
// the tight re-solve) run IPOPT's monotone barrier from a small mu; the optimum is still the
// closed form -|c|, and the settings are validated.
TEST(SipExchange, TailRoundsByMonotoneBarrierReachTheClosedFormOptimum) {
  const Eigen::Vector2d c(1.0, 0.5);
  DiscFamily family(3);
  const sip::SemiInfiniteFamily* families[] = {&family};
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(5);
  x0.head<3>().setConstant(0.25);
  for (const double violation : {1e-3, 10.0}) {
    sip::ExchangeSettings tail;
    tail.intermediate_tolerance = 1e-2;
    tail.tail_mu = 1e-9;
    tail.tail_violation = violation;
    DiscSubproblem sub(c, std::nullopt);
    const sip::ExchangeResult r = sip::solveByExchange(families, sub, x0, tail, tightSolver());
    ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
    EXPECT_NEAR(r.solver.objective, -c.norm(), 2e-7) << "tail_violation " << violation;
    EXPECT_GE(r.worst_margins[0], -1e-7);
  }
  sip::ExchangeSettings bad;
  DiscSubproblem sub(c, std::nullopt);
  bad.tail_mu = 0.0;
  EXPECT_THROW(sip::solveByExchange(families, sub, x0, bad, tightSolver()), InputError);
  bad.tail_mu = 1e-9;
  bad.tail_violation = -1.0;
  EXPECT_THROW(sip::solveByExchange(families, sub, x0, bad, tightSolver()), InputError);
}

// new_cut_multiplier: a warm round's new rows start with a multiplier (their slot's most active
// one, at least the setting) instead of 0. The optimum is still the closed form -|c| whatever the
// start, for a start far from the optimum (rows violated by ~1) and one near it; the setting is
// validated.
TEST(SipExchange, NewCutMultipliersReachTheClosedFormOptimum) {
  const Eigen::Vector2d c(1.0, 0.5);
  for (const Eigen::Vector2d& start : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(3.0, 0.0)}) {
    sip::ExchangeSettings plain;
    plain.intermediate_tolerance = 1e-2;
    plain.tail_mu = 1e-9;
    const sip::ExchangeResult r0 = solveDisc(c, std::nullopt, plain, nullptr, start);
    ASSERT_TRUE(nlp::isSolved(r0.solver.status)) << r0.solver.message;
    for (const double magnitude : {1e-4, 1.0}) {
      sip::ExchangeSettings s = plain;
      s.new_cut_multiplier = magnitude;
      const sip::ExchangeResult r = solveDisc(c, std::nullopt, s, nullptr, start);
      ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
      EXPECT_GT(r.rounds, 1);
      EXPECT_NEAR(r.solver.objective, -c.norm(), 2e-7) << "start " << start.x() << ", magnitude " << magnitude;
      EXPECT_LT((r.x.tail<2>() - c / c.norm()).norm(), 1e-3);
      EXPECT_GE(r.worst_margins[0], -1e-7);
      // The warm starts are not the plain ones (a multiplier of 1 on rows the plain start puts at 0).
      if (magnitude == 1.0) {
        EXPECT_NE(r.solver.iterations, r0.solver.iterations) << "start " << start.x();
      }
    }
  }
  for (const double bad : {0.0, -1e-3, std::numeric_limits<double>::infinity()}) {
    sip::ExchangeSettings s;
    s.new_cut_multiplier = bad;
    try {
      solveDisc(c, std::nullopt, s);
      ADD_FAILURE() << "no error for new_cut_multiplier " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("new_cut_multiplier"), std::string::npos) << e.what();
    }
  }
}

TEST(SipCutSet, RowOrderDeduplicationAndMultiplierCarry) {
  sip::CutSet cuts({2, 1});
  EXPECT_EQ(cuts.familyCount(), 2u);
  EXPECT_TRUE(cuts.add(0, 0, {0.0}, 1.0));
  EXPECT_FALSE(cuts.add(0, 0, {0.5e-6}, 1.0));  // within kSameCutTau * h: the same row
  EXPECT_TRUE(cuts.add(0, 0, {0.1}, 1.0));
  EXPECT_TRUE(cuts.add(0, 1, {0.0, 1.0}, 1.0));
  EXPECT_FALSE(cuts.add(0, 1, {0.0, 1.0 + 2.0 * std::numbers::pi}, 1.0));  // same plane
  EXPECT_TRUE(cuts.add(0, 1, {0.0, 1.5}, 1.0));                               // another plane
  EXPECT_TRUE(cuts.add(1, 0, {-0.2}, 1.0));
  EXPECT_EQ(cuts.rows(), 5);
  EXPECT_EQ(cuts.rows(0), 4);
  const sip::CutSet earlier = cuts;
  cuts.add(0, 0, {-0.3}, 1.0);  // slot (0, 0) gains a third row
  cuts.add(1, 0, {0.4}, 1.0);
  Eigen::VectorXd old_lambda(6);
  old_lambda << 1, 2, 3, 4, 5, 9;  // five cut rows, then one fixed row
  const Eigen::VectorXd lambda = cuts.carryMultipliers(earlier, old_lambda);
  Eigen::VectorXd expected(8);
  expected << 1, 2, 0, 3, 4, 5, 0, 9;
  EXPECT_EQ(lambda, expected);
  EXPECT_THROW(earlier.carryMultipliers(cuts, expected), LogicError);  // not a prefix
  // New rows from their slot's most active carried multiplier (IPOPT's sign: active rows of
  // g >= lower are <= 0), or from -magnitude when that is larger in magnitude.
  Eigen::VectorXd signed_lambda(6);
  signed_lambda << -0.5, -2e-3, 3, -1e-5, -0.2, 9;  // slot (0, 0): -0.5, -2e-3; (0, 1): 3, -1e-5; (1, 0): -0.2
  const Eigen::VectorXd seeded = cuts.carryMultipliers(earlier, signed_lambda, 1e-2);
  Eigen::VectorXd expected_seeded(8);
  expected_seeded << -0.5, -2e-3, -0.5, 3, -1e-5, -0.2, -0.2, 9;
  EXPECT_EQ(seeded, expected_seeded);
  const Eigen::VectorXd floor = cuts.carryMultipliers(earlier, signed_lambda, 1.0);
  EXPECT_EQ(floor[2], -1.0);
  EXPECT_EQ(floor[6], -1.0);
  EXPECT_EQ(cuts.carryMultipliers(earlier, signed_lambda, 0.0)[2], -0.5);
  EXPECT_THROW(cuts.carryMultipliers(earlier, signed_lambda, -1.0), LogicError);
  // The same correspondence as row indices (the active-set rounds' warm start).
  const std::vector<Eigen::Index> map = cuts.rowMap(earlier, 1);
  EXPECT_EQ(map, (std::vector<Eigen::Index>{0, 1, 3, 4, 5, 7}));
  for (std::size_t i = 0; i < map.size(); ++i) EXPECT_EQ(lambda[map[i]], old_lambda[static_cast<Eigen::Index>(i)]);
  EXPECT_THROW(earlier.rowMap(cuts, 0), LogicError);
  EXPECT_THROW(cuts.cuts(2, 0), LogicError);
  EXPECT_THROW(cuts.add(0, 5, {0.0}, 1.0), LogicError);
}

// solver.max_cpu_time is CPU time of the solving thread over all rounds. A solve that waits (here:
// sleeps 0.25 s before each round, as a loaded machine makes it wait for a core) spends wall time
// beyond the budget but little CPU: it must not stop. With the budget charged in wall time, as it
// was, the rounds after the second got the 1e-3 s floor and the exchange ended with TimeLimit.
TEST(SipExchange, CpuBudgetIsNotSpentByWaiting) {
  const double budget = 0.5;  // s of CPU time
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuSeconds();
  const sip::ExchangeResult r = solveDisc({1.0, 0.5}, std::nullopt, {}, nullptr, Eigen::Vector2d::Zero(),
                                          [] { std::this_thread::sleep_for(std::chrono::milliseconds(250)); }, budget);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = threadCpuSeconds() - cpu0;
  ASSERT_TRUE(nlp::isSolved(r.solver.status)) << r.solver.message;
  EXPECT_NEAR(r.solver.objective, -std::sqrt(1.25), 2e-7);
  // The premise: the wall time exceeded the budget, the CPU time did not.
  EXPECT_GT(r.rounds, 3);
  EXPECT_GT(wall, budget);
  EXPECT_LT(cpu, budget);
}

// The other way round: CPU time spent between the IPOPT solves (here: 0.2 s burnt before each
// round, as assembling a large NLP does) counts. Round 1 starts with 0.2 of the 0.3 s spent and
// solves; round 2 starts with 0.4 s spent: its IPOPT gets the floor of 1e-3 s, or, if it solves
// within that, round 3 is not started. Either way the exchange reports TimeLimit after 2 rounds.
TEST(SipExchange, CpuBudgetCountsWhatIsSpentBetweenTheSolves) {
  auto burn = [] {
    const double until = threadCpuSeconds() + 0.2;
    volatile double sink = 0.0;
    while (threadCpuSeconds() < until) sink = sink + 1.0;
  };
  const sip::ExchangeResult r = solveDisc({1.0, 0.5}, std::nullopt, {}, nullptr, Eigen::Vector2d::Zero(), burn, 0.3);
  EXPECT_EQ(r.solver.status, nlp::SolverStatus::TimeLimit) << r.solver.message;
  EXPECT_EQ(r.rounds, 2);
  ASSERT_EQ(r.x.size(), 5);
  EXPECT_TRUE(r.x.allFinite());
}

// The helper itself: thread CPU time advances with work, not with sleep, and agrees with the
// process's CPU clock (std::clock) on work done by this single thread.
TEST(CpuTime, ThreadCpuSecondsCountsWorkNotSleep) {
  const double a = threadCpuSeconds();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double slept = threadCpuSeconds() - a;
  EXPECT_LT(slept, 0.05);
  const std::clock_t c0 = std::clock();
  const double b = threadCpuSeconds();
  volatile double sink = 0.0;
  while (threadCpuSeconds() - b < 0.1) sink = sink + 1.0;
  const double worked = threadCpuSeconds() - b;
  const double process = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  EXPECT_GE(worked, 0.1);
  EXPECT_NEAR(process, worked, 0.02);  // other threads of this process (none here) would add to it
}

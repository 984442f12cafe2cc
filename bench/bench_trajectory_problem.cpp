// Whole trajectory-NLP evaluations (trajectory_problem.hpp; docs/benchmarks.md "## trajectory"):
// what IPOPT pays per iterate, and how it scales with the joints (HRP-2 30, JVRC-1 34 coordinates),
// the joint spline's degree (degree + 1 control points act on an interval) and the number of
// intervals (= knot spans: control points = intervals + degree).
//  - BM_TrajNlp_Update: TrajectoryEvaluation::update at a new x — every interval's Taylor models
//    of d_f, CoM, contact points, forces and torques with their Jacobians w.r.t. C_q, C_f (the
//    shared cache of every constraint and cost term);
//  - BM_TrajNlp_RoundEvaluation: one round's problem (the first round: one cut per slot of every
//    family, plus the fixed rows and the costs) at a new x: update + constraints + Jacobian values
//    + cost + gradient, as one IPOPT iteration asks for them (Hessian excluded).
//  - BM_TrajNlp_Hessian: the same problem's Gauss–Newton Hessian values at one x (the effort
//    cost's per-interval rank-k updates, the jerk's Gram entries; the rows add none), what IPOPT
//    asks once per iteration besides the evaluations above.
// Arguments: robot (0 HRP-2, 1 JVRC-1), intervals, joint degree. Both alternate between two
// points so that the cache never hits. Counters: per_interval (CPU s per interval), rows, nnz.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "../tests/testing/standing_robot.hpp"
#include "contacto/nlp/variable_layout.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace {

using namespace contacto;

using Robot = testing::StandingRobot;

const Robot& robot(int which) {
  static const Robot hrp2("hrp2"), jvrc1("jvrc1");
  return which == 0 ? hrp2 : jvrc1;
}

std::shared_ptr<TrajectorySetup> squat(const Robot& r, int intervals, int degree) {
  TrajectorySettings s;
  s.intervals = intervals;
  s.joint_degree = degree;
  s.duration = 2.2;
  s.com_offset = Eigen::Vector3d(0, 0, -0.10);
  s.weight_torque = 0.1;
  return r.setup(s);
}

/// Two points near the start with every variable moved differently.
std::vector<Eigen::VectorXd> points(const TrajectoryEvaluation& e) {
  std::vector<Eigen::VectorXd> xs;
  for (double phase : {0.3, 1.1}) {
    Eigen::VectorXd x = e.initialPoint();
    const Eigen::Index nQ = e.setup().jointVariables();
    for (Eigen::Index i = 0; i < x.size(); ++i)
      x[i] += (i < nQ ? 0.02 : 0.05) * std::sin(1.7 * static_cast<double>(i) + phase);
    xs.push_back(std::move(x));
  }
  return xs;
}

void setCounters(benchmark::State& state, int intervals) {
  state.counters["per_interval"] =
      benchmark::Counter(intervals, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_TrajNlp_Update(benchmark::State& state) {
  const auto setup = squat(robot(static_cast<int>(state.range(0))), static_cast<int>(state.range(1)),
                           static_cast<int>(state.range(2)));
  TrajectoryEvaluation e(setup);
  nlp::VariableLayout layout;
  layout.append("C_q", setup->jointVariables());
  layout.append("C_f", setup->forceVariables());
  e.link(layout);
  const auto xs = points(e);
  std::size_t i = 0;
  for (auto _ : state) {
    e.update(xs[i++ & 1]);
    benchmark::ClobberMemory();
  }
  setCounters(state, setup->intervalCount());
}

/// The first exchange round's problem of a squat (one initial cut per slot of every family, plus
/// the fixed rows and the costs), assembled at the first of points(): what both benchmarks below
/// evaluate. Not movable: the subproblem refers to the evaluation and the families.
struct FirstRound {
  explicit FirstRound(std::shared_ptr<const TrajectorySetup> setup)
      : evaluation(std::move(setup)), families(makeTrajectoryFamilies(evaluation)), xs(points(evaluation)) {
    std::vector<const TrajectoryFamily*> views;
    std::vector<std::size_t> slots;
    for (const auto& f : families) views.push_back(f.get()), slots.push_back(f->slotCount());
    sip::CutSet cuts(slots);
    std::vector<sip::Cut> initial;
    for (std::size_t f = 0; f < families.size(); ++f) {
      families[f]->initialCuts(xs[0], initial);
      for (std::size_t s = 0; s < initial.size(); ++s) cuts.add(f, s, initial[s], families[f]->halfWidth(s));
    }
    subproblem = std::make_unique<TrajectorySubproblem>(evaluation, std::move(views));
    problem = &subproblem->assemble(cuts, xs[0]);
  }
  FirstRound(const FirstRound&) = delete;
  FirstRound& operator=(const FirstRound&) = delete;

  TrajectoryEvaluation evaluation;
  std::vector<std::unique_ptr<TrajectoryFamily>> families;
  std::vector<Eigen::VectorXd> xs;
  std::unique_ptr<TrajectorySubproblem> subproblem;
  nlp::Problem* problem = nullptr;
};

void BM_TrajNlp_RoundEvaluation(benchmark::State& state) {
  const auto setup = squat(robot(static_cast<int>(state.range(0))), static_cast<int>(state.range(1)),
                           static_cast<int>(state.range(2)));
  FirstRound round(setup);
  nlp::Problem& problem = *round.problem;
  const auto& xs = round.xs;
  Eigen::VectorXd g(problem.numConstraints()), jac(problem.jacobianNonZeros()), grad(problem.numVariables());
  std::size_t i = 0;
  double sink = 0.0;
  for (auto _ : state) {
    problem.setVariables(xs[i++ & 1]);
    problem.constraints(g);
    problem.jacobianValues(jac);
    sink += problem.objective();
    problem.gradient(grad);
    benchmark::DoNotOptimize(sink);
    benchmark::ClobberMemory();
  }
  setCounters(state, setup->intervalCount());
  state.counters["rows"] = static_cast<double>(problem.numConstraints());
  state.counters["nnz"] = static_cast<double>(problem.jacobianNonZeros());
  state.counters["vars"] = static_cast<double>(problem.numVariables());
}

void BM_TrajNlp_Hessian(benchmark::State& state) {
  const auto setup = squat(robot(static_cast<int>(state.range(0))), static_cast<int>(state.range(1)),
                           static_cast<int>(state.range(2)));
  FirstRound round(setup);
  nlp::Problem& problem = *round.problem;
  problem.setVariables(round.xs[0]);
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
  Eigen::VectorXd h(problem.hessianNonZeros());
  for (auto _ : state) {
    problem.hessianValues(1.0, lambda, h);
    benchmark::ClobberMemory();
  }
  setCounters(state, setup->intervalCount());
  state.counters["hess_nnz"] = static_cast<double>(problem.hessianNonZeros());
}

void arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"robot", "intervals", "degree"});
  for (int r : {0, 1}) b->Args({r, 11, 5});            // joints: HRP-2 vs JVRC-1
  for (int n : {5, 22, 44}) b->Args({0, n, 5});        // intervals (and control points n + 5)
  for (int p : {3, 7}) b->Args({0, 11, p});            // degree: p + 1 control points per interval
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_TrajNlp_Update)->Apply(arguments);
BENCHMARK(BM_TrajNlp_RoundEvaluation)->Apply(arguments);
BENCHMARK(BM_TrajNlp_Hessian)->Apply(arguments);

}  // namespace

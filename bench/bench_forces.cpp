// Force optimization, HRP-2 double support (paper Sec. V): 8 points, f~ of dimension 18, 20
// cubic control points per component (360 variables), 17 intervals, K = 5. Setup (Taylor
// expansion, affine force models, cost, initial point) and solve (IPOPT) per formulation; the
// motion is the test motion of tests/forces/scenarios.hpp (upper body moving in double support)
// at two friction coefficients: mu = 0.7 (constraints inactive at the optimum) and mu = 1.5x the
// smallest feasible one (constraints near active).
#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/forces/scenarios.hpp"
#include "contacto/forces/force_expansion.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/forces/friction_diagnosis.hpp"

namespace {

using namespace contacto;

const ForceOptimizationInput& baseInput(bool tight) {
  static const ForceOptimizationInput loose = testing::makeInput(testing::hrp2Spec());
  static const ForceOptimizationInput near = [] {
    testing::TestMotionOptions o;
    o.mu = 0.0151;  // 1.5 x max_t |F_xy| / F_z = 0.0101 for this motion
    return testing::makeInput(testing::hrp2Spec(), o);
  }();
  return tight ? near : loose;
}

ForceOptimizationInput input(ConstraintFormulation f, bool tight) {
  ForceOptimizationInput in = baseInput(tight);
  in.settings.formulation = f;
  in.settings.samples_per_interval = 3;
  in.solver.max_iterations = 500;
  return in;
}

void BM_ForceSetup(benchmark::State& state) {
  const ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  for (auto _ : state) {
    ForceNlp nlp(in);
    benchmark::DoNotOptimize(nlp.initialPoint().data());
  }
}
BENCHMARK(BM_ForceSetup)->Unit(benchmark::kMillisecond);

// The motion's expansion alone (intervals, jets of d_f and of the contact points, affine force
// models, cost): the setup of the exchange path, which builds no direct-row NLP.
void BM_ForceExpansion(benchmark::State& state) {
  const ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  for (auto _ : state) {
    ForceExpansion expansion(in);
    benchmark::DoNotOptimize(expansion.intervals().data());
  }
}
BENCHMARK(BM_ForceExpansion)->Unit(benchmark::kMillisecond);

// A problem on an existing expansion (another formulation and mu, as `study compare` and
// `study frontier` build them): the friction coefficients and slots only.
void BM_ForceSetupOnSharedExpansion(benchmark::State& state) {
  ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  const auto expansion = std::make_shared<const ForceExpansion>(in);
  std::vector<ContactSurface> surfaces = in.contacts.surfaces();
  for (ContactSurface& s : surfaces) s.mu = 0.0151;
  in.contacts = ContactSet(std::move(surfaces), in.contacts.root().name, "mu = 0.0151");
  in.settings.formulation = ConstraintFormulation::Sampled;
  for (auto _ : state) {
    ForceProblemSetup setup(in, expansion);
    if (setup.expansion() != expansion) state.SkipWithError("the expansion was not reused");
    benchmark::DoNotOptimize(setup.slots().size());
  }
}
BENCHMARK(BM_ForceSetupOnSharedExpansion)->Unit(benchmark::kMicrosecond);

// Cases: 0 continuous-min (exchange, the default), 1 continuous-min (direct rows, the paper's),
// 2 continuous-critical (exchange), 3 sampled (3 per interval), 4 hull.
void BM_ForceOptimize(benchmark::State& state) {
  const long c = state.range(0);
  const ConstraintFormulation f = c <= 1   ? ConstraintFormulation::ContinuousMin
                                  : c == 2 ? ConstraintFormulation::ContinuousCritical
                                  : c == 3 ? ConstraintFormulation::Sampled
                                           : ConstraintFormulation::Hull;
  const bool tight = state.range(1) != 0;
  ForceOptimizationInput in = input(f, tight);
  in.settings.strategy = c == 1 ? ContinuousStrategy::Direct : ContinuousStrategy::Exchange;
  double setup = 0, solve = 0;
  int iterations = 0, solved = 0, runs = 0, rounds = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solver.iterations;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    rounds += r.exchange_rounds;
    ++runs;
  }
  state.SetLabel(toString(f) + (c == 1 ? " direct" : c <= 2 ? " exchange" : "") + (tight ? " mu=0.0151" : " mu=0.7"));
  state.counters["ipopt_solves"] = static_cast<double>(rounds) / runs;
  state.counters["iterations"] = static_cast<double>(iterations) / runs;
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["ms_per_iter"] = iterations > 0 ? 1e3 * solve / iterations : 0.0;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}
BENCHMARK(BM_ForceOptimize)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// One callback round at the initial point: constraints + Jacobian, and the Hessian of the Lagrangian.
void BM_ForceCallbacks(benchmark::State& state) {
  const ForceOptimizationInput in = input(ConstraintFormulation::ContinuousMin, false);
  ForceNlp nlp(in);
  nlp::Problem& p = nlp.problem();
  const Eigen::VectorXd x = nlp.initialPoint();
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(p.numConstraints(), 0.1);
  Eigen::VectorXd jac(p.jacobianNonZeros()), hess(p.hessianNonZeros());
  for (auto _ : state) {
    p.setVariables(x);
    p.jacobianValues(jac);
    if (state.range(0)) p.hessianValues(1.0, lambda, hess);
    benchmark::DoNotOptimize(hess.data());
  }
  state.SetLabel(state.range(0) ? "setVariables + Jacobian + Hessian" : "setVariables + Jacobian");
}
BENCHMARK(BM_ForceCallbacks)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

// The shipped sways (examples/hrp2_sway.yaml, jvrc1_sway.yaml: 4 s, 40 intervals, friction really
// used), setup + solve as `contacto solve` runs them (motion generated once, outside the timing).
// Arg 0: hrp2_sway, 1: jvrc1_sway. The scenarios' solver.max_iterations (500) is IPOPT's.
const ForceOptimizationInput& swayInput(long which) {
  static const ForceOptimizationInput hrp2 =
      io::buildScenarioProblem(io::loadScenario(std::string(CONTACTO_SOURCE_DATA_DIR) + "/../examples/hrp2_sway.yaml"))
          .input;
  static const ForceOptimizationInput jvrc1 =
      io::buildScenarioProblem(io::loadScenario(std::string(CONTACTO_SOURCE_DATA_DIR) + "/../examples/jvrc1_sway.yaml"))
          .input;
  return which == 0 ? hrp2 : jvrc1;
}

void BM_ForceSway(benchmark::State& state) {
  ForceOptimizationInput in = swayInput(state.range(0));
  in.settings.exchange_by_ipopt = state.range(1) != 0;
  double setup = 0, solve = 0;
  int iterations = 0, solved = 0, runs = 0, rounds = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solver.iterations;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    rounds += r.exchange_rounds;
    ++runs;
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "hrp2_sway" : "jvrc1_sway") +
                 (state.range(1) ? " ipopt rounds" : " active-set rounds"));
  state.counters["rounds"] = static_cast<double>(rounds) / runs;
  state.counters["iterations"] = static_cast<double>(iterations) / runs;
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}
BENCHMARK(BM_ForceSway)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

// hrp2_sway with the fixed-row formulations (rows active): arg 0: sampled (S = 3) / hull / sampled
// (S = 1: the exact cone at the midpoints, solved by tangent planes in the QP), arg 1:
// pyramid / exact cone, arg 2: the default path (the dual active-set QP on the fixed rows, IPOPT
// after it where a cone row is violated) / IPOPT on the direct rows (settings.fixed_rows_by_ipopt).
// The exact cone's IPOPT solves take 8-15 s each.
void BM_ForceSwayFixedRows(benchmark::State& state) {
  ForceOptimizationInput in = swayInput(0);
  in.settings.formulation = state.range(0) == 1 ? ConstraintFormulation::Hull : ConstraintFormulation::Sampled;
  in.settings.samples_per_interval = state.range(0) == 2 ? 1 : 3;
  in.settings.friction = state.range(1) == 0 ? FrictionModel::Pyramid : FrictionModel::ExactCone;
  in.settings.fixed_rows_by_ipopt = state.range(2) != 0;
  double setup = 0, solve = 0;
  int iterations = 0, changes = 0, solved = 0, runs = 0, by_qp = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solve_path == ForceSolvePath::FixedRowQp ? 0 : r.solver.iterations;
    changes += r.fixed_row_qp_changes;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    by_qp += r.solve_path == ForceSolvePath::FixedRowQp ? 1 : 0;
    ++runs;
  }
  state.SetLabel(std::string("hrp2_sway ") + toString(in.settings.formulation) +
                 (state.range(0) == 1 ? "" : " S=" + std::to_string(in.settings.samples_per_interval)) + " " +
                 toString(in.settings.friction) +
                 (state.range(2) ? " ipopt" : " fixed-row qp"));
  state.counters["ipopt_iterations"] = static_cast<double>(iterations) / runs;
  state.counters["qp_changes"] = static_cast<double>(changes) / runs;
  state.counters["qp_decided"] = static_cast<double>(by_qp) / runs;
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}
BENCHMARK(BM_ForceSwayFixedRows)->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);
// The per-instant friction diagnosis (forces/friction_diagnosis.hpp) of the same motion at 1 kHz:
// d_f and the contact points at every sample and interval end (the exact evaluator), mu*(t) by
// the LP solver warm-started along the motion, the golden-section refinement of interior maxima.
void BM_DiagnoseFriction(benchmark::State& state) {
  const contacto::ForceOptimizationInput& in = baseInput(false);
  std::vector<double> times;
  const double t0 = in.motion.t0(), t1 = in.motion.t1();
  const long n = static_cast<long>(std::round((t1 - t0) * 1000.0));
  for (long i = 0; i <= n; ++i) times.push_back(t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n));
  std::size_t instants = 0;
  long lps = 0;
  for (auto _ : state) {
    const contacto::FrictionDiagnosis d = contacto::diagnoseFriction(in, times);
    instants = d.instants.size();
    lps = d.linear_programs;
    benchmark::DoNotOptimize(d.max_instant_mu);
  }
  state.counters["instants"] = static_cast<double>(instants);
  state.counters["LPs_per_instant"] = static_cast<double>(lps) / static_cast<double>(instants);
}
BENCHMARK(BM_DiagnoseFriction)->Unit(benchmark::kMillisecond);

// ---- Issue 13's sway cases and the sway's scaling (docs/benchmarks.md "forces") ----
// Variants of the shipped hrp2_sway scenario (the motion generated once per variant, outside the
// timing): its duration and motion resolution, its contact points, its friction coefficient.
namespace {

io::Scenario swayScenario(const char* name) {
  return io::loadScenario(std::string(CONTACTO_SOURCE_DATA_DIR) + "/../examples/" + name);
}

// `spans` motion spans over `duration` seconds (degree-5 joint spline), the f~ knots on every
// `force_every`-th motion knot, one constraint interval per motion span.
ForceOptimizationInput swayVariant(const char* name, double duration, int spans, int force_every, double ramp = 1.0) {
  io::Scenario s = swayScenario(name);
  s.motion.generated.duration = duration;
  s.motion.generated.sway_ramp = ramp;
  s.motion.generated.control_points = spans + s.motion.generated.degree;
  s.forces.control_points = spans / force_every + s.forces.degree;
  s.intervals.max_length = 1.0001 * duration / spans;
  return io::buildScenarioProblem(s).input;
}

// The sole polygons with `per_sole` points each: 3 (a triangle of corners), 4 (the corners), 6
// (plus the midpoints of the two long edges), 8 (plus every edge midpoint).
ForceOptimizationInput withPointsPerSole(const ForceOptimizationInput& base, int per_sole) {
  std::vector<ContactSurface> surfaces = base.contacts.surfaces();
  for (ContactSurface& s : surfaces) {
    const Eigen::Matrix3Xd c = s.points;  // 4 corners, counter-clockwise
    Eigen::Matrix3Xd p(3, per_sole);
    if (per_sole <= 4) {
      p = c.leftCols(per_sole);
    } else {
      p.leftCols(4) = c;
      const int edges[] = {0, 2, 1, 3};  // long edges (0-1, 2-3) first, then the short ones
      for (int e = 0; e < per_sole - 4; ++e) p.col(4 + e) = 0.5 * (c.col(edges[e]) + c.col((edges[e] + 1) % 4));
    }
    s.points = p;
  }
  ForceOptimizationInput out = base;
  out.contacts = ContactSet(surfaces, base.contacts.root().name, "bench (points per sole)");
  return out;
}

ForceOptimizationInput withMu(const ForceOptimizationInput& base, double mu) {
  std::vector<ContactSurface> surfaces = base.contacts.surfaces();
  for (ContactSurface& s : surfaces) s.mu = mu;
  ForceOptimizationInput out = base;
  out.contacts = ContactSet(surfaces, base.contacts.root().name, "bench (mu)");
  return out;
}

void runSway(benchmark::State& state, const ForceOptimizationInput& in, const std::string& label) {
  double setup = 0, solve = 0;
  int iterations = 0, solved = 0, runs = 0, rounds = 0;
  long variables = 0, rows = 0, intervals = 0;
  for (auto _ : state) {
    const ForceOptimizationResult r = optimizeForces(in);
    setup += r.setup_time_s;
    solve += r.solve_time_s;
    iterations += r.solver.iterations;
    solved += nlp::isSolved(r.solver.status) ? 1 : 0;
    rounds += r.exchange_rounds;
    variables = r.variables;
    rows = r.constraints;
    intervals = static_cast<long>(r.intervals.size());
    ++runs;
  }
  state.SetLabel(label);
  state.counters["rounds"] = static_cast<double>(rounds) / runs;
  state.counters["iterations"] = static_cast<double>(iterations) / runs;
  state.counters["variables"] = static_cast<double>(variables);
  state.counters["rows"] = static_cast<double>(rows);
  state.counters["intervals"] = static_cast<double>(intervals);
  state.counters["setup_ms"] = 1e3 * setup / runs;
  state.counters["solve_ms"] = 1e3 * solve / runs;
  state.counters["solved"] = static_cast<double>(solved) / runs;
}

// hrp2_sway at 1.1 x its friction frontier: the smallest mu with a solution, found once by
// bisection (relative precision 0.5 %) outside the timing.
void BM_ForceSwayNearFrontier(benchmark::State& state) {
  static const double frontier = [] {
    const ForceOptimizationInput& base = swayInput(0);
    double lo = 0.005, hi = 0.7;
    while (hi / lo > 1.005) {
      const double mid = std::sqrt(lo * hi);
      (nlp::isSolved(optimizeForces(withMu(base, mid)).solver.status) ? hi : lo) = mid;
    }
    return hi;
  }();
  static const ForceOptimizationInput in = withMu(swayInput(0), 1.1 * frontier);
  runSway(state, in, "hrp2_sway mu = 1.1 x frontier " + std::to_string(frontier));
}
BENCHMARK(BM_ForceSwayNearFrontier)->Unit(benchmark::kMillisecond);

// Scaling with the number of intervals: the sway lasts N / 10 s at the shipped resolution (0.1 s
// motion spans, f~ on every other motion knot, one interval per motion span); its on / off ramps
// last min(1 s, T / 4).
void BM_ForceSwayIntervals(benchmark::State& state) {
  const int spans = static_cast<int>(state.range(0));
  const double duration = 0.1 * spans;
  const ForceOptimizationInput in = swayVariant("hrp2_sway.yaml", duration, spans, 2, std::min(1.0, duration / 4));
  runSway(state, in, "hrp2_sway " + std::to_string(duration) + " s, " + std::to_string(spans) + " intervals");
}
BENCHMARK(BM_ForceSwayIntervals)->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMillisecond);

// Scaling with the number of contact points: hrp2_sway with 3, 4, 6, 8 points per sole.
void BM_ForceSwayPoints(benchmark::State& state) {
  const int per_sole = static_cast<int>(state.range(0));
  const ForceOptimizationInput in = withPointsPerSole(swayInput(0), per_sole);
  runSway(state, in, "hrp2_sway, " + std::to_string(2 * per_sole) + " contact points");
}
BENCHMARK(BM_ForceSwayPoints)->Arg(3)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);

// The 20 s hrp2_sway (200 intervals, f~ on every other motion knot: 103 control points).
void BM_ForceSwayLong(benchmark::State& state) {
  static const ForceOptimizationInput in = swayVariant("hrp2_sway.yaml", 20.0, 200, 2);
  runSway(state, in, "hrp2_sway 20 s, 200 intervals");
}
BENCHMARK(BM_ForceSwayLong)->Unit(benchmark::kMillisecond);

// The 774-variable sway with f~ knots aligned with the motion's (43 control points, 40
// intervals), on the shipped JVRC-1 (nq 36, 62 kg): the closest shipped model to the issue's
// 32-DoF 90 kg humanoid, whose model is not shipped.
void BM_ForceSwayAligned(benchmark::State& state) {
  static const ForceOptimizationInput in = swayVariant("jvrc1_sway.yaml", 4.0, 40, 1);
  runSway(state, in, "jvrc1_sway, f~ knots on every motion knot");
}
BENCHMARK(BM_ForceSwayAligned)->Unit(benchmark::kMillisecond);

}  // namespace

// optimizeForces: the direct rows in one IPOPT solve, the continuous formulations by the exchange
// driver (sip/exchange.hpp) over the friction family (force_exchange.hpp), sampled and hull by the
// dual active-set QP on their fixed rows (fixed_row_solve.hpp), IPOPT where that is inconclusive.
#include "contacto/forces/force_optimization.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "contacto/core/cpu_time.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_exchange.hpp"
#include "contacto/forces/force_expansion.hpp"
#include "contacto/forces/fixed_row_solve.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/nlp/solve.hpp"

namespace contacto {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

bool isContinuous(ConstraintFormulation f) {
  return f == ConstraintFormulation::ContinuousMin || f == ConstraintFormulation::ContinuousCritical;
}

// The caller's solver settings with the force problem's default mu_init where it left it empty.
nlp::SolverSettings forceSolverSettings(const ForceOptimizationInput& input) {
  nlp::SolverSettings s = input.solver;
  if (!s.mu_init) s.mu_init = input.default_mu_init;
  return s;
}

ForceOptimizationResult resultShell(const ForceProblemSetup& setup, const Eigen::VectorXd& x) {
  ForceOptimizationResult out{SolverResults{}, setup.forceSpline(x)};
  out.intervals = setup.intervalBounds();
  out.variables = static_cast<int>(setup.numVariables());
  out.expansion = setup.expansion();
  return out;
}

// The active-set changes the fixed-row QP may take over all its rounds: kFixedRowChangesPerVariable
// per variable, at least kFixedRowMinChanges (a change adds or drops one row). Measured: the
// shipped cases need 0-413 (hrp2_sway at its frontier with S = 1, 19 rounds of planes: 2397);
// hrp2_sway at mu 0.01 (infeasible, S = 1) ran 100000 without deciding. Reaching the budget is
// inconclusive: IPOPT solves the direct rows then.
constexpr int kFixedRowChangesPerVariable = 20;
constexpr int kFixedRowMinChanges = 2000;

// The direct rows (sampled, hull, or the continuous formulations with strategy: direct). start:
// IPOPT's initial point (and, with solver.warm_start, multipliers); null: the unconstrained minimizer.
ForceOptimizationResult solveDirect(const std::shared_ptr<const ForceProblemSetup>& setup,
                                    const ForceOptimizationInput& input, const SolverResults* start,
                                    const ProgressCallback& progress, Clock::time_point t0, double cpu0) {
  ForceNlp nlp(setup, start ? &start->x : nullptr);
  const auto t1 = Clock::now();
  const double cpu1 = threadCpuSeconds();
  SolverResults res = nlp::solve(nlp.problem(), forceSolverSettings(input), start, progress);
  const auto t2 = Clock::now();
  const double cpu2 = threadCpuSeconds();
  res.objective *= nlp.cost().scale();  // report the integral itself, not IPOPT's scaled objective
  const Eigen::VectorXd x = res.x.size() == setup->numVariables() ? res.x : nlp.problem().initialValues();
  ForceOptimizationResult out = resultShell(*setup, x);
  out.solver = std::move(res);
  out.constraints = static_cast<int>(nlp.problem().numConstraints());
  out.setup_time_s = seconds(t0, t1);
  out.solve_time_s = seconds(t1, t2);
  out.setup_cpu_time_s = cpu1 - cpu0;
  out.solve_cpu_time_s = cpu2 - cpu1;
  out.taylor_min_margin = FrictionFamily(*setup, input.settings.exchange_tolerance).lowestMargin(x);
  return out;
}

// Sampled and hull (docs/forces.md "Sampled and hull"): the dual active-set QP on their linear rows
// decides the problem when every row is linear or every cone row holds at its optimum (or it is
// infeasible); otherwise IPOPT solves the direct rows from that optimum. solve_path says which.
ForceOptimizationResult solveFixedRows(const std::shared_ptr<const ForceProblemSetup>& setup,
                                       const ForceOptimizationInput& input, const ForceOptimizationResult* warm,
                                       const ProgressCallback& progress, Clock::time_point t0, double cpu0) {
  // The QP ignores IPOPT's settings; a bad one is reported all the same (as by the exchange).
  const nlp::SolverSettings solver = forceSolverSettings(input);
  nlp::validateSettings(solver);
  if (solver.warm_start && !warm)
    throw InputError("SolverSettings.warm_start: set but no previous results were given to solve()");
  const auto t1 = Clock::now();
  const double cpu1 = threadCpuSeconds();
  const int budget =
      std::max(kFixedRowMinChanges, kFixedRowChangesPerVariable * static_cast<int>(setup->numVariables()));
  FixedRowQpSolve qp = solveFixedRowsByQp(setup, budget);
  const auto rows = static_cast<int>(qp.solver.g.size());
  bool stopped = false;
  if (progress) {
    nlp::IterationInfo info;
    info.iteration = qp.solver.iterations;
    info.objective = qp.solver.objective;
    info.inf_pr = qp.solver.max_constraint_violation;
    info.constraints = rows;
    stopped = !progress(info);
  }
  if (qp.conclusive() || stopped) {
    if (stopped && nlp::isSolved(qp.solver.status)) {
      qp.solver.status = SolverStatus::UserStop;
      qp.solver.message = "fixed-row QP: stopped by the progress callback";
    }
    // The budget is checked after the QP, as the exchange checks it after each round.
    if (nlp::isSolved(qp.solver.status) && threadCpuSeconds() - cpu1 > solver.max_cpu_time) {
      qp.solver.status = SolverStatus::TimeLimit;
      qp.solver.message = "fixed-row QP: max_cpu_time (" + std::to_string(solver.max_cpu_time) + " s of CPU time) spent";
    }
    const auto t2 = Clock::now();
    const double cpu2 = threadCpuSeconds();
    ForceOptimizationResult out = resultShell(*setup, qp.solver.x);
    out.solver = std::move(qp.solver);
    out.constraints = rows;
    out.solve_path = ForceSolvePath::FixedRowQp;
    out.fixed_row_qp_changes = out.solver.iterations;
    out.exchange_rounds = qp.rounds;
    out.setup_time_s = seconds(t0, t1);
    out.solve_time_s = seconds(t1, t2);
    out.setup_cpu_time_s = cpu1 - cpu0;
    out.solve_cpu_time_s = cpu2 - cpu1;
    out.taylor_min_margin = FrictionFamily(*setup, input.settings.exchange_tolerance).lowestMargin(out.solver.x);
    return out;
  }
  // A cone row violated at the QP's optimum (or the QP stopped at its limit): IPOPT on the direct
  // rows exactly as with fixed_rows_by_ipopt (from the unconstrained minimizer or the warm start).
  // Started at the QP's optimum instead, IPOPT was 5-6x faster on hrp2_sway but reached another
  // KKT point of the (nonconvex) hull problem, 7.6e-6 relative higher (docs/benchmarks.md).
  // solver.max_cpu_time covers the QP and IPOPT together (IPOPT's floor as the exchange's rounds).
  ForceOptimizationInput remaining = input;
  remaining.solver.max_cpu_time = std::max(1e-3, input.solver.max_cpu_time - (threadCpuSeconds() - cpu1));
  ForceOptimizationResult out = solveDirect(setup, remaining, warm ? &warm->solver : nullptr, progress, t0, cpu0);
  const auto t2 = Clock::now();
  const double cpu2 = threadCpuSeconds();
  out.solve_path = ForceSolvePath::FixedRowQpThenIpopt;
  out.fixed_row_qp_changes = qp.solver.iterations;
  // The QP and IPOPT's problem assembly count as solve time here.
  out.setup_time_s = seconds(t0, t1);
  out.solve_time_s = seconds(t1, t2);
  out.setup_cpu_time_s = cpu1 - cpu0;
  out.solve_cpu_time_s = cpu2 - cpu1;
  return out;
}

// The continuous formulations by the semi-infinite exchange (docs/forces.md "Exchange"): rows at
// fixed tau, linear in x, so every round is a convex QP with constant derivatives.
ForceOptimizationResult solveByExchange(const std::shared_ptr<const ForceProblemSetup>& setup,
                                        const ForceOptimizationInput& input, const ForceOptimizationResult* warm,
                                        const ProgressCallback& progress, Clock::time_point t0, double cpu0) {
  const ForceProblemSettings& settings = input.settings;
  // Without a warm start the loop starts at the cost's unconstrained minimizer; the active-set
  // rounds take it from their own factorization of the cost's Hessian (an empty x0).
  const Eigen::VectorXd x0 = warm                         ? setup->variablesOf(warm->force_spline)
                             : settings.exchange_by_ipopt ? setup->unconstrainedMinimizer()
                                                          : Eigen::VectorXd();
  const FrictionFamily family(*setup, settings.exchange_tolerance);
  const sip::SemiInfiniteFamily* families[] = {&family};
  ForceExchangeSubproblem subproblem(setup);
  sip::ExchangeSettings exchange;
  exchange.rule = settings.formulation == ConstraintFormulation::ContinuousCritical
                      ? sip::ExchangeRule::EveryCriticalPoint
                      : sip::ExchangeRule::WorstPoint;
  exchange.max_rounds = settings.max_exchange_rounds;
  exchange.warm_start = settings.exchange_warm_start;
  exchange.round_solver = settings.exchange_by_ipopt ? sip::RoundSolver::Ipopt : sip::RoundSolver::DualActiveSet;
  nlp::SolverSettings solver = forceSolverSettings(input);
  // Every exchange row is linear and the cost quadratic: IPOPT may evaluate the constraint
  // Jacobian and the Hessian once.
  solver.constant_inequality_jacobian = true;
  solver.constant_hessian = true;
  sip::ExchangeStart start;
  if (warm) {
    start.cuts = &warm->exchange_cuts;
    start.solver = &warm->solver;
  }
  // The setup time ends where the first round's assembly starts, as for the direct rows.
  const auto t1 = Clock::now();
  const double cpu1 = threadCpuSeconds();
  sip::ExchangeResult run = sip::solveByExchange(families, subproblem, x0, exchange, solver, progress, start);
  const auto t2 = Clock::now();
  const double cpu2 = threadCpuSeconds();
  run.solver.objective *= ForceNlp::objectiveScale(*setup);
  ForceOptimizationResult out = resultShell(*setup, run.x);
  out.solver = std::move(run.solver);
  out.constraints = static_cast<int>(run.constraints);
  out.strategy = ContinuousStrategy::Exchange;
  out.solve_path = settings.exchange_by_ipopt ? ForceSolvePath::ExchangeIpopt : ForceSolvePath::ExchangeQp;
  out.exchange_rounds = run.rounds;
  out.exchange_cuts = std::move(run.cuts);
  out.taylor_min_margin = run.worst_margins.front();
  // The whole loop (the rounds, the QP's factorization, the scans), as for the CPU time below;
  // run.solve_time_s counts the rounds' solves only.
  out.setup_time_s = seconds(t0, t1);
  out.solve_time_s = seconds(t1, t2);
  out.setup_cpu_time_s = cpu1 - cpu0;
  out.solve_cpu_time_s = cpu2 - cpu1;  // the whole loop: rounds and scans
  return out;
}

ForceOptimizationResult run(const ForceOptimizationInput& input, const ForceOptimizationResult* warm,
                            const ProgressCallback& progress) {
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  // The motion's expansion from the input, else from the warm start's solve, else computed.
  std::shared_ptr<const ForceExpansion> expansion = input.expansion;
  if (!(expansion && input.model && expansion->serves(input)) && warm) expansion = warm->expansion;
  auto setup = std::make_shared<const ForceProblemSetup>(input, std::move(expansion));
  if (warm && warm->solver.x.size() != setup->numVariables())
    throw InputError("warm start: " + std::to_string(warm->solver.x.size()) + " variables, expected " +
                     std::to_string(setup->numVariables()));
  if (isContinuous(input.settings.formulation) && input.settings.strategy == ContinuousStrategy::Exchange)
    return solveByExchange(setup, input, warm, progress, t0, cpu0);
  if (!isContinuous(input.settings.formulation) && !input.settings.fixed_rows_by_ipopt)
    return solveFixedRows(setup, input, warm, progress, t0, cpu0);
  return solveDirect(setup, input, warm ? &warm->solver : nullptr, progress, t0, cpu0);
}

}  // namespace

std::string toString(ForceSolvePath path) {
  switch (path) {
    case ForceSolvePath::Ipopt: return "ipopt";
    case ForceSolvePath::ExchangeIpopt: return "exchange-ipopt";
    case ForceSolvePath::ExchangeQp: return "exchange-qp";
    case ForceSolvePath::FixedRowQp: return "fixed-row-qp";
    case ForceSolvePath::FixedRowQpThenIpopt: return "fixed-row-qp-then-ipopt";
  }
  return "unknown";
}

ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ProgressCallback& progress) {
  return run(input, nullptr, progress);
}

ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ForceOptimizationResult& warm_start,
                                       const ProgressCallback& progress) {
  return run(input, &warm_start, progress);
}

}  // namespace contacto

#include "contacto/sip/exchange.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/nlp/solve.hpp"

namespace contacto::sip {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// The remaining CPU budget of a round is floored: IPOPT rejects max_cpu_time <= 0, and a round
// started with (almost) no time left must still report TimeLimit rather than fail to start.
constexpr double kMinRoundCpuTime = 1e-3;  // s

std::vector<std::size_t> slotCounts(std::span<const SemiInfiniteFamily* const> families) {
  std::vector<std::size_t> counts;
  for (const SemiInfiniteFamily* f : families) counts.push_back(f->slotCount());
  return counts;
}

// Scans every family at x and adds the cuts the rule asks for; returns how many were added and
// fills each family's lowest margin.
int addViolatedCuts(std::span<const SemiInfiniteFamily* const> families, const Eigen::VectorXd& x, ExchangeRule rule,
                    CutSet& cuts, std::vector<double>& worst) {
  int added = 0;
  worst.assign(families.size(), std::numeric_limits<double>::infinity());
  for (std::size_t f = 0; f < families.size(); ++f) {
    const SemiInfiniteFamily& family = *families[f];
    const double tolerance = family.tolerance();
    family.scan(x, rule, [&](std::size_t slot, std::span<const Candidate> candidates) {
      const Candidate* lowest = nullptr;  // the first of the lowest (NaN margins never are)
      bool cut_here = false;
      for (const Candidate& c : candidates) {
        if (c.margin < (lowest ? lowest->margin : std::numeric_limits<double>::infinity())) lowest = &c;
        if (rule == ExchangeRule::EveryCriticalPoint && c.critical && c.margin < -tolerance) {
          added += cuts.add(f, slot, c.cut, family.halfWidth(slot)) ? 1 : 0;
          cut_here = true;
        }
      }
      if (!lowest) return;
      worst[f] = std::min(worst[f], lowest->margin);
      if (!cut_here && lowest->margin < -tolerance) added += cuts.add(f, slot, lowest->cut, family.halfWidth(slot)) ? 1 : 0;
    });
  }
  return added;
}

bool anyViolation(std::span<const SemiInfiniteFamily* const> families, const std::vector<double>& worst) {
  for (std::size_t f = 0; f < families.size(); ++f)
    if (worst[f] < -families[f]->tolerance()) return true;
  return false;
}

}  // namespace

ExchangeResult solveByExchange(std::span<const SemiInfiniteFamily* const> families, ExchangeSubproblem& subproblem,
                               const Eigen::VectorXd& x0, const ExchangeSettings& settings,
                               const nlp::SolverSettings& solver, const nlp::ProgressCallback& progress,
                               const ExchangeStart& start) {
  if (settings.max_rounds < 1)
    throw InputError("exchange: max_rounds = " + std::to_string(settings.max_rounds) + ": expected >= 1");
  ExchangeResult out;
  out.x = x0;
  out.cuts = CutSet(slotCounts(families));
  out.worst_margins.assign(families.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> worst;
  if (start.cuts && start.cuts->sameSlots(out.cuts)) {
    out.cuts = *start.cuts;  // a warm start keeps its rows, so that IPOPT can reuse its multipliers
  } else {
    std::vector<Cut> initial;
    for (std::size_t f = 0; f < families.size(); ++f) {
      families[f]->initialCuts(out.x, initial);
      if (initial.size() != families[f]->slotCount())
        throw LogicError("exchange: family '" + std::string(families[f]->name()) + "' gave " +
                         std::to_string(initial.size()) + " initial cuts for " +
                         std::to_string(families[f]->slotCount()) + " slots");
      for (std::size_t s = 0; s < initial.size(); ++s) out.cuts.add(f, s, initial[s], families[f]->halfWidth(s));
    }
    addViolatedCuts(families, out.x, settings.rule, out.cuts, worst);
  }

  int iterations = 0;
  const auto solve_start = Clock::now();
  CutSet solved_cuts;  // the rows of the previous round
  for (int round = 0; round < settings.max_rounds; ++round) {
    nlp::Problem& problem = subproblem.assemble(out.cuts, out.x);
    if (problem.numConstraints() < out.cuts.rows())
      throw LogicError("exchange: the subproblem has " + std::to_string(problem.numConstraints()) + " rows for " +
                       std::to_string(out.cuts.rows()) + " cuts");
    nlp::SolverSettings round_solver = solver;
    round_solver.max_iterations = std::max(0, solver.max_iterations - iterations);
    round_solver.max_cpu_time = std::max(kMinRoundCpuTime, solver.max_cpu_time - secondsSince(solve_start));
    // Later rounds restart from the previous primal-dual point: old rows keep their multipliers,
    // new ones start at 0.
    const nlp::SolverResults* warm = nullptr;
    nlp::SolverResults previous;
    if (round == 0 && start.solver && solver.warm_start && start.solver->lambda.size() == problem.numConstraints()) {
      warm = start.solver;
    } else if (round > 0 && settings.warm_start) {
      previous.x = out.x;
      previous.z_lower = Eigen::VectorXd::Zero(out.x.size());
      previous.z_upper = Eigen::VectorXd::Zero(out.x.size());
      previous.lambda = out.cuts.carryMultipliers(solved_cuts, out.solver.lambda);
      warm = &previous;
    }
    round_solver.warm_start = warm != nullptr;
    const int offset = iterations;
    const long rows = static_cast<long>(problem.numConstraints());
    nlp::ProgressCallback shifted;
    if (progress)
      shifted = [&progress, offset, round, rows](const nlp::IterationInfo& info) {
        nlp::IterationInfo i = info;
        i.iteration += offset;
        i.round = round + 1;
        i.constraints = rows;
        return progress(i);
      };
    solved_cuts = out.cuts;
    const auto a = Clock::now();
    nlp::SolverResults res = nlp::solve(problem, round_solver, warm, shifted);
    out.solve_time_s += secondsSince(a);
    iterations += res.iterations;
    res.iterations = iterations;
    ++out.rounds;
    if (res.x.size() == out.x.size()) out.x = res.x;
    out.constraints = problem.numConstraints();
    out.solver = std::move(res);
    if (!nlp::isSolved(out.solver.status)) break;  // infeasible, limits, errors: reported as such
    const int added = addViolatedCuts(families, out.x, settings.rule, out.cuts, worst);
    out.worst_margins = worst;
    if (!anyViolation(families, worst)) break;  // no model violated
    double lowest = std::numeric_limits<double>::infinity();
    for (const double w : worst) lowest = std::min(lowest, w);
    if (added == 0) {
      // Violated only at its own rows at the solver's tolerance: not a missing row.
      out.solver.status = nlp::SolverStatus::Error;
      out.solver.message = "exchange: violated at its own rows by " + std::to_string(-lowest) +
                           " (tighten solver.tolerance or raise constraints.margin)";
      break;
    }
    if (round + 1 == settings.max_rounds) {
      out.solver.status = nlp::SolverStatus::IterationLimit;
      out.solver.message = "exchange: " + std::to_string(settings.max_rounds) + " rounds, model margin still " +
                           std::to_string(lowest);
    }
  }
  return out;
}

}  // namespace contacto::sip

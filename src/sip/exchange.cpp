#include "contacto/sip/exchange.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "contacto/core/cpu_time.hpp"
#include "contacto/core/error.hpp"
#include "contacto/nlp/dual_active_set.hpp"
#include "contacto/nlp/solve.hpp"

namespace contacto::sip {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

// solver.max_cpu_time is a CPU-time budget for all rounds together (IPOPT's max_cpu_time is CPU
// time): each round gets what the solving thread has not yet spent since the exchange started.
// Wall time would be wrong on a shared machine, where a solve waiting for a core used to hit its
// limit early (a 120 s CPU sway repair reached a 300 s limit).
//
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

// One round by IPOPT; rounds after the first restart from the previous primal-dual point (old
// rows keep their multipliers, new ones start at 0 or as ExchangeSettings::new_cut_multiplier says).
nlp::SolverResults solveRoundByIpopt(nlp::Problem& problem, const nlp::SolverSettings& solver, int iterations,
                                     double elapsed_cpu_s, int round, const ExchangeResult& out,
                                     const CutSet& solved_cuts, bool warm_start, const ExchangeStart& start,
                                     const nlp::ProgressCallback& progress, const std::optional<double>& tail_mu,
                                     const std::optional<double>& new_cut_multiplier) {
  nlp::SolverSettings round_solver = solver;
  round_solver.max_iterations = std::max(0, solver.max_iterations - iterations);
  round_solver.max_cpu_time = std::max(kMinRoundCpuTime, solver.max_cpu_time - elapsed_cpu_s);
  const nlp::SolverResults* warm = nullptr;
  nlp::SolverResults previous;
  if (round == 0 && start.solver && solver.warm_start && start.solver->lambda.size() == problem.numConstraints()) {
    warm = start.solver;
  } else if (round > 0 && warm_start) {
    previous.x = out.x;
    previous.z_lower = Eigen::VectorXd::Zero(out.x.size());
    previous.z_upper = Eigen::VectorXd::Zero(out.x.size());
    previous.lambda = new_cut_multiplier ? out.cuts.carryMultipliers(solved_cuts, out.solver.lambda, *new_cut_multiplier)
                                         : out.cuts.carryMultipliers(solved_cuts, out.solver.lambda);
    warm = &previous;
  }
  round_solver.warm_start = warm != nullptr;
  if (tail_mu && round > 0 && warm != nullptr) {
    // A tail round (ExchangeSettings::tail_mu): its start is near the optimum, keep mu small.
    round_solver.mu_strategy = nlp::MuStrategy::Monotone;
    round_solver.warm_start_mu_init = *tail_mu;
  }
  const long rows = static_cast<long>(problem.numConstraints());
  nlp::ProgressCallback shifted;
  if (progress)
    shifted = [&progress, iterations, round, rows](const nlp::IterationInfo& info) {
      nlp::IterationInfo i = info;
      i.iteration += iterations;
      i.round = round + 1;
      i.constraints = rows;
      return progress(i);
    };
  return nlp::solve(problem, round_solver, warm, shifted);
}

// The rows of the cuts not yet in the QP (slot by slot; `in_qp[k]`: how many of global slot k's
// cuts it holds), appended to it; `pool_slot` / `pool_position` record each QP row's slot and
// position in it.
void appendNewRows(std::span<const SemiInfiniteFamily* const> families, const ExchangeSubproblem& subproblem,
                   const CutSet& cuts, std::vector<std::size_t>& in_qp, std::vector<std::size_t>& pool_slot,
                   std::vector<std::size_t>& pool_position, nlp::DualActiveSetQp& qp) {
  std::vector<Eigen::Index> start{0}, columns;
  std::vector<double> values, offset, lower;
  std::size_t global = 0;
  for (std::size_t f = 0; f < families.size(); ++f)
    for (std::size_t slot = 0; slot < cuts.slotCount(f); ++slot, ++global) {
      const std::vector<Cut>& list = cuts.cuts(f, slot);
      for (std::size_t c = in_qp[global]; c < list.size(); ++c) {
        double o = 0.0, l = 0.0;
        subproblem.linearRow(f, slot, list[c], columns, values, o, l);
        start.push_back(static_cast<Eigen::Index>(columns.size()));
        offset.push_back(o);
        lower.push_back(l);
        pool_slot.push_back(global);
        pool_position.push_back(c);
      }
      in_qp[global] = list.size();
    }
  if (values.size() != columns.size()) throw LogicError("exchange: linearRow gave columns and values of other sizes");
  qp.appendRows(start, columns, values, offset, lower);
}

// A QP result over the pool's rows, reordered to the CutSet's row order (g and lambda).
void toCutOrder(const CutSet& cuts, const std::vector<std::size_t>& pool_slot,
                const std::vector<std::size_t>& pool_position, nlp::SolverResults& res) {
  std::vector<Eigen::Index> first;  // first row of every global slot
  first.reserve(pool_slot.size());
  Eigen::Index row = 0;
  for (std::size_t f = 0; f < cuts.familyCount(); ++f)
    for (std::size_t slot = 0; slot < cuts.slotCount(f); ++slot) {
      first.push_back(row);
      row += static_cast<Eigen::Index>(cuts.cuts(f, slot).size());
    }
  Eigen::VectorXd g(res.g.size()), lambda(res.lambda.size());
  for (std::size_t r = 0; r < pool_slot.size(); ++r) {
    const Eigen::Index to = first[pool_slot[r]] + static_cast<Eigen::Index>(pool_position[r]);
    g[to] = res.g[static_cast<Eigen::Index>(r)];
    lambda[to] = res.lambda[static_cast<Eigen::Index>(r)];
  }
  res.g = std::move(g);
  res.lambda = std::move(lambda);
}

}  // namespace

void ExchangeSubproblem::quadraticCost(Eigen::SparseMatrix<double>&, Eigen::VectorXd&, double&) const {
  throw LogicError("ExchangeSubproblem::quadraticCost: this subproblem provides no linear rows");
}

void ExchangeSubproblem::linearRow(std::size_t, std::size_t, const Cut&, std::vector<Eigen::Index>&,
                                   std::vector<double>&, double&, double&) const {
  throw LogicError("ExchangeSubproblem::linearRow: this subproblem provides no linear rows");
}

ExchangeResult solveByExchange(std::span<const SemiInfiniteFamily* const> families, ExchangeSubproblem& subproblem,
                               const Eigen::VectorXd& x0, const ExchangeSettings& settings,
                               const nlp::SolverSettings& solver, const nlp::ProgressCallback& progress,
                               const ExchangeStart& start) {
  if (settings.max_rounds < 1)
    throw InputError("exchange: max_rounds = " + std::to_string(settings.max_rounds) + ": expected >= 1");
  if (settings.intermediate_tolerance &&
      !(*settings.intermediate_tolerance > 0.0 && std::isfinite(*settings.intermediate_tolerance)))
    throw InputError("exchange: intermediate_tolerance = " + std::to_string(*settings.intermediate_tolerance) +
                     ": expected a finite number > 0");
  if (settings.tail_mu && !(*settings.tail_mu > 0.0 && std::isfinite(*settings.tail_mu)))
    throw InputError("exchange: tail_mu = " + std::to_string(*settings.tail_mu) + ": expected a finite number > 0");
  if (settings.new_cut_multiplier && !(*settings.new_cut_multiplier > 0.0 && std::isfinite(*settings.new_cut_multiplier)))
    throw InputError("exchange: new_cut_multiplier = " + std::to_string(*settings.new_cut_multiplier) +
                     ": expected a finite number > 0");
  if (settings.tail_max_iterations < 1)
    throw InputError("exchange: tail_max_iterations = " + std::to_string(settings.tail_max_iterations) +
                     ": expected >= 1");
  if (!(settings.tail_violation > 0.0 && std::isfinite(settings.tail_violation)))
    throw InputError("exchange: tail_violation = " + std::to_string(settings.tail_violation) +
                     ": expected a finite number > 0");
  if (settings.max_active_set_changes < 0)
    throw InputError("exchange: max_active_set_changes = " + std::to_string(settings.max_active_set_changes) +
                     ": expected >= 0");
  const bool qp_rows = settings.round_solver == RoundSolver::DualActiveSet && subproblem.providesLinearRows();
  nlp::DualActiveSetQp qp;
  if (settings.round_solver == RoundSolver::DualActiveSet) nlp::validateSettings(solver);
  ExchangeResult out;
  if (qp_rows) {
    Eigen::SparseMatrix<double> lower;
    Eigen::VectorXd c;
    double f0 = 0.0;
    subproblem.quadraticCost(lower, c, f0);
    qp.setCost(lower, c, f0);
  }
  if (x0.size() == 0 && !qp_rows)
    throw LogicError("exchange: an empty x0 needs a subproblem with linear rows solved by the dual active-set QP");
  out.x = x0.size() == 0 ? qp.unconstrainedMinimizer() : x0;
  out.cuts = CutSet(slotCounts(families));
  out.worst_margins.assign(families.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> worst;
  if (start.cuts && start.cuts->sameSlots(out.cuts)) {
    out.cuts = *start.cuts;  // a warm start keeps its rows, so that IPOPT can reuse its multipliers
  } else {
    std::vector<Cut> initial;
    for (std::size_t f = 0; f < families.size(); ++f) {
      if (!families[f]->seedsInitialCuts()) continue;  // rows only where a scan finds a violation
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
  const double cpu_start = threadCpuSeconds();
  CutSet solved_cuts;  // the rows of the previous round
  std::size_t total_slots = 0;
  for (std::size_t f = 0; f < families.size(); ++f) total_slots += out.cuts.slotCount(f);
  std::vector<std::size_t> in_qp(total_slots, 0), pool_slot, pool_position;
  // Inexact early rounds (settings.intermediate_tolerance): loose until a round leaves nothing violated.
  bool tight = !settings.intermediate_tolerance || settings.round_solver != RoundSolver::Ipopt;
  nlp::SolverSettings loose = solver;
  if (!tight) loose.tolerance = std::max(solver.tolerance, *settings.intermediate_tolerance);
  bool tail_round = false;  // this round's start violates the models by < settings.tail_violation
  for (int round = 0; round < settings.max_rounds; ++round) {
    // A round started with the budget spent (assembling and scanning cost CPU too) would get
    // IPOPT's floor of kMinRoundCpuTime, which a small round may finish within: stop here.
    if (round > 0 && threadCpuSeconds() - cpu_start >= solver.max_cpu_time) {
      out.solver.status = nlp::SolverStatus::TimeLimit;
      out.solver.message = "exchange: max_cpu_time (" + std::to_string(solver.max_cpu_time) +
                           " s of CPU time) spent after round " + std::to_string(round);
      break;
    }
    nlp::Problem* problem = nullptr;
    Eigen::Index rows = 0;
    const auto a = Clock::now();
    if (qp_rows) {
      appendNewRows(families, subproblem, out.cuts, in_qp, pool_slot, pool_position, qp);
      rows = qp.rowCount();
    } else {
      problem = &subproblem.assemble(out.cuts, out.x);
      rows = problem->numConstraints();
      if (rows < out.cuts.rows())
        throw LogicError("exchange: the subproblem has " + std::to_string(rows) + " rows for " +
                         std::to_string(out.cuts.rows()) + " cuts");
    }
    nlp::SolverResults res;
    if (settings.round_solver == RoundSolver::DualActiveSet) {
      nlp::QpSettings qp_settings;
      qp_settings.max_iterations = std::max(0, settings.max_active_set_changes - iterations);
      if (qp_rows) {
        // Rows are only appended to the QP: its optimum and active set start this round.
        res = qp.solve(qp_settings);
        toCutOrder(out.cuts, pool_slot, pool_position, res);
      } else {
        // Rows are only appended: the previous optimum and active set start this round.
        const Eigen::Index fixed_rows = rows - out.cuts.rows();
        qp.load(*problem, round == 0 ? std::vector<Eigen::Index>{} : out.cuts.rowMap(solved_cuts, fixed_rows));
        res = qp.solve(*problem, qp_settings);
      }
      if (progress) {
        nlp::IterationInfo info;
        info.iteration = iterations + res.iterations;
        info.objective = res.objective;
        info.inf_pr = res.max_constraint_violation;
        info.round = round + 1;
        info.constraints = static_cast<long>(rows);
        if (!progress(info) && nlp::isSolved(res.status)) {
          res.status = nlp::SolverStatus::UserStop;
          res.message = "exchange: stopped by the progress callback";
        }
      }
      if (nlp::isSolved(res.status) &&
          threadCpuSeconds() - cpu_start > solver.max_cpu_time) {
        res.status = nlp::SolverStatus::TimeLimit;
        res.message = "exchange: max_cpu_time reached after round " + std::to_string(round + 1);
      }
    } else {
      const bool by_tail = tail_round && settings.tail_mu && settings.warm_start && round > 0;
      nlp::SolverSettings round_settings = tight ? solver : loose;
      if (by_tail) round_settings.max_iterations = std::min(round_settings.max_iterations, iterations + settings.tail_max_iterations);
      res = solveRoundByIpopt(*problem, round_settings, iterations, threadCpuSeconds() - cpu_start, round, out,
                              solved_cuts, settings.warm_start, start, progress,
                              by_tail ? settings.tail_mu : std::optional<double>{}, settings.new_cut_multiplier);
      if (by_tail && res.status != nlp::SolverStatus::Solved) {
        // The monotone barrier did not converge within tail_max_iterations (a stalled small mu, e.g.
        // an active velocity limit): the round again from the same start by the caller's strategy.
        iterations += res.iterations;
        res = solveRoundByIpopt(*problem, tight ? solver : loose, iterations, threadCpuSeconds() - cpu_start, round,
                                out, solved_cuts, settings.warm_start, start, progress, std::optional<double>{},
                                settings.new_cut_multiplier);
      }
    }
    out.solve_time_s += secondsSince(a);
    solved_cuts = out.cuts;
    iterations += res.iterations;
    res.iterations = iterations;
    ++out.rounds;
    if (res.x.size() == out.x.size()) out.x = res.x;
    out.constraints = rows;
    out.solver = std::move(res);
    if (!nlp::isSolved(out.solver.status)) break;  // infeasible, limits, errors: reported as such
    const int added = addViolatedCuts(families, out.x, settings.rule, out.cuts, worst);
    out.worst_margins = worst;
    const bool violated = anyViolation(families, worst);
    if (!tight && (!violated || added == 0)) {
      // A loose round: solve it again to solver.tolerance (same rows, warm start) before deciding.
      tight = true;
      tail_round = !violated;  // same rows, only a tighter tolerance
      if (round + 1 == settings.max_rounds) {
        out.solver.status = nlp::SolverStatus::IterationLimit;
        out.solver.message = "exchange: " + std::to_string(settings.max_rounds) +
                             " rounds, the last one solved to the intermediate tolerance only";
      }
      continue;
    }
    if (!violated) break;  // no model violated
    double lowest = std::numeric_limits<double>::infinity();
    for (const double w : worst) lowest = std::min(lowest, w);
    tail_round = lowest > -settings.tail_violation;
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

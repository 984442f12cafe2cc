#pragma once
/// \file
/// A semi-infinite programming exchange (cutting-plane) driver (docs/forces.md, "Exchange"):
///
///   min f(x)  s.t.  g_s(x, t) >= 0 for every t of slot s's interval, for every slot of every family
///
/// is solved as a sequence of finite NLPs whose rows sit at fixed points (the cuts). After each
/// solve every family scans its models of g at the solution; where a margin is below
/// -tolerance, a cut joins the slot and the next NLP starts from the previous primal-dual point.
/// The loop stops when no model is violated (solved), when a solve is not solved (its status is
/// the result's), when no new cut can be placed (Error: violated at its own rows), or after
/// max_rounds (IterationLimit).
///
/// The driver knows nothing about what g is: a family gives the candidates where its margin may
/// be lowest (friction cones, joint limits, torque limits alike), the subproblem turns cuts into
/// the rows of an nlp::Problem, and nlp::solve (IPOPT) solves it.
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/progress.hpp"
#include "contacto/nlp/solver_results.hpp"
#include "contacto/nlp/solver_settings.hpp"
#include "contacto/sip/cut_set.hpp"

namespace contacto::sip {

/// One place where a slot's margin may be lowest at x.
struct Candidate {
  Cut cut;
  double margin = 0.0;    ///< g there, in the family's units (>= 0: satisfied)
  bool critical = true;   ///< an end or a critical point of the slot's model (false: a sample in between)
};

/// Which violated candidates become cuts.
enum class ExchangeRule {
  WorstPoint,          ///< continuous-min: each violated slot gains its lowest candidate
  EveryCriticalPoint,  ///< continuous-critical: every violated critical candidate (else the lowest)
};

/// A family of semi-infinite constraints g_s(x, t) >= 0, one per slot s (an interval and a
/// function). Implementations evaluate their own models; they are called outside any IPOPT
/// callback (once per round) and may allocate.
class SemiInfiniteFamily {
 public:
  /// Receives one slot's candidates (never empty).
  using CandidateVisitor = std::function<void(std::size_t slot, std::span<const Candidate> candidates)>;

  virtual ~SemiInfiniteFamily() = default;
  virtual std::string_view name() const = 0;
  virtual std::size_t slotCount() const = 0;
  /// Half-width h of the slot's interval (tau in [-h, h]).
  virtual double halfWidth(std::size_t slot) const = 0;
  /// A margin below -tolerance() is a violation (the family's units).
  virtual double tolerance() const = 0;
  /// The cut every slot starts with at x (one per slot, in slot order).
  virtual void initialCuts(const Eigen::VectorXd& x, std::vector<Cut>& cuts) const = 0;
  /// Whether the first round holds initialCuts()' rows. False: the family's slots start without
  /// rows and gain one only where a scan finds them violated (a family that is rarely active
  /// then costs no rows in the rounds where it holds anyway).
  virtual bool seedsInitialCuts() const { return true; }
  /// Calls visit once per slot, in slot order, with the candidates of its model at x: at least
  /// its lowest point; with EveryCriticalPoint also every end and critical point.
  virtual void scan(const Eigen::VectorXd& x, ExchangeRule rule, const CandidateVisitor& visit) const = 0;
};

/// The finite problem of one round.
class ExchangeSubproblem {
 public:
  virtual ~ExchangeSubproblem() = default;
  /// The finalized NLP whose first rows are one per cut of `cuts`, in CutSet order, followed by
  /// any fixed rows (the same number every round), with initial point x. It stays valid until
  /// the next call.
  virtual nlp::Problem& assemble(const CutSet& cuts, const Eigen::VectorXd& x) = 0;

  // Optional (RoundSolver::DualActiveSet): the rounds' QP given directly, so that each round
  // appends its new cuts' rows to one QP instead of assembling and reading a problem. A
  // subproblem that provides it has no fixed rows, its objective is quadratic and every row is
  // linear in x and depends on its own cut only, exactly as assemble() would build them.

  /// True when quadraticCost() and linearRow() are available.
  virtual bool providesLinearRows() const { return false; }
  /// The objective 1/2 x^T H x + c^T x + f0 of assemble()'s problem (`lower`: H's lower triangle).
  virtual void quadraticCost(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& c, double& f0) const;
  /// The row of `cut` in slot `slot` of family `family`: g(x) = offset + sum_e values[e] x[columns[e]]
  /// >= lower, its entries APPENDED to columns / values.
  virtual void linearRow(std::size_t family, std::size_t slot, const Cut& cut, std::vector<Eigen::Index>& columns,
                         std::vector<double>& values, double& offset, double& lower) const;
};

/// What solves a round.
enum class RoundSolver {
  Ipopt,          ///< nlp::solve, warm-started from the previous primal-dual point
  DualActiveSet,  ///< nlp::DualActiveSetQp: every round must be a strictly convex QP with
                  ///< inequality rows and free variables; each round continues from the previous
                  ///< round's optimum and active set (the Hessian is factored once)
};

struct ExchangeSettings {
  ExchangeRule rule = ExchangeRule::WorstPoint;
  RoundSolver round_solver = RoundSolver::Ipopt;
  /// DualActiveSet: at most this many active-set changes over all rounds (then IterationLimit);
  /// solver.max_iterations counts IPOPT iterations and does not apply to these rounds.
  int max_active_set_changes = 100000;
  int max_rounds = 40;      ///< at most this many solves (then IterationLimit)
  bool warm_start = true;   ///< rounds after the first start from the previous primal-dual point
  /// IPOPT tol of the rounds whose rows may still change (RoundSolver::Ipopt; empty: solver.tolerance
  /// for every round). A round solved to this looser optimality tolerance (feasibility keeps
  /// constr_viol_tol) that leaves no model violated is solved again to solver.tolerance from its
  /// primal-dual point with the same rows, and every later round is solved tightly: the result is
  /// always a solver.tolerance solve whose scan found no violation. Rows placed from an inexact
  /// round are still valid cuts; it only saves the linearly converging tail of the early rounds.
  std::optional<double> intermediate_tolerance;
  /// Tail rounds by monotone barrier (RoundSolver::Ipopt, warm_start; empty: every round keeps
  /// solver.mu_strategy). A warm-started round whose start violates the models by less than
  /// tail_violation (the scan's lowest margin > -tail_violation), and the tight re-solve of a loose
  /// round that left nothing violated, are solved with mu_strategy monotone from mu_init =
  /// *tail_mu: their start is already near the optimum, and the adaptive strategy re-centred it
  /// (raising mu) before converging. Rounds with larger violations keep the caller's strategy.
  std::optional<double> tail_mu;
  double tail_violation = 1e-3;  ///< the start's largest model violation for a tail round (> 0)
  /// A tail round not Solved within this many iterations is solved again from the same start by
  /// solver.mu_strategy (its iterations count too).
  int tail_max_iterations = 40;
  /// The multiplier magnitude a new cut's row starts with in a warm-started round (RoundSolver::Ipopt,
  /// warm_start; empty: 0, which IPOPT raises to its warm_start_mult_bound_push): the largest of this
  /// and the multipliers of the rows its slot already holds (CutSet::carryMultipliers). A new row is
  /// violated at the start; with a multiplier at the bound push, its slack (pushed to just inside
  /// its bound) is the cheapest way for the Newton step to absorb the violation, so the step is cut
  /// to ~push / violation by the fraction-to-boundary rule and the round crawls. A multiplier that
  /// stiffens the slack lets the step move x instead (measured in docs/benchmarks.md).
  std::optional<double> new_cut_multiplier;
};

/// Optional start of the loop (a previous exchange result of the same problem).
struct ExchangeStart {
  const CutSet* cuts = nullptr;                ///< used if it has the families' slots
  const nlp::SolverResults* solver = nullptr;  ///< round 0's warm start if its sizes match and solver.warm_start
};

struct ExchangeResult {
  /// The last solve's results, with iterations summed over all rounds and the status adjusted
  /// (IterationLimit after max_rounds, Error when violated at its own rows).
  nlp::SolverResults solver;
  CutSet cuts;               ///< the rows of the last round
  Eigen::VectorXd x;         ///< the final point (x0 if no solve returned one)
  int rounds = 0;            ///< solves
  Eigen::Index constraints = 0;  ///< rows of the last NLP
  /// Lowest margin of each family at x (NaN when not scanned: the last solve failed).
  std::vector<double> worst_margins;
  double solve_time_s = 0.0;  ///< wall time of all solves
};

/// Runs the exchange from x0 (families: the order of their rows). solver.max_iterations and
/// solver.max_cpu_time bound all rounds together; the time is the CPU time of the calling thread
/// (threadCpuSeconds, core/cpu_time.hpp) since the call, not wall time: each IPOPT round gets the
/// remainder as its max_cpu_time, and a round is not started once it is spent (TimeLimit). progress sees every IPOPT iteration with
/// `iteration` counted over all rounds, `round` (1-based) and `constraints` set. With
/// RoundSolver::DualActiveSet an iteration is one active-set change (settings.max_active_set_changes
/// bounds them), progress is called once per round, solver.max_cpu_time is checked between
/// rounds, and no other IPOPT setting applies (they are validated all the same). With a subproblem
/// that providesLinearRows(), those rounds never call assemble(): each appends its new rows to one
/// QP (H factored once), and an empty x0 means the QP's unconstrained minimizer.
ExchangeResult solveByExchange(std::span<const SemiInfiniteFamily* const> families, ExchangeSubproblem& subproblem,
                               const Eigen::VectorXd& x0, const ExchangeSettings& settings,
                               const nlp::SolverSettings& solver, const nlp::ProgressCallback& progress = {},
                               const ExchangeStart& start = {});

}  // namespace contacto::sip

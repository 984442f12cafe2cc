#pragma once
/// \file
/// One force problem solved with every constraint formulation (paper Sec. IV and its baselines),
/// each solution checked densely with the exact functions (no Taylor series): the evidence for
/// "continuous holds at every instant, sampled does not, the hull is conservative".
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "contacto/core/output_folder.hpp"
#include "contacto/forces/force_evaluation.hpp"

namespace contacto::study {

/// A formulation with its parameters, as one column of a comparison.
struct FormulationCase {
  std::string label;  ///< e.g. "sampled-x4"
  ConstraintFormulation formulation = ConstraintFormulation::ContinuousMin;
  int samples_per_interval = 1;  ///< Sampled only
};

/// continuous-min, continuous-critical, sampled-x1 (one sample per interval: as many constraints
/// as continuous-min), sampled-x4 (four times as many), hull.
std::vector<FormulationCase> standardCases();

/// Dense check times: uniform at `rate` Hz on [t0, t1], both ends included.
std::vector<double> denseTimes(double t0, double t1, double rate);

/// A solution is called truly feasible when the dense check finds every cone margin and normal
/// force >= -kFeasibilityTolerance (N) (IPOPT's own constraint tolerance is 1e-8 on the Taylor
/// models; 1e-6 N leaves room for the truncation error the paper quotes).
inline constexpr double kFeasibilityTolerance = 1e-6;

/// Outcome of one formulation on one problem.
struct CaseOutcome {
  FormulationCase formulation;
  SolverStatus status = SolverStatus::Error;
  std::string message;
  int iterations = 0;
  double setup_time_s = 0.0, solve_time_s = 0.0;  ///< wall time
  double objective = 0.0;                          ///< integral of |f|^2 (+ regularization)
  int variables = 0, constraints = 0, intervals = 0;
  int exchange_rounds = 1;  ///< IPOPT solves (the continuous formulations' exchange strategy runs several)
  DenseCheck dense;  ///< at denseTimes(rate) plus the intervals' critical points
  /// Sampled: max(0, -min(cone margin, normal force)) over the dense check, i.e. the worst
  /// violation between the samples (the samples themselves are constrained). NaN otherwise.
  double violation_between_samples = 0.0;
  bool solved() const;
  /// solved() and the dense minima >= -kFeasibilityTolerance.
  bool denselyFeasible() const;
};

/// input with the formulation of `c` (copy).
ForceOptimizationInput withFormulation(const ForceOptimizationInput& input, const FormulationCase& c);

/// Bounds on every solve of a study, so that a study's run time is bounded: a solve that reaches
/// one ends "not solved" with the status saying which (iteration_limit, time_limit). The studies
/// make hundreds of solves, many at infeasible parameters where IPOPT may wander for thousands of
/// iterations before it declares local infeasibility; a bounded "not solved" is the honest outcome.
struct SolveLimits {
  int max_iterations = 0;       ///< IPOPT max_iter; 0 keeps the scenario's solver.max_iterations
  double cpu_time_s = 0.0;      ///< IPOPT max_cpu_time [s]; 0 keeps the scenario's
  /// Wall-clock limit [s], checked after every IPOPT iteration (the machine is shared, so CPU
  /// and wall time differ); reaching it reports time_limit. 0: none.
  double wall_time_s = 0.0;
  /// SolverSettings::mumps_mem_percent of every solve (empty: the scenario's).
  std::optional<int> mumps_mem_percent;
  /// Extra IPOPT options (name -> value), applied on top of the scenario's solver settings.
  std::map<std::string, std::string> ipopt_options;
};

/// input with the limits applied to its solver settings (copy). InputError on negative limits.
ForceOptimizationInput withLimits(const ForceOptimizationInput& input, const SolveLimits& limits);

/// Solve `input` with `c` and check densely at `rate` Hz (plus critical points). No solution
/// (IPOPT failed) still gets a dense check of the point IPOPT returned.
CaseOutcome runCase(const ForceOptimizationInput& input, const FormulationCase& c, double rate = 1000.0);
/// Same within `limits`.
CaseOutcome runCase(const ForceOptimizationInput& input, const FormulationCase& c, double rate,
                    const SolveLimits& limits);

/// One scenario, every case.
struct Comparison {
  std::string scenario;
  double mu = 0.0;  ///< friction coefficient of the root surface
  int contact_points = 0;
  std::string strategy = "exchange";  ///< continuous formulations' strategy (ForceProblemSettings::strategy)
  double constraint_margin = 0.0;     ///< safety margin delta [N] asked of every formulation
  std::vector<CaseOutcome> rows;
};

Comparison compareFormulations(const ForceOptimizationInput& input, const std::string& scenario,
                               const std::vector<FormulationCase>& cases, double rate = 1000.0,
                               const SolveLimits& limits = {});

/// Table as Markdown / CSV / JSON text.
std::string comparisonMarkdown(const Comparison& comparison);
std::string comparisonCsv(const Comparison& comparison);
std::string comparisonJson(const Comparison& comparison);

/// Writes the output folder dir with compare.md, compare.csv and compare.json (writeDirectoryAtomically:
/// dir must be new, empty or a previous contacto output).
void writeComparison(const Comparison& comparison, const std::filesystem::path& dir,
                     const OutputFolderRules& rules = {});

}  // namespace contacto::study

namespace contacto::study {

/// The standard cases whose labels are listed (comma-separated, e.g. "continuous-min,hull"); an
/// empty list means all of them. InputError naming `field` and the accepted labels otherwise.
std::vector<FormulationCase> selectCases(const std::string& labels, const std::string& field = "--formulations");

}  // namespace contacto::study

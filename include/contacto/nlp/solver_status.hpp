#pragma once
// Outcome of an NLP solve: a status enum, never a bool.
#include <optional>
#include <string_view>

namespace contacto::nlp {

enum class SolverStatus {
  Solved,                   ///< converged to the requested tolerance
  SolvedToAcceptableLevel,  ///< converged to the acceptable tolerance (IPOPT's acceptable_* options)
  Infeasible,               ///< locally infeasible (IPOPT converged to a point of minimal infeasibility)
  IterationLimit,           ///< max_iter reached
  TimeLimit,                ///< max_cpu_time reached
  Diverging,                ///< iterates diverge (unbounded problem?)
  RestorationFailed,        ///< restoration phase failed
  InvalidNumber,            ///< NaN/Inf in a function or derivative
  UserStop,                 ///< the progress callback asked to stop
  Error                     ///< anything else (step computation, search direction too small, internal)
};

/// Stable lower-case name, e.g. "solved", "iteration_limit" (used in reports).
std::string_view toString(SolverStatus status);

/// Inverse of toString (report files); nullopt for any other name.
std::optional<SolverStatus> parseStatus(std::string_view name);
/// True only for Solved and SolvedToAcceptableLevel.
bool isSolved(SolverStatus status);

}  // namespace contacto::nlp

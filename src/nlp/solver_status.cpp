#include "contacto/nlp/solver_status.hpp"

namespace contacto::nlp {

std::string_view toString(SolverStatus status) {
  switch (status) {
    case SolverStatus::Solved: return "solved";
    case SolverStatus::SolvedToAcceptableLevel: return "solved_to_acceptable_level";
    case SolverStatus::Infeasible: return "infeasible";
    case SolverStatus::IterationLimit: return "iteration_limit";
    case SolverStatus::TimeLimit: return "time_limit";
    case SolverStatus::Diverging: return "diverging";
    case SolverStatus::RestorationFailed: return "restoration_failed";
    case SolverStatus::InvalidNumber: return "invalid_number";
    case SolverStatus::UserStop: return "user_stop";
    case SolverStatus::Error: return "error";
  }
  return "error";
}

std::optional<SolverStatus> parseStatus(std::string_view name) {
  for (const auto s : {SolverStatus::Solved, SolverStatus::SolvedToAcceptableLevel, SolverStatus::Infeasible,
                       SolverStatus::IterationLimit, SolverStatus::TimeLimit, SolverStatus::Diverging,
                       SolverStatus::RestorationFailed, SolverStatus::InvalidNumber, SolverStatus::UserStop,
                       SolverStatus::Error})
    if (toString(s) == name) return s;
  return std::nullopt;
}

bool isSolved(SolverStatus status) {
  return status == SolverStatus::Solved || status == SolverStatus::SolvedToAcceptableLevel;
}

}  // namespace contacto::nlp

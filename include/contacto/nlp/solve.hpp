#pragma once
// Solve a Problem with IPOPT.
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/progress.hpp"
#include "contacto/nlp/solver_results.hpp"
#include "contacto/nlp/solver_settings.hpp"

namespace contacto::nlp {

/// Solve `problem` (finalized if needed) with IPOPT.
///  - warm_start: previous results of a problem of the same sizes. With settings.warm_start the
///    whole primal-dual point (x, z_lower, z_upper, lambda) initializes IPOPT
///    (warm_start_init_point); without it only x is used as the initial point.
///    settings.warm_start without warm_start results throws InputError (a settings field); warm-start
///    results of the wrong sizes throw LogicError.
///  - progress: called once per IPOPT iteration (including iteration 0); returning false stops.
/// Throws InputError for invalid settings / options (naming the field) and when the exact Hessian
/// is requested but a component provides none; an exception thrown by a component during the solve
/// is rethrown. Every other outcome is a status in the results (never solved unless IPOPT says so).
SolverResults solve(Problem& problem, const SolverSettings& settings, const SolverResults* warm_start = nullptr,
                    const ProgressCallback& progress = {});

}  // namespace contacto::nlp

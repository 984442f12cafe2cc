#pragma once
// Options shared by the study sub-commands (compare, frontier, scaling): the bounds on every solve
// (study::SolveLimits) and the per-solve progress line on stderr.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "contacto/core/error.hpp"
#include "contacto/study/formulation_comparison.hpp"

namespace contacto::cli {

struct StudyLimitOptions {
  int max_iterations = 0;
  double time_limit = 0.0;
  std::vector<std::string> ipopt;
  /// IPOPT mumps_mem_percent of every study solve. MUMPS's default extra workspace (1000 %) costs
  /// a fresh, page-faulted and zeroed allocation per factorization: about half the solve time of
  /// these problems on this machine. 10 % gives the same iterates (IPOPT enlarges it if MUMPS
  /// asks) in half the time. An --ipopt mumps_mem_percent=N overrides it.
  int mumps_mem_percent = 10;

  /// --max-iterations, --time-limit (CPU and wall clock), --ipopt NAME=VALUE (repeatable).
  void add(CLI::App& sub, int default_iterations, double default_time) {
    max_iterations = default_iterations;
    time_limit = default_time;
    sub.add_option("--max-iterations", max_iterations,
                   "IPOPT iteration cap of every solve (0: the scenario's solver.max_iterations)")
        ->capture_default_str();
    sub.add_option("--time-limit", time_limit,
                   "CPU and wall-clock limit of every solve [s] (0: the scenario's); reaching it is time_limit")
        ->capture_default_str();
    sub.add_option("--ipopt", ipopt, "Extra IPOPT option NAME=VALUE for every solve (repeatable; mumps_mem_percent=10 is preset)");
  }

  study::SolveLimits limits() const {
    study::SolveLimits l;
    if (max_iterations < 0) throw InputError("--max-iterations: expected >= 0, got " + std::to_string(max_iterations));
    if (!(time_limit >= 0.0)) throw InputError("--time-limit: expected >= 0 s, got " + std::to_string(time_limit));
    l.max_iterations = max_iterations;
    l.cpu_time_s = time_limit;
    l.wall_time_s = time_limit;
    l.mumps_mem_percent = mumps_mem_percent;
    for (const std::string& kv : ipopt) {
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
        throw InputError("--ipopt: expected NAME=VALUE, got '" + kv + "'");
      l.ipopt_options[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    return l;
  }
};

/// "<prefix>: <what>: <status>, <iterations> it, <time> s" on stderr.
inline void reportSolve(const char* command, const std::string& what, const study::CaseOutcome& o) {
  std::fprintf(stderr, "contacto %s: %s: %s, %d it, %.2f s (dense min margin %.3g N)\n", command, what.c_str(),
               std::string(nlp::toString(o.status)).c_str(), o.iterations, o.setup_time_s + o.solve_time_s,
               o.dense.min_cone_margin);
}

}  // namespace contacto::cli

#pragma once
// The per-instant friction check as printed by `contacto diagnose` and after an unsuccessful
// `contacto solve` (docs/diagnosis.md).
#include <cmath>
#include <cstdio>
#include <string>

#include "contacto/forces/friction_diagnosis.hpp"

namespace contacto::cli {

inline void printDiagnosis(const FrictionDiagnosis& d) {
  int refined = 0;
  for (const InstantDiagnosis& i : d.instants) refined += i.refined;
  std::printf("diagnosis     %zu instants (%d refined maxima) in %.3f s: per-instant friction mu*(t) %s mu = %.4g\n",
              d.instants.size(), refined, d.time_s, d.per_instant_feasible ? "<=" : "exceeds", d.scenario_mu);
  if (std::isfinite(d.max_instant_mu))
    std::printf("              max mu*(t) = %.6g at t = %.4f s\n", d.max_instant_mu, d.t_max_instant_mu);
  else
    std::printf("              no contact forces at all at t = %.4f s (outside the unilateral cone)\n", d.t_max_instant_mu);
  if (!d.worst_instants.empty()) {
    std::printf("              infeasible at %d instants; worst: ", d.infeasible_instants);
    for (std::size_t i = 0; i < d.worst_instants.size(); ++i) std::printf("%s%.4f s", i ? ", " : "", d.worst_instants[i]);
    std::printf("\n");
  }
  if (d.not_converged_instants > 0)
    std::printf("              warning: %d instants did not converge to the tolerance (bounds still valid)\n",
                d.not_converged_instants);
  std::printf("advice        %s\n", d.advice.c_str());
}

}  // namespace contacto::cli

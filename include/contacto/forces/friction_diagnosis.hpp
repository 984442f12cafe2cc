#pragma once
// Why is a force problem infeasible? (issue 10 §4, docs/diagnosis.md). The per-instant check:
// at every given time and at the local maxima of mu*(t) inside every constraint interval, the
// smallest friction coefficient mu*(t) for which contact forces at the contacts' points balance
// the motion's d_f(t) in the exact cones (contact/instant_friction.hpp). A continuous solution of
// the force problem is such a distribution at every instant, so it can never need less friction
// than max_t mu*(t): if mu*(t) > mu somewhere, the MOTION is infeasible there; if not, the force
// parametrization (f~'s splines) is what failed.
//
// Lives in the forces layer: it needs the problem's motion, d_f, the contact set and the same
// constraint intervals as the optimization (the interval ends and critical points); the per-instant
// solver itself is a contact-layer concept (it knows points, normals and a wrench only).
#include <string>
#include <vector>

#include "contacto/contact/instant_friction.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/forces/force_optimization.hpp"

namespace contacto {

struct FrictionDiagnosisSettings {
  InstantFrictionSettings instant;
  int worst_instants = 5;           ///< how many times to list in worst_instants
  double time_tolerance = 1e-6;     ///< [s] golden-section refinement of interior maxima
};

/// One evaluated instant.
struct InstantDiagnosis {
  double t = 0.0;
  double mu = 0.0;     ///< mu*(t) (certified upper bound; +inf: no forces at all)
  double lower = 0.0;  ///< certified lower bound
  InstantFrictionStatus status = InstantFrictionStatus::Bounded;
  bool refined = false;  ///< a refined local maximum (not one of the given times)
};

struct FrictionDiagnosis {
  std::vector<InstantDiagnosis> instants;  ///< time order
  /// The friction coefficient the check compares with: the largest surface mu; with per-surface
  /// coefficients every cone is |f_t| <= mu* (mu_s / mu) f_n (same proportions as the scenario).
  double scenario_mu = 0.0;
  bool per_instant_feasible = true;        ///< mu*(t) <= scenario_mu at every instant
  double max_instant_mu = 0.0;             ///< max_t mu*(t): the friction the motion needs at least
  double t_max_instant_mu = 0.0;
  bool forces_exist = true;                ///< false: some instant is outside the unilateral cone
  std::vector<double> worst_instants;      ///< up to N infeasible times (worst first), one per run
  double first_infeasible_t = 0.0;         ///< valid when !per_instant_feasible
  int infeasible_instants = 0;
  int not_converged_instants = 0;          ///< instants whose bounds stayed apart (should be 0)
  int suggested_control_points = 0;        ///< f~ control points giving f~ the motion's knot count
  std::string advice;                      ///< one or two sentences with the figures
  double time_s = 0.0;                     ///< CPU-independent wall time of the sweep
  long linear_programs = 0;                ///< LPs of the per-instant solver, all instants
  long simplex_pivots = 0;                 ///< their simplex pivots
};

/// The per-instant check on `times` (increasing, inside the motion) plus the refined interior
/// maxima of every constraint interval of `input` (its settings' intervals).
FrictionDiagnosis diagnoseFriction(const ForceOptimizationInput& input, const std::vector<double>& times,
                                   const FrictionDiagnosisSettings& settings = {});

/// The advice sentence for a diagnosis after a solve that ended with `status` (solved: the figures only).
std::string diagnosisAdvice(const FrictionDiagnosis& diagnosis, const ForceOptimizationInput& input, bool solved);

}  // namespace contacto

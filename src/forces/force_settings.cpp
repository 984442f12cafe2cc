#include "contacto/forces/force_settings.hpp"

#include <cmath>

#include "contacto/core/error.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

std::string toString(ConstraintFormulation formulation) {
  switch (formulation) {
    case ConstraintFormulation::ContinuousMin: return "continuous-min";
    case ConstraintFormulation::ContinuousCritical: return "continuous-critical";
    case ConstraintFormulation::Sampled: return "sampled";
    case ConstraintFormulation::Hull: return "hull";
  }
  return "unknown";
}

ConstraintFormulation parseFormulation(const std::string& name) {
  for (const auto f : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical,
                       ConstraintFormulation::Sampled, ConstraintFormulation::Hull})
    if (toString(f) == name) return f;
  throw InputError("constraint formulation '" + name +
                   "': expected one of continuous-min, continuous-critical, sampled, hull");
}

std::string toString(FrictionModel model) {
  return model == FrictionModel::ExactCone ? "exact-cone" : "pyramid";
}

FrictionModel parseFrictionModel(const std::string& name) {
  if (name == "exact-cone") return FrictionModel::ExactCone;
  if (name == "pyramid") return FrictionModel::Pyramid;
  throw InputError("friction model '" + name + "': expected one of exact-cone, pyramid");
}

void validate(const ForceProblemSettings& s) {
  if (s.force_degree < 1 || s.force_degree > BSpline::kMaxDegree)
    throw InputError("settings.force_degree = " + std::to_string(s.force_degree) + ": expected 1.." +
                     std::to_string(BSpline::kMaxDegree));
  if (s.force_control_points < s.force_degree + 1)
    throw InputError("settings.force_control_points = " + std::to_string(s.force_control_points) +
                     ": expected >= force_degree + 1 = " + std::to_string(s.force_degree + 1));
  if (!(s.max_interval_length > 0.0) || !std::isfinite(s.max_interval_length))
    throw InputError("settings.max_interval_length = " + std::to_string(s.max_interval_length) +
                     ": expected a finite value > 0 [s]");
  if (s.taylor_order < 3 || s.taylor_order > 7)
    throw InputError("settings.taylor_order = " + std::to_string(s.taylor_order) + ": expected 3..7");
  if (s.formulation == ConstraintFormulation::Sampled && (s.samples_per_interval < 1 || s.samples_per_interval > 1000))
    throw InputError("settings.samples_per_interval = " + std::to_string(s.samples_per_interval) +
                     ": expected 1..1000");
  if (!(s.regularization >= 0.0) || !std::isfinite(s.regularization))
    throw InputError("settings.regularization = " + std::to_string(s.regularization) +
                     ": expected a finite value >= 0");
}

}  // namespace contacto

#include "contacto/forces/force_setup.hpp"

#include <string>

#include "contacto/core/error.hpp"

namespace contacto {
namespace {

// The expansion this input can use: the candidate when it serves the input (the input's own
// settings still validated here), else a new one (which validates the whole input).
std::shared_ptr<const ForceExpansion> expansionFor(const ForceOptimizationInput& input,
                                                   std::shared_ptr<const ForceExpansion> candidate) {
  if (candidate && input.model && candidate->serves(input)) {
    validate(input.settings);
    return candidate;
  }
  return std::make_shared<const ForceExpansion>(input);
}

}  // namespace

ForceProblemSetup::ForceProblemSetup(const ForceOptimizationInput& input) : ForceProblemSetup(input, input.expansion) {}

ForceProblemSetup::ForceProblemSetup(const ForceOptimizationInput& input, std::shared_ptr<const ForceExpansion> expansion)
    : input_(input), expansion_(expansionFor(input, std::move(expansion))) {
  const ContactSet& contacts = input_.contacts;
  for (const Eigen::Index s : contacts.order())
    for (Eigen::Index i = 0; i < contacts.surface(s).pointCount(); ++i) mu_.push_back(contacts.surface(s).mu);
  slots_ = FrictionSlots(static_cast<int>(intervals().size()), pointCount(), frictionFunctions(input_.settings.friction));
}

double ForceProblemSetup::functionScale(FrictionFunction fn) const {
  return isQuadratic(fn) ? referenceForce() * referenceForce() : referenceForce();
}

void ForceProblemSetup::constraintForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                                    Eigen::Ref<const Eigen::VectorXd> x,
                                                    Eigen::Ref<Eigen::MatrixXd> u) const {
  localForceCoefficients(iv, point_model, x, u);
  u(2, 0) -= input_.settings.constraint_margin / mu(point_model.point);
}

void ForceProblemSetup::functionCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                             FrictionFunction fn, Eigen::Ref<const Eigen::VectorXd> x, double* c) const {
  const int n = order() + 1;
  Eigen::Matrix<double, 3, kMaxTaylorOrder + 1> u;
  constraintForceCoefficients(iv, point_model, x, u.leftCols(n));
  frictionCoefficients(fn, mu(point_model.point), u.leftCols(n), std::span<double>(c, static_cast<std::size_t>(n)));
}

}  // namespace contacto

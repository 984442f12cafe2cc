#include "contacto/forces/force_nlp.hpp"

#include <limits>

namespace contacto {

ForceNlp::ForceNlp(const ForceOptimizationInput& input) : ForceNlp(std::make_shared<const ForceProblemSetup>(input)) {}

ForceNlp::ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, const Eigen::VectorXd* x0)
    : ForceNlp(setup, std::make_unique<FrictionConstraints>(*setup), x0) {}

ForceNlp::ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, const sip::CutSet& cuts, const Eigen::VectorXd* x0)
    : ForceNlp(setup, std::make_unique<FrictionConstraints>(*setup, cuts), x0) {}

ForceNlp::ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, std::unique_ptr<FrictionConstraints> constraints,
                   const Eigen::VectorXd* x0)
    : setup_(std::move(setup)) {
  const ForceProblemSetup& s = *setup_;
  x0_ = x0 ? *x0 : s.unconstrainedMinimizer();
  const Eigen::Index n = s.numVariables();
  const double inf = std::numeric_limits<double>::infinity();
  problem_.addVariableSet(
      nlp::VariableSet(kForceVariables, Eigen::VectorXd::Constant(n, -inf), Eigen::VectorXd::Constant(n, inf), x0_));
  constraints_ = constraints.get();
  problem_.addConstraintSet(std::move(constraints));
  auto cost = std::make_unique<ForceCost>(s, objectiveScale(s));
  cost_ = cost.get();
  problem_.addCostTerm(std::move(cost));
  problem_.finalize();
}

double ForceNlp::objectiveScale(const ForceProblemSetup& setup) {
  // The cost of carrying the average load W over the motion: an O(1) objective for IPOPT.
  const double duration = setup.input().motion.t1() - setup.input().motion.t0();
  return setup.referenceForce() * setup.referenceForce() * duration * setup.pointCount();
}

}  // namespace contacto

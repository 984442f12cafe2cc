#pragma once
/// \file
/// Problem assembly: the NLP of the force problem from its components, one variable set
/// (kForceVariables: the f~ control points, x[c D + d] = component d of control point c, unbounded,
/// initial value the unconstrained minimizer of the cost), the friction constraints and the cost.
/// Each component finds its columns through the variable layout, so the same components serve in
/// a larger problem (docs/architecture.md, "Adding a variable set or a constraint set").
#include <memory>

#include "contacto/forces/force_cost.hpp"
#include "contacto/forces/force_setup.hpp"
#include "contacto/forces/friction_constraints.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/sip/cut_set.hpp"

namespace contacto {

class ForceNlp {
 public:
  /// Builds the setup (InputError on bad input) and the finalized problem with the direct rows.
  explicit ForceNlp(const ForceOptimizationInput& input);
  /// The finalized problem on an existing setup with the direct rows of its formulation; x0: the
  /// initial point (default: the unconstrained minimizer of the cost).
  explicit ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, const Eigen::VectorXd* x0 = nullptr);
  /// The same with the exchange rows: one per cut of family 0 of `cuts` (FrictionConstraints).
  ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, const sip::CutSet& cuts, const Eigen::VectorXd* x0 = nullptr);

  const ForceProblemSetup& setup() const { return *setup_; }
  nlp::Problem& problem() { return problem_; }
  FrictionConstraints& constraints() { return *constraints_; }
  ForceCost& cost() { return *cost_; }
  /// The initial point.
  const Eigen::VectorXd& initialPoint() const { return x0_; }
  /// Objective scale W^2 T k: IPOPT's objective times this is the force integral [N^2 s].
  static double objectiveScale(const ForceProblemSetup& setup);

 private:
  ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, std::unique_ptr<FrictionConstraints> constraints,
           const Eigen::VectorXd* x0);
  std::shared_ptr<const ForceProblemSetup> setup_;
  nlp::Problem problem_;
  FrictionConstraints* constraints_ = nullptr;
  ForceCost* cost_ = nullptr;
  Eigen::VectorXd x0_;
};

}  // namespace contacto

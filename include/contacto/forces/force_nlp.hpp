#pragma once
/// \file
/// The assembled NLP of the force problem: one variable set (the f~ control points, x[c D + d] =
/// component d of control point c, unbounded, initial value the unconstrained minimizer of the
/// cost), the friction constraints and the cost.
#include <memory>
#include <vector>

#include "contacto/forces/force_cost.hpp"
#include "contacto/forces/force_setup.hpp"
#include "contacto/forces/friction_constraints.hpp"
#include "contacto/nlp/problem.hpp"

namespace contacto {

class ForceNlp {
 public:
  /// Builds the setup (InputError on bad input) and the finalized problem.
  explicit ForceNlp(const ForceOptimizationInput& input);
  /// The finalized problem on an existing setup; weights and cone_faces as FrictionConstraints
  /// takes them (the exchange strategy's rows; empty: the setup's formulation); x0: the initial
  /// point (default: the unconstrained minimizer of the cost).
  explicit ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, std::vector<RowWeights> weights = {},
                    std::vector<std::vector<double>> cone_faces = {}, const Eigen::VectorXd* x0 = nullptr);

  const ForceProblemSetup& setup() const { return *setup_; }
  nlp::Problem& problem() { return problem_; }
  FrictionConstraints& constraints() { return *constraints_; }
  ForceCost& cost() { return *cost_; }
  /// The initial point (unconstrained minimizer of the cost).
  const Eigen::VectorXd& initialPoint() const { return x0_; }

 private:
  std::shared_ptr<const ForceProblemSetup> setup_;
  nlp::Problem problem_;
  FrictionConstraints* constraints_ = nullptr;
  ForceCost* cost_ = nullptr;
  Eigen::VectorXd x0_;
};

}  // namespace contacto

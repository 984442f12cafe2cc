#include "contacto/trajectory/initial_guess.hpp"

#include <algorithm>

#include "contacto/core/error.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto {

Eigen::MatrixXd referenceControlPoints(const TrajectorySetup& s) {
  if (!s.settings.tracking.reference)
    throw InputError("trajectory: the initial guess 'reference' needs a reference motion");
  const BSpline& ref = *s.settings.tracking.reference;
  const int n = s.joint_control_points, p = s.settings.joint_degree;
  Eigen::MatrixXd P(s.nq, n);
  for (int i = 0; i < n; ++i) {
    double g = 0.0;
    for (int j = 1; j <= p; ++j) g += s.knots_q[static_cast<std::size_t>(i + j)];
    P.col(i) = ref.evaluate(std::clamp(g / p, 0.0, 1.0));
  }
  for (int i = 0; i < TrajectorySetup::kFixedFront; ++i) P.col(i) = s.q0;  // fixed: start at rest from q0
  for (int i = n - 3; i < n - 1; ++i) P.col(i) = P.col(n - 1);          // rest at the end
  return P;
}

}  // namespace contacto

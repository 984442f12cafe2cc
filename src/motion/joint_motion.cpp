#include "contacto/motion/joint_motion.hpp"

#include <algorithm>
#include <cmath>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"

namespace contacto {

BSpline fitJointSpline(const std::vector<double>& times, const Eigen::MatrixXd& samples,
                       const JointSplineOptions& options) {
  if (times.size() < 2 || static_cast<Eigen::Index>(times.size()) != samples.cols())
    throw InputError("fitJointSpline: need >= 2 sample times matching the " + std::to_string(samples.cols()) +
                     " sample columns, got " + std::to_string(times.size()));
  const double t0 = times.front(), t1 = times.back();
  if (!(t1 > t0)) throw InputError("fitJointSpline: sample times must span a positive duration");
  int ncp = options.control_points;
  if (ncp == 0) {
    if (!(options.span_duration > 0.0)) throw InputError("fitJointSpline: span_duration must be > 0");
    const int spans = std::max(1, static_cast<int>(std::lround((t1 - t0) / options.span_duration)));
    ncp = spans + options.degree;
  }
  if (ncp < options.degree + 1)
    throw InputError("fitJointSpline: " + std::to_string(ncp) + " control points, degree " +
                     std::to_string(options.degree) + " needs at least " + std::to_string(options.degree + 1));
  if (static_cast<int>(times.size()) < ncp)
    throw InputError("fitJointSpline: " + std::to_string(times.size()) + " samples cannot determine " +
                     std::to_string(ncp) + " control points (need at least as many samples)");
  auto knots = BSpline::clampedUniformKnots(options.degree, ncp, t0, t1);
  return BSpline::fit(options.degree, std::move(knots), times, samples, options.smoothing);
}

Eigen::Isometry3d linkPoseFromUrdfRoot(const Model& model, const std::string& link, const Eigen::VectorXd& q,
                                       const Eigen::Isometry3d& urdf_root_pose) {
  const FixedRoot base(model, model.urdfRootLink(), urdf_root_pose);
  Data<double> data(model);
  forwardKinematics(model, base, data, q);
  return toIsometry(framePose(model, data, model.linkIndex(link)));
}

}  // namespace contacto

#include "contacto/motion/whole_body_ik.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"

namespace contacto {

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  // Eigen's AngleAxis handles the near-pi case through the symmetric part of R.
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

void centerOfMassJacobian(const Model& model, const FixedRoot& root, const Data<double>& data,
                          Eigen::Ref<Eigen::MatrixXd> J) {
  CenterOfMassJacobianWorkspace work;
  centerOfMassJacobian(model, root, data, J, work);
}

void centerOfMassJacobian(const Model& model, const FixedRoot& root, const Data<double>& data,
                          Eigen::Ref<Eigen::MatrixXd> J, CenterOfMassJacobianWorkspace& work) {
  if (J.rows() != 3 || J.cols() != model.nq())
    throw NumericError("centerOfMassJacobian: expected a 3 x nq = 3 x " + std::to_string(model.nq()) + " matrix");
  const auto& bodies = model.bodies();
  const std::size_t nb = bodies.size();
  // Subtree mass and first moment (sum m c), accumulated leaf-to-root in reverse traversal order.
  std::vector<double>& mass = work.mass;
  std::vector<Eigen::Vector3d>& moment = work.moment;
  mass.resize(nb);
  moment.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    mass[b] = bodies[b].mass;
    moment[b] = bodies[b].mass * data.com[b];
  }
  const auto& steps = root.steps();
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    mass[it->parent] += mass[it->body];
    moment[it->parent] += moment[it->body];
  }
  J.setZero();
  const double inv_total = 1.0 / model.totalMass();
  for (const TraversalStep& st : steps) {
    const Eigen::Vector3d& s = data.axis[st.body];
    if (st.prismatic)
      J.col(st.coordinate) += (st.scale * mass[st.body] * inv_total) * s;
    else
      J.col(st.coordinate) +=
          (st.scale * inv_total) * s.cross(moment[st.body] - mass[st.body] * data.joint_point[st.body]);
  }
}

WholeBodyIk::WholeBodyIk(const Model& model, const FixedRoot& root)
    : model_(model), root_(root), data_(model), frame_jacobian_(6, model.nq()) {
  if (root.nbodies() != model.nbodies()) throw InputError("WholeBodyIk: the FixedRoot was built for another model");
}

void WholeBodyIk::setJointLimitMargin(double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) throw InputError("WholeBodyIk: joint limit margin must be >= 0");
  margin_ = margin;
}

namespace {

void checkTask(const Model& model, const IkTask& t, std::size_t index) {
  const std::string where = "IK task " + std::to_string(index) + " (" + t.label + ")";
  if (t.kind == IkTaskKind::Posture) {
    if (t.posture_reference.size() != model.nq())
      throw InputError(where + ": posture reference has " + std::to_string(t.posture_reference.size()) +
                       " entries, the model has nq = " + std::to_string(model.nq()));
    if (t.posture_weights.size() != 0 && t.posture_weights.size() != model.nq())
      throw InputError(where + ": posture weights must be empty or have nq entries");
  } else if (t.kind != IkTaskKind::CenterOfMass && t.link >= model.nlinks()) {
    throw InputError(where + ": link index " + std::to_string(t.link) + " out of range");
  }
  if (!(t.weight > 0.0) || !std::isfinite(t.weight)) throw InputError(where + ": weight must be > 0");
}

}  // namespace

std::vector<IkTaskResidual> WholeBodyIk::residuals(const std::vector<IkTask>& tasks, const Eigen::VectorXd& q) {
  forwardKinematics(model_, root_, data_, q);
  std::vector<IkTaskResidual> out;
  out.reserve(tasks.size());
  for (const IkTask& t : tasks) {
    IkTaskResidual r;
    r.label = t.label;
    switch (t.kind) {
      case IkTaskKind::Pose:
      case IkTaskKind::Position:
      case IkTaskKind::Orientation: {
        const Pose<double> P = framePose(model_, data_, t.link);
        if (t.kind != IkTaskKind::Orientation) {
          const Eigen::Vector3d e = P.translation + P.rotation * t.point - t.target_position;
          double s = 0;
          for (int k = 0; k < 3; ++k)
            if (t.kind == IkTaskKind::Pose || t.axes[k]) s += e[k] * e[k];
          r.position_error = std::sqrt(s);
        }
        if (t.kind != IkTaskKind::Position)
          r.orientation_error = rotationLog(P.rotation * t.target_rotation.transpose()).norm();
        break;
      }
      case IkTaskKind::CenterOfMass: {
        const Eigen::Vector3d e = centerOfMass(model_, data_) - t.target_position;
        double s = 0;
        for (int k = 0; k < 3; ++k)
          if (t.axes[k]) s += e[k] * e[k];
        r.position_error = std::sqrt(s);
        break;
      }
      case IkTaskKind::Posture: r.posture_error = (q - t.posture_reference).norm(); break;
    }
    out.push_back(r);
  }
  return out;
}

IkResult WholeBodyIk::solve(const std::vector<IkTask>& tasks, const Eigen::VectorXd& q0, const IkSettings& settings) {
  const int nq = model_.nq();
  if (q0.size() != nq)
    throw InputError("WholeBodyIk::solve: initial posture has " + std::to_string(q0.size()) +
                     " entries, the model has nq = " + std::to_string(nq));
  Eigen::Index hard_rows = 0, soft_rows = 0;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    checkTask(model_, tasks[i], i);
    (tasks[i].priority == IkPriority::Hard ? hard_rows : soft_rows) += tasks[i].rows(nq);
  }

  LeastSquaresProblem problem;
  problem.variables = nq;
  problem.hard_rows = hard_rows;
  problem.soft_rows = soft_rows;
  problem.lower = model_.lowerLimits();
  problem.upper = model_.upperLimits();
  for (int j = 0; j < nq; ++j) {
    // Shrink finite limits by the margin (never past the middle of the range).
    const double m = std::min(margin_, 0.5 * (problem.upper[j] - problem.lower[j]));
    if (std::isfinite(problem.lower[j])) problem.lower[j] += m;
    if (std::isfinite(problem.upper[j])) problem.upper[j] -= m;
  }
  Eigen::MatrixXd Jcom(3, nq);
  problem.evaluate = [&](const Eigen::VectorXd& q, Eigen::VectorXd& rh, Eigen::MatrixXd& Jh, Eigen::VectorXd& rs,
                         Eigen::MatrixXd& Js) {
    forwardKinematics(model_, root_, data_, q);
    bool com_ready = false;
    Eigen::Index ih = 0, is = 0;
    for (const IkTask& t : tasks) {
      const bool hard = t.priority == IkPriority::Hard;
      Eigen::VectorXd& r = hard ? rh : rs;
      Eigen::MatrixXd& J = hard ? Jh : Js;
      Eigen::Index& row = hard ? ih : is;
      const double w = std::sqrt(t.weight);
      switch (t.kind) {
        case IkTaskKind::Pose:
        case IkTaskKind::Position:
        case IkTaskKind::Orientation: {
          const Pose<double> P = framePose(model_, data_, t.link);
          frameJacobian(model_, root_, data_, t.link, t.point, frame_jacobian_);
          if (t.kind != IkTaskKind::Orientation) {
            const Eigen::Vector3d e = P.translation + P.rotation * t.point - t.target_position;
            for (int k = 0; k < 3; ++k)
              if (t.kind == IkTaskKind::Pose || t.axes[k]) {
                r[row] = w * e[k];
                J.row(row) = w * frame_jacobian_.row(k);
                ++row;
              }
          }
          if (t.kind != IkTaskKind::Position) {
            // World rotation error log(R R_t^T); its rate is the angular velocity to first order
            // (exact at the solution, which is all Gauss–Newton needs).
            const Eigen::Vector3d e = rotationLog(P.rotation * t.target_rotation.transpose());
            r.segment<3>(row) = w * e;
            J.middleRows(row, 3) = w * frame_jacobian_.bottomRows<3>();
            row += 3;
          }
          break;
        }
        case IkTaskKind::CenterOfMass: {
          if (!com_ready) {
            centerOfMassJacobian(model_, root_, data_, Jcom);
            com_ready = true;
          }
          const Eigen::Vector3d e = centerOfMass(model_, data_) - t.target_position;
          for (int k = 0; k < 3; ++k)
            if (t.axes[k]) {
              r[row] = w * e[k];
              J.row(row) = w * Jcom.row(k);
              ++row;
            }
          break;
        }
        case IkTaskKind::Posture: {
          J.middleRows(row, nq).setZero();
          for (int j = 0; j < nq; ++j) {
            const double wj = w * (t.posture_weights.size() ? std::sqrt(t.posture_weights[j]) : 1.0);
            r[row + j] = wj * (q[j] - t.posture_reference[j]);
            J(row + j, j) = wj;
          }
          row += nq;
          break;
        }
      }
    }
  };

  const LeastSquaresResult ls = solveConstrainedLeastSquares(problem, q0, settings);
  IkResult result;
  result.status = ls.status;
  result.q = ls.x;
  result.iterations = ls.iterations;
  result.tasks = residuals(tasks, ls.x);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].priority == IkPriority::Hard) {
      result.max_position_error = std::max(result.max_position_error, result.tasks[i].position_error);
      result.max_orientation_error = std::max(result.max_orientation_error, result.tasks[i].orientation_error);
    }
  return result;
}

}  // namespace contacto

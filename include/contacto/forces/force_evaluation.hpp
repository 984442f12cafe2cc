#pragma once
/// \file
/// Evaluation and dense check of a force solution with the exact functions (no Taylor series):
/// q, q', q'' from the motion spline, forward kinematics and Newton-Euler in double,
/// f = Y d_f + Z(q) f~(t) (eq. 11) from the contact layer, the friction functions of
/// contact/friction.hpp.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/forces/force_optimization.hpp"

namespace contacto {

/// One contact point at one time.
struct PointSample {
  std::string contact;            ///< surface name
  int index = 0;                  ///< point index within its surface (file order)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();       ///< world [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();          ///< applied by the environment on the robot, world [N]
  Eigen::Vector3d normal_inward = Eigen::Vector3d::UnitZ(); ///< unit contact normal into the robot, world
  double mu = 0.0;                ///< friction coefficient of its surface
};

/// Exact state at one time (no Taylor series).
struct ForceSample {
  double t = 0.0;
  Eigen::VectorXd q;                                          ///< joint coordinates (nq)
  Eigen::Isometry3d urdf_root_pose = Eigen::Isometry3d::Identity();  ///< world pose of the URDF root link
  Vector6d wrench_df = Vector6d::Zero();                      ///< d_f = [F; M_O] (eq. 8), N and N m
  std::vector<PointSample> points;                            ///< ContactSet surface order, points in file order
  Vector6d fed_residual = Vector6d::Zero();                   ///< sum_k [f_k; p_k x f_k] - d_f
};

/// Exact evaluation of q, base pose, d_f and f at any t: q, q', q'' from the motion spline, d_f by
/// Newton-Euler in double, point positions by forward kinematics, f = Y d_f + Z(q) f~(t) (eq. 11).
/// A reusable workspace: evaluate() allocates nothing once `out` has been filled once.
class ForceEvaluator {
 public:
  ForceEvaluator(const ForceOptimizationInput& input, const BSpline& force_spline);
  ~ForceEvaluator();
  ForceEvaluator(ForceEvaluator&&) noexcept;
  ForceEvaluator& operator=(ForceEvaluator&&) noexcept;

  /// Fills `out` at time t in [t0, t1] (LogicError outside: the caller's times are wrong).
  void evaluate(double t, ForceSample& out);
  double t0() const;
  double t1() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Dense check from the exact functions.
struct DenseCheck {
  double max_fed_residual = 0.0;   ///< max |sum_k [f_k; p_k x f_k] - d_f|_inf [N or N m]
  double min_normal_force = 0.0;   ///< min n.f [N]
  double min_cone_margin = 0.0;    ///< min mu f_n - |f_t| [N]
  double max_cone_ratio = 0.0;     ///< max |f_t| / (mu f_n) (inf if f_n <= 0 somewhere)
  double t_min_cone_margin = 0.0;  ///< where min_cone_margin is attained [s]
  int samples = 0;                 ///< number of times evaluated
};

/// Dense check at `times` plus, for every interval of `result`, the critical points (in the
/// interval) of the Taylor models of every point's constraint functions at the solution. A time
/// outside the motion is a LogicError (as in ForceEvaluator::evaluate).
DenseCheck denseCheck(ForceEvaluator& evaluator, const ForceOptimizationInput& input,
                      const ForceOptimizationResult& result, const std::vector<double>& times);

}  // namespace contacto

#pragma once
/// \file
/// The contact-force optimization of the paper (Secs. III-V) for a fixed motion q(t):
///
///   min   integral_0^T |f(t)|^2 dt (+ regularization)
///   over  the control points of the f~ B-splines
///   s.t.  f(t) = Y d_f(q, q', q'') + Z(q) f~(t)            (eq. 11: Newton-Euler at every t)
///         every point force in its friction cone on every interval (Sec. IV formulations).
///
/// This header is the API the io layer and the CLI code against (FORCES_CONTRACT.md). The maths
/// as implemented is documented in docs/forces.md.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/contact/contact_set.hpp"
#include "contacto/forces/force_settings.hpp"
#include "contacto/model/model.hpp"
#include "contacto/nlp/progress.hpp"
#include "contacto/nlp/solver_results.hpp"
#include "contacto/nlp/solver_settings.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

using nlp::IterationInfo;
using nlp::ProgressCallback;
using nlp::SolverResults;
using nlp::SolverSettings;
using nlp::SolverStatus;

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Everything the optimization needs (no file I/O).
struct ForceOptimizationInput {
  std::shared_ptr<const Model> model;
  std::string root_link;          ///< must be the root contact surface's link
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();  ///< world pose of root_link (constant)
  ContactSet contacts;            ///< one surface is the root
  BSpline motion;                 ///< q(t): Model::jointNames() order, t in [t0, t1]
  ForceProblemSettings settings;
  SolverSettings solver;
};

/// Outcome of optimizeForces.
struct ForceOptimizationResult {
  SolverResults solver;           ///< status, iterations, objective (unscaled integral), x, multipliers
  BSpline force_spline;           ///< f~(t), dimension 3k - 6, on the motion's [t0, t1]
  std::vector<std::pair<double, double>> intervals = {};  ///< [t_a, t_b], in time order
  int variables = 0, constraints = 0;
  double setup_time_s = 0, solve_time_s = 0;
  /// IPOPT solves (1 unless the exchange strategy ran; solver.iterations sums them all).
  int exchange_rounds = 1;
  /// Exchange strategy: the fixed points (tau = t - t_mid) of every (interval, point, function)
  /// slot, in row order (intervals, points in parametrization order, functions); empty otherwise.
  std::vector<std::vector<double>> exchange_points = {};
  /// Exchange strategy, exact cone: the tangent-plane angle of every row of the cone slots (same
  /// layout as exchange_points; empty lists for the other slots).
  std::vector<std::vector<double>> exchange_faces = {};
  /// Worst Taylor-model margin at the solution [N] (min over intervals, points and functions of
  /// the analytic minimum, in N: normal force, pyramid face or mu u_n - |u_t| at the cone's
  /// minimizer, all after the constraint_margin shift). NaN when not computed.
  double taylor_min_margin = std::numeric_limits<double>::quiet_NaN();
};

/// Builds the problem (validating the input: InputError naming the field) and solves it with IPOPT.
/// progress is called once per IPOPT iteration (return false to stop: status UserStop).
ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ProgressCallback& progress = {});

/// Same, started from a previous result of the same problem size (warm start): its control points
/// are the initial point; with input.solver.warm_start also its multipliers (IPOPT
/// warm_start_init_point). InputError if the sizes differ.
ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ForceOptimizationResult& warm_start,
                                       const ProgressCallback& progress = {});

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

  /// Fills `out` at time t in [t0, t1] (NumericError outside).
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
/// interval) of the Taylor models of every point's constraint functions at the solution.
DenseCheck denseCheck(ForceEvaluator& evaluator, const ForceOptimizationInput& input,
                      const ForceOptimizationResult& result, const std::vector<double>& times);

}  // namespace contacto

#pragma once
/// \file
/// The contact-force optimization of the paper (Secs. III-V) for a fixed motion q(t):
///
///   min   integral_0^T |f(t)|^2 dt (+ regularization)
///   over  the control points of the f~ B-splines
///   s.t.  f(t) = Y d_f(q, q', q'') + Z(q) f~(t)            (eq. 11: Newton-Euler at every t)
///         every point force in its friction cone on every interval (Sec. IV formulations).
///
/// This header is the API the io layer and the CLI code against; the exact evaluation and the
/// dense check of a solution are in force_evaluation.hpp. The maths as implemented is documented
/// in docs/forces.md.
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
#include "contacto/sip/cut_set.hpp"
#include "contacto/spline/bspline.hpp"

namespace contacto {

using nlp::IterationInfo;
using nlp::ProgressCallback;
using nlp::SolverResults;
using nlp::SolverSettings;
using nlp::SolverStatus;

using Vector6d = Eigen::Matrix<double, 6, 1>;

class ForceExpansion;  // force_expansion.hpp: the motion's Taylor expansion, shareable

/// What solved a force problem (ForceOptimizationResult::solve_path).
enum class ForceSolvePath {
  Ipopt,          ///< IPOPT on the direct rows (one NLP)
  ExchangeIpopt,  ///< the exchange loop, rounds by IPOPT (settings.exchange_by_ipopt)
  ExchangeQp,     ///< the exchange loop, rounds by the dual active-set QP
  /// Sampled / hull: the dual active-set QP on the linear rows decided the problem (every row
  /// linear, or every quadratic cone row holding at its optimum, or the QP infeasible);
  /// solver.iterations are its active-set changes.
  FixedRowQp,
  /// Sampled / hull with the exact cone: a cone row was violated at the QP's optimum (the QP on
  /// the linear rows is only a relaxation then), so IPOPT solved the direct rows (as Ipopt).
  FixedRowQpThenIpopt,
};

/// "ipopt", "exchange-ipopt", "exchange-qp", "fixed-row-qp", "fixed-row-qp-then-ipopt".
std::string toString(ForceSolvePath path);

/// Everything the optimization needs (no file I/O).
struct ForceOptimizationInput {
  std::shared_ptr<const Model> model;
  std::string root_link;          ///< must be the root contact surface's link
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();  ///< world pose of root_link (constant)
  ContactSet contacts;            ///< one surface is the root
  BSpline motion;                 ///< q(t): Model::jointNames() order, t in [t0, t1]
  ForceProblemSettings settings;
  SolverSettings solver;
  /// IPOPT mu_init of the force problem's cold starts where solver.mu_init is empty. The initial
  /// point is the unconstrained optimum or a previous solution and the objective is scaled to
  /// O(1), so IPOPT's own 0.1 only pushes it away first (32 iterations instead of 4 on the HRP-2
  /// double support, docs/forces.md "Solve").
  double default_mu_init = 1e-4;
  /// Optional: the motion's expansion from an earlier problem on the same motion (another
  /// formulation, another mu, the result of a solve). Used when it serves this input
  /// (ForceExpansion::serves), recomputed otherwise: the result is the same either way.
  std::shared_ptr<const ForceExpansion> expansion = nullptr;
};

/// Outcome of optimizeForces.
struct ForceOptimizationResult {
  SolverResults solver;           ///< status, iterations, objective (unscaled integral), x, multipliers
  BSpline force_spline;           ///< f~(t), dimension 3k - 6, on the motion's [t0, t1]
  std::vector<std::pair<double, double>> intervals = {};  ///< [t_a, t_b], in time order
  int variables = 0, constraints = 0;
  double setup_time_s = 0, solve_time_s = 0;  ///< wall-clock times [s]
  /// The same phases in CPU time of the calling thread [s] (comparable with the benchmarks' CPU
  /// figures; on a shared machine the wall times are several times larger).
  double setup_cpu_time_s = 0, solve_cpu_time_s = 0;
  /// How the rows were built: Exchange only for a continuous formulation with that strategy.
  ContinuousStrategy strategy = ContinuousStrategy::Direct;
  /// IPOPT solves (1 unless the exchange strategy ran; solver.iterations sums them all); with
  /// solve_path FixedRowQp the QP's solves (more than 1 where tangent planes were added).
  int exchange_rounds = 1;
  /// What solved it. With FixedRowQpThenIpopt, solver.iterations are IPOPT's and
  /// fixed_row_qp_changes the QP's active-set changes before it.
  ForceSolvePath solve_path = ForceSolvePath::Ipopt;
  int fixed_row_qp_changes = 0;
  /// Exchange strategy: the rows of the last round, one family whose slots are the friction
  /// slots (friction_slots.hpp); a cut's tau is t - t_mid, its direction the tangent-plane angle
  /// of a cone row (NaN for the other functions). No family otherwise.
  sip::CutSet exchange_cuts = {};
  /// Worst Taylor-model margin at the solution [N] (min over intervals, points and functions of
  /// the analytic minimum, in N: normal force, pyramid face or mu u_n - |u_t| at the cone's
  /// minimizer, all after the constraint_margin shift). NaN when not computed.
  double taylor_min_margin = std::numeric_limits<double>::quiet_NaN();
  /// The motion's expansion the solve used: denseCheck and later problems on the same motion
  /// reuse it (ForceOptimizationInput::expansion).
  std::shared_ptr<const ForceExpansion> expansion = nullptr;
};

/// Builds the problem (validating the input: InputError naming the field) and solves it with IPOPT.
/// progress is called once per IPOPT iteration (return false to stop: status UserStop).
ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ProgressCallback& progress = {});

/// Same, started from a previous result of the same problem size (warm start): its control points
/// are the initial point; with input.solver.warm_start also its multipliers (IPOPT
/// warm_start_init_point). InputError if the sizes differ.
ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ForceOptimizationResult& warm_start,
                                       const ProgressCallback& progress = {});

}  // namespace contacto

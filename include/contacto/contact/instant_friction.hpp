#pragma once
// The smallest friction coefficient of ONE instant (issue 10 §4, docs/diagnosis.md): for contact
// points p_k with inward unit normals n_k and a required contact wrench d = [F; M_O] (the
// model's d_f, moments about the world origin),
//
//   mu*(d) = min s   such that forces f_k exist with  sum_k [f_k; p_k x f_k] = d,
//                                                      |f_t,k| <= s c_k f_n,k   (exact cone)
//
// (c_k: a per-point scale of the coefficient, 1 for "one mu everywhere"); +infinity when no forces
// exist even without friction limits (d outside the contacts' unilateral cone: e.g. the centre of
// pressure outside the support polygon).
//
// The problem is quasi-convex in s. For any w in R^6 with d.w < 0, v_k = [I; [p_k]x]^T w (the
// "velocity" of point k under the twist w) gives the certified LOWER bound
//   phi(w) = min_k (n_k.v_k) / (c_k |v_t,k|)     (Farkas: no forces exist for any s < phi(w)),
// and any force distribution f balancing d gives the certified UPPER bound max_k |f_t,k| / (c_k f_n,k).
// For a trial s, the conic dual of the feasibility problem,
//   p(s) = min d.w  over w in the dual cones (n_k.v_k >= s c_k |v_t,k|), normalized by u.w = 1
//   (u = sum_k [n_k; p_k x n_k], the wrench of unit normal forces: positive on the dual cones),
// is a 5-variable second-order-cone program, solved by a barrier method (Newton on 5 x 5
// systems): an iterate with d.w < 0 certifies s < mu* (and phi(w) >= s); otherwise the barrier's
// multipliers are forces in the cones whose wrench is d - beta u, and beta >= 0 certifies s >= mu*
// (add beta of normal force at every point). The outer loop is a safeguarded secant on p(s)
// inside the certified bracket and stops when the bounds agree to relative_tolerance. Before
// that, an NNLS on the normal directions (tangential directions projected out) decides the
// unilateral cone exactly (mu* = infinity). Warm start: the previous instant's mu* and w.
#include <limits>

#include <Eigen/Core>

namespace contacto {

/// Contacts at one instant, world frame.
struct InstantContacts {
  Eigen::Matrix3Xd positions;     ///< 3 x k [m]
  Eigen::Matrix3Xd normals;       ///< 3 x k unit normals pointing INTO the robot
  Eigen::VectorXd friction_scale; ///< k entries c_k > 0; empty: all 1
};

enum class InstantFrictionStatus {
  Bounded,       ///< mu* found: lower <= mu* <= mu, (mu - lower) <= tolerance * mu
  NoForces,      ///< the wrench is outside the unilateral cone: mu* = +infinity
  NotConverged,  ///< round or Newton-step limit: lower and mu still bracket mu*, farther apart
};

const char* toString(InstantFrictionStatus status);

struct InstantFrictionSettings {
  double relative_tolerance = 1e-3;    ///< stop when mu - lower <= tolerance * mu (+ absolute_tolerance)
  double absolute_tolerance = 1e-12;   ///< for mu* ~ 0 (no friction needed)
  double unilateral_tolerance = 1e-10; ///< relative residual of the unilateral-cone NNLS counted as inside
  int max_rounds = 40;                 ///< Dinkelbach / certificate rounds per instant
  int max_newton_steps = 600;          ///< barrier Newton steps per instant (all rounds)
};

struct InstantFrictionResult {
  InstantFrictionStatus status = InstantFrictionStatus::NotConverged;
  double mu = std::numeric_limits<double>::infinity();  ///< certified upper bound (the forces achieve it)
  double lower = 0.0;                                    ///< certified lower bound (the certificate proves it)
  Eigen::VectorXd forces;                                ///< 3k: a distribution with ratio <= mu, sum = d
  Eigen::Matrix<double, 6, 1> certificate = Eigen::Matrix<double, 6, 1>::Zero();  ///< w (d.w < 0)
  int rounds = 0;
  int newton_steps = 0;
};

/// Certified upper bound of a force distribution: max_k |f_t,k| / (c_k f_n,k) (0/0 = 0; +inf if a
/// normal force is negative, or zero with a tangential force). Does not check the balance.
double frictionRatioOf(const InstantContacts& contacts, const Eigen::VectorXd& forces);
/// Certified lower bound of a dual direction w: phi(w) when d.w < 0 and every n_k.v_k >= 0, else 0.
double dualFrictionBound(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench,
                         const Eigen::Matrix<double, 6, 1>& w);

/// Reusable solver (keeps its buffers and the warm start between calls).
class InstantFrictionSolver {
 public:
  explicit InstantFrictionSolver(InstantFrictionSettings settings = {});
  /// mu* for these contacts and wrench d = [F; M_O] (N, N m). NumericError on non-finite input.
  const InstantFrictionResult& solve(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench);
  /// Forget the previous instant (the next solve starts cold).
  void resetWarmStart() { has_warm_ = false; }
  const InstantFrictionSettings& settings() const { return settings_; }

 private:
  /// Outcome of one trial coefficient.
  struct Trial {
    int side = 0;          ///< -1: s < mu* (w certifies it), +1: s >= mu* (forces certify it), 0: undecided
    double value = 0.0;    ///< estimate of p(s) (for the secant)
    double lower = 0.0;    ///< phi(w) when side = -1
    double upper = std::numeric_limits<double>::infinity();  ///< force ratio when side = +1
  };
  void prepare(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench);
  bool outsideUnilateralCone();
  double phi(const Eigen::Matrix<double, 6, 1>& w_scaled) const;
  bool findInterior(double sigma, Eigen::Matrix<double, 5, 1>& xi, int& steps);
  Trial trial(double sigma, Eigen::Matrix<double, 5, 1>& xi, int& steps, bool side_only);
  bool bracketClosed() const;
  double certifyForces(double sigma, const Eigen::Matrix<double, 5, 1>& xi, double t, double& beta);
  Eigen::Matrix<double, 6, 1> toWorldDual(const Eigen::Matrix<double, 6, 1>& w_scaled) const;

  InstantFrictionSettings settings_;
  InstantFrictionResult result_;
  // Per-instant data in scaled coordinates: wrench about the centroid c, moments / L, |d| = 1.
  Eigen::Index k_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double length_ = 1.0, wrench_norm_ = 0.0;
  Eigen::Matrix<double, 6, 1> d_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, Eigen::Dynamic> an_, a1_, a2_;  // columns: wrench of a unit force along n, t1, t2
  Eigen::Matrix3Xd t1_, t2_;
  Eigen::VectorXd c_;
  Eigen::Matrix<double, 6, 1> u_ = Eigen::Matrix<double, 6, 1>::Zero();  // sum of normal wrenches (dual normalization)
  Eigen::Matrix<double, 6, 1> w0_ = Eigen::Matrix<double, 6, 1>::Zero();  // u / |u|^2
  Eigen::Matrix<double, 6, 5> basis_;  // orthonormal basis of u's complement: w = w0 + B xi
  Eigen::Matrix<double, 5, 1> e_ = Eigen::Matrix<double, 5, 1>::Zero();   // B^T d
  Eigen::Matrix<double, 6, 1> best_w_ = Eigen::Matrix<double, 6, 1>::Zero();
  // Per point: n.v_k = alpha_k + g_k.xi, v_t,k = beta_k + H_k xi.
  Eigen::VectorXd alpha_;
  Eigen::Matrix<double, 5, Eigen::Dynamic> g_, h1_, h2_;
  Eigen::Matrix2Xd beta_;
  Eigen::Matrix<double, 6, 6> gram_ = Eigen::Matrix<double, 6, 6>::Zero();  // sum of a a^T (force -> wrench map)
  Eigen::VectorXd forces_scaled_, best_forces_;  // 3k, (f_n, f_1, f_2) per point, for |d| = 1
  // Warm start: the previous instant's dual direction, world coordinates (d.w < 0 there).
  bool has_warm_ = false;
  Eigen::Matrix<double, 6, 1> warm_w_ = Eigen::Matrix<double, 6, 1>::Zero();
  double warm_mu_ = 0.0;
};

}  // namespace contacto

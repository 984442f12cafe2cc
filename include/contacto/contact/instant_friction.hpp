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
// Method (chosen by measurement, docs/diagnosis.md): the problem is quasi-convex in s, and the
// feasibility of one trial s is decided by a 6-row linear program. The cone of coefficient s is
// replaced by the INSCRIBED pyramid whose m edges n + s c (cos a_j t1 + sin a_j t2) lie on the
// exact cone; phase 1 of a dense revised simplex (6 x 6 basis inverse, artificial start) asks
// whether non-negative edge weights reach d. Pricing is O(k) per pivot whatever m: for each point
// the best edge is the one nearest the dual's tangential direction (an angle, rounded to the
// grid). Each LP returns a certified bound:
//   - feasible: forces made of exact-cone edges, UPPER bound max_k |f_t,k| / (c_k f_n,k) <= s;
//   - infeasible: the pyramid contains the exact cone of coefficient s cos(pi/m), so
//     mu* > s cos(pi/m); and the simplex multipliers give w with d.w < 0, whose
//     phi(w) = min_k (n_k.v_k) / (c_k |v_t,k|), v_k = [I; [p_k]x]^T w, is a Farkas LOWER bound
//     checked independently of the LP (the larger of the two is reported).
// The outer loop narrows the certified bracket [lower, mu] (exponential search from the previous
// instant's mu*, then bisection, then a probe just below the upper bound) until
// mu - lower <= relative_tolerance mu + absolute_tolerance; the pyramid's own gap 1 - cos(pi/m)
// (7.5e-5 for m = 256) must stay below relative_tolerance. A wrench no trial s reaches is
// checked against the unilateral cone (edges n_k and +-t1, +-t2 free): outside it, mu* = infinity
// with a certificate w (d.w < 0, v_t,k = 0, n_k.v_k >= 0).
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
  Bounded,       ///< mu* found: lower <= mu* <= mu, mu - lower <= relative_tolerance mu + absolute_tolerance
  NoForces,      ///< the wrench is outside the unilateral cone: mu* = +infinity (certificate w)
  NotConverged,  ///< LP or pivot limit reached: lower and mu still bracket mu*, farther apart
};

const char* toString(InstantFrictionStatus status);

struct InstantFrictionSettings {
  double relative_tolerance = 1e-3;     ///< stop when mu - lower <= tolerance * mu + absolute_tolerance
  double absolute_tolerance = 1e-9;     ///< for mu* ~ 0 (no friction needed)
  int cone_edges = 256;                 ///< m: edges of the inscribed pyramid (gap 1 - cos(pi/m))
  double feasibility_tolerance = 1e-10; ///< |B x - d| (|d| = 1) counted as balanced
  int max_rounds = 60;                  ///< LPs per instant
  int max_pivots = 400;                 ///< simplex pivots per LP
};

struct InstantFrictionResult {
  InstantFrictionStatus status = InstantFrictionStatus::NotConverged;
  double mu = std::numeric_limits<double>::infinity();  ///< certified upper bound (the forces achieve it)
  double lower = 0.0;                                    ///< certified lower bound
  Eigen::VectorXd forces;                                ///< 3k world forces [N]: ratio <= mu, sum = d
  /// Farkas direction w (world, d.w < 0) of the best lower bound: w.A_k g >= 0 for every pyramid
  /// edge g of every point at coefficient certificate_mu (which proves lower >= certificate_mu cos(pi/m));
  /// for NoForces (certificate_mu = inf): n_k.v_k >= 0 and v_t,k = 0, v_k = A_k^T w.
  Eigen::Matrix<double, 6, 1> certificate = Eigen::Matrix<double, 6, 1>::Zero();
  double certificate_mu = 0.0;
  int rounds = 0;  ///< LPs solved
  int pivots = 0;  ///< simplex pivots, all LPs
};

/// The first tangent t1 of a unit normal n (t2 = n x t1): pyramid edge j of a point is
/// n + s c (cos(2 pi j / m) t1 + sin(2 pi j / m) t2).
Eigen::Vector3d frictionTangent(const Eigen::Vector3d& n);
/// Certified upper bound of a force distribution: max_k |f_t,k| / (c_k f_n,k) (0/0 = 0; +inf if a
/// normal force is negative, or zero with a tangential force). Does not check the balance.
double frictionRatioOf(const InstantContacts& contacts, const Eigen::VectorXd& forces);
/// Certified lower bound of a dual direction w: phi(w) when d.w < 0 and every n_k.v_k >= 0, else 0
/// (+inf when every v_t,k = 0: no friction helps).
double dualFrictionBound(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench,
                         const Eigen::Matrix<double, 6, 1>& w);

/// Reusable solver: keeps its buffers and the warm start (previous mu*, previous basis) between
/// calls; it allocates only when the number of points grows.
class InstantFrictionSolver {
 public:
  explicit InstantFrictionSolver(InstantFrictionSettings settings = {});
  /// mu* for these contacts and wrench d = [F; M_O] (N, N m). InputError on inconsistent sizes,
  /// NumericError on non-finite input.
  const InstantFrictionResult& solve(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench);
  /// Forget the previous instant (the next solve starts cold).
  void resetWarmStart() {
    has_warm_ = false;
    has_basis_ = false;
  }
  const InstantFrictionSettings& settings() const { return settings_; }

 private:
  enum class Columns { Pyramid, Unilateral };
  struct LpOutcome {
    bool feasible = false;
    bool optimal = false;  ///< false: pivot limit
    double residual = 0.0; ///< phase-1 objective (sum of the artificials)
  };
  void prepare(const InstantContacts& contacts, const Eigen::Matrix<double, 6, 1>& wrench);
  /// Phase 1 at coefficient s (Pyramid) or without friction limits (Unilateral).
  LpOutcome phaseOne(Columns columns, double s);
  Eigen::Matrix<double, 6, 1> column(Columns columns, int code, double s) const;
  /// Multipliers y = c_B^T B^{-1} of the current basis.
  Eigen::Matrix<double, 6, 1> multipliers() const;
  bool refactor(Columns columns, double s);
  /// Upper bound of the current basic solution (its forces stored in scaled units).
  double basisForcesBound(double s);
  Eigen::Matrix<double, 6, 1> toWorldDual(const Eigen::Matrix<double, 6, 1>& w_scaled) const;

  InstantFrictionSettings settings_;
  InstantFrictionResult result_;
  const InstantContacts* contacts_ = nullptr;  // the instant being solved (valid during solve())
  // Per-instant data in scaled coordinates: moments about the centroid divided by the largest
  // point distance L, the wrench normalized to |d| = 1.
  Eigen::Index k_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double length_ = 1.0, wrench_norm_ = 0.0;
  Eigen::Matrix<double, 6, 1> d_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> sign_ = Eigen::Matrix<double, 6, 1>::Ones();  // artificial i: sign_i e_i
  Eigen::Matrix3Xd normals_, t1_, t2_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> an_, a1_, a2_;  // wrench of a unit force along n, t1, t2
  Eigen::VectorXd c_;
  Eigen::VectorXd edge_cos_, edge_sin_;  // the pyramid's edge directions
  // Simplex state: basis codes (-1 - i: artificial i; Pyramid: k m + j; Unilateral: 5 k + q),
  // B^{-1} and the basic values.
  int basis_[6] = {-1, -2, -3, -4, -5, -6};
  Eigen::Matrix<double, 6, 6> basis_inverse_ = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix<double, 6, 1> basic_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::VectorXd forces_scaled_, best_forces_;  // 3k, (f_n, f_1, f_2) per point, |d| = 1
  // Warm start: the previous mu* and the previous pyramid basis.
  bool has_warm_ = false, has_basis_ = false;
  double warm_mu_ = 0.0;
  int warm_basis_[6] = {-1, -2, -3, -4, -5, -6};
};

}  // namespace contacto

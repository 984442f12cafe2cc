#pragma once
// "g(x, t) >= 0 for every t of an interval" as a FIXED number of smooth constraints on x
// (paper Sec. IV). Per interval the caller gives the interval [a, b] in tau = t - t_mid, the K + 1
// Taylor coefficients of g~ (eq. 14's expansion) and their Jacobian with respect to x as a dense
// (K + 1) x m block (m global variable indices, fixed for the interval). This layer is the one
// home of the four formulations: the force problem, the studies and the Sec. II demo use it.
//
// Interface choice: a virtual base class. One call per interval (~0.1-1 us of work) makes the
// virtual dispatch irrelevant, and a base class lets the forces layer hold "a formulation"
// picked at run time from a scenario file without a variant visitor at every use.
//
// All four formulations are linear in the coefficients once their evaluation points are fixed:
// constraint r = sum_j W(r, j) coef_j(x). The weight matrix W (the "value weights") is what the
// Hessian of the Lagrangian needs: H += lambda_r sum_j W(r, j) d^2 coef_j / dx^2. The Jacobian row
// is sum_j G(r, j) d coef_j / dx with gradient weights G, equal to W except for constraints at a
// point that moves with x off a critical point (real parts of complex roots, continuous-critical).
// Hessian caveat: at an interior critical point tau*(x) (g~'(tau*) = 0, so tau* moves with x by
// d tau*/dx = -(d g~'/dx) / g~''(tau*), implicit function theorem) the exact Hessian of
// g~(x, tau*(x)) has the extra term -(d g~'/dx)(d g~'/dx)^T / g~''(tau*), with
// d g~'/dx = sum_j j tau*^(j-1) d coef_j / dx; sum_j W d^2 coef_j omits it (it is exact for
// sampled, hull and end-point constraints). IntervalWeights::slope and ::curvature hold what that
// term needs, and addCriticalPointHessianTerm() adds it. Not covered: the continuous-critical
// slots at real parts of complex roots (their Hessian is approximated by W alone).
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace contacto {

/// The four formulations of Sec. IV: the one enum (settings, scenarios, studies, the demo).
enum class ConstraintFormulation {
  ContinuousMin,       ///< eqs. (15, 17): one constraint per interval, g~(tau_min(x))
  ContinuousCritical,  ///< the paper's backup: both ends and every critical point (K + 1 constraints)
  Sampled,             ///< g~ at S fixed points per interval (refs. [3], [8])
  Hull,                ///< all Bernstein coefficients of g~ (ref. [2], Lengagne et al.)
};

/// "continuous-min", "continuous-critical", "sampled", "hull".
std::string toString(ConstraintFormulation formulation);
/// Inverse of toString; InputError naming the accepted names otherwise.
ConstraintFormulation parseFormulation(std::string_view name);

}  // namespace contacto

namespace contacto::constraints {

/// Weights of the last evaluation of one interval, and the formulation's scratch. Create with
/// IntervalFormulation::makeWeights() (sizes fixed once; evaluation allocates nothing). One per
/// thread; it may be shared by all intervals of a problem.
struct IntervalWeights {
  Eigen::MatrixXd value;     ///< W: constraints x (K + 1), constraint r = W.row(r) . coef
  Eigen::MatrixXd gradient;  ///< G: constraints x (K + 1), Jacobian row r = G.row(r) * dcoef
  Eigen::VectorXd points;    ///< tau of each constraint (NaN for hull: no single point)
  /// S: constraints x (K + 1). For a constraint r at an interior real critical point tau_r of g~
  /// (continuous-min's interior argmin, continuous-critical's real critical slots), row r holds
  /// j tau_r^(j-1), so that d g~'(tau_r)/dx = S.row(r) * dcoef; zero rows otherwise.
  Eigen::MatrixXd slope;
  /// g~''(tau_r) where row r of slope is set, 0 otherwise (also 0 at a degenerate critical point,
  /// |g~''| <= kDegenerateCurvature times its scale on the interval, where tau*(x) is not
  /// differentiable and the term would blow up).
  Eigen::VectorXd curvature;
  // Cache of interval-only weights (sampled, hull, fixed points): valid while [a, b] is
  // unchanged and the same formulation computed them.
  double cached_a = 0.0, cached_b = 0.0;
  bool cache_valid = false;
  const void* cache_owner = nullptr;
};

/// A critical point whose |g~''| is below this fraction of sum_j j (j - 1) |coef_j| h^(j-2)
/// (its size on the interval, h the larger of |a|, |b|) is degenerate: tau*(x) has no finite
/// derivative there and the Hessian term -v v^T / g~'' would be noise amplified by 1 / g~''.
inline constexpr double kDegenerateCurvature = 1e-10;

/// Adds scale * (-(d g~'/dx)(d g~'/dx)^T / g~''(tau_r)) to hessian (m x m, both triangles), the
/// part of constraint r's exact Hessian that sum_j W(r, j) d^2 coef_j / dx^2 misses at an interior
/// critical point (file comment). Call it after evaluate() with the same dcoef ((K + 1) x m) and
/// the same w; scale is typically the constraint's multiplier. Does nothing for constraints
/// without the term (curvature 0). scratch needs m entries (no allocation). Throws NumericError on
/// mismatched sizes.
void addCriticalPointHessianTerm(const IntervalWeights& w, int r, const Eigen::Ref<const Eigen::MatrixXd>& dcoef,
                                 double scale, Eigen::Ref<Eigen::MatrixXd> hessian,
                                 Eigen::Ref<Eigen::VectorXd> scratch);

/// The same term from v = d g~'(tau_r)/dx = dcoef^T S.row(r), for callers that form v without
/// forming dcoef (the force problem builds it from its affine force models): adds
/// -scale / curvature * v v^T to the LOWER triangle of hessian (m x m). curvature 0: nothing.
void addCriticalPointHessianTerm(double curvature, const Eigen::Ref<const Eigen::VectorXd>& slope_gradient,
                                 double scale, Eigen::Ref<Eigen::MatrixXd> hessian);

/// Common interface; see the file comment.
class IntervalFormulation {
 public:
  virtual ~IntervalFormulation() = default;

  virtual ConstraintFormulation kind() const = 0;
  /// Taylor order K (K + 1 coefficients per interval).
  int order() const { return order_; }
  /// Constraints per interval: fixed, independent of x (IPOPT's structure is computed once).
  virtual int constraintsPerInterval() const = 0;

  /// Workspace sized for this formulation.
  IntervalWeights makeWeights() const;

  /// Values (constraintsPerInterval() entries) and Jacobian rows, row-major: jacobian[r * m + k]
  /// is d constraint_r / d x_{columns[k]} (same column order as dcoef). coef has K + 1 entries,
  /// dcoef is (K + 1) x m. Weights are left in w. Throws NumericError on NaN/Inf coefficients or
  /// Jacobian entries, a non-finite, empty or reversed interval, or wrong sizes (including a w
  /// made by a formulation with another constraint count or order).
  void evaluate(double a, double b, std::span<const double> coef, const Eigen::Ref<const Eigen::MatrixXd>& dcoef,
                std::span<double> values, std::span<double> jacobian, IntervalWeights& w) const;

  /// Values only (same checks on coef and the interval).
  void evaluateValues(double a, double b, std::span<const double> coef, std::span<double> values,
                      IntervalWeights& w) const;

  /// Sparsity of one interval's block: rows row_offset + r, columns columns[k], in the order of
  /// evaluate()'s jacobian. rows and cols need constraintsPerInterval() * columns.size() entries.
  void jacobianStructure(int row_offset, std::span<const int> columns, std::span<int> rows,
                         std::span<int> cols) const;

 protected:
  explicit IntervalFormulation(int order);
  /// Fill w.value, w.gradient, w.points, w.slope, w.curvature for this interval (inputs checked).
  virtual void computeWeights(double a, double b, std::span<const double> coef, IntervalWeights& w) const = 0;
  /// For weights that depend on [a, b] only (sampled, hull): true if w already holds this
  /// formulation's weights for [a, b]; otherwise marks them as about to be computed.
  bool reuseCachedWeights(double a, double b, IntervalWeights& w) const;

 private:
  void check(double a, double b, std::span<const double> coef, std::size_t values, const IntervalWeights& w) const;
  int order_;
};

/// Weights of rows at given points tau (the exchange strategy's rows, smooth in x): value =
/// gradient = tau^j, points = tau, no critical-point term (no point: no row). InputError for a
/// non-finite point.
IntervalWeights weightsAtPoints(int order, std::span<const double> taus);

/// Settings to build a formulation at run time.
struct FormulationSettings {
  ConstraintFormulation formulation = ConstraintFormulation::ContinuousMin;
  int order = 5;    ///< K (the paper's 5)
  int samples = 5;  ///< S, sampled formulation only: uniform points including both ends
};

/// Builds the formulation; throws InputError on an order outside [1, 32] or samples < 1.
std::unique_ptr<IntervalFormulation> makeFormulation(const FormulationSettings& settings);

}  // namespace contacto::constraints

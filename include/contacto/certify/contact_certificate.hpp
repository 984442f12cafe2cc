#pragma once
// The certificate of a contact-force solution (issue 15, docs/certificate.md): a proof that on
// every interval, for every contact point, the exact functions
//     f_n(t) = n(t).f(t) >= 0   and   mu f_n(t) - |f_t(t)| >= 0        (the friction cone)
// hold for ALL t, and that the Newton–Euler residual sum_k A(p_k) f_k - d_f stays below a stated
// bound (fed_relative x the weight). "Exact" = the functions `contacto check` samples (q, f~
// the stored B-splines, forward kinematics and Newton–Euler of the model, f = Y d_f + Z(q) f~
// with the stored FED matrices) evaluated in real arithmetic: every rounding of the certificate's
// own evaluation is enclosed.
//
// Functions expanded per point (parametrization order p): f_n, the squared cone
// g_c = mu^2 f_n^2 - |f_t|^2, the margin m = mu f_n - |f_t| (its Taylor model exists where |f_t|
// stays away from 0 on the piece; elsewhere its coefficients are unbounded) and |f_t|^2; then the
// six components of d_f - sum_moving A(p_j) f_j and the n2 = 3 k_f - 6 free root components of
// f~. The cone's proven bound on a piece is the best of: the margin's own Taylor-model bound,
// and the bound implied by the squared form (see constraintLowerBound).
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "contacto/certify/function_certificate.hpp"
#include "contacto/forces/force_optimization.hpp"

namespace contacto::certify {

struct ContactCertificateSettings {
  CertifySettings certify;
  /// Newton–Euler: the residual must stay <= fed_relative x the weight (M g) on every interval.
  double fed_relative = 1e-9;
  /// The hull expansions (the remainders) with first-order Taylor models in the expansion point
  /// (taylor/linear_taylor_model.hpp) instead of intervals: less wrapping, ~3x the cost per hull.
  bool hull_taylor_models = false;
};

enum class ContactConstraintKind { NormalForce, ConeMargin, NewtonEuler };

/// The contact-force functions of one solution as a FunctionSet (function_certificate.hpp).
class ContactFunctionSet {
 public:
  ContactFunctionSet(const ForceOptimizationInput& input, const BSpline& force_spline, double fed_bound);
  ~ContactFunctionSet();
  ContactFunctionSet(const ContactFunctionSet&) = delete;
  ContactFunctionSet& operator=(const ContactFunctionSet&) = delete;

  int functionCount() const;
  /// Constraints: 2 per contact point in output order (normal force, cone margin), then Newton–Euler.
  int constraintCount() const;
  template <int N>
  void expand(const Interval& t, std::span<Jet<N, Interval>> g);
  double constraintLowerBound(int k, std::span<const FunctionRange> g) const;
  void sample(double t, std::span<double> c);

  ContactConstraintKind kind(int k) const;
  /// "<surface>.<index>" of a point constraint, "newton_euler" for the last one.
  std::string constraintName(int k) const;
  /// Output index of the point of a point constraint (-1 for Newton–Euler).
  int pointOf(int k) const;
  double fedBound() const;
  /// See ContactCertificateSettings::hull_taylor_models.
  void setHullTaylorModels(bool on);
  double weight() const;
  /// Knots of the motion and force splines (where the functions may not be smooth).
  std::vector<double> breakpoints() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The summary `contacto certify` prints and report.json's `certificate` holds.
struct ContactCertificate {
  FunctionCertificate functions;  ///< per interval, per constraint (ContactFunctionSet order)
  std::vector<std::string> constraint_names;
  std::vector<ContactConstraintKind> kinds;
  Verdict verdict = Verdict::NotCertified;
  double weight = 0.0;              ///< M g [N]
  double fed_residual_limit = 0.0;  ///< [N, N m]
  // Proven figures (min / max over every interval) and where they are attained.
  double min_cone_margin_bound = 0.0, min_normal_force_bound = 0.0;
  int cone_interval = -1, normal_interval = -1;  ///< index into functions.intervals
  std::string cone_point, normal_point;
  double max_fed_residual_bound = 0.0;  ///< proven sup of |residual|_inf [N or N m]
  // Sampled figures (the certificate's own exact samples).
  double sampled_min_cone_margin = 0.0, sampled_min_normal_force = 0.0;
  double t_sampled_min_cone_margin = 0.0;
  std::vector<int> uncertified_intervals;  ///< intervals with some proven bound < 0
};

/// Certifies a solution on the given intervals (a solution's `intervals`). InputError if the
/// force spline does not fit the contact set or an interval lies outside the motion.
ContactCertificate certifyContactForces(const ForceOptimizationInput& input, const BSpline& force_spline,
                                        const std::vector<std::pair<double, double>>& intervals,
                                        const ContactCertificateSettings& settings = {});

}  // namespace contacto::certify

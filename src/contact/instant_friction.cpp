#include "contacto/contact/instant_friction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A reduced cost counts as negative below this (the problem is scaled: |d| = 1, lengths <= 1).
constexpr double kPricingTolerance = 1e-12;
/// Pivot entries below this are not used by the ratio test.
constexpr double kPivotTolerance = 1e-11;
/// A warm basis whose basic values are >= -this is accepted (values clamped to 0).
constexpr double kWarmBasisTolerance = 1e-13;
/// Refactorize B^{-1} after this many product-form updates.
constexpr int kRefactorInterval = 24;

}  // namespace

Eigen::Vector3d frictionTangent(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (a - a.dot(n) * n).normalized();
}

const char* toString(InstantFrictionStatus status) {
  switch (status) {
    case InstantFrictionStatus::Bounded: return "bounded";
    case InstantFrictionStatus::NoForces: return "no_forces";
    case InstantFrictionStatus::NotConverged: return "not_converged";
  }
  return "unknown";
}

double frictionRatioOf(const InstantContacts& contacts, const Eigen::VectorXd& forces) {
  double worst = 0.0;
  for (Eigen::Index k = 0; k < contacts.positions.cols(); ++k) {
    const Eigen::Vector3d n = contacts.normals.col(k).normalized();
    const Eigen::Vector3d f = forces.segment<3>(3 * k);
    const double fn = n.dot(f), ft = (f - fn * n).norm();
    const double c = contacts.friction_scale.size() ? contacts.friction_scale[k] : 1.0;
    if (fn < 0.0 || (fn == 0.0 && ft > 0.0)) return kInf;
    if (fn > 0.0) worst = std::max(worst, ft / (c * fn));
  }
  return worst;
}

double dualFrictionBound(const InstantContacts& contacts, const Vec6& wrench, const Vec6& w) {
  if (!(wrench.dot(w) < 0.0)) return 0.0;
  double bound = kInf;
  for (Eigen::Index k = 0; k < contacts.positions.cols(); ++k) {
    const Eigen::Vector3d n = contacts.normals.col(k).normalized();
    const Eigen::Vector3d v = w.head<3>() + w.tail<3>().cross(contacts.positions.col(k));  // A_k^T w
    const double vn = n.dot(v), vt = (v - vn * n).norm();
    const double c = contacts.friction_scale.size() ? contacts.friction_scale[k] : 1.0;
    if (vn < 0.0) return 0.0;
    if (vt > 0.0) bound = std::min(bound, vn / (c * vt));
  }
  return bound;
}

InstantFrictionSolver::InstantFrictionSolver(InstantFrictionSettings settings) : settings_(settings) {
  if (!(settings_.relative_tolerance >= 0.0) || !(settings_.absolute_tolerance >= 0.0) ||
      !(settings_.relative_tolerance + settings_.absolute_tolerance > 0.0) || settings_.max_rounds < 1 ||
      settings_.max_pivots < 1 || settings_.cone_edges < 3 || !(settings_.feasibility_tolerance > 0.0))
    throw InputError("InstantFrictionSolver: tolerances must be >= 0 (not both 0), feasibility_tolerance > 0, "
                     "cone_edges >= 3, limits >= 1");
  const int m = settings_.cone_edges;
  edge_cos_.resize(m);
  edge_sin_.resize(m);
  for (int j = 0; j < m; ++j) {
    const double a = 2.0 * std::numbers::pi * j / m;
    edge_cos_[j] = std::cos(a);
    edge_sin_[j] = std::sin(a);
  }
}

void InstantFrictionSolver::prepare(const InstantContacts& contacts, const Vec6& wrench) {
  contacts_ = &contacts;
  const Eigen::Index k_before = k_;
  k_ = contacts.positions.cols();
  if (k_ < 1 || contacts.normals.cols() != k_ ||
      (contacts.friction_scale.size() != 0 && contacts.friction_scale.size() != k_))
    throw InputError("InstantFrictionSolver: expected k >= 1 positions, k normals and 0 or k friction scales");
  if (!contacts.positions.allFinite() || !contacts.normals.allFinite() || !wrench.allFinite() ||
      !contacts.friction_scale.allFinite())
    throw NumericError("InstantFrictionSolver: non-finite contact position, normal or wrench");
  if (k_ != k_before) has_basis_ = false;  // basis codes index the points
  c_ = contacts.friction_scale.size() ? contacts.friction_scale : Eigen::VectorXd::Ones(k_);
  if (!(c_.minCoeff() > 0.0)) throw InputError("InstantFrictionSolver: friction scales must be > 0");
  // Scaled coordinates: moments about the centroid, divided by the largest point distance, and
  // the wrench normalized, so that every quantity the simplex compares is O(1).
  centre_ = contacts.positions.rowwise().mean();
  length_ = 0.0;
  for (Eigen::Index k = 0; k < k_; ++k) length_ = std::max(length_, (contacts.positions.col(k) - centre_).norm());
  if (!(length_ > 1e-9)) length_ = 1.0;
  Vec6 d;
  d.head<3>() = wrench.head<3>();
  d.tail<3>() = (wrench.tail<3>() - centre_.cross(wrench.head<3>())) / length_;
  wrench_norm_ = d.norm();
  d_ = wrench_norm_ > 0 ? Vec6(d / wrench_norm_) : d;
  for (int i = 0; i < 6; ++i) sign_[i] = d_[i] >= 0.0 ? 1.0 : -1.0;
  normals_.resize(3, k_);
  t1_.resize(3, k_);
  t2_.resize(3, k_);
  an_.resize(6, k_);
  a1_.resize(6, k_);
  a2_.resize(6, k_);
  for (Eigen::Index k = 0; k < k_; ++k) {
    const double nn = contacts.normals.col(k).norm();
    if (!(nn > 0.0)) throw InputError("InstantFrictionSolver: a contact normal is zero");
    const Eigen::Vector3d n = contacts.normals.col(k) / nn;
    const Eigen::Vector3d t1 = frictionTangent(n), t2 = n.cross(t1);
    normals_.col(k) = n;
    t1_.col(k) = t1;
    t2_.col(k) = t2;
    const Eigen::Vector3d r = (contacts.positions.col(k) - centre_) / length_;
    an_.col(k) << n, r.cross(n);
    a1_.col(k) << t1, r.cross(t1);
    a2_.col(k) << t2, r.cross(t2);
  }
  forces_scaled_.resize(3 * k_);
  best_forces_.resize(3 * k_);
}

Vec6 InstantFrictionSolver::column(Columns columns, int code, double s) const {
  if (code < 0) {
    const int i = -1 - code;
    Vec6 e = Vec6::Zero();
    e[i] = sign_[i];
    return e;
  }
  if (columns == Columns::Pyramid) {
    const int m = settings_.cone_edges;
    const Eigen::Index k = code / m;
    const int j = code % m;
    const double sc = s * c_[k];
    return an_.col(k) + (sc * edge_cos_[j]) * a1_.col(k) + (sc * edge_sin_[j]) * a2_.col(k);
  }
  const Eigen::Index k = code / 5;
  switch (code % 5) {
    case 0: return an_.col(k);
    case 1: return a1_.col(k);
    case 2: return -a1_.col(k);
    case 3: return a2_.col(k);
    default: return -a2_.col(k);
  }
}

Vec6 InstantFrictionSolver::multipliers() const {
  Vec6 y = Vec6::Zero();
  for (int i = 0; i < 6; ++i)
    if (basis_[i] < 0) y += basis_inverse_.row(i).transpose();
  return y;
}

bool InstantFrictionSolver::refactor(Columns columns, double s) {
  Mat6 B;
  for (int i = 0; i < 6; ++i) B.col(i) = column(columns, basis_[i], s);
  const Eigen::FullPivLU<Mat6> lu(B);
  if (!lu.isInvertible()) return false;
  basis_inverse_ = lu.inverse();
  basic_ = basis_inverse_ * d_;
  return basic_.allFinite();
}

InstantFrictionSolver::LpOutcome InstantFrictionSolver::phaseOne(Columns columns, double s) {
  // Phase 1 of the revised simplex: min sum(artificials) s.t. B-columns x = d, x >= 0.
  bool warm = false;
  if (columns == Columns::Pyramid && has_basis_) {
    std::copy(std::begin(warm_basis_), std::end(warm_basis_), std::begin(basis_));
    warm = refactor(columns, s) && basic_.minCoeff() >= -kWarmBasisTolerance;
    if (warm) basic_ = basic_.cwiseMax(0.0);
  }
  if (!warm) {
    for (int i = 0; i < 6; ++i) basis_[i] = -1 - i;
    basis_inverse_ = sign_.asDiagonal();
    basic_ = d_.cwiseAbs();
  }
  const int m = settings_.cone_edges;
  const double edge_angle = 2.0 * std::numbers::pi / m;
  LpOutcome out;
  int since_refactor = 0;  // product-form updates since B^{-1} was factorized (the start is exact)
  for (int pivot = 0;; ++pivot) {
    const Vec6 y = multipliers();
    // Pricing: the most negative reduced cost (Dantzig). Structural columns cost 0: r = -y.g.
    double best = -kPricingTolerance;
    int entering = 0;
    bool found = false;
    for (Eigen::Index k = 0; k < k_; ++k) {
      const double pn = y.dot(an_.col(k)), p1 = y.dot(a1_.col(k)), p2 = y.dot(a2_.col(k));
      if (columns == Columns::Pyramid) {
        // The edge nearest the tangential direction (p1, p2) maximizes y.g.
        int j = static_cast<int>(std::lround(std::atan2(p2, p1) / edge_angle));
        j = ((j % m) + m) % m;
        const double r = -(pn + s * c_[k] * (edge_cos_[j] * p1 + edge_sin_[j] * p2));
        if (r < best) {
          best = r;
          entering = static_cast<int>(k) * m + j;
          found = true;
        }
      } else {
        const double r_all[5] = {-pn, -p1, p1, -p2, p2};
        for (int q = 0; q < 5; ++q)
          if (r_all[q] < best) {
            best = r_all[q];
            entering = static_cast<int>(k) * 5 + q;
            found = true;
          }
      }
    }
    for (int i = 0; i < 6; ++i) {
      if (std::find(std::begin(basis_), std::end(basis_), -1 - i) != std::end(basis_)) continue;
      const double r = 1.0 - sign_[i] * y[i];
      if (r < best) {
        best = r;
        entering = -1 - i;
        found = true;
      }
    }
    if (!found) {
      // Optimal only if confirmed with a freshly factorized basis (product-form updates drift).
      if (since_refactor == 0) {
        out.optimal = true;
        break;
      }
      since_refactor = 0;
      if (!refactor(columns, s)) break;
      basic_ = basic_.cwiseMax(0.0);
      continue;
    }
    if (pivot >= settings_.max_pivots) break;
    const Vec6 delta = basis_inverse_ * column(columns, entering, s);
    // Ratio test; ties go to artificials (drive them out), then to the larger pivot.
    int leave = -1;
    double theta = kInf;
    for (int i = 0; i < 6; ++i) {
      if (!(delta[i] > kPivotTolerance)) continue;
      const double ratio = basic_[i] / delta[i];
      const bool tie = leave >= 0 && std::abs(ratio - theta) <= 1e-14;
      const bool better_tie = tie && ((basis_[i] < 0 && basis_[leave] >= 0) ||
                                      ((basis_[i] < 0) == (basis_[leave] < 0) && delta[i] > delta[leave]));
      if (leave < 0 || (ratio < theta && !tie) || better_tie) {
        leave = i;
        theta = ratio;
      }
    }
    if (leave < 0) {  // cannot happen in exact arithmetic (the objective is bounded below)
      out.optimal = true;
      break;
    }
    ++result_.pivots;
    basic_ -= theta * delta;
    basic_[leave] = theta;
    basic_ = basic_.cwiseMax(0.0);
    basis_[leave] = entering;
    const double pivot_value = delta[leave];
    basis_inverse_.row(leave) /= pivot_value;
    for (int i = 0; i < 6; ++i)
      if (i != leave) basis_inverse_.row(i) -= delta[i] * basis_inverse_.row(leave);
    if (++since_refactor >= kRefactorInterval) {
      since_refactor = 0;
      if (!refactor(columns, s)) break;
      basic_ = basic_.cwiseMax(0.0);
    }
  }
  if (refactor(columns, s)) basic_ = basic_.cwiseMax(0.0);
  out.residual = 0.0;
  for (int i = 0; i < 6; ++i)
    if (basis_[i] < 0) out.residual += basic_[i];
  // Verdicts are checked on their own terms, not on the factorization's word (an ill-conditioned
  // basis gives inaccurate basic values and multipliers):
  //  - feasible: the structural columns with the clamped basic values must reproduce d;
  //  - infeasible: y must be a Farkas direction, y.d > 0 (pricing checked y.g <= tolerance).
  Vec6 reached = Vec6::Zero();
  for (int i = 0; i < 6; ++i)
    if (basis_[i] >= 0) reached += basic_[i] * column(columns, basis_[i], s);
  out.feasible = (reached - d_).norm() <= settings_.feasibility_tolerance;
  if (!out.feasible && out.optimal) {
    const Vec6 y = multipliers();
    out.optimal = y.dot(d_) > 1e-9 * std::max(1.0, y.norm());
  }
  return out;
}

double InstantFrictionSolver::basisForcesBound(double s) {
  const int m = settings_.cone_edges;
  forces_scaled_.setZero();
  for (int i = 0; i < 6; ++i) {
    if (basis_[i] < 0) continue;
    const Eigen::Index k = basis_[i] / m;
    const int j = basis_[i] % m;
    const double x = basic_[i], sc = s * c_[k];
    forces_scaled_.segment<3>(3 * k) += x * Eigen::Vector3d(1.0, sc * edge_cos_[j], sc * edge_sin_[j]);
  }
  double worst = 0.0;
  for (Eigen::Index k = 0; k < k_; ++k) {
    const double fn = forces_scaled_[3 * k], ft = std::hypot(forces_scaled_[3 * k + 1], forces_scaled_[3 * k + 2]);
    if (fn < 0.0 || (fn == 0.0 && ft > 0.0)) return kInf;
    if (fn > 0.0) worst = std::max(worst, ft / (c_[k] * fn));
  }
  return worst;
}

Vec6 InstantFrictionSolver::toWorldDual(const Vec6& ws) const {
  // ws . d_scaled = (w_O . d) / |d'|: w_O = [ws_F - (ws_M x c) / L; ws_M / L].
  Vec6 w;
  w.head<3>() = ws.head<3>() - ws.tail<3>().cross(centre_) / length_;
  w.tail<3>() = ws.tail<3>() / length_;
  return w;
}

const InstantFrictionResult& InstantFrictionSolver::solve(const InstantContacts& contacts, const Vec6& wrench) {
  prepare(contacts, wrench);
  result_.status = InstantFrictionStatus::NotConverged;
  result_.mu = kInf;
  result_.lower = 0.0;
  result_.rounds = result_.pivots = 0;
  result_.certificate.setZero();
  result_.certificate_mu = 0.0;
  result_.forces.setZero(3 * k_);
  if (wrench_norm_ == 0.0) {  // no wrench: zero forces, no friction needed
    result_.status = InstantFrictionStatus::Bounded;
    result_.mu = 0.0;
    return result_;
  }
  const double rtol = settings_.relative_tolerance, atol = settings_.absolute_tolerance;
  // The exact cone of coefficient s cos(pi/m) lies inside the pyramid of coefficient s.
  const double pyramid_gap = std::cos(std::numbers::pi / settings_.cone_edges);
  const int m = settings_.cone_edges;
  double lo = 0.0, hi = kInf;
  Vec6 best_w = Vec6::Zero();
  double best_w_s = 0.0;
  double s = has_warm_ ? std::max(warm_mu_ * (1.0 + 0.5 * rtol), 10.0 * atol) : 0.5;
  double grow = has_warm_ ? 0.5 * rtol : 1.0;
  bool unilateral_checked = false, no_forces = false, last_feasible = false;
  for (int round = 0; round < settings_.max_rounds; ++round) {
    const LpOutcome lp = phaseOne(Columns::Pyramid, s);
    ++result_.rounds;
#ifdef CONTACTO_DEBUG_INSTANT_FRICTION
    std::fprintf(stderr, "  s %.9g feasible %d optimal %d residual %.3g pivots %d lo %.9g hi %.9g\n", s, lp.feasible,
                 lp.optimal, lp.residual, result_.pivots, lo, hi);
#endif
    double newton = kInf;  // the predicted root of the phase-1 residual (infeasible side only)
    if (lp.feasible) {
      const double upper = basisForcesBound(s);
      if (upper < hi) {
        hi = upper;
        best_forces_ = forces_scaled_;
      }
    } else {
      // Farkas: w = -y has d.w = -residual < 0 and w.g >= 0 on every edge of the pyramid at s.
      const Vec6 y = multipliers();
      // phi(w) evaluated in world coordinates, as anyone checking the certificate would.
      const double phi = dualFrictionBound(*contacts_, wrench, toWorldDual(-y));
      double bound = phi;
      // A clear phase-1 verdict: no pyramid forces at s, hence no exact-cone forces at s cos(pi/m).
      if (lp.optimal && lp.residual > 100.0 * settings_.feasibility_tolerance) bound = std::max(bound, s * pyramid_gap);
      if (bound > lo) {
        lo = bound;
        best_w = -y;
        best_w_s = s;
      }
      // The residual's slope (envelope theorem on the phase-1 LP): -y^T (dG/ds) x.
      double slope = 0.0;
      for (int i = 0; i < 6; ++i) {
        if (basis_[i] < 0) continue;
        const Eigen::Index k = basis_[i] / m;
        const int j = basis_[i] % m;
        slope -= basic_[i] * c_[k] * (edge_cos_[j] * y.dot(a1_.col(k)) + edge_sin_[j] * y.dot(a2_.col(k)));
      }
      // (at most a factor 4 per step: the residual is far from linear far from the root)
      if (lp.optimal && slope < 0.0) newton = std::min(s - lp.residual / slope, 4.0 * s + atol);
    }
    // The next LP starts from this basis (phase 1 accepts any basis with B^{-1} d >= 0).
    std::copy(std::begin(basis_), std::end(basis_), std::begin(warm_basis_));
    has_basis_ = true;
    if (std::isinf(lo)) {  // a direction with v_t = 0 everywhere: no friction can help
      no_forces = true;
      break;
    }
    const double tolerance = rtol * (std::isfinite(hi) ? hi : s) + atol;
    if (std::isfinite(hi) && hi - lo <= rtol * hi + atol) {
      result_.status = InstantFrictionStatus::Bounded;
      break;
    }
    // The unilateral cone is checked once the search leaves ordinary coefficients (at large s
    // the pyramid's edges are nearly tangential and the LP ill-conditioned).
    if (!unilateral_checked && (lo >= 1.0 || s >= 1.0 || (std::isinf(hi) && round >= 2))) {
      unilateral_checked = true;
      const LpOutcome u = phaseOne(Columns::Unilateral, 0.0);
      if (u.optimal && !u.feasible && u.residual > 100.0 * settings_.feasibility_tolerance) {
        best_w = -multipliers();
        best_w_s = kInf;
        no_forces = true;
        break;
      }
    }
    // Next trial. From the infeasible side: Newton on the phase-1 residual, or, once the step is
    // within the tolerance, a probe just beyond the root (it certifies the upper side). From the
    // feasible side: a probe just below the upper bound, then exponential search or bisection.
    double next;
    if (!lp.feasible && std::isfinite(newton) && newton > s) {
      const double tol_n = rtol * newton + atol;
      if (newton >= hi - 0.5 * tolerance) next = hi - 0.5 * tolerance;  // the root is just below hi
      else next = newton - s <= 0.5 * tol_n ? std::max(newton, s) + 0.5 * tol_n : newton;
    } else if (!lp.feasible) {
      next = std::max(s, lo) * (1.0 + grow);
      grow *= 4.0;
    } else if (lo <= 0.0) {
      next = hi / (1.0 + grow);
      grow *= 4.0;
    } else {
      // Just below hi after an infeasible trial (Newton from the infeasible side lands near the
      // root), bisection after two feasible trials in a row.
      next = !last_feasible || hi - lo <= 4.0 * tolerance ? hi - 0.5 * tolerance
             : hi > 4.0 * lo                           ? std::sqrt(lo * hi)
                                                       : 0.5 * (lo + hi);
    }
    last_feasible = lp.feasible;
    // Stay strictly inside the certified bracket.
    if (std::isfinite(hi) && !(next < hi)) next = 0.5 * (std::max(lo, s) + hi);
    if (!(next > lo)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * std::max(lo, s);
    s = next;
  }
  if (no_forces) {
    result_.status = InstantFrictionStatus::NoForces;
    result_.mu = result_.lower = kInf;
    result_.certificate = toWorldDual(best_w);
    result_.certificate_mu = best_w_s;
    has_warm_ = false;
    return result_;
  }
  result_.mu = hi;
  result_.lower = std::min(lo, hi);
  result_.certificate = toWorldDual(best_w);
  result_.certificate_mu = best_w_s;
  if (std::isfinite(hi))
    for (Eigen::Index k = 0; k < k_; ++k)
      result_.forces.segment<3>(3 * k) =
          wrench_norm_ * (best_forces_[3 * k] * normals_.col(k) + best_forces_[3 * k + 1] * t1_.col(k) +
                          best_forces_[3 * k + 2] * t2_.col(k));
  has_warm_ = std::isfinite(hi);
  warm_mu_ = hi;
  return result_;
}

}  // namespace contacto

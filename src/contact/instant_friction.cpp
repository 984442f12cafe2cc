#include "contacto/contact/instant_friction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec5 = Eigen::Matrix<double, 5, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Barrier parameter growth per stage, and how close to the central path a stage ends
/// (Newton decrement^2 / 2): loose in intermediate stages, tight in the last one, whose
/// multipliers become the force distribution.
constexpr double kBarrierGrowth = 10.0;
constexpr double kCenteringLoose = 1e-5;
constexpr double kMaxBarrierParameter = 1e16;
constexpr double kDualRadius = 1e4;
/// A trial below mu* goes on until the duality gap is this fraction of |p(sigma)|.
constexpr double kValueAccuracy = 0.02;

Eigen::Vector3d anyTangent(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (a - a.dot(n) * n).normalized();
}

/// Lawson–Hanson non-negative least squares: min |E x - f| over x >= 0 (E is 6 x k, k small).
Eigen::VectorXd nonNegativeLeastSquares(const Eigen::Matrix<double, 6, Eigen::Dynamic>& E, const Vec6& f) {
  const Eigen::Index k = E.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
  std::vector<bool> passive(static_cast<std::size_t>(k), false);
  const double tol = 1e-14 * std::max(1.0, E.cwiseAbs().maxCoeff());
  auto solvePassive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> idx;
    for (Eigen::Index j = 0; j < k; ++j)
      if (passive[static_cast<std::size_t>(j)]) idx.push_back(j);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Ep(6, static_cast<Eigen::Index>(idx.size()));
    for (std::size_t c = 0; c < idx.size(); ++c) Ep.col(static_cast<Eigen::Index>(c)) = E.col(idx[c]);
    const Eigen::VectorXd zp = Ep.colPivHouseholderQr().solve(f);
    z.setZero(k);
    for (std::size_t c = 0; c < idx.size(); ++c) z[idx[c]] = zp[static_cast<Eigen::Index>(c)];
  };
  Eigen::VectorXd z(k);
  for (int outer = 0; outer < 3 * static_cast<int>(k) + 6; ++outer) {
    const Eigen::VectorXd grad = E.transpose() * (f - E * x);
    Eigen::Index best = -1;
    double best_value = tol;
    for (Eigen::Index j = 0; j < k; ++j)
      if (!passive[static_cast<std::size_t>(j)] && grad[j] > best_value) {
        best_value = grad[j];
        best = j;
      }
    if (best < 0) break;
    passive[static_cast<std::size_t>(best)] = true;
    for (int inner = 0; inner < 3 * static_cast<int>(k) + 6; ++inner) {
      solvePassive(z);
      double alpha = 1.0;
      bool clipped = false;
      for (Eigen::Index j = 0; j < k; ++j)
        if (passive[static_cast<std::size_t>(j)] && z[j] <= 0.0) {
          clipped = true;
          alpha = std::min(alpha, x[j] / (x[j] - z[j]));
        }
      if (!clipped) break;
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < k; ++j)
        if (passive[static_cast<std::size_t>(j)] && x[j] <= 1e-15) {
          passive[static_cast<std::size_t>(j)] = false;
          x[j] = 0.0;
        }
    }
    x = z.cwiseMax(0.0);
  }
  return x;
}

}  // namespace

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
    const Eigen::Vector3d n = contacts.normals.col(k);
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
    const Eigen::Vector3d n = contacts.normals.col(k);
    const Eigen::Vector3d v = w.head<3>() + w.tail<3>().cross(contacts.positions.col(k));  // A_k^T w
    const double vn = n.dot(v), vt = (v - vn * n).norm();
    const double c = contacts.friction_scale.size() ? contacts.friction_scale[k] : 1.0;
    if (vn < 0.0) return 0.0;
    if (vt > 0.0) bound = std::min(bound, vn / (c * vt));
  }
  return bound;
}

InstantFrictionSolver::InstantFrictionSolver(InstantFrictionSettings settings) : settings_(settings) {}

void InstantFrictionSolver::prepare(const InstantContacts& contacts, const Vec6& wrench) {
  k_ = contacts.positions.cols();
  if (k_ < 1 || contacts.normals.cols() != k_ ||
      (contacts.friction_scale.size() != 0 && contacts.friction_scale.size() != k_))
    throw InputError("InstantFrictionSolver: expected k >= 1 positions, k normals and 0 or k friction scales");
  if (!contacts.positions.allFinite() || !contacts.normals.allFinite() || !wrench.allFinite() ||
      !contacts.friction_scale.allFinite())
    throw NumericError("InstantFrictionSolver: non-finite contact position, normal or wrench");
  c_ = contacts.friction_scale.size() ? contacts.friction_scale : Eigen::VectorXd::Ones(k_);
  if (!(c_.minCoeff() > 0.0)) throw InputError("InstantFrictionSolver: friction scales must be > 0");
  // Scaled coordinates: moments about the centroid, divided by the largest point distance, and
  // the wrench normalized, so that every quantity below is O(1).
  centre_ = contacts.positions.rowwise().mean();
  length_ = 0.0;
  for (Eigen::Index k = 0; k < k_; ++k) length_ = std::max(length_, (contacts.positions.col(k) - centre_).norm());
  if (!(length_ > 1e-9)) length_ = 1.0;
  Vec6 d;
  d.head<3>() = wrench.head<3>();
  d.tail<3>() = (wrench.tail<3>() - centre_.cross(wrench.head<3>())) / length_;
  wrench_norm_ = d.norm();
  d_ = wrench_norm_ > 0 ? Vec6(d / wrench_norm_) : d;
  an_.resize(6, k_);
  a1_.resize(6, k_);
  a2_.resize(6, k_);
  t1_.resize(3, k_);
  t2_.resize(3, k_);
  gram_.setZero();
  for (Eigen::Index k = 0; k < k_; ++k) {
    const Eigen::Vector3d n = contacts.normals.col(k).normalized();
    const Eigen::Vector3d t1 = anyTangent(n), t2 = n.cross(t1);
    t1_.col(k) = t1;
    t2_.col(k) = t2;
    const Eigen::Vector3d r = (contacts.positions.col(k) - centre_) / length_;
    an_.col(k) << n, r.cross(n);
    a1_.col(k) << t1, r.cross(t1);
    a2_.col(k) << t2, r.cross(t2);
    gram_ += an_.col(k) * an_.col(k).transpose() + a1_.col(k) * a1_.col(k).transpose() +
             a2_.col(k) * a2_.col(k).transpose();
  }
  // Dual normalization u.w = 1 with u the wrench of unit normal forces at every point: on the
  // dual cones u.w = sum_k n_k.v_k >= 0, so {u.w = 1} cuts them in a compact base.
  u_ = an_.rowwise().sum();
  w0_ = u_ / u_.squaredNorm();
  const Eigen::HouseholderQR<Vec6> qr(u_);
  const Mat6 Q = qr.householderQ();
  basis_ = Q.rightCols<5>();
  e_ = basis_.transpose() * d_;
  alpha_.resize(k_);
  beta_.resize(2, k_);
  g_.resize(5, k_);
  h1_.resize(5, k_);
  h2_.resize(5, k_);
  for (Eigen::Index k = 0; k < k_; ++k) {
    alpha_[k] = an_.col(k).dot(w0_);
    beta_(0, k) = a1_.col(k).dot(w0_);
    beta_(1, k) = a2_.col(k).dot(w0_);
    g_.col(k) = basis_.transpose() * an_.col(k);
    h1_.col(k) = basis_.transpose() * a1_.col(k);
    h2_.col(k) = basis_.transpose() * a2_.col(k);
  }
}

bool InstantFrictionSolver::outsideUnilateralCone() {
  // Without friction limits the tangential forces are free: project their span out, then the
  // normal forces (>= 0) must reach the rest of d: a non-negative least-squares problem.
  Eigen::Matrix<double, 6, Eigen::Dynamic> tangential(6, 2 * k_);
  tangential << a1_, a2_;
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic>> qr(tangential);
  Eigen::Index rank = 0;
  const double rmax = qr.matrixR().diagonal().cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < std::min<Eigen::Index>(6, 2 * k_); ++i)
    if (std::abs(qr.matrixR()(i, i)) > 1e-10 * rmax) ++rank;
  const Mat6 Q = qr.householderQ() * Mat6::Identity();
  const Eigen::MatrixXd Qr = Q.leftCols(rank);
  const Vec6 pd = d_ - Qr * (Qr.transpose() * d_);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> pa = an_ - Qr * (Qr.transpose() * an_);
  const Eigen::VectorXd lambda = nonNegativeLeastSquares(pa, pd);
  const Vec6 residual = pd - pa * lambda;
  if (residual.norm() <= settings_.unilateral_tolerance) return false;
  // Certificate: w = -residual has d.w = -|residual|^2 < 0, n.v_k >= 0 and v_t,k = 0 (NNLS optimality).
  result_.certificate = toWorldDual(-residual);
  return true;
}

double InstantFrictionSolver::phi(const Vec6& w) const {
  if (!(d_.dot(w) < 0.0)) return 0.0;
  double bound = kInf;
  for (Eigen::Index k = 0; k < k_; ++k) {
    const double vn = an_.col(k).dot(w);
    const double vt = std::hypot(a1_.col(k).dot(w), a2_.col(k).dot(w));
    if (vn < 0.0) return 0.0;
    if (vt > 0.0) bound = std::min(bound, vn / (c_[k] * vt));
  }
  return bound;
}

Vec6 InstantFrictionSolver::toWorldDual(const Vec6& ws) const {
  // ws . d_scaled = (w_O . d) / |d'|: w_O = [ws_F - (ws_M x c) / L; ws_M / L].
  Vec6 w;
  w.head<3>() = ws.head<3>() - ws.tail<3>().cross(centre_) / length_;
  w.tail<3>() = ws.tail<3>() / length_;
  return w;
}

bool InstantFrictionSolver::findInterior(double sigma, Vec5& xi, int& steps) {
  // Phase I: maximize tau with n.v_k - tau >= sigma c_k |v_t,k| on the base u.w = 1 (bounded:
  // sum_k n.v_k = 1), stopped as soon as tau > 0 (xi is then strictly inside every dual cone).
  using Vec6x = Vec6;
  Vec6x x;
  x.head<5>() = xi;
  auto margins = [&](const Vec6x& y, double& worst) {
    worst = kInf;
    for (Eigen::Index k = 0; k < k_; ++k) {
      const double vn = alpha_[k] + g_.col(k).dot(y.head<5>());
      const double vt = std::hypot(beta_(0, k) + h1_.col(k).dot(y.head<5>()), beta_(1, k) + h2_.col(k).dot(y.head<5>()));
      worst = std::min(worst, vn - sigma * c_[k] * vt);
    }
  };
  double worst = 0.0;
  margins(x, worst);
  if (worst > 0.0) return true;
  x.setZero();  // the previous point is outside this sigma's cones: restart from w0 = u / |u|^2
  margins(x, worst);
  if (worst > 0.0) {
    xi.setZero();
    return true;
  }
  x[5] = worst - std::max(1e-3, 0.1 * std::abs(worst));
  const double R2 = kDualRadius * kDualRadius;
  auto value = [&](const Vec6x& y, double t) {
    const double room = R2 - y.head<5>().squaredNorm();
    if (!(room > 0.0)) return kInf;
    double F = -t * y[5] - std::log(room);
    for (Eigen::Index k = 0; k < k_; ++k) {
      const double a = alpha_[k] + g_.col(k).dot(y.head<5>()) - y[5];
      const double s = sigma * c_[k];
      const double b1 = s * (beta_(0, k) + h1_.col(k).dot(y.head<5>()));
      const double b2 = s * (beta_(1, k) + h2_.col(k).dot(y.head<5>()));
      const double u = a * a - b1 * b1 - b2 * b2;
      if (!(a > 0.0) || !(u > 0.0)) return kInf;
      F -= std::log(u);
    }
    return F;
  };
  Vec6x grad, step;
  Mat6 H;
  for (double t = 1.0; t < kMaxBarrierParameter; t *= kBarrierGrowth) {
    for (int it = 0; it < 50 && steps < settings_.max_newton_steps; ++it) {
      const double room = R2 - x.head<5>().squaredNorm();
      grad.setZero();
      grad[5] = -t;
      H.setZero();
      grad.head<5>() += 2.0 * x.head<5>() / room;
      H.topLeftCorner<5, 5>() += (2.0 / room) * Eigen::Matrix<double, 5, 5>::Identity() +
                                 (4.0 / (room * room)) * x.head<5>() * x.head<5>().transpose();
      for (Eigen::Index k = 0; k < k_; ++k) {
        const double s = sigma * c_[k];
        const double a = alpha_[k] + g_.col(k).dot(x.head<5>()) - x[5];
        const double b1 = s * (beta_(0, k) + h1_.col(k).dot(x.head<5>()));
        const double b2 = s * (beta_(1, k) + h2_.col(k).dot(x.head<5>()));
        const double u = a * a - b1 * b1 - b2 * b2;
        Vec6x da, j1, j2;
        da << g_.col(k), -1.0;
        j1 << s * h1_.col(k), 0.0;
        j2 << s * h2_.col(k), 0.0;
        const Vec6x du = 2.0 * (a * da - b1 * j1 - b2 * j2);
        grad -= du / u;
        H.noalias() += du * du.transpose() / (u * u) - (2.0 / u) * (da * da.transpose() - j1 * j1.transpose() - j2 * j2.transpose());
      }
      Eigen::LLT<Mat6> llt(H);
      if (llt.info() != Eigen::Success) llt.compute(H + 1e-12 * (1.0 + H.trace()) * Mat6::Identity());
      step = -llt.solve(grad);
      const double decrement = -grad.dot(step);
      if (!(decrement >= 0.0) || !step.allFinite() || 0.5 * decrement <= kCenteringLoose) break;
      const double F0 = value(x, t);
      double len = 1.0;
      for (int ls = 0; ls < 80 && value(x + len * step, t) > F0 - 0.25 * len * decrement; ++ls) len *= 0.5;
      x += len * step;
      ++steps;
      margins(x, worst);
      if (worst > 0.0) {
        xi = x.head<5>();
        return true;
      }
    }
    if (steps >= settings_.max_newton_steps) break;
    if (x[5] + 2.0 * static_cast<double>(k_ + 1) / t < 0.0) break;  // tau* < 0: no interior point
  }
  return false;
}

double InstantFrictionSolver::certifyForces(double sigma, const Vec5& xi, double t, double& beta) {
  // Barrier multipliers as forces: f_k = (2 / (t u_k)) (n.v_k n - sigma^2 c_k^2 v_t,k) lies in the
  // cone of coefficient sigma c_k (because w is inside the dual cone), and centrality makes
  // sum_k A_k f_k = d - beta u. With beta >= 0, adding beta of normal force at every point gives a
  // distribution balancing d exactly (up to the least-norm correction of the centering residual).
  forces_scaled_.resize(3 * k_);
  Vec6 total = Vec6::Zero();
  for (Eigen::Index k = 0; k < k_; ++k) {
    const double s2 = sigma * sigma * c_[k] * c_[k];
    const double vn = alpha_[k] + g_.col(k).dot(xi);
    const double v1 = beta_(0, k) + h1_.col(k).dot(xi), v2 = beta_(1, k) + h2_.col(k).dot(xi);
    const double scale = 2.0 / (t * (vn * vn - s2 * (v1 * v1 + v2 * v2)));
    const double fn = scale * vn, f1 = -scale * s2 * v1, f2 = -scale * s2 * v2;
    forces_scaled_.segment<3>(3 * k) << fn, f1, f2;
    total += fn * an_.col(k) + f1 * a1_.col(k) + f2 * a2_.col(k);
  }
  beta = (d_ - total).dot(u_) / u_.squaredNorm();
  if (!(beta >= 0.0)) return kInf;
  for (Eigen::Index k = 0; k < k_; ++k) forces_scaled_[3 * k] += beta;
  total += beta * u_;
  const Vec6 y = gram_.completeOrthogonalDecomposition().solve(Vec6(d_ - total));
  double ratio = 0.0;
  for (Eigen::Index k = 0; k < k_; ++k) {
    forces_scaled_.segment<3>(3 * k) += Eigen::Vector3d(an_.col(k).dot(y), a1_.col(k).dot(y), a2_.col(k).dot(y));
    const double fn = forces_scaled_[3 * k], ft = std::hypot(forces_scaled_[3 * k + 1], forces_scaled_[3 * k + 2]);
    if (fn < 0.0 || (fn == 0.0 && ft > 0.0)) return kInf;
    if (fn > 0.0) ratio = std::max(ratio, ft / (c_[k] * fn));
  }
  return ratio;
}

bool InstantFrictionSolver::bracketClosed() const {
  return std::isfinite(result_.mu) &&
         result_.mu - result_.lower <= settings_.relative_tolerance * result_.mu + settings_.absolute_tolerance;
}

InstantFrictionSolver::Trial InstantFrictionSolver::trial(double sigma, Vec5& xi, int& steps, bool side_only) {
  // p(sigma) = min d.w on the base of the dual cones, by the barrier t d.w - sum_k log u_k(w).
  Trial out;
  if (!findInterior(sigma, xi, steps)) {
    out.side = 0;
    return out;
  }
  const double R2 = kDualRadius * kDualRadius;
  auto value = [&](const Vec5& y, double t) {
    const double room = R2 - y.squaredNorm();
    if (!(room > 0.0)) return kInf;
    double F = t * e_.dot(y) - std::log(room);
    for (Eigen::Index k = 0; k < k_; ++k) {
      const double s2 = sigma * sigma * c_[k] * c_[k];
      const double vn = alpha_[k] + g_.col(k).dot(y);
      const double v1 = beta_(0, k) + h1_.col(k).dot(y), v2 = beta_(1, k) + h2_.col(k).dot(y);
      const double u = vn * vn - s2 * (v1 * v1 + v2 * v2);
      if (!(vn > 0.0) || !(u > 0.0)) return kInf;
      F -= std::log(u);
    }
    return F;
  };
  const double dw0 = d_.dot(w0_);
  // An iterate with d.w < 0 proves sigma < mu*; the solve goes on until p(sigma) is known to a few
  // percent (the secant needs its value, not only its sign).
  auto below = [&](const Vec5& y) {
    const double dw = dw0 + e_.dot(y);
    if (!(dw < 0.0)) return false;
    const Vec6 w = w0_ + basis_ * y;
    out.side = -1;
    out.value = dw;
    out.lower = phi(w);
    if (out.lower > result_.lower) {
      result_.lower = out.lower;
      best_w_ = w;
    }
    return true;
  };
  if (below(xi) && (side_only || bracketClosed())) return out;
  Vec5 grad, step;
  Eigen::Matrix<double, 5, 5> H;
  for (double t = 1.0; t < kMaxBarrierParameter; t *= kBarrierGrowth) {
    for (int it = 0; it < 50 && steps < settings_.max_newton_steps; ++it) {
      const double room = R2 - xi.squaredNorm();
      grad = t * e_ + 2.0 * xi / room;
      H = (2.0 / room) * Eigen::Matrix<double, 5, 5>::Identity() + (4.0 / (room * room)) * xi * xi.transpose();
      for (Eigen::Index k = 0; k < k_; ++k) {
        const double s2 = sigma * sigma * c_[k] * c_[k];
        const double vn = alpha_[k] + g_.col(k).dot(xi);
        const double v1 = beta_(0, k) + h1_.col(k).dot(xi), v2 = beta_(1, k) + h2_.col(k).dot(xi);
        const double u = vn * vn - s2 * (v1 * v1 + v2 * v2);
        const Vec5 du = 2.0 * (vn * g_.col(k) - s2 * (v1 * h1_.col(k) + v2 * h2_.col(k)));
        grad -= du / u;
        H.noalias() += du * du.transpose() / (u * u) -
                       (2.0 / u) * (g_.col(k) * g_.col(k).transpose() -
                                    s2 * (h1_.col(k) * h1_.col(k).transpose() + h2_.col(k) * h2_.col(k).transpose()));
      }
      Eigen::LLT<Eigen::Matrix<double, 5, 5>> llt(H);
      if (llt.info() != Eigen::Success)
        llt.compute(H + 1e-12 * (1.0 + H.trace()) * Eigen::Matrix<double, 5, 5>::Identity());
      step = -llt.solve(grad);
      const double decrement = -grad.dot(step);
      if (!(decrement >= 0.0) || !step.allFinite() || 0.5 * decrement <= kCenteringLoose) break;
      const double F0 = value(xi, t);
      double len = 1.0;
      for (int ls = 0; ls < 80 && value(xi + len * step, t) > F0 - 0.25 * len * decrement; ++ls) len *= 0.5;
      xi += len * step;
      ++steps;
      if (below(xi) && (side_only || bracketClosed())) return out;
    }
    // At a central point beta <= p(sigma) <= d.w: certificates on either side, and the value.
    const double dw = dw0 + e_.dot(xi);
    double beta = 0.0;
    const double ratio = certifyForces(sigma, xi, t, beta);
    if (std::isfinite(ratio)) {
      if (ratio <= sigma * (1.0 + 1e-9) + 1e-15) out.side = +1;  // the forces prove sigma >= mu*
      out.upper = std::min(out.upper, ratio);
      if (ratio < result_.mu) {
        result_.mu = ratio;
        best_forces_ = forces_scaled_;
      }
    }
    out.value = out.side < 0 ? std::min(dw, -1e-300) : (out.side > 0 ? std::max(beta, 1e-300) : 0.5 * (dw + beta));
    const bool accurate = std::abs(dw - beta) <= kValueAccuracy * std::max(std::abs(dw), std::abs(beta));
    if ((out.side != 0 && (accurate || side_only || bracketClosed())) || steps >= settings_.max_newton_steps) break;
  }
  return out;
}

const InstantFrictionResult& InstantFrictionSolver::solve(const InstantContacts& contacts, const Vec6& wrench) {
  prepare(contacts, wrench);
  result_ = InstantFrictionResult{};
  result_.forces = Eigen::VectorXd::Zero(3 * k_);
  if (wrench_norm_ == 0.0) {  // no wrench: zero forces, no friction needed
    result_.status = InstantFrictionStatus::Bounded;
    result_.mu = result_.lower = 0.0;
    return result_;
  }
  if (outsideUnilateralCone()) {
    result_.status = InstantFrictionStatus::NoForces;
    result_.mu = result_.lower = kInf;
    has_warm_ = false;
    return result_;
  }
  const double tol = settings_.relative_tolerance;
  best_w_ = w0_;
  best_forces_ = Eigen::VectorXd::Zero(3 * k_);
  Vec5 xi = Vec5::Zero();
  double sigma = 0.1;  // cold start: a typical coefficient
  if (has_warm_) {
    // The previous dual direction in this instant's scaled coordinates (inverse of toWorldDual).
    Vec6 ws;
    ws.tail<3>() = warm_w_.tail<3>() * length_;
    ws.head<3>() = warm_w_.head<3>() + warm_w_.tail<3>().cross(centre_);
    const double uw = u_.dot(ws);
    if (uw > 0.0) {
      ws /= uw;
      xi = basis_.transpose() * ws;
      const double bound = phi(ws);
      if (bound > result_.lower && std::isfinite(bound)) {
        result_.lower = bound;
        best_w_ = ws;
      }
    }
    sigma = warm_mu_;
  }
  int steps = 0;
  // Regula falsi (Illinois) on p(sigma), increasing in sigma and zero at mu*, inside the certified
  // bracket [lower, mu]; before both sides are known, steps outwards from the warm start.
  bool have_below = false, have_above = false;
  double reach = 0.01;  // relative step outwards while only one side is known (grows x4)
  double s_below = 0.0, p_below = 0.0, s_above = 0.0, p_above = 0.0;
  int last_side = 0;
  result_.status = InstantFrictionStatus::NotConverged;
  for (int round = 0; round < settings_.max_rounds; ++round) {
    ++result_.rounds;
    const bool narrow = std::isfinite(result_.mu) && result_.mu - result_.lower < 4.0 * tol * result_.mu;
    const Trial tr = trial(sigma, xi, steps, narrow);
    if (std::getenv("CONTACTO_DEBUG_FRICTION"))
      std::fprintf(stderr, "round %d sigma %.12g side %d p %.3g lo %.12g hi %.12g steps %d\n", round, sigma, tr.side,
                   tr.value, result_.lower, result_.mu, steps);
    const double lo = result_.lower, hi = result_.mu;
    if (!std::isfinite(lo)) break;
    if (std::isfinite(hi) && hi - lo <= tol * hi + settings_.absolute_tolerance) {
      result_.status = InstantFrictionStatus::Bounded;
      break;
    }
    if (steps >= settings_.max_newton_steps) break;
    if (tr.side < 0) {
      if (have_below && last_side < 0 && have_above) p_above *= 0.5;  // Illinois
      s_below = sigma;
      p_below = tr.value;
      have_below = true;
    } else if (tr.side > 0) {
      if (have_above && last_side > 0 && have_below) p_below *= 0.5;
      s_above = sigma;
      p_above = tr.value;
      have_above = true;
    }
    if (tr.side != 0) last_side = tr.side;
    double next;
    if (have_below && have_above && p_above > p_below)
      next = s_below - p_below * (s_above - s_below) / (p_above - p_below);
    else if (have_above)
      next = std::min(hi, s_above) * (1.0 - std::min(0.5, reach));
    else
      next = std::max(lo, sigma) * (1.0 + reach) + (lo > 0.0 ? 0.0 : 1e-3);
    if (!(have_below && have_above)) reach *= 4.0;
    // Safeguards: inside the certified bracket; once it is narrow, try just below the upper bound
    // (a trial below mu* there proves the lower bound within the tolerance).
    const double top = std::isfinite(hi) ? hi : std::max(2.0 * lo, lo + 1.0);
    const double edge = 0.25 * tol * top;
    if (std::isfinite(hi) && (hi - lo < 4.0 * tol * hi || !(next < hi * (1.0 - tol))))
      next = hi * (1.0 - 0.5 * tol);
    else if (!std::isfinite(next) || !(next > lo + edge) || !(next < top - edge))
      next = 0.5 * (lo + top);
    sigma = next;
  }
  result_.newton_steps = steps;
  if (!std::isfinite(result_.lower)) {
    result_.status = InstantFrictionStatus::NoForces;
    result_.mu = kInf;
  }
  result_.certificate = toWorldDual(best_w_);
  for (Eigen::Index k = 0; k < k_; ++k) {
    const Eigen::Vector3d n = an_.col(k).head<3>();
    result_.forces.segment<3>(3 * k) = wrench_norm_ * (best_forces_[3 * k] * n + best_forces_[3 * k + 1] * t1_.col(k) +
                                                       best_forces_[3 * k + 2] * t2_.col(k));
  }
  has_warm_ = std::isfinite(result_.mu);
  warm_mu_ = result_.mu;
  warm_w_ = result_.certificate;
  return result_;
}

}  // namespace contacto

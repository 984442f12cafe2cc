#pragma once
// Friction functions of one contact point (docs/forces.md "Constraints", paper Sec. V): f is the
// force the environment applies on the robot, n the unit normal pointing INTO the robot, (t1, t2)
// a unit tangent basis (the surface frame axes, contact_surface.hpp). Constraints g(f) >= 0:
//
//   normal:   g_n = n.f                                   (unilateral contact)
//   cone:     g_c = mu^2 (n.f)^2 - |f - (n.f) n|^2        (exact Coulomb cone; smooth, quadratic;
//                                                           with g_n >= 0 it selects the upper nappe)
//   pyramid:  g_p = (mu n.f + t1.f, mu n.f - t1.f, mu n.f + t2.f, mu n.f - t2.f)   (linear option)
//             With the cone's mu this 4-sided pyramid CIRCUMSCRIBES the cone (|t_i.f| <= mu f_n allows
//             |f_t| up to sqrt(2) mu f_n on the edges); the friction model Pyramid uses the
//             conservative inscribed pyramid, inscribedPyramidMu(mu) = mu / sqrt(2).
//
// This header is the one definition of these functions. In the surface frame u = (t1.f, t2.f, n.f)
// every one of them is a linear form a . u (normal, pyramid faces, the cone's tangent planes) or the
// diagonal quadratic form sum_i c_i u_i^2 with c = (-1, -1, mu^2) (the cone): frictionWeights()
// gives a or c, and frictionCoefficients() applies the form to truncated Taylor series (the force
// problem's models). The world-frame functions below evaluate the same functions from f and n
// alone, with gradients and (constant) Hessians w.r.t. f; values and gradients are templated: n, t
// and f may be double or Jet<K>. Diagnostics (double): cone margin mu f_n - |f_t| [N] and ratio
// |f_t| / (mu f_n) (< 1 inside, as plotted in the paper's Figs. 4-5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "contacto/contact/contact_surface.hpp"

namespace contacto {

/// Friction model of one contact point.
enum class FrictionModel {
  ExactCone,  ///< f_n >= 0 and mu^2 f_n^2 - |f_t|^2 >= 0
  Pyramid     ///< the 4-face pyramid INSCRIBED in the cone (mu / sqrt 2): conservative
};

/// "exact-cone", "pyramid".
std::string toString(FrictionModel model);
/// Inverse of toString; InputError naming the accepted values otherwise.
FrictionModel parseFrictionModel(const std::string& name);

/// One constraint function of a contact point (surface frame u = (t1.f, t2.f, n.f)).
enum class FrictionFunction { Normal, Cone, FacePlusT1, FaceMinusT1, FacePlusT2, FaceMinusT2 };

/// The functions a model constrains, in row order: exact cone {Normal, Cone}; pyramid its 4 faces.
std::vector<FrictionFunction> frictionFunctions(FrictionModel model);

/// Friction coefficient of the 4-sided pyramid inscribed in the cone of coefficient mu.
inline double inscribedPyramidMu(double mu) { return mu / std::sqrt(2.0); }

/// True for the cone (quadratic in u); every other function is linear in u.
inline bool isQuadratic(FrictionFunction fn) { return fn == FrictionFunction::Cone; }

/// The form of fn in the surface frame: g = a . u for the linear functions (the pyramid's faces
/// inscribed: mu' = inscribedPyramidMu(mu)), g = sum_i c_i u_i^2 with c = (-1, -1, mu^2) for the cone.
inline Eigen::Vector3d frictionWeights(FrictionFunction fn, double mu) {
  switch (fn) {
    case FrictionFunction::Normal: return {0.0, 0.0, 1.0};
    case FrictionFunction::Cone: return {-1.0, -1.0, mu * mu};
    case FrictionFunction::FacePlusT1: return {1.0, 0.0, inscribedPyramidMu(mu)};
    case FrictionFunction::FaceMinusT1: return {-1.0, 0.0, inscribedPyramidMu(mu)};
    case FrictionFunction::FacePlusT2: return {0.0, 1.0, inscribedPyramidMu(mu)};
    case FrictionFunction::FaceMinusT2: return {0.0, -1.0, inscribedPyramidMu(mu)};
  }
  return Eigen::Vector3d::Zero();
}

/// The cone's tangent plane in tangential direction theta: mu u_n - cos(theta) u_1 - sin(theta) u_2
/// >= 0 (linear; the intersection over all theta is the cone, and no plane has a vanishing gradient
/// at f = 0, unlike g_c).
inline Eigen::Vector3d coneTangentPlaneWeights(double mu, double theta) {
  return {-std::cos(theta), -std::sin(theta), mu};
}

/// Taylor coefficients of fn from those of the surface-frame force u (3 x n, rows t1.f, t2.f,
/// n.f; columns m = 0..n-1), for c.size() = n or 2n - 1 coefficients: the linear form term by term
/// (zero past n - 1), the cone's squares as Cauchy products, truncated at c.size() - 1 (n
/// coefficients: what Jet<n - 1> arithmetic gives; 2n - 1: the exact product of the two
/// polynomials). No allocation.
inline void frictionCoefficients(FrictionFunction fn, double mu, const Eigen::Ref<const Eigen::MatrixXd>& u,
                                 std::span<double> c) {
  const int n = static_cast<int>(u.cols());
  const int size = static_cast<int>(c.size());
  const Eigen::Vector3d a = frictionWeights(fn, mu);
  if (isQuadratic(fn)) {
    for (int m = 0; m < size; ++m) {
      double s = 0.0;
      for (int i = std::max(0, m - n + 1); i <= std::min(m, n - 1); ++i)
        s += a[2] * u(2, i) * u(2, m - i) + a[0] * u(0, i) * u(0, m - i) + a[1] * u(1, i) * u(1, m - i);
      c[static_cast<std::size_t>(m)] = s;
    }
    return;
  }
  for (int m = 0; m < size; ++m)
    c[static_cast<std::size_t>(m)] = m < n ? a[2] * u(2, m) + a[0] * u(0, m) + a[1] * u(1, m) : 0.0;
}

/// The cone margin from the normal and tangential force magnitudes: mu f_n - |f_t| [N].
inline double coneMargin(double mu, double normal_force, double tangential_force) {
  return mu * normal_force - tangential_force;
}

namespace friction_detail {
template <class DA, class DB>
auto dot3(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b) {
  return b(0) * a(0) + b(1) * a(1) + b(2) * a(2);
}
}  // namespace friction_detail

/// Unit normal (into the robot) and unit tangents of one contact point, world frame.
struct PointFrame {
  Eigen::Vector3d normal;
  Eigen::Vector3d tangent1;
  Eigen::Vector3d tangent2;
};

/// World frame of a surface's points for a world orientation of its link: (R t1, R t2, R n).
inline PointFrame pointFrame(const ContactSurface& surface, const Eigen::Matrix3d& worldFromLinkRotation) {
  const Eigen::Matrix3d a = worldFromLinkRotation * surface.axes;
  return {a.col(2), a.col(0), a.col(1)};
}

/// g_n = n.f (normal force, >= 0 for a unilateral contact).
template <class DN, class DF>
auto normalFunction(const Eigen::MatrixBase<DN>& n, const Eigen::MatrixBase<DF>& f) {
  return friction_detail::dot3(n, f);
}

/// dg_n/df = n; the Hessian is zero.
inline Eigen::Vector3d normalGradient(const Eigen::Vector3d& n) { return n; }

/// g_c = mu^2 (n.f)^2 - |f_t|^2 with f_t = f - (n.f) n (n unit).
template <class DN, class DF>
auto coneFunction(double mu, const Eigen::MatrixBase<DN>& n, const Eigen::MatrixBase<DF>& f) {
  const auto fn = friction_detail::dot3(n, f);
  const auto tx = f(0) - fn * n(0);
  const auto ty = f(1) - fn * n(1);
  const auto tz = f(2) - fn * n(2);
  return fn * fn * (mu * mu) - (tx * tx + ty * ty + tz * tz);
}

/// dg_c/df = 2 mu^2 (n.f) n - 2 f_t (n unit). Returns a 3-vector of the promoted scalar.
template <class DN, class DF>
auto coneGradient(double mu, const Eigen::MatrixBase<DN>& n, const Eigen::MatrixBase<DF>& f) {
  const auto fn = friction_detail::dot3(n, f);
  using S = std::decay_t<decltype(fn)>;
  Eigen::Matrix<S, 3, 1> g;
  for (int i = 0; i < 3; ++i) {
    const S ti = f(i) - fn * n(i);
    g(i) = fn * n(i) * (2.0 * mu * mu) - ti * 2.0;
  }
  return g;
}

/// d^2 g_c / df^2 = 2 (1 + mu^2) n n^T - 2 I (constant; n unit).
inline Eigen::Matrix3d coneHessian(double mu, const Eigen::Vector3d& n) {
  return 2.0 * (1.0 + mu * mu) * n * n.transpose() - 2.0 * Eigen::Matrix3d::Identity();
}

/// The 4 pyramid faces (mu n.f + t1.f, mu n.f - t1.f, mu n.f + t2.f, mu n.f - t2.f), all >= 0 inside.
template <class DF>
auto pyramidFunctions(double mu, const PointFrame& frame, const Eigen::MatrixBase<DF>& f) {
  using S = typename DF::Scalar;
  const S fn = friction_detail::dot3(frame.normal, f) * mu;
  const S f1 = friction_detail::dot3(frame.tangent1, f);
  const S f2 = friction_detail::dot3(frame.tangent2, f);
  Eigen::Matrix<S, 4, 1> g;
  g(0) = fn + f1;
  g(1) = fn - f1;
  g(2) = fn + f2;
  g(3) = fn - f2;
  return g;
}

/// Rows: gradients of the 4 pyramid faces w.r.t. f (constant; the Hessians are zero).
inline Eigen::Matrix<double, 4, 3> pyramidGradient(double mu, const PointFrame& frame) {
  Eigen::Matrix<double, 4, 3> G;
  G.row(0) = (mu * frame.normal + frame.tangent1).transpose();
  G.row(1) = (mu * frame.normal - frame.tangent1).transpose();
  G.row(2) = (mu * frame.normal + frame.tangent2).transpose();
  G.row(3) = (mu * frame.normal - frame.tangent2).transpose();
  return G;
}

/// Cone margin mu f_n - |f_t| [N] (>= 0 inside the cone, including its upper nappe only).
inline double coneMargin(double mu, const Eigen::Vector3d& n, const Eigen::Vector3d& f) {
  const double fn = n.dot(f);
  return coneMargin(mu, fn, (f - fn * n).norm());
}

/// Cone ratio |f_t| / (mu f_n) (< 1 strictly inside). f_n <= 0: +infinity (outside, whatever f_t).
inline double coneRatio(double mu, const Eigen::Vector3d& n, const Eigen::Vector3d& f) {
  const double fn = n.dot(f);
  if (!(fn > 0.0)) return std::numeric_limits<double>::infinity();
  return (f - fn * n).norm() / (mu * fn);
}

}  // namespace contacto

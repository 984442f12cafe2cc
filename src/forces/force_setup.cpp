#include "contacto/forces/force_setup.hpp"

#include <cmath>
#include <string>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "contacto/core/error.hpp"
#include "contacto/core/finite.hpp"
#include "contacto/forces/intervals.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto {
namespace {

const ForceOptimizationInput& validated(const ForceOptimizationInput& in) {
  if (!in.model) throw InputError("input.model: expected a robot model, got none");
  validate(in.settings);
  const Model& model = *in.model;
  if (in.motion.dimension() != model.nq())
    throw InputError("input.motion: dimension " + std::to_string(in.motion.dimension()) +
                     ", expected the model's nq = " + std::to_string(model.nq()) + " joint coordinates");
  if (!model.hasLink(in.root_link))
    throw InputError("input.root_link '" + in.root_link + "': no such link in model '" + model.name() + "'");
  if (in.contacts.root().link != in.root_link)
    throw InputError("input.root_link '" + in.root_link + "': expected the root contact surface's link '" +
                     in.contacts.root().link + "' (surface '" + in.contacts.root().name + "')");
  for (const ContactSurface& s : in.contacts.surfaces())
    if (!model.hasLink(s.link))
      throw InputError("contacts: surface '" + s.name + "': unknown link '" + s.link + "' in model '" +
                       model.name() + "'");
  const Eigen::Matrix4d T = in.root_pose.matrix();
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(T.data()[i])) throw InputError("input.root_pose: expected finite entries");
  return in;
}

std::vector<PointFunction> functionsOf(FrictionModel friction) {
  if (friction == FrictionModel::ExactCone) return {PointFunction::Normal, PointFunction::Cone};
  return {PointFunction::FacePlusT1, PointFunction::FaceMinusT1, PointFunction::FacePlusT2, PointFunction::FaceMinusT2};
}

// Integral of tau^n over [-h, h].
double moment(int n, double h) { return n % 2 == 1 ? 0.0 : 2.0 * std::pow(h, n + 1) / (n + 1); }

}  // namespace

ForceProblemSetup::ForceProblemSetup(const ForceOptimizationInput& input)
    : input_(validated(input)),
      root_(*input_.model, input_.root_link, input_.root_pose),
      fed_(input_.contacts.rootPointsWorld(input_.root_pose), input_.contacts.movingPointCount()),
      force_(input_.settings.force_degree,
             BSpline::clampedUniformKnots(input_.settings.force_degree, input_.settings.force_control_points,
                                          input_.motion.t0(), input_.motion.t1()),
             Eigen::MatrixXd::Zero(3 * input_.contacts.pointCount() - 6, input_.settings.force_control_points)),
      order_(input_.settings.taylor_order),
      reduced_(static_cast<int>(input_.contacts.reducedDimension())) {
  const Model& model = *input_.model;
  const ContactSet& cs = input_.contacts;
  for (const Eigen::Index s : cs.order()) {
    const ContactSurface& surf = cs.surface(s);
    for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
      links_.push_back(model.linkPoint(surf.link, surf.points.col(i)));
      axes_.push_back(surf.axes);
      surface_of_point_.push_back(static_cast<int>(s));
      index_in_surface_.push_back(static_cast<int>(i));
      mu_.push_back(surf.mu);
    }
  }
  functions_ = functionsOf(input_.settings.friction);
  reference_force_ = model.totalMass() * 9.81 / static_cast<double>(cs.pointCount());
  if (!(reference_force_ > 0.0)) reference_force_ = 1.0;

  const std::vector<double> breaks = mergeBreakpoints({input_.motion.breakpoints(), force_.breakpoints()});
  const std::vector<double>& fixed = input_.settings.interval_boundaries;
  const auto bounds = fixed.empty() ? subdivideIntervals(breaks, input_.settings.max_interval_length)
                                    : fixedIntervals(fixed, breaks);
  intervals_.resize(bounds.size());
  const int p = force_.degree();
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    IntervalTaylorModel& iv = intervals_[i];
    iv.t_a = bounds[i].first;
    iv.t_b = bounds[i].second;
    iv.t_mid = 0.5 * (iv.t_a + iv.t_b);
    iv.h = 0.5 * (iv.t_b - iv.t_a);
    // Both throw NumericError if the interval straddles a knot (it cannot by construction).
    iv.motion_span = input_.motion.spanOfInterval(iv.t_a, iv.t_b);
    iv.force_span = force_.spanOfInterval(iv.t_a, iv.t_b);
    iv.first_control_point = force_.firstControlPoint(iv.force_span);
    iv.first_variable = static_cast<Eigen::Index>(iv.first_control_point) * reduced_;
    iv.local_variables = static_cast<Eigen::Index>(p + 1) * reduced_;
    iv.force_span_matrix = force_.spanPolynomialMatrix(iv.force_span, iv.t_mid);
    iv.weights = RowWeights(input_.settings.formulation, order_, iv.h, input_.settings.samples_per_interval);
  }
  switch (order_) {
    case 3: expand<3>(); break;
    case 4: expand<4>(); break;
    case 5: expand<5>(); break;
    case 6: expand<6>(); break;
    case 7: expand<7>(); break;
    default: throw InputError("settings.taylor_order = " + std::to_string(order_) + ": expected 3..7");
  }
  buildCosts();
}

template <int K>
void ForceProblemSetup::expand() {
  using J = Jet<K>;
  using JVec = Eigen::Matrix<J, Eigen::Dynamic, 1>;
  const Model& model = *input_.model;
  const BSpline& motion = input_.motion;
  const int nq = model.nq();
  const int k = pointCount();
  const int kf = static_cast<int>(input_.contacts.rootPointCount());
  const int kj = k - kf;
  const int D = reduced_;
  const int n2 = 3 * kf - 6;
  const int p = force_.degree();
  const int pm = motion.degree();
  Data<J> data(model);
  JVec q(nq), qd(nq), qdd(nq);
  Eigen::Matrix<J, 3, Eigen::Dynamic> P(3, kj);
  Eigen::Matrix<J, Eigen::Dynamic, Eigen::Dynamic> Zj(3 * k, D);
  JVec yd(3 * k);
  std::vector<Eigen::MatrixXd> Za(K + 1, Eigen::MatrixXd(3 * k, D));

  for (IntervalTaylorModel& iv : intervals_) {
    // q, q', q'' as order-K jets from the motion's polynomial piece (exact: q enters with K + 2).
    const Eigen::MatrixXd poly = motion.spanPolynomial(iv.motion_span, iv.t_mid);  // nq x (pm+1)
    for (int i = 0; i < nq; ++i) {
      J a, b, c;
      for (int m = 0; m <= K; ++m) {
        a[m] = m <= pm ? poly(i, m) : 0.0;
        b[m] = m + 1 <= pm ? (m + 1) * poly(i, m + 1) : 0.0;
        c[m] = m + 2 <= pm ? (m + 1) * (m + 2) * poly(i, m + 2) : 0.0;
      }
      q(i) = a;
      qd(i) = b;
      qdd(i) = c;
    }
    forwardKinematics(model, root_, data, q, qd, qdd);
    const Vector6<J> d = newtonEulerWrench(model, data);  // eq. (8), moments about O
    iv.wrench.resize(6, K + 1);
    for (int r = 0; r < 6; ++r)
      for (int m = 0; m <= K; ++m) iv.wrench(r, m) = d(r)[m];
    for (int j = 0; j < kj; ++j) P.col(j) = pointPosition(model, data, links_[static_cast<std::size_t>(kf + j)]);
    // Taylor coefficients of Z(q(t)) and of the particular solution Y d_f (eq. 11).
    fed_.nullSpaceMatrix(P, Zj);
    fed_.particularForces(d, yd);
    for (int m = 0; m <= K; ++m)
      for (int c = 0; c < D; ++c)
        for (int r = 0; r < 3 * k; ++r) Za[static_cast<std::size_t>(m)](r, c) = Zj(r, c)[m];
    const Eigen::MatrixXd& M = iv.force_span_matrix;
    const int bmax = p < K ? p : K;

    iv.points.clear();
    iv.points.resize(static_cast<std::size_t>(k));
    for (int r = 0; r < k; ++r) {
      PointTaylorModel& pm_ = iv.points[static_cast<std::size_t>(r)];
      pm_.point = r;
      pm_.mu = mu_[static_cast<std::size_t>(r)];
      // Columns the force of this point depends on: all for a root point, its own f~ block otherwise.
      pm_.columns.clear();
      for (int kk = 0; kk <= p; ++kk) {
        if (r < kf) {
          for (int c = 0; c < D; ++c) pm_.columns.push_back(static_cast<Eigen::Index>(kk) * D + c);
        } else {
          for (int a = 0; a < 3; ++a) pm_.columns.push_back(static_cast<Eigen::Index>(kk) * D + n2 + 3 * (r - kf) + a);
        }
      }
      const Eigen::Index nc = static_cast<Eigen::Index>(pm_.columns.size());
      pm_.world_offset.resize(3, K + 1);
      for (int a = 0; a < 3; ++a) {
        pm_.world_linear[static_cast<std::size_t>(a)].setZero(K + 1, nc);
        for (int m = 0; m <= K; ++m) pm_.world_offset(a, m) = yd(3 * r + a)[m];
      }
      // f_m = sum_{b <= min(m, p)} Z_{m-b} f~_b,  f~_b = sum_kk M(b, kk) P_{c0+kk}.
      for (Eigen::Index ci = 0; ci < nc; ++ci) {
        const Eigen::Index col = pm_.columns[static_cast<std::size_t>(ci)];
        const int kk = static_cast<int>(col / D), c = static_cast<int>(col % D);
        for (int m = 0; m <= K; ++m) {
          for (int a = 0; a < 3; ++a) {
            double s = 0.0;
            for (int b = 0; b <= bmax && b <= m; ++b) s += M(b, kk) * Za[static_cast<std::size_t>(m - b)](3 * r + a, c);
            pm_.world_linear[static_cast<std::size_t>(a)](m, ci) = s;
          }
        }
      }
      // Surface frame (t1, t2, n) in the world: R_link(t) * axes, as jets.
      const Pose<J> pose = framePose(model, data, links_[static_cast<std::size_t>(r)].link);
      const Eigen::Matrix3d& ax = axes_[static_cast<std::size_t>(r)];
      std::vector<Eigen::Matrix3d> Rs(K + 1, Eigen::Matrix3d::Zero());  // Rs[l](i, alpha)
      for (int i = 0; i < 3; ++i)
        for (int al = 0; al < 3; ++al) {
          J e(0.0);
          for (int c = 0; c < 3; ++c) e = e + pose.rotation(i, c) * ax(c, al);
          for (int l = 0; l <= K; ++l) Rs[static_cast<std::size_t>(l)](i, al) = e[l];
        }
      pm_.local_offset.setZero(3, K + 1);
      for (int al = 0; al < 3; ++al) pm_.local_linear[static_cast<std::size_t>(al)].setZero(K + 1, nc);
      for (int m = 0; m <= K; ++m)
        for (int l = 0; l <= m; ++l) {
          const Eigen::Matrix3d& R = Rs[static_cast<std::size_t>(l)];
          for (int al = 0; al < 3; ++al)
            for (int i = 0; i < 3; ++i) {
              const double w = R(i, al);
              if (w == 0.0) continue;
              pm_.local_offset(al, m) += w * pm_.world_offset(i, m - l);
              pm_.local_linear[static_cast<std::size_t>(al)].row(m) +=
                  w * pm_.world_linear[static_cast<std::size_t>(i)].row(m - l);
            }
        }
    }
  }
}

void ForceProblemSetup::buildCosts() {
  const int K = order_;
  const int p = force_.degree();
  const int D = reduced_;
  const double rho = input_.settings.regularization;
  costs_.resize(intervals_.size());
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const IntervalTaylorModel& iv = intervals_[i];
    IntervalCost& ic = costs_[i];
    const Eigen::Index nl = iv.local_variables;
    ic.A.setZero(nl, nl);
    ic.b.setZero(nl);
    ic.c = 0.0;
    // G_ij = integral tau^(i+j): integral (sum_i f_i tau^i).(sum_j f_j tau^j) = sum_ij f_i.f_j G_ij.
    Eigen::MatrixXd G(K + 1, K + 1);
    for (int a = 0; a <= K; ++a)
      for (int b = 0; b <= K; ++b) G(a, b) = moment(a + b, iv.h);
    for (const PointTaylorModel& pm : iv.points) {
      const Eigen::Index nc = static_cast<Eigen::Index>(pm.columns.size());
      Eigen::MatrixXd Al = Eigen::MatrixXd::Zero(nc, nc);
      Eigen::VectorXd bl = Eigen::VectorXd::Zero(nc);
      for (int a = 0; a < 3; ++a) {
        const Eigen::MatrixXd& L = pm.world_linear[static_cast<std::size_t>(a)];
        const Eigen::VectorXd o = pm.world_offset.row(a).transpose();
        const Eigen::MatrixXd GL = G * L;
        Al.noalias() += L.transpose() * GL;
        bl.noalias() += GL.transpose() * o;
        ic.c += o.dot(G * o);
      }
      for (Eigen::Index u = 0; u < nc; ++u) {
        ic.b(pm.columns[static_cast<std::size_t>(u)]) += bl(u);
        for (Eigen::Index v = 0; v < nc; ++v)
          ic.A(pm.columns[static_cast<std::size_t>(u)], pm.columns[static_cast<std::size_t>(v)]) += Al(u, v);
      }
    }
    if (rho > 0.0 && p >= 2) {
      // integral |f~''|^2: f~''(tau) = sum_m (m+1)(m+2) f~_{m+2} tau^m (exact: f~ is a polynomial here).
      const Eigen::MatrixXd& M = iv.force_span_matrix;
      const int nm = p - 1;  // m = 0..p-2
      Eigen::MatrixXd E(nm, p + 1);  // row m: coefficient of tau^m of f~'' per local control point
      for (int m = 0; m < nm; ++m) E.row(m) = (m + 1.0) * (m + 2.0) * M.row(m + 2);
      Eigen::MatrixXd Gm(nm, nm);
      for (int a = 0; a < nm; ++a)
        for (int b = 0; b < nm; ++b) Gm(a, b) = moment(a + b, iv.h);
      const Eigen::MatrixXd S = E.transpose() * Gm * E;  // (p+1) x (p+1)
      for (int u = 0; u <= p; ++u)
        for (int v = 0; v <= p; ++v)
          for (int c = 0; c < D; ++c)
            ic.A(static_cast<Eigen::Index>(u) * D + c, static_cast<Eigen::Index>(v) * D + c) += rho * S(u, v);
    }
  }
}

std::vector<std::pair<double, double>> ForceProblemSetup::intervalBounds() const {
  std::vector<std::pair<double, double>> b;
  b.reserve(intervals_.size());
  for (const auto& iv : intervals_) b.emplace_back(iv.t_a, iv.t_b);
  return b;
}

double ForceProblemSetup::functionScale(PointFunction fn) const {
  return fn == PointFunction::Cone ? reference_force_ * reference_force_ : reference_force_;
}

BSpline ForceProblemSetup::forceSpline(const Eigen::VectorXd& x) const {
  if (x.size() != numVariables())
    throw InputError("forceSpline: " + std::to_string(x.size()) + " variables, expected " +
                     std::to_string(numVariables()));
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(x.data(), reduced_, controlPoints());
  return BSpline(force_.degree(), force_.knots(), P);
}

Eigen::VectorXd ForceProblemSetup::variablesOf(const BSpline& s) const {
  if (s.degree() != force_.degree() || s.dimension() != reduced_ || s.numControlPoints() != controlPoints())
    throw InputError("force spline: degree " + std::to_string(s.degree()) + ", dimension " +
                     std::to_string(s.dimension()) + ", " + std::to_string(s.numControlPoints()) +
                     " control points; expected degree " + std::to_string(force_.degree()) + ", dimension " +
                     std::to_string(reduced_) + ", " + std::to_string(controlPoints()) + " control points");
  const auto& ka = s.knots();
  const auto& kb = force_.knots();
  for (std::size_t i = 0; i < ka.size(); ++i)
    if (std::abs(ka[i] - kb[i]) > 1e-12 * (kb.back() - kb.front()))
      throw InputError("force spline: knot " + std::to_string(i) + " differs from the problem's uniform knots");
  return Eigen::Map<const Eigen::VectorXd>(s.controlPoints().data(), numVariables());
}

void ForceProblemSetup::localForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& pm,
                                               const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> u) const {
  const int n = order_ + 1;
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd& L = pm.local_linear[static_cast<std::size_t>(a)];
    for (int m = 0; m < n; ++m) {
      double s = pm.local_offset(a, m);
      for (std::size_t c = 0; c < pm.columns.size(); ++c)
        s += L(m, static_cast<Eigen::Index>(c)) * x(iv.first_variable + pm.columns[c]);
      u(a, m) = s;
    }
  }
}

void ForceProblemSetup::constraintForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& pm,
                                                    const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> u) const {
  localForceCoefficients(iv, pm, x, u);
  u(2, 0) -= input_.settings.constraint_margin / pm.mu;
}

void ForceProblemSetup::worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& pm,
                                               const Eigen::VectorXd& x, Eigen::Ref<Eigen::MatrixXd> f) const {
  const int n = order_ + 1;
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd& L = pm.world_linear[static_cast<std::size_t>(a)];
    for (int m = 0; m < n; ++m) {
      double s = pm.world_offset(a, m);
      for (std::size_t c = 0; c < pm.columns.size(); ++c)
        s += L(m, static_cast<Eigen::Index>(c)) * x(iv.first_variable + pm.columns[c]);
      f(a, m) = s;
    }
  }
}

void ForceProblemSetup::functionCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& pm,
                                             PointFunction fn, const Eigen::VectorXd& x, double* c) const {
  const int n = order_ + 1;
  Eigen::Matrix<double, 3, 8> u;  // K <= 7
  constraintForceCoefficients(iv, pm, x, u.leftCols(n));
  functionFromSurfaceForce(fn, pm.mu, u.leftCols(n), c);
}

void functionFromSurfaceForce(PointFunction fn, double mu, const Eigen::Ref<const Eigen::MatrixXd>& u, double* c) {
  const int n = static_cast<int>(u.cols());
  const double mp = mu / std::sqrt(2.0);  // inscribed pyramid
  switch (fn) {
    case PointFunction::Normal:
      for (int m = 0; m < n; ++m) c[m] = u(2, m);
      return;
    case PointFunction::Cone:
      // g = mu^2 s^2 - r1^2 - r2^2 (Cauchy products truncated at K).
      for (int m = 0; m < n; ++m) {
        double s = 0.0;
        for (int i = 0; i <= m; ++i) s += mu * mu * u(2, i) * u(2, m - i) - u(0, i) * u(0, m - i) - u(1, i) * u(1, m - i);
        c[m] = s;
      }
      return;
    case PointFunction::FacePlusT1:
      for (int m = 0; m < n; ++m) c[m] = mp * u(2, m) + u(0, m);
      return;
    case PointFunction::FaceMinusT1:
      for (int m = 0; m < n; ++m) c[m] = mp * u(2, m) - u(0, m);
      return;
    case PointFunction::FacePlusT2:
      for (int m = 0; m < n; ++m) c[m] = mp * u(2, m) + u(1, m);
      return;
    case PointFunction::FaceMinusT2:
      for (int m = 0; m < n; ++m) c[m] = mp * u(2, m) - u(1, m);
      return;
  }
}

double ForceProblemSetup::cost(const Eigen::VectorXd& x) const {
  double v = 0.0;
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const auto& iv = intervals_[i];
    const auto& ic = costs_[i];
    const auto xl = x.segment(iv.first_variable, iv.local_variables);
    v += xl.dot(ic.A * xl) + 2.0 * ic.b.dot(xl) + ic.c;
  }
  return v;
}

Eigen::VectorXd ForceProblemSetup::unconstrainedMinimizer() const {
  const Eigen::Index n = numVariables();
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const auto& iv = intervals_[i];
    const auto& ic = costs_[i];
    for (Eigen::Index u = 0; u < iv.local_variables; ++u) {
      b(iv.first_variable + u) += ic.b(u);
      for (Eigen::Index v = 0; v < iv.local_variables; ++v)
        if (ic.A(u, v) != 0.0) trip.emplace_back(iv.first_variable + u, iv.first_variable + v, ic.A(u, v));
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success)
    throw NumericError("force problem: the cost's Hessian is singular (a control point acts on no interval?)");
  Eigen::VectorXd x = ldlt.solve(-b);
  requireFinite(x, "force problem: unconstrained minimizer");
  return x;
}

}  // namespace contacto

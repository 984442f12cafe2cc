#include "contacto/forces/force_setup.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <Eigen/OrderingMethods>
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

// Integral of tau^n over [-h, h].
double moment(int n, double h) { return n % 2 == 1 ? 0.0 : 2.0 * std::pow(h, n + 1) / (n + 1); }

// Two knot vectors are the same when they agree to this fraction of the motion's duration
// (knots computed by different formulas differ by an ulp or so).
constexpr double kSameKnot = 1e-12;

// q, q', q'' on an interval as order-K jets in tau from the motion's polynomial piece (exact:
// q enters with its coefficients up to K + 2).
template <int K>
void motionJets(const BSpline& motion, const IntervalTaylorModel& iv, Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>& q,
                Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>& qd, Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>& qdd) {
  const Eigen::MatrixXd piece = motion.spanPolynomial(iv.motion_span, iv.t_mid);  // nq x (degree + 1)
  const int degree = motion.degree();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    Jet<K> value, velocity, acceleration;
    for (int m = 0; m <= K; ++m) {
      value[m] = m <= degree ? piece(i, m) : 0.0;
      velocity[m] = m + 1 <= degree ? (m + 1) * piece(i, m + 1) : 0.0;
      acceleration[m] = m + 2 <= degree ? (m + 1) * (m + 2) * piece(i, m + 2) : 0.0;
    }
    q(i) = value;
    qd(i) = velocity;
    qdd(i) = acceleration;
  }
}

// Coefficients R_l of the point's surface frame R_link(t) * axes (columns t1, t2, n), l = 0..K.
template <int K>
std::array<Eigen::Matrix3d, K + 1> surfaceFrameCoefficients(const Pose<Jet<K>>& link_pose, const Eigen::Matrix3d& axes) {
  std::array<Eigen::Matrix3d, K + 1> frame;
  for (int i = 0; i < 3; ++i)
    for (int axis = 0; axis < 3; ++axis) {
      Jet<K> e(0.0);
      for (int c = 0; c < 3; ++c) e = e + link_pose.rotation(i, c) * axes(c, axis);
      for (int l = 0; l <= K; ++l) frame[static_cast<std::size_t>(l)](i, axis) = e[l];
    }
  return frame;
}

// The world-frame force model of one point: f_m = (Y d_f)_m + sum_{b <= min(m, p)} Z_{m-b} f~_b
// with f~_b = sum_k M(b, k) P_{c0+k} (eq. 11). null_space[m] holds the coefficient Z_m of Z(q(t)),
// particular the jets of Y d_f.
template <int K>
void worldForceModel(int point, int reduced, int force_degree, const Eigen::MatrixXd& span_matrix,
                     const std::vector<Eigen::MatrixXd>& null_space,
                     const Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>& particular, PointTaylorModel& model) {
  const auto nc = static_cast<Eigen::Index>(model.columns.size());
  const int bmax = force_degree < K ? force_degree : K;
  model.world_offset.resize(3, K + 1);
  for (int a = 0; a < 3; ++a) {
    model.world_linear[static_cast<std::size_t>(a)].setZero(K + 1, nc);
    for (int m = 0; m <= K; ++m) model.world_offset(a, m) = particular(3 * point + a)[m];
  }
  for (Eigen::Index ci = 0; ci < nc; ++ci) {
    const Eigen::Index col = model.columns[static_cast<std::size_t>(ci)];
    const int k = static_cast<int>(col / reduced), c = static_cast<int>(col % reduced);
    for (int m = 0; m <= K; ++m)
      for (int a = 0; a < 3; ++a) {
        double s = 0.0;
        for (int b = 0; b <= bmax && b <= m; ++b)
          s += span_matrix(b, k) * null_space[static_cast<std::size_t>(m - b)](3 * point + a, c);
        model.world_linear[static_cast<std::size_t>(a)](m, ci) = s;
      }
  }
}

// The same model in the point's surface frame: u_m = sum_{l <= m} R_l^T f_{m-l}.
template <int K>
void surfaceForceModel(const std::array<Eigen::Matrix3d, K + 1>& frame, PointTaylorModel& model) {
  const auto nc = static_cast<Eigen::Index>(model.columns.size());
  model.local_offset.setZero(3, K + 1);
  for (int axis = 0; axis < 3; ++axis) model.local_linear[static_cast<std::size_t>(axis)].setZero(K + 1, nc);
  for (int m = 0; m <= K; ++m)
    for (int l = 0; l <= m; ++l) {
      const Eigen::Matrix3d& R = frame[static_cast<std::size_t>(l)];
      for (int axis = 0; axis < 3; ++axis)
        for (int i = 0; i < 3; ++i) {
          const double w = R(i, axis);
          if (w == 0.0) continue;
          model.local_offset(axis, m) += w * model.world_offset(i, m - l);
          model.local_linear[static_cast<std::size_t>(axis)].row(m) +=
              w * model.world_linear[static_cast<std::size_t>(i)].row(m - l);
        }
    }
}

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
  reference_force_ = model.weight() / static_cast<double>(cs.pointCount());
  if (!(reference_force_ > 0.0)) reference_force_ = 1.0;
  buildIntervals();
  slots_ = FrictionSlots(static_cast<int>(intervals_.size()), pointCount(), frictionFunctions(input_.settings.friction));
  expandOrder();
  buildCosts();
}

void ForceProblemSetup::buildIntervals() {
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
  }
}

// Compile-time dispatch over kMinTaylorOrder..kMaxTaylorOrder (validate() checked the range).
void ForceProblemSetup::expandOrder() {
  static_assert(kMinTaylorOrder == 3 && kMaxTaylorOrder == 7, "one case per supported Taylor order");
  switch (order_) {
    case 3: return expand<3>();
    case 4: return expand<4>();
    case 5: return expand<5>();
    case 6: return expand<6>();
    case 7: return expand<7>();
    default: throw LogicError("ForceProblemSetup: Taylor order " + std::to_string(order_) + " passed validation");
  }
}

// Columns (local variable indices) the force of a point depends on: all of f~ for a root point
// (its force balances the others'), its own three components of f~ for a moving point.
std::vector<Eigen::Index> ForceProblemSetup::pointColumns(int point) const {
  const int root_points = static_cast<int>(input_.contacts.rootPointCount());
  const int root_dimensions = 3 * root_points - 6;  // f~ components that belong to the root surface
  const int D = reduced_;
  std::vector<Eigen::Index> columns;
  for (int k = 0; k <= force_.degree(); ++k) {
    if (point < root_points) {
      for (int c = 0; c < D; ++c) columns.push_back(static_cast<Eigen::Index>(k) * D + c);
    } else {
      for (int a = 0; a < 3; ++a)
        columns.push_back(static_cast<Eigen::Index>(k) * D + root_dimensions + 3 * (point - root_points) + a);
    }
  }
  return columns;
}

// Per interval: the jets of q, d_f (eq. 8) and the moving points, Z(q(t)) and Y d_f (eq. 11),
// then every point's affine force model in the world and in its surface frame.
template <int K>
void ForceProblemSetup::expand() {
  using JetVector = Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>;
  const Model& model = *input_.model;
  const int nq = model.nq();
  const int k = pointCount();
  const int root_points = static_cast<int>(input_.contacts.rootPointCount());
  const int moving_points = k - root_points;
  Data<Jet<K>> data(model);
  JetVector q(nq), qd(nq), qdd(nq);
  Eigen::Matrix<Jet<K>, 3, Eigen::Dynamic> moving(3, moving_points);
  Eigen::Matrix<Jet<K>, Eigen::Dynamic, Eigen::Dynamic> null_space_jets(3 * k, reduced_);
  JetVector particular(3 * k);
  std::vector<Eigen::MatrixXd> null_space(K + 1, Eigen::MatrixXd(3 * k, reduced_));

  for (IntervalTaylorModel& iv : intervals_) {
    motionJets<K>(input_.motion, iv, q, qd, qdd);
    forwardKinematics(model, root_, data, q, qd, qdd);
    const Vector6<Jet<K>> d = newtonEulerWrench(model, data);  // eq. (8), moments about O
    iv.wrench.resize(6, K + 1);
    for (int r = 0; r < 6; ++r)
      for (int m = 0; m <= K; ++m) iv.wrench(r, m) = d(r)[m];
    for (int j = 0; j < moving_points; ++j)
      moving.col(j) = pointPosition(model, data, links_[static_cast<std::size_t>(root_points + j)]);
    fed_.nullSpaceMatrix(moving, null_space_jets);
    fed_.particularForces(d, particular);
    for (int m = 0; m <= K; ++m)
      for (int c = 0; c < reduced_; ++c)
        for (int r = 0; r < 3 * k; ++r) null_space[static_cast<std::size_t>(m)](r, c) = null_space_jets(r, c)[m];

    iv.points.clear();
    iv.points.resize(static_cast<std::size_t>(k));
    for (int r = 0; r < k; ++r) {
      PointTaylorModel& point_model = iv.points[static_cast<std::size_t>(r)];
      point_model.point = r;
      point_model.mu = mu_[static_cast<std::size_t>(r)];
      point_model.columns = pointColumns(r);
      worldForceModel<K>(r, reduced_, force_.degree(), iv.force_span_matrix, null_space, particular, point_model);
      const Pose<Jet<K>> pose = framePose(model, data, links_[static_cast<std::size_t>(r)].link);
      surfaceForceModel<K>(surfaceFrameCoefficients<K>(pose, axes_[static_cast<std::size_t>(r)]), point_model);
    }
  }
}

void ForceProblemSetup::buildCosts() {
  const int K = order_;
  const int p = force_.degree();
  const int D = reduced_;
  const double rho = input_.settings.regularization;
  costs_.resize(intervals_.size());
  // Workspaces sized once: the largest point block (a root point's, all local variables).
  Eigen::Index max_columns = 0;
  for (const IntervalTaylorModel& iv : intervals_)
    for (const PointTaylorModel& pm : iv.points) max_columns = std::max(max_columns, static_cast<Eigen::Index>(pm.columns.size()));
  Eigen::MatrixXd G(K + 1, K + 1), GL(K + 1, max_columns), Al(max_columns, max_columns);
  Eigen::VectorXd bl(max_columns), o(K + 1);
  // The points whose force depends on all local variables (the root surface's) share their
  // columns: their 3 (K+1)-row blocks are stacked, so that sum L^T G L is one product with a long
  // inner dimension (measured: the per-point rank-(K+1) products were ~15 % of the flagship).
  const int full_points = static_cast<int>(input_.contacts.rootPointCount());
  Eigen::MatrixXd stacked_l(3 * full_points * (K + 1), max_columns), stacked_gl(3 * full_points * (K + 1), max_columns);
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const IntervalTaylorModel& iv = intervals_[i];
    IntervalCost& ic = costs_[i];
    const Eigen::Index nl = iv.local_variables;
    ic.A.setZero(nl, nl);
    ic.b.setZero(nl);
    ic.c = 0.0;
    // G_ij = integral tau^(i+j): integral (sum_i f_i tau^i).(sum_j f_j tau^j) = sum_ij f_i.f_j G_ij.
    for (int a = 0; a <= K; ++a)
      for (int b = 0; b <= K; ++b) G(a, b) = moment(a + b, iv.h);
    Eigen::Index stacked_rows = 0;
    for (const PointTaylorModel& pm : iv.points) {
      const Eigen::Index nc = static_cast<Eigen::Index>(pm.columns.size());
      if (nc == nl && pm.columns.front() == 0 && pm.columns.back() == nl - 1 &&
          stacked_rows + 3 * (K + 1) <= stacked_l.rows()) {
        // pm.columns = 0 .. nl - 1 (pointColumns of a root point): stacked, added below.
        for (int a = 0; a < 3; ++a) {
          const Eigen::MatrixXd& L = pm.world_linear[static_cast<std::size_t>(a)];
          o = pm.world_offset.row(a).transpose();
          auto l = stacked_l.block(stacked_rows, 0, K + 1, nl);
          auto gl = stacked_gl.block(stacked_rows, 0, K + 1, nl);
          l = L;
          gl.noalias() = G * L;
          ic.b.noalias() += gl.transpose() * o;
          ic.c += o.dot(G * o);
          stacked_rows += K + 1;
        }
        continue;
      }
      auto al = Al.topLeftCorner(nc, nc);
      auto b_local = bl.head(nc);
      auto gl = GL.leftCols(nc);
      al.setZero();
      b_local.setZero();
      for (int a = 0; a < 3; ++a) {
        const Eigen::MatrixXd& L = pm.world_linear[static_cast<std::size_t>(a)];
        o = pm.world_offset.row(a).transpose();
        gl.noalias() = G * L;
        // L^T G L is symmetric: its lower triangle only (half the products).
        al.triangularView<Eigen::Lower>() += L.transpose() * gl;
        b_local.noalias() += gl.transpose() * o;
        ic.c += o.dot(G * o);
      }
      // pm.columns increases with the local index, so the lower triangle maps into ic.A's.
      for (Eigen::Index v = 0; v < nc; ++v) {
        const Eigen::Index cv = pm.columns[static_cast<std::size_t>(v)];
        ic.b(cv) += b_local(v);
        for (Eigen::Index u = v; u < nc; ++u) ic.A(pm.columns[static_cast<std::size_t>(u)], cv) += al(u, v);
      }
    }
    if (stacked_rows > 0)  // L^T G L is symmetric: its lower triangle only
      ic.A.triangularView<Eigen::Lower>() +=
          stacked_l.topLeftCorner(stacked_rows, nl).transpose() * stacked_gl.topLeftCorner(stacked_rows, nl);
    for (Eigen::Index v = 0; v < nl; ++v)
      for (Eigen::Index u = v + 1; u < nl; ++u) ic.A(v, u) = ic.A(u, v);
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

double ForceProblemSetup::functionScale(FrictionFunction fn) const {
  return isQuadratic(fn) ? reference_force_ * reference_force_ : reference_force_;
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
    if (std::abs(ka[i] - kb[i]) > kSameKnot * (kb.back() - kb.front()))
      throw InputError("force spline: knot " + std::to_string(i) + " differs from the problem's uniform knots");
  return Eigen::Map<const Eigen::VectorXd>(s.controlPoints().data(), numVariables());
}

namespace {

// offset(a, m) + sum_c linear[a](m, c) x_local(columns[c]): one point's force coefficients.
void affineForceCoefficients(const Eigen::MatrixXd& offset, const std::array<Eigen::MatrixXd, 3>& linear,
                             const std::vector<Eigen::Index>& columns, const double* x_local, int n,
                             Eigen::Ref<Eigen::MatrixXd> out) {
  const Eigen::Index* column = columns.data();
  const auto nc = static_cast<Eigen::Index>(columns.size());
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd& L = linear[static_cast<std::size_t>(a)];
    for (int m = 0; m < n; ++m) {
      double s = offset(a, m);
      for (Eigen::Index c = 0; c < nc; ++c) s += L(m, c) * x_local[column[c]];
      out(a, m) = s;
    }
  }
}

}  // namespace

void ForceProblemSetup::localForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                               Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const {
  affineForceCoefficients(point_model.local_offset, point_model.local_linear, point_model.columns,
                          x.data() + iv.first_variable, order_ + 1, u);
}

void ForceProblemSetup::constraintForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                                    Eigen::Ref<const Eigen::VectorXd> x,
                                                    Eigen::Ref<Eigen::MatrixXd> u) const {
  localForceCoefficients(iv, point_model, x, u);
  u(2, 0) -= input_.settings.constraint_margin / point_model.mu;
}

void ForceProblemSetup::worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                               Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> f) const {
  affineForceCoefficients(point_model.world_offset, point_model.world_linear, point_model.columns,
                          x.data() + iv.first_variable, order_ + 1, f);
}

void ForceProblemSetup::functionCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                             FrictionFunction fn, Eigen::Ref<const Eigen::VectorXd> x, double* c) const {
  const int n = order_ + 1;
  Eigen::Matrix<double, 3, kMaxTaylorOrder + 1> u;
  constraintForceCoefficients(iv, point_model, x, u.leftCols(n));
  frictionCoefficients(fn, point_model.mu, u.leftCols(n), std::span<double>(c, static_cast<std::size_t>(n)));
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

void ForceProblemSetup::costQuadratic(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& b, double& c) const {
  // Column j of the lower triangle is the dense run of rows j .. (last variable of the intervals
  // containing j): assembled in place, without triplets or a sort.
  const Eigen::Index n = numVariables();
  std::vector<Eigen::Index> last(static_cast<std::size_t>(n), -1);
  for (const IntervalTaylorModel& iv : intervals_)
    for (Eigen::Index v = 0; v < iv.local_variables; ++v) {
      Eigen::Index& l = last[static_cast<std::size_t>(iv.first_variable + v)];
      l = std::max(l, iv.first_variable + iv.local_variables - 1);
    }
  lower.resize(n, n);
  Eigen::Index nonzeros = 0;
  for (Eigen::Index j = 0; j < n; ++j) nonzeros += std::max<Eigen::Index>(last[static_cast<std::size_t>(j)] - j + 1, 0);
  lower.resizeNonZeros(nonzeros);
  int* outer = lower.outerIndexPtr();
  int* inner = lower.innerIndexPtr();
  double* value = lower.valuePtr();
  outer[0] = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    int k = outer[j];
    for (Eigen::Index i = j; i <= last[static_cast<std::size_t>(j)]; ++i, ++k) {
      inner[k] = static_cast<int>(i);
      value[k] = 0.0;
    }
    outer[j + 1] = k;
  }
  b.setZero(n);
  c = 0.0;
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const IntervalTaylorModel& iv = intervals_[i];
    const IntervalCost& ic = costs_[i];
    for (Eigen::Index v = 0; v < iv.local_variables; ++v) {
      const Eigen::Index col = iv.first_variable + v;
      b[col] += ic.b(v);
      double* column = value + outer[col] - col;  // column[row] for row >= col
      for (Eigen::Index u = v; u < iv.local_variables; ++u) column[iv.first_variable + u] += ic.A(u, v);
    }
    c += ic.c;
  }
}

Eigen::VectorXd ForceProblemSetup::unconstrainedMinimizer() const {
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
  double c = 0.0;
  costQuadratic(A, b, c);
  // Natural ordering: A is banded, so it makes no fill outside the band (AMD's ordering costs more).
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt(A);
  if (ldlt.info() != Eigen::Success)
    throw NumericError("force problem: the cost's Hessian is singular (a control point acts on no interval?)");
  Eigen::VectorXd x = ldlt.solve(-b);
  requireFinite(x, "force problem: unconstrained minimizer");
  return x;
}

}  // namespace contacto

#include "contacto/forces/force_expansion.hpp"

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
#include "contacto/model/expansion.hpp"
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

bool sameSpline(const BSpline& a, const BSpline& b) {
  return a.degree() == b.degree() && a.knots() == b.knots() && a.controlPoints().rows() == b.controlPoints().rows() &&
         a.controlPoints().cols() == b.controlPoints().cols() && a.controlPoints() == b.controlPoints();
}

// The same contact geometry: surfaces in the same order, on the same links, with the same points
// and axes, and the same root (the friction coefficients may differ).
bool sameGeometry(const ContactSet& a, const ContactSet& b) {
  if (a.surfaceCount() != b.surfaceCount() || a.rootIndex() != b.rootIndex() || a.order() != b.order()) return false;
  for (Eigen::Index s = 0; s < a.surfaceCount(); ++s) {
    const ContactSurface& sa = a.surface(s);
    const ContactSurface& sb = b.surface(s);
    if (sa.link != sb.link || sa.points.cols() != sb.points.cols() || sa.points != sb.points || sa.axes != sb.axes)
      return false;
  }
  return true;
}

// The settings the expansion depends on.
bool sameDiscretization(const ForceProblemSettings& a, const ForceProblemSettings& b) {
  return a.force_degree == b.force_degree && a.force_control_points == b.force_control_points &&
         a.max_interval_length == b.max_interval_length && a.interval_boundaries == b.interval_boundaries &&
         a.taylor_order == b.taylor_order && a.regularization == b.regularization;
}

// ---- the expansion of one interval, step by step ---------------------------------------------

// The jets of one interval: the model layer's expansion of d_f and of the moving points
// (model/expansion.hpp), then the FED maps on them (eq. 11).
template <int K>
struct IntervalJets {
  IntervalJets(const Model& model, int force_dimension, int reduced)
      : data(model), null_space_jets(force_dimension, reduced), particular(force_dimension),
        null_space(K + 1, Eigen::MatrixXd(force_dimension, reduced)) {}
  DataJet<K> data;
  IntervalExpansion<K> kinematics;   // d_f (eq. 8), moving point positions
  Eigen::Matrix<Jet<K>, 3, Eigen::Dynamic> moving;
  Eigen::Matrix<Jet<K>, Eigen::Dynamic, Eigen::Dynamic> null_space_jets;  // Z(q(t))
  Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1> particular;                     // Y d_f
  std::vector<Eigen::MatrixXd> null_space;                                 // Z_m, m = 0..K
};

// Step 1: d_f (eq. 8) and the moving points as jets in tau = t - t_mid, from the motion's piece.
template <int K>
void kinematicJets(const Model& model, const FixedRoot& root, const BSpline& motion, const IntervalTaylorModel& iv,
                   const std::vector<LinkPoint>& moving_points, IntervalJets<K>& jets) {
  expandOnInterval<K>(model, root, jets.data, motion, iv.t_a, iv.t_b, moving_points, jets.kinematics);
  jets.moving.resize(3, static_cast<Eigen::Index>(moving_points.size()));
  for (std::size_t j = 0; j < moving_points.size(); ++j)
    jets.moving.col(static_cast<Eigen::Index>(j)) = jets.kinematics.points[j];
}

// Step 2: the FED maps on the jets: Z(q(t)) split into its Taylor coefficients Z_m, and Y d_f (eq. 11).
template <int K>
void fedJets(const FedParametrization& fed, IntervalJets<K>& jets) {
  fed.nullSpaceMatrix(jets.moving, jets.null_space_jets);
  fed.particularForces(jets.kinematics.wrench, jets.particular);
  for (int m = 0; m <= K; ++m) {
    Eigen::MatrixXd& Zm = jets.null_space[static_cast<std::size_t>(m)];
    for (Eigen::Index c = 0; c < Zm.cols(); ++c)
      for (Eigen::Index r = 0; r < Zm.rows(); ++r) Zm(r, c) = jets.null_space_jets(r, c)[m];
  }
}

// Step 3: the Taylor coefficients of d_f as a 6 x (K+1) matrix.
template <int K>
Eigen::MatrixXd wrenchCoefficients(const Vector6<Jet<K>>& wrench) {
  Eigen::MatrixXd out(6, K + 1);
  for (int r = 0; r < 6; ++r)
    for (int m = 0; m <= K; ++m) out(r, m) = wrench(r)[m];
  return out;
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

// Step 4a: the world-frame force model of one point: f_m = (Y d_f)_m + sum_{b <= min(m, p)} Z_{m-b} f~_b
// with f~_b = sum_k M(b, k) P_{c0+k} (eq. 11). null_space[m] holds the coefficient Z_m of Z(q(t)),
// particular the jets of Y d_f.
template <int K>
void worldForceModel(int point, int reduced, int force_degree, const Eigen::MatrixXd& span_matrix,
                     const std::vector<Eigen::MatrixXd>& null_space,
                     const Eigen::Matrix<Jet<K>, Eigen::Dynamic, 1>& particular, PointTaylorModel& model) {
  const auto column_count = static_cast<Eigen::Index>(model.columns.size());
  const int highest_force_term = force_degree < K ? force_degree : K;
  model.world_offset.resize(3, K + 1);
  for (int a = 0; a < 3; ++a) {
    model.world_linear[static_cast<std::size_t>(a)].resize(K + 1, column_count);  // every entry set below
    for (int m = 0; m <= K; ++m) model.world_offset(a, m) = particular(3 * point + a)[m];
  }
  for (Eigen::Index ci = 0; ci < column_count; ++ci) {
    const Eigen::Index col = model.columns[static_cast<std::size_t>(ci)];
    const int k = static_cast<int>(col / reduced), c = static_cast<int>(col % reduced);
    for (int m = 0; m <= K; ++m)
      for (int a = 0; a < 3; ++a) {
        double s = 0.0;
        for (int b = 0; b <= highest_force_term && b <= m; ++b)
          s += span_matrix(b, k) * null_space[static_cast<std::size_t>(m - b)](3 * point + a, c);
        model.world_linear[static_cast<std::size_t>(a)](m, ci) = s;
      }
  }
}

// Step 4b: the same model in the point's surface frame: u_m = sum_{l <= m} R_l^T f_{m-l}.
template <int K>
void surfaceForceModel(const std::array<Eigen::Matrix3d, K + 1>& frame, PointTaylorModel& model) {
  const auto column_count = static_cast<Eigen::Index>(model.columns.size());
  model.local_offset.setZero(3, K + 1);
  for (int axis = 0; axis < 3; ++axis) model.local_linear[static_cast<std::size_t>(axis)].setZero(K + 1, column_count);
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

// The cost's pieces on one interval (buildCosts).

// G_ij = integral tau^(i+j) over [-h, h]: integral (sum_i f_i tau^i).(sum_j f_j tau^j) = sum_ij f_i.f_j G_ij.
void momentMatrix(double h, Eigen::Ref<Eigen::MatrixXd> gram) {
  for (Eigen::Index a = 0; a < gram.rows(); ++a)
    for (Eigen::Index b = 0; b < gram.cols(); ++b) gram(a, b) = moment(static_cast<int>(a + b), h);
}

// rho integral |f~''|^2 on the interval, added to A: f~''(tau) = sum_m (m+1)(m+2) f~_{m+2} tau^m
// (exact: f~ is a polynomial here), the same for every component of f~.
void addRegularization(const IntervalTaylorModel& iv, int force_degree, int reduced, double rho, Eigen::MatrixXd& A) {
  const Eigen::MatrixXd& M = iv.force_span_matrix;
  const int p = force_degree;
  const int terms = p - 1;  // m = 0..p-2
  Eigen::MatrixXd E(terms, p + 1);  // row m: coefficient of tau^m of f~'' per local control point
  for (int m = 0; m < terms; ++m) E.row(m) = (m + 1.0) * (m + 2.0) * M.row(m + 2);
  Eigen::MatrixXd gram(terms, terms);
  momentMatrix(iv.h, gram);
  const Eigen::MatrixXd S = E.transpose() * gram * E;  // (p+1) x (p+1)
  for (int u = 0; u <= p; ++u)
    for (int v = 0; v <= p; ++v)
      for (int c = 0; c < reduced; ++c)
        A(static_cast<Eigen::Index>(u) * reduced + c, static_cast<Eigen::Index>(v) * reduced + c) += rho * S(u, v);
}

}  // namespace

ForceExpansion::ForceExpansion(const ForceOptimizationInput& input)
    : model_(validated(input).model),
      root_link_(input.root_link),
      root_pose_(input.root_pose.matrix()),
      contacts_(input.contacts),
      motion_(input.motion),
      settings_(input.settings),
      root_(*model_, root_link_, input.root_pose),
      fed_(contacts_.rootPointsWorld(input.root_pose), contacts_.movingPointCount()),
      force_(settings_.force_degree,
             BSpline::clampedUniformKnots(settings_.force_degree, settings_.force_control_points, motion_.t0(),
                                          motion_.t1()),
             Eigen::MatrixXd::Zero(3 * contacts_.pointCount() - 6, settings_.force_control_points)),
      order_(settings_.taylor_order),
      reduced_(static_cast<int>(contacts_.reducedDimension())) {
  const Model& model = *model_;
  for (const Eigen::Index s : contacts_.order()) {
    const ContactSurface& surf = contacts_.surface(s);
    for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
      links_.push_back(model.linkPoint(surf.link, surf.points.col(i)));
      axes_.push_back(surf.axes);
      surface_of_point_.push_back(static_cast<int>(s));
      index_in_surface_.push_back(static_cast<int>(i));
    }
  }
  reference_force_ = model.weight() / static_cast<double>(contacts_.pointCount());
  if (!(reference_force_ > 0.0)) reference_force_ = 1.0;
  buildIntervals();
  expandOrder();
  buildCosts();
}

bool ForceExpansion::serves(const ForceOptimizationInput& input) const {
  return input.model.get() == model_.get() && input.root_link == root_link_ && input.root_pose.matrix() == root_pose_ &&
         sameGeometry(input.contacts, contacts_) && sameSpline(input.motion, motion_) &&
         sameDiscretization(input.settings, settings_);
}

void ForceExpansion::buildIntervals() {
  const std::vector<double> breaks = mergeBreakpoints({motion_.breakpoints(), force_.breakpoints()});
  const std::vector<double>& fixed = settings_.interval_boundaries;
  const auto bounds = fixed.empty() ? subdivideIntervals(breaks, settings_.max_interval_length)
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
    iv.motion_span = motion_.spanOfInterval(iv.t_a, iv.t_b);
    iv.force_span = force_.spanOfInterval(iv.t_a, iv.t_b);
    iv.first_control_point = force_.firstControlPoint(iv.force_span);
    iv.first_variable = static_cast<Eigen::Index>(iv.first_control_point) * reduced_;
    iv.local_variables = static_cast<Eigen::Index>(p + 1) * reduced_;
    iv.force_span_matrix = force_.spanPolynomialMatrix(iv.force_span, iv.t_mid);
  }
}

// Compile-time dispatch over kMinTaylorOrder..kMaxTaylorOrder (validate() checked the range).
void ForceExpansion::expandOrder() {
  static_assert(kMinTaylorOrder == 3 && kMaxTaylorOrder == 7, "one case per supported Taylor order");
  switch (order_) {
    case 3: return expand<3>();
    case 4: return expand<4>();
    case 5: return expand<5>();
    case 6: return expand<6>();
    case 7: return expand<7>();
    default: throw LogicError("ForceExpansion: Taylor order " + std::to_string(order_) + " passed validation");
  }
}

// Columns (local variable indices) the force of a point depends on: all of f~ for a root point
// (its force balances the others'), its own three components of f~ for a moving point.
std::vector<Eigen::Index> ForceExpansion::pointColumns(int point) const {
  const int root_points = static_cast<int>(contacts_.rootPointCount());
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

// Per interval: the jets of d_f (eq. 8) and of the moving points, Z(q(t)) and Y d_f (eq. 11), then
// every point's affine force model in the world and in its surface frame.
template <int K>
void ForceExpansion::expand() {
  const Model& model = *model_;
  const int points = pointCount();
  const auto root_points = static_cast<std::ptrdiff_t>(contacts_.rootPointCount());
  const std::vector<LinkPoint> moving_points(links_.begin() + root_points, links_.end());
  IntervalJets<K> jets(model, 3 * points, reduced_);
  std::vector<std::vector<Eigen::Index>> columns(static_cast<std::size_t>(points));  // the same on every interval
  for (int r = 0; r < points; ++r) columns[static_cast<std::size_t>(r)] = pointColumns(r);
  for (IntervalTaylorModel& iv : intervals_) {
    kinematicJets<K>(model, root_, motion_, iv, moving_points, jets);
    fedJets<K>(fed_, jets);
    iv.wrench = wrenchCoefficients<K>(jets.kinematics.wrench);
    iv.points.clear();
    iv.points.resize(static_cast<std::size_t>(points));
    for (int r = 0; r < points; ++r) {
      PointTaylorModel& point_model = iv.points[static_cast<std::size_t>(r)];
      point_model.point = r;
      point_model.columns = columns[static_cast<std::size_t>(r)];
      worldForceModel<K>(r, reduced_, force_.degree(), iv.force_span_matrix, jets.null_space, jets.particular,
                         point_model);
      const Pose<Jet<K>> pose = framePose(model, jets.data, links_[static_cast<std::size_t>(r)].link);
      surfaceForceModel<K>(surfaceFrameCoefficients<K>(pose, axes_[static_cast<std::size_t>(r)]), point_model);
    }
  }
}

// Per interval: the exact integral of |f|^2 over the Taylor model (a quadratic in the local
// variables, every point's L^T G L, L^T G o, o^T G o) plus the regularization.
void ForceExpansion::buildCosts() {
  const int K = order_;
  const double rho = settings_.regularization;
  costs_.resize(intervals_.size());
  // Workspaces sized once: the largest point block (a root point's, all local variables).
  Eigen::Index max_columns = 0;
  for (const IntervalTaylorModel& iv : intervals_)
    for (const PointTaylorModel& point_model : iv.points)
      max_columns = std::max(max_columns, static_cast<Eigen::Index>(point_model.columns.size()));
  Eigen::MatrixXd gram(K + 1, K + 1), gram_linear(K + 1, max_columns), point_A(max_columns, max_columns);
  Eigen::VectorXd point_b(max_columns), offset(K + 1);
  // The points whose force depends on all local variables (the root surface's) share their
  // columns: their 3 (K+1)-row blocks are stacked, so that sum L^T G L is one product with a long
  // inner dimension (measured: the per-point rank-(K+1) products were ~15 % of the flagship).
  const auto full_points = static_cast<Eigen::Index>(contacts_.rootPointCount());
  Eigen::MatrixXd stacked_linear(3 * full_points * (K + 1), max_columns);
  Eigen::MatrixXd stacked_gram_linear(3 * full_points * (K + 1), max_columns);
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const IntervalTaylorModel& iv = intervals_[i];
    IntervalCost& ic = costs_[i];
    const Eigen::Index local = iv.local_variables;
    ic.A.setZero(local, local);
    ic.b.setZero(local);
    ic.c = 0.0;
    momentMatrix(iv.h, gram);
    Eigen::Index stacked_rows = 0;
    for (const PointTaylorModel& point_model : iv.points) {
      const auto columns = static_cast<Eigen::Index>(point_model.columns.size());
      if (columns == local && point_model.columns.front() == 0 && point_model.columns.back() == local - 1 &&
          stacked_rows + 3 * (K + 1) <= stacked_linear.rows()) {
        // point_model.columns = 0 .. local - 1 (pointColumns of a root point): stacked, added below.
        for (int a = 0; a < 3; ++a) {
          const Eigen::MatrixXd& L = point_model.world_linear[static_cast<std::size_t>(a)];
          offset = point_model.world_offset.row(a).transpose();
          auto l = stacked_linear.block(stacked_rows, 0, K + 1, local);
          auto gl = stacked_gram_linear.block(stacked_rows, 0, K + 1, local);
          l = L;
          gl.noalias() = gram * L;
          ic.b.noalias() += gl.transpose() * offset;
          ic.c += offset.dot(gram * offset);
          stacked_rows += K + 1;
        }
        continue;
      }
      auto al = point_A.topLeftCorner(columns, columns);
      auto bl = point_b.head(columns);
      auto gl = gram_linear.leftCols(columns);
      al.setZero();
      bl.setZero();
      for (int a = 0; a < 3; ++a) {
        const Eigen::MatrixXd& L = point_model.world_linear[static_cast<std::size_t>(a)];
        offset = point_model.world_offset.row(a).transpose();
        gl.noalias() = gram * L;
        // L^T G L is symmetric: its lower triangle only (half the products).
        al.triangularView<Eigen::Lower>() += L.transpose() * gl;
        bl.noalias() += gl.transpose() * offset;
        ic.c += offset.dot(gram * offset);
      }
      // point_model.columns increases with the local index, so the lower triangle maps into ic.A's.
      for (Eigen::Index v = 0; v < columns; ++v) {
        const Eigen::Index cv = point_model.columns[static_cast<std::size_t>(v)];
        ic.b(cv) += bl(v);
        for (Eigen::Index u = v; u < columns; ++u) ic.A(point_model.columns[static_cast<std::size_t>(u)], cv) += al(u, v);
      }
    }
    if (stacked_rows > 0)  // L^T G L is symmetric: its lower triangle only
      ic.A.triangularView<Eigen::Lower>() += stacked_linear.topLeftCorner(stacked_rows, local).transpose() *
                                             stacked_gram_linear.topLeftCorner(stacked_rows, local);
    for (Eigen::Index v = 0; v < local; ++v)
      for (Eigen::Index u = v + 1; u < local; ++u) ic.A(v, u) = ic.A(u, v);
    if (rho > 0.0 && force_.degree() >= 2) addRegularization(iv, force_.degree(), reduced_, rho, ic.A);
  }
}

std::vector<std::pair<double, double>> ForceExpansion::intervalBounds() const {
  std::vector<std::pair<double, double>> b;
  b.reserve(intervals_.size());
  for (const auto& iv : intervals_) b.emplace_back(iv.t_a, iv.t_b);
  return b;
}

BSpline ForceExpansion::forceSpline(const Eigen::VectorXd& x) const {
  if (x.size() != numVariables())
    throw InputError("forceSpline: " + std::to_string(x.size()) + " variables, expected " +
                     std::to_string(numVariables()));
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(x.data(), reduced_, controlPoints());
  return BSpline(force_.degree(), force_.knots(), P);
}

Eigen::VectorXd ForceExpansion::variablesOf(const BSpline& s) const {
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
  const auto column_count = static_cast<Eigen::Index>(columns.size());
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd& L = linear[static_cast<std::size_t>(a)];
    for (int m = 0; m < n; ++m) {
      double s = offset(a, m);
      for (Eigen::Index c = 0; c < column_count; ++c) s += L(m, c) * x_local[column[c]];
      out(a, m) = s;
    }
  }
}

}  // namespace

void ForceExpansion::localForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                            Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> u) const {
  affineForceCoefficients(point_model.local_offset, point_model.local_linear, point_model.columns,
                          x.data() + iv.first_variable, order_ + 1, u);
}

void ForceExpansion::worldForceCoefficients(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                            Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> f) const {
  affineForceCoefficients(point_model.world_offset, point_model.world_linear, point_model.columns,
                          x.data() + iv.first_variable, order_ + 1, f);
}

double ForceExpansion::cost(const Eigen::VectorXd& x) const {
  double v = 0.0;
  for (std::size_t i = 0; i < intervals_.size(); ++i) {
    const auto& iv = intervals_[i];
    const auto& ic = costs_[i];
    const auto xl = x.segment(iv.first_variable, iv.local_variables);
    v += xl.dot(ic.A * xl) + 2.0 * ic.b.dot(xl) + ic.c;
  }
  return v;
}

void ForceExpansion::costQuadratic(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& b, double& c) const {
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

Eigen::VectorXd ForceExpansion::unconstrainedMinimizer() const {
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

#include "contacto/trajectory/trajectory_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <span>
#include <utility>

#include "contacto/core/error.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"
#include "contacto/nlp/constraint_set.hpp"
#include "contacto/nlp/cost_term.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/polynomial.hpp"
#include "contacto/spline/gauss_legendre.hpp"
#include "contacto/trajectory/free_duration.hpp"
#include "contacto/trajectory/spline_costs.hpp"
#include "contacto/trajectory/initial_guess.hpp"
#include "contacto/trajectory/trajectory_formulation.hpp"

namespace contacto {

namespace {
constexpr int K = kTrajectoryOrder;
constexpr int R = K + 1;
constexpr double kInf = std::numeric_limits<double>::infinity();

// BLAS's symmetric rank-k update (Fortran interface; the runtime BLAS of IPOPT and MUMPS), with the
// hidden lengths of its two character arguments that gfortran-built BLAS expect.
extern "C" void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* beta, double* c, const int* ldc,
                       std::size_t uplo_len, std::size_t trans_len);

/// upper(C) += A A^T, A = the leading m x k block of `a`, C = the leading m x m block of `c`.
void rankUpdateUpper(const Eigen::MatrixXd& a, Eigen::Index m, Eigen::Index k, Eigen::MatrixXd& c) {
  const int mm = static_cast<int>(m), kk = static_cast<int>(k), lda = static_cast<int>(a.rows()),
            ldc = static_cast<int>(c.rows());
  const double one = 1.0;
  dsyrk_("U", "N", &mm, &kk, &one, a.data(), &lda, &one, c.data(), &ldc, 1, 1);
}

double power(double x, int m) {
  double r = 1.0;
  for (int i = 0; i < m; ++i) r *= x;
  return r;
}
}  // namespace

// ---- setup --------------------------------------------------------------------------------------

TrajectorySetup::TrajectorySetup(const Model& model_, FixedRoot root_, ContactSet contacts_, Eigen::VectorXd q0_,
                                 const TrajectorySettings& settings_)
    : model(model_),
      root(std::move(root_)),
      contact_set(std::move(contacts_)),
      contacts(model_, contact_set, root.rootLinkPose()),
      q0(std::move(q0_)),
      settings(settings_),
      nq(model_.nq()) {
  const TrajectorySettings& s = settings;
  if (s.intervals < 1 || s.intervals > 200) throw InputError("trajectory: intervals must be in 1..200");
  if (s.joint_degree < 3 || s.joint_degree > 7) throw InputError("trajectory: joint degree must be in 3..7");
  if (s.force_degree < 1 || s.force_degree > 7) throw InputError("trajectory: force degree must be in 1..7");
  if (!(s.duration > 0.0) || !std::isfinite(s.duration)) throw InputError("trajectory: duration must be > 0");
  validateFreeDuration(s);  // free_duration.hpp
  if (!(s.drift_tolerance > 0.0)) throw InputError("trajectory: drift tolerance must be > 0");
  if (!(s.com_tolerance > 0.0)) throw InputError("trajectory: CoM tolerance must be > 0");
  if (!(s.friction_margin >= 0.0) || !std::isfinite(s.friction_margin)) throw InputError("trajectory: friction margin must be >= 0");
  if (s.formulation == ConstraintFormulation::Sampled && !(s.samples_per_interval >= 1 && s.samples_per_interval <= 64))
    throw InputError("trajectory: samples per interval must be in 1..64");
  // The solve's defaults, checked here so that the error names them (SolverSettings and
  // ExchangeSettings would name their own fields, which the caller did not set).
  if (!(s.default_warm_start_bound_push > 0.0 && s.default_warm_start_bound_push < 0.5))
    throw InputError("trajectory: default_warm_start_bound_push must be in (0, 0.5)");
  if (!(s.default_tail_mu > 0.0 && std::isfinite(s.default_tail_mu)))
    throw InputError("trajectory: default_tail_mu must be a finite number > 0");
  if (!(s.default_new_cut_multiplier > 0.0 && std::isfinite(s.default_new_cut_multiplier)))
    throw InputError("trajectory: default_new_cut_multiplier must be a finite number > 0");
  if (!(s.default_intermediate_tolerance > 0.0 && std::isfinite(s.default_intermediate_tolerance)))
    throw InputError("trajectory: default_intermediate_tolerance must be a finite number > 0");
  if (q0.size() != nq || !q0.allFinite()) throw InputError("trajectory: initial posture has the wrong size or is not finite");
  joint_control_points = s.intervals + s.joint_degree;
  force_control_points = s.intervals + s.force_degree;
  if (joint_control_points < kFixedFront + 3) throw InputError("trajectory: too few joint control points");
  knots_q = BSpline::clampedUniformKnots(s.joint_degree, joint_control_points, 0.0, 1.0);
  knots_f = BSpline::clampedUniformKnots(s.force_degree, force_control_points, 0.0, 1.0);
  for (int i = 0; i <= s.intervals; ++i) cuts.push_back(static_cast<double>(i) / s.intervals);
  const int k = static_cast<int>(contacts.points.size());
  force_scale = model.totalMass() * model.gravity().norm() / k;

  Data<double> d(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
  const Vector6<double> df = newtonEulerWrench(model, root, d, q0, zero, zero);
  com_target = centerOfMass(model, d) + s.com_offset;
  // Held points: three per non-root surface (the drift check's points).
  for (Eigen::Index sfc = 0; sfc < contact_set.surfaceCount(); ++sfc) {
    if (sfc == contact_set.rootIndex()) continue;
    const std::vector<int> idx = driftCheckPoints(contact_set.surface(sfc));
    for (int j : idx) {
      // contacts.points is in parametrization order: find the point of surface sfc, index j.
      int found = -1, count = 0;
      for (std::size_t p = 0; p < contacts.points.size(); ++p)
        if (contacts.surface[p] == static_cast<int>(sfc)) {
          if (count == j) found = static_cast<int>(p);
          ++count;
        }
      if (found < 0) throw LogicError("trajectory: held point not found");
      held_points.push_back(found);
    }
  }
  held_start.resize(3, static_cast<Eigen::Index>(held_points.size()));
  for (std::size_t h = 0; h < held_points.size(); ++h)
    held_start.col(static_cast<Eigen::Index>(h)) =
        pointPosition(model, d, contacts.points[static_cast<std::size_t>(held_points[h])]);
  // Both position methods hold [q_min + m, q_max - m] (m = limit_margin): a narrower range leaves
  // no feasible posture, which IPOPT would only report as an invalid problem or infeasibility.
  if (s.limits.positions)
    for (int c = 0; c < nq; ++c) {
      const double lo = model.lowerLimits()[c], hi = model.upperLimits()[c];
      if (std::isfinite(lo) && std::isfinite(hi) && !(hi - lo > 2.0 * s.limit_margin))
        throw InputError("trajectory: joint " + model.jointNames()[static_cast<std::size_t>(c)] + ": its range [" +
                         std::to_string(lo) + ", " + std::to_string(hi) +
                         "] is not wider than twice the joint limit margin (" + std::to_string(s.limit_margin) +
                         " rad or m each side): the position limits cannot hold; widen it in the URDF or turn "
                         "the position limits off (limits.positions: false)");
    }
  if (s.limit_method == TrajectoryLimitMethod::Exact)
    for (int c = 0; c < nq; ++c) {
      if (s.limits.positions && (std::isfinite(model.lowerLimits()[c]) || std::isfinite(model.upperLimits()[c])))
        position_joints.push_back(c);
      const double v = s.limits.velocity_scale * model.velocityLimits()[c];
      if (s.limits.velocities && std::isfinite(v) && v > 0.0) velocity_joints.push_back(c);
    }
  if (s.limits.torques)
    for (int c = 0; c < nq; ++c) {
      const double e = model.effortLimits()[c];
      if (std::isfinite(e) && e > 0.0) torque_joints.push_back(c);
    }
  // Static minimum-norm forces consistent with Newton–Euler at q0: f~ = argmin |Y d_f + Z f~|.
  const int kf = contacts.root_points;
  Eigen::Matrix3Xd moving(3, k - kf);
  for (int j = 0; j < k - kf; ++j) moving.col(j) = pointPosition(model, d, contacts.points[static_cast<std::size_t>(kf + j)]);
  Eigen::MatrixXd Z(3 * k, contacts.reduced_dimension);
  contacts.fed.nullSpaceMatrix(moving, Z);
  Eigen::VectorXd y(3 * k);
  contacts.fed.particularForces(df, y);
  initial_force = -(Z.transpose() * Z).ldlt().solve(Z.transpose() * y);
  validateTracking(*this);  // reference cost and pose goals (tracking.hpp)
}

// ---- evaluation ---------------------------------------------------------------------------------

TrajectoryEvaluation::TrajectoryEvaluation(std::shared_ptr<const TrajectorySetup> setup)
    : setup_(std::move(setup)),
      Q_(setup_->settings.joint_degree, setup_->knots_q, setup_->q0.replicate(1, setup_->joint_control_points)),
      F_(setup_->settings.force_degree, setup_->knots_f,
         setup_->initial_force.replicate(1, setup_->force_control_points)) {
  const TrajectorySetup& s = *setup_;
  if (s.settings.start_from_reference) Q_.setControlPoints(referenceControlPoints(s));  // initial_guess.hpp
  P_ = Q_.controlPoints();
  PF_ = F_.controlPoints();
  for (int i = 0; i < s.intervalCount(); ++i) {
    kin_.push_back(std::make_unique<Kin>(s.model, s.root, s.contacts.points, Q_.degree()));
    forces_.push_back(std::make_unique<Forces>(s.contacts, s.nq, Q_.degree(), F_.degree()));
  }
  q_offset_ = 0;
  f_offset_ = s.jointVariables();
  t_offset_ = s.settings.duration_free ? s.jointVariables() + s.forceVariables() : -1;
  duration_ = s.settings.duration;
  update(initialPoint());
}

void TrajectoryEvaluation::link(const nlp::VariableLayout& vars) {
  const Eigen::Index q = vars.block("C_q").offset, f = vars.block("C_f").offset,
                     t = setup_->settings.duration_free ? vars.block("T").offset : -1;
  // Moved offsets: the next update recomputes. Same offsets (every exchange round's problem): the
  // models at last_x_ stay valid, and the round's first evaluation, at the previous round's
  // solution, is a cache hit.
  if (q != q_offset_ || f != f_offset_ || t != t_offset_) last_x_.resize(0);
  q_offset_ = q;
  f_offset_ = f;
  t_offset_ = t;
}

Eigen::VectorXd TrajectoryEvaluation::initialPoint() const {
  const TrajectorySetup& s = *setup_;
  Eigen::VectorXd x(s.jointVariables() + s.forceVariables() + s.durationVariables());
  const int nq = s.nq, D = s.contacts.reduced_dimension;
  for (int cp = TrajectorySetup::kFixedFront; cp < s.joint_control_points; ++cp)
    x.segment(static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * nq, nq) = P_.col(cp);
  for (int cp = 0; cp < s.force_control_points; ++cp)
    x.segment(s.jointVariables() + static_cast<Eigen::Index>(cp) * D, D) = PF_.col(cp) / s.force_scale;
  if (s.settings.duration_free) x[x.size() - 1] = s.settings.duration;
  return x;
}

void TrajectoryEvaluation::setSplines(Eigen::Ref<const Eigen::VectorXd> x) {
  const TrajectorySetup& s = *setup_;
  const int nq = s.nq, D = s.contacts.reduced_dimension;
  for (int cp = TrajectorySetup::kFixedFront; cp < s.joint_control_points; ++cp)
    P_.col(cp) = x.segment(q_offset_ + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * nq, nq);
  Q_.setControlPoints(P_);
  for (int cp = 0; cp < s.force_control_points; ++cp)
    PF_.col(cp) = s.force_scale * x.segment(f_offset_ + static_cast<Eigen::Index>(cp) * D, D);
  F_.setControlPoints(PF_);
  duration_ = t_offset_ >= 0 ? x[t_offset_] : s.settings.duration;
}

void TrajectoryEvaluation::expandInterval(int i) {
  const TrajectorySetup& s = *setup_;
  const double sa = s.cuts[static_cast<std::size_t>(i)], sb = s.cuts[static_cast<std::size_t>(i) + 1];
  Kin& kin = *kin_[static_cast<std::size_t>(i)];
  Forces& f = *forces_[static_cast<std::size_t>(i)];
  expandWithDerivatives<K>(s.model, s.root, Q_, sa, sb, duration_, kin);
  forcesWithDerivatives<K>(s.model, s.root, s.contacts, F_, sa, sb, kin, f);
  torquesWithDerivatives<K>(s.model, s.root, f.world_matrix, kin);
}

void TrajectoryEvaluation::update(Eigen::Ref<const Eigen::VectorXd> x) {
  if (last_x_.size() == x.size() && last_x_ == x) return;
  if (!x.allFinite()) throw NumericError("trajectory: non-finite variables");
  last_x_ = x;
  setSplines(x);
  for (int i = 0; i < setup_->intervalCount(); ++i) expandInterval(i);
  ++updates_;
}

void TrajectoryEvaluation::probe(Eigen::Ref<const Eigen::VectorXd> x, int interval, int cp, int joint, double delta) {
  last_x_.resize(0);
  setSplines(x);
  P_(joint, cp) += delta;
  Q_.setControlPoints(P_);
  expandInterval(interval);
}

Eigen::Index TrajectoryEvaluation::qColumn(int interval, int local) const {
  const int nq = setup_->nq;
  const int cp = kin(interval).basis.first + local / nq;
  if (cp < TrajectorySetup::kFixedFront) return -1;
  return q_offset_ + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * nq + local % nq;
}

Eigen::Index TrajectoryEvaluation::fColumn(int interval, int local) const {
  return f_offset_ + static_cast<Eigen::Index>(forces(interval).force_basis.first) * setup_->contacts.reduced_dimension +
         local;
}

// ---- families -----------------------------------------------------------------------------------

TrajectoryFamily::TrajectoryFamily(TrajectoryFamilyKind kind, TrajectoryEvaluation& evaluation)
    : kind_(kind), evaluation_(evaluation) {
  const TrajectorySetup& s = evaluation.setup();
  for (int i = 0; i < s.intervalCount(); ++i) {
    switch (kind) {
      case TrajectoryFamilyKind::Friction:
        for (int p = 0; p < static_cast<int>(s.contacts.points.size()); ++p)
          for (FrictionFunction fn : frictionFunctions(s.settings.friction)) slots_.push_back({i, p, static_cast<int>(fn)});
        break;
      case TrajectoryFamilyKind::Torque:
        for (int c : s.torque_joints) slots_.push_back({i, c, +1}), slots_.push_back({i, c, -1});
        break;
      case TrajectoryFamilyKind::Drift:
        for (int h = 0; h < static_cast<int>(s.held_points.size()) * 3; ++h)
          slots_.push_back({i, h, +1}), slots_.push_back({i, h, -1});
        break;
      case TrajectoryFamilyKind::Position:
        for (int c : s.position_joints) {
          if (std::isfinite(s.model.upperLimits()[c])) slots_.push_back({i, c, +1});
          if (std::isfinite(s.model.lowerLimits()[c])) slots_.push_back({i, c, -1});
        }
        break;
      case TrajectoryFamilyKind::Velocity:
        for (int c : s.velocity_joints) slots_.push_back({i, c, +1}), slots_.push_back({i, c, -1});
        break;
    }
  }
  buildSupports();
}

namespace {
/// Coordinates on the path from the root body to contact point p's body (ascending).
std::vector<int> pathCoordinates(const TrajectorySetup& s, const TrajectoryEvaluation::Kin& kin, std::size_t p) {
  std::vector<int> c;
  const int step = kin.partials.point_step[p];
  if (step >= 0)
    for (int n : kin.partials.path_steps[static_cast<std::size_t>(step)])
      c.push_back(s.root.steps()[static_cast<std::size_t>(n)].coordinate);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}
}  // namespace

void TrajectoryFamily::buildSupports() {
  const TrajectorySetup& s = evaluation_.setup();
  const TrajectoryEvaluation::Kin& kin = evaluation_.kin(0);  // the tree's structure: every interval's
  const int nq = s.nq, D = s.contacts.reduced_dimension, kf = s.contacts.root_points, n2 = 3 * kf - 6;
  const int fc = (s.settings.force_degree + 1) * D;
  std::vector<int> every(static_cast<std::size_t>(nq)), everyForce(static_cast<std::size_t>(fc));
  for (int c = 0; c < nq; ++c) every[static_cast<std::size_t>(c)] = c;
  for (int c = 0; c < fc; ++c) everyForce[static_cast<std::size_t>(c)] = c;
  // The local force columns of moving point j's f~ components (kk D + n2 + 3 j + a).
  auto movingForceColumns = [&](int j, std::vector<int>& out) {
    for (int kk = 0; kk <= s.settings.force_degree; ++kk)
      for (int a = 0; a < 3; ++a) out.push_back(kk * D + n2 + 3 * j + a);
  };
  const int points = static_cast<int>(s.contacts.points.size());
  switch (kind_) {
    case TrajectoryFamilyKind::Friction:
      for (int p = 0; p < points; ++p) {
        if (p < kf) {
          joint_support_.push_back(every);
          force_support_.push_back(everyForce);
        } else {
          joint_support_.push_back(pathCoordinates(s, kin, static_cast<std::size_t>(p)));
          force_support_.emplace_back();
          movingForceColumns(p - kf, force_support_.back());
        }
      }
      break;
    case TrajectoryFamilyKind::Torque:
      joint_support_.assign(static_cast<std::size_t>(nq), {});
      force_support_.assign(static_cast<std::size_t>(nq), {});
      for (const auto& [i, j] : kin.partials.torque_pairs) joint_support_[static_cast<std::size_t>(i)].push_back(j);
      for (int j = 0; j < points - kf; ++j)  // d tau_i / d f_j = -(J_j^T)_i: coordinate i on point j's path
        for (int c : pathCoordinates(s, kin, static_cast<std::size_t>(kf + j)))
          movingForceColumns(j, force_support_[static_cast<std::size_t>(c)]);
      break;
    case TrajectoryFamilyKind::Drift:
      for (int h = 0; h < static_cast<int>(s.held_points.size()); ++h)
        for (int a = 0; a < 3; ++a) {
          joint_support_.push_back(pathCoordinates(s, kin, static_cast<std::size_t>(s.held_points[static_cast<std::size_t>(h)])));
          force_support_.emplace_back();
        }
      break;
    case TrajectoryFamilyKind::Position:
    case TrajectoryFamilyKind::Velocity:
      for (int c = 0; c < nq; ++c) joint_support_.push_back({c}), force_support_.emplace_back();
      break;
  }
  for (auto* list : {&joint_support_, &force_support_})
    for (auto& v : *list) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    }
}

std::string_view TrajectoryFamily::name() const {
  switch (kind_) {
    case TrajectoryFamilyKind::Friction: return "friction";
    case TrajectoryFamilyKind::Torque: return "torque";
    case TrajectoryFamilyKind::Drift: return "drift";
    case TrajectoryFamilyKind::Position: return "joint_position";
    case TrajectoryFamilyKind::Velocity: return "joint_velocity";
  }
  return "?";
}

double TrajectoryFamily::halfWidth(std::size_t slot) const {
  return evaluation_.kin(slots_[slot].interval).basis.half_width;
}

TrajectoryFamily::Form TrajectoryFamily::form(const Slot& slot, const sip::Cut& cut) const {
  const TrajectorySetup& s = evaluation_.setup();
  Form f;
  switch (kind_) {
    case TrajectoryFamilyKind::Friction: {
      const auto fn = static_cast<FrictionFunction>(slot.function);
      const double mu = s.contacts.mu[static_cast<std::size_t>(slot.item)];
      f.components = 3;
      f.scale = 1.0 / s.force_scale;
      f.offset = -s.settings.friction_margin;  // [N]: the row is (w . u - margin) / W
      f.weights = fn == FrictionFunction::Cone ? coneTangentPlaneWeights(mu, cut.hasDirection() ? cut.direction : 0.0)
                                               : frictionWeights(fn, mu);
      break;
    }
    case TrajectoryFamilyKind::Torque: {
      const double limit = s.settings.limits.torque_scale * s.model.effortLimits()[slot.item];
      f.offset = 1.0 - s.settings.torque_margin;  // the Taylor model's remainder, as for the drift
      f.weights[0] = -slot.function / limit;
      break;
    }
    case TrajectoryFamilyKind::Drift: {
      const int h = slot.item / 3, a = slot.item % 3;
      const double eps = s.settings.drift_tolerance;
      // (1 - margin): the row is the Taylor model of the drift; the margin covers its remainder.
      f.offset = 1.0 - s.settings.drift_margin + slot.function * s.held_start(a, h) / eps;
      f.weights[0] = -slot.function / eps;
      break;
    }
    case TrajectoryFamilyKind::Position:  // q_max - q or q - q_min [rad or m]
      f.offset = (slot.function > 0 ? s.model.upperLimits()[slot.item] : -s.model.lowerLimits()[slot.item]) -
                 s.settings.limit_margin;
      f.weights[0] = -slot.function;
      break;
    case TrajectoryFamilyKind::Velocity: {  // 1 -+ Q_s / (v_max T)
      const double v = s.settings.limits.velocity_scale * s.model.velocityLimits()[slot.item];
      f.offset = 1.0 - s.settings.limit_margin;
      f.weights[0] = -slot.function / (v * evaluation_.duration());
      break;
    }
  }
  return f;
}

double TrajectoryFamily::coefficient(const Slot& slot, int a, int m) const {
  switch (kind_) {
    case TrajectoryFamilyKind::Friction: return evaluation_.forces(slot.interval).local[static_cast<std::size_t>(slot.item)][a][m];
    case TrajectoryFamilyKind::Torque: return evaluation_.kin(slot.interval).torque[slot.item][m];
    case TrajectoryFamilyKind::Drift: {
      const int h = slot.item / 3, ax = slot.item % 3;
      const int p = evaluation_.setup().held_points[static_cast<std::size_t>(h)];
      return evaluation_.kin(slot.interval).points[static_cast<std::size_t>(p)][ax][m];
    }
    // q and Q_s on the interval: exact polynomials (taylor(c, j) = sum_k B(j, k) P_{first+k, c}).
    case TrajectoryFamilyKind::Position: return evaluation_.kin(slot.interval).taylor(slot.item, m);
    case TrajectoryFamilyKind::Velocity: return (m + 1) * evaluation_.kin(slot.interval).taylor(slot.item, m + 1);
  }
  return 0.0;
}

void TrajectoryFamily::marginPolynomial(const Slot& slot, const sip::Cut& cut, double* c) const {
  const Form f = form(slot, cut);
  for (int m = 0; m <= K; ++m) {
    double v = m == 0 ? f.offset : 0.0;
    for (int a = 0; a < f.components; ++a) v += f.weights[a] * coefficient(slot, a, m);
    c[m] = f.scale * v;
  }
}

void TrajectoryFamily::rowValue(const Slot& slot, const sip::Cut& cut, double& value) const {
  double c[R];
  marginPolynomial(slot, cut, c);
  value = poly::evaluate(std::span<const double>(c, R), cut.tau);
}

void TrajectoryFamily::rowGradient(const Slot& slot, const sip::Cut& cut, Eigen::Ref<Eigen::VectorXd> gq,
                                   Eigen::Ref<Eigen::VectorXd> gf) const {
  const Form f = form(slot, cut);
  double pw[R];
  for (int m = 0; m <= K; ++m) pw[m] = power(cut.tau, m);
  const TrajectoryEvaluation::Kin& kin = evaluation_.kin(slot.interval);
  const TrajectoryEvaluation::Forces& F = evaluation_.forces(slot.interval);
  const TrajectorySetup& st = evaluation_.setup();  // C_f is in units of W
  // The row is v . (the quantity's Taylor coefficient rows) with v[a R + m] = scale w_a tau^m: one
  // transposed product with the Jacobian rows (contiguous down each column), not a row-by-row sum.
  Eigen::Matrix<double, 3 * R, 1> v;
  for (int a = 0; a < f.components; ++a)
    for (int m = 0; m <= K; ++m) v[a * R + m] = f.scale * f.weights[a] * pw[m];
  const auto vr = v.head(f.components * R);
  switch (kind_) {
    case TrajectoryFamilyKind::Friction: {
      const auto p = static_cast<std::size_t>(slot.item);
      gq.noalias() = F.local_q[p].transpose() * vr;
      gf.noalias() = F.local_f[p].transpose() * (st.force_scale * vr);
      return;
    }
    case TrajectoryFamilyKind::Torque:
      gq.noalias() = kin.torque_x.middleRows(slot.item * R, R).transpose() * vr;
      gf.noalias() = F.torque_f.middleRows(slot.item * R, R).transpose() * (st.force_scale * vr);
      return;
    case TrajectoryFamilyKind::Drift: {
      const int h = slot.item / 3, ax = slot.item % 3;
      const auto p = static_cast<std::size_t>(st.held_points[static_cast<std::size_t>(h)]);
      gq.noalias() = kin.points_x[p].middleRows(ax * R, R).transpose() * vr;
      gf.setZero();
      return;
    }
    case TrajectoryFamilyKind::Position:
    case TrajectoryFamilyKind::Velocity: {
      gq.setZero();
      gf.setZero();
      const bool position = kind_ == TrajectoryFamilyKind::Position;
      const int nq = st.nq;
      for (int m = 0; m <= K; ++m) {
        const double c = vr[m];
        if (c == 0.0) continue;
        const int j = position ? m : m + 1;
        const double factor = position ? 1.0 : m + 1.0;
        for (int k = 0; k < kin.basis.coefficients.cols(); ++k) gq[k * nq + slot.item] += c * factor * kin.basis.coefficients(j, k);
      }
      return;
    }
  }
}

void TrajectoryFamily::initialCuts(const Eigen::VectorXd& x, std::vector<sip::Cut>& cuts) const {
  evaluation_.update(x);
  cuts.clear();
  for (const Slot& slot : slots_) {
    sip::Cut cut;
    cut.tau = 0.0;
    if (kind_ == TrajectoryFamilyKind::Friction && static_cast<FrictionFunction>(slot.function) == FrictionFunction::Cone) {
      const double u1 = coefficient(slot, 0, 0), u2 = coefficient(slot, 1, 0);
      cut.direction = std::atan2(u2, u1);
    }
    cuts.push_back(cut);
  }
}

bool TrajectoryFamily::seedsInitialCuts() const {
  return kind_ == TrajectoryFamilyKind::Friction || kind_ == TrajectoryFamilyKind::Drift ||
         evaluation_.setup().settings.seed_limit_cuts;
}

void TrajectoryFamily::scanSlot(std::size_t s, sip::ExchangeRule rule, std::vector<sip::Candidate>& out) const {
  const Slot& slot = slots_[s];
  const double h = halfWidth(s);
  out.clear();
  const bool cone =
      kind_ == TrajectoryFamilyKind::Friction && static_cast<FrictionFunction>(slot.function) == FrictionFunction::Cone;
  if (!cone) {
    double c[R];
    marginPolynomial(slot, sip::Cut{}, c);
    const std::span<const double> cs(c, R);
    const poly::IntervalMinimum lo = poly::intervalMinimum(cs, -h, h);
    out.push_back({sip::Cut{lo.argmin}, lo.value, true});
    if (rule == sip::ExchangeRule::EveryCriticalPoint) {
      double crit[R];
      const int n = poly::criticalPoints(cs, -h, h, std::span<double>(crit, R));
      for (double t : {-h, h}) out.push_back({sip::Cut{t}, poly::evaluate(cs, t), true});
      for (int j = 0; j < n; ++j) out.push_back({sip::Cut{crit[j]}, poly::evaluate(cs, crit[j]), true});
    }
    return;
  }
  // Cone margin (mu u_n - |u_t|) / W: candidates at the critical points of the untruncated product
  // mu^2 u_n^2 - |u_t|^2, both ends and uniform samples; a cut faces u_t there.
  const TrajectorySetup& st = evaluation_.setup();
  const double mu = st.contacts.mu[static_cast<std::size_t>(slot.item)];
  Eigen::Matrix<double, 3, R> u;
  for (int a = 0; a < 3; ++a)
    for (int m = 0; m <= K; ++m) u(a, m) = coefficient(slot, a, m);
  double prod[2 * K + 1];
  frictionCoefficients(FrictionFunction::Cone, mu, u, std::span<double>(prod, 2 * K + 1));
  double crit[2 * K + 1];
  const int n = poly::criticalPoints(std::span<const double>(prod, 2 * K + 1), -h, h, std::span<double>(crit, 2 * K + 1));
  auto candidate = [&](double t, bool critical) {
    Eigen::Vector3d v;
    for (int a = 0; a < 3; ++a) {
      double acc = 0.0;
      for (int m = K; m >= 0; --m) acc = acc * t + u(a, m);
      v[a] = acc;
    }
    sip::Candidate c;
    c.cut.tau = t;
    c.cut.direction = std::atan2(v[1], v[0]);
    c.margin = (mu * v[2] - std::hypot(v[0], v[1]) - st.settings.friction_margin) / st.force_scale;
    c.critical = critical;
    out.push_back(c);
  };
  candidate(-h, true);
  candidate(h, true);
  for (int j = 0; j < n; ++j) candidate(crit[j], true);
  constexpr int kSamples = 8;
  for (int j = 1; j < kSamples; ++j) candidate(-h + 2.0 * h * j / kSamples, false);
  if (rule == sip::ExchangeRule::WorstPoint) {
    auto lowest = std::min_element(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.margin < b.margin; });
    const sip::Candidate best = *lowest;
    out.assign(1, best);
  }
}

void TrajectoryFamily::scan(const Eigen::VectorXd& x, sip::ExchangeRule rule, const CandidateVisitor& visit) const {
  evaluation_.update(x);
  std::vector<sip::Candidate> candidates;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    scanSlot(s, rule, candidates);
    visit(s, candidates);
  }
}

std::vector<std::unique_ptr<TrajectoryFamily>> makeTrajectoryFamilies(TrajectoryEvaluation& evaluation) {
  std::vector<std::unique_ptr<TrajectoryFamily>> f;
  f.push_back(std::make_unique<TrajectoryFamily>(TrajectoryFamilyKind::Friction, evaluation));
  if (!evaluation.setup().torque_joints.empty())
    f.push_back(std::make_unique<TrajectoryFamily>(TrajectoryFamilyKind::Torque, evaluation));
  if (!evaluation.setup().held_points.empty())
    f.push_back(std::make_unique<TrajectoryFamily>(TrajectoryFamilyKind::Drift, evaluation));
  if (!evaluation.setup().position_joints.empty())
    f.push_back(std::make_unique<TrajectoryFamily>(TrajectoryFamilyKind::Position, evaluation));
  if (!evaluation.setup().velocity_joints.empty())
    f.push_back(std::make_unique<TrajectoryFamily>(TrajectoryFamilyKind::Velocity, evaluation));
  return f;
}

// ---- components ---------------------------------------------------------------------------------

namespace {

bool gaussNewton(const TrajectoryEvaluation& e) { return e.setup().settings.hessian != TrajectoryHessian::LimitedMemory; }
bool constraintCurvature(const TrajectoryEvaluation& e) {
  return e.setup().settings.hessian == TrajectoryHessian::ExactByDifferences;
}

/// One row per cut of every family, in CutSet order.
class CutRows final : public nlp::ConstraintSet {
 public:
  struct Row {
    const TrajectoryFamily* family;
    TrajectoryFamily::Slot slot;
    sip::Cut cut;
  };
  CutRows(TrajectoryEvaluation& e, std::vector<Row> rows)
      : nlp::ConstraintSet("cuts", Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows.size())),
                           Eigen::VectorXd::Constant(static_cast<Eigen::Index>(rows.size()), kInf)),
        e_(e), rows_(std::move(rows)) {
    const auto& s = e.setup();
    const int qc = (s.settings.joint_degree + 1) * s.nq, fc = (s.settings.force_degree + 1) * s.contacts.reduced_dimension;
    gq_.resize(qc);
    gf_.resize(fc);
    if (constraintCurvature(e)) {
      probe_ = std::make_unique<TrajectoryEvaluation>(e.setupPointer());
      for (auto kind : {TrajectoryFamilyKind::Friction, TrajectoryFamilyKind::Torque, TrajectoryFamilyKind::Drift,
                        TrajectoryFamilyKind::Position, TrajectoryFamilyKind::Velocity})
        probe_families_.push_back(std::make_unique<TrajectoryFamily>(kind, *probe_));
      rows_of_.resize(static_cast<std::size_t>(s.intervalCount()));
      for (std::size_t r = 0; r < rows_.size(); ++r) rows_of_[static_cast<std::size_t>(rows_[r].slot.interval)].push_back(r);
      g0_.resize(qc + fc);
      g1_.resize(qc + fc);
      M_.resize(qc + fc, qc);
    }
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override {
    e_.link(vars);
    if (probe_) probe_->link(vars);
  }
  /// visit(local) for the row's joint columns, ascending: the columns k nq + c of the control
  /// points that are variables (from kFixedFront on) and the coordinates of the row's structural
  /// support (TrajectoryFamily::jointSupport: the others are zero at every x).
  template <class Visit>
  void forEachUsedColumn(const Row& row, Visit&& visit) const {
    const int nq = e_.setup().nq;
    const std::vector<int>& support = row.family->jointSupport(row.slot);
    for (int k = std::max(0, TrajectorySetup::kFixedFront - e_.kin(row.slot.interval).basis.first);
         static_cast<Eigen::Index>(k) * nq < gq_.size(); ++k)
      for (int c : support) visit(static_cast<Eigen::Index>(k) * nq + c);
  }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    for (std::size_t r = 0; r < rows_.size(); ++r) rows_[r].family->rowValue(rows_[r].slot, rows_[r].cut, g[static_cast<Eigen::Index>(r)]);
  }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const int i = rows_[r].slot.interval;
      forEachUsedColumn(rows_[r], [&](Eigen::Index c) { pattern.add(static_cast<Eigen::Index>(r), e_.qColumn(i, static_cast<int>(c))); });
      if (rows_[r].family->dependsOnForces())
        for (int c : rows_[r].family->forceSupport(rows_[r].slot)) pattern.add(static_cast<Eigen::Index>(r), e_.fColumn(i, c));
      if (rows_[r].family->dependsOnDuration()) pattern.add(static_cast<Eigen::Index>(r), e_.tColumn());
    }
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override {
    Eigen::Index n = 0;
    for (const Row& row : rows_) {
      row.family->rowGradient(row.slot, row.cut, gq_, gf_);
      forEachUsedColumn(row, [&](Eigen::Index c) { values[n++] = gq_[c]; });
      if (row.family->dependsOnForces())
        for (int c : row.family->forceSupport(row.slot)) values[n++] = gf_[c];
      if (row.family->dependsOnDuration()) values[n++] = row.family->rowDurationDerivative(row.slot, row.cut);
    }
  }
  // Gauss–Newton strategy: the rows' curvature is neglected (empty Hessian block), or (with
  // ExactByDifferences) sum_r lambda_r d^2 g_r / dx^2 per interval by forward
  // differences of the exact gradients in the interval's joint columns (the rows are linear in C_f:
  // the f-f block is zero; the q-q block is symmetrized).
  bool hasHessian() const override { return gaussNewton(e_); }
  Eigen::Index localColumn(int i, Eigen::Index l) const {
    const Eigen::Index qc = gq_.size();
    return l < qc ? e_.qColumn(i, static_cast<int>(l)) : e_.fColumn(i, static_cast<int>(l - qc));
  }
  template <class Visit>
  void forEachHessianEntry(int i, Visit&& visit) const {
    const Eigen::Index qc = gq_.size(), n = qc + gf_.size();
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b <= std::min(a, qc - 1); ++b) {
        const Eigen::Index ga = localColumn(i, a), gb = localColumn(i, b);
        if (ga < 0 || gb < 0) continue;
        visit(a, b, std::max(ga, gb), std::min(ga, gb));
      }
  }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    if (!probe_) return;
    for (int i = 0; i < e_.setup().intervalCount(); ++i)
      if (!rows_of_[static_cast<std::size_t>(i)].empty())
        forEachHessianEntry(i, [&](Eigen::Index, Eigen::Index, Eigen::Index r, Eigen::Index c) { pattern.add(r, c); });
  }
  /// sum_r lambda_r * gradient of row r (local columns: joint then force) from `families`' evaluation.
  void weightedGradient(int i, Eigen::Ref<const Eigen::VectorXd> lambda, bool fromProbe, Eigen::VectorXd& g) const {
    g.setZero();
    const Eigen::Index qc = gq_.size();
    for (std::size_t r : rows_of_[static_cast<std::size_t>(i)]) {
      const double l = lambda[static_cast<Eigen::Index>(r)];
      if (l == 0.0 || rows_[r].family->linear()) continue;
      const TrajectoryFamily* fam =
          fromProbe ? probe_families_[static_cast<std::size_t>(rows_[r].family->kind())].get() : rows_[r].family;
      fam->rowGradient(rows_[r].slot, rows_[r].cut, gq_, gf_);
      g.head(qc) += l * gq_;
      if (rows_[r].family->dependsOnForces()) g.tail(gf_.size()) += l * gf_;
    }
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override {
    if (!probe_) return;
    const Eigen::VectorXd& x = e_.point();
    const int nq = e_.setup().nq;
    constexpr double kStep = 1e-6;  // rad; forward differences of exact gradients
    Eigen::Index n = 0;
    for (int i = 0; i < e_.setup().intervalCount(); ++i) {
      if (rows_of_[static_cast<std::size_t>(i)].empty()) continue;
      weightedGradient(i, lambda, false, g0_);
      const int first = e_.kin(i).basis.first;
      for (Eigen::Index l = 0; l < M_.cols(); ++l) {
        if (e_.qColumn(i, static_cast<int>(l)) < 0 || g0_.isZero(0.0)) {
          M_.col(l).setZero();
          continue;
        }
        probe_->probe(x, i, first + static_cast<int>(l) / nq, static_cast<int>(l) % nq, kStep);
        weightedGradient(i, lambda, true, g1_);
        M_.col(l) = (g1_ - g0_) / kStep;
      }
      const Eigen::Index qc = gq_.size();
      forEachHessianEntry(i, [&](Eigen::Index a, Eigen::Index b, Eigen::Index, Eigen::Index) {
        values[n++] = a < qc ? 0.5 * (M_(a, b) + M_(b, a)) : M_(a, b);
      });
    }
  }

 private:
  TrajectoryEvaluation& e_;
  std::vector<Row> rows_;
  mutable Eigen::VectorXd gq_, gf_;  // scratch
  // Constraint curvature by differences (ExactByDifferences only).
  std::unique_ptr<TrajectoryEvaluation> probe_;
  std::vector<std::unique_ptr<TrajectoryFamily>> probe_families_;  // by TrajectoryFamilyKind
  std::vector<std::vector<std::size_t>> rows_of_;                   // rows of each interval
  mutable Eigen::VectorXd g0_, g1_;                                 // scratch
  mutable Eigen::MatrixXd M_;                                       // scratch
};

/// |Q_s control points| <= scale v_max T per joint with a finite velocity limit (linear, scaled to +-1).
class VelocityRows final : public nlp::ConstraintSet {
 public:
  struct Row {
    int cp, joint;  // derivative control point i: p (P_{i+1} - P_i) / (u_{i+p+1} - u_{i+1})
    double factor;  // p / (knot difference) / v_max (the row divides by the current T)
  };
  VelocityRows(TrajectoryEvaluation& e, std::vector<Row> rows)
      : nlp::ConstraintSet("velocity_limits",
                           Eigen::VectorXd::Constant(static_cast<Eigen::Index>(rows.size()), -bound(e.setup())),
                           Eigen::VectorXd::Constant(static_cast<Eigen::Index>(rows.size()), bound(e.setup()))),
        e_(e), rows_(std::move(rows)) {}
  // |derivative control point| <= (1 - limit_margin) v_max, the exact velocity rows' margin.
  static double bound(const TrajectorySetup& s) { return 1.0 - s.settings.limit_margin; }
  static std::vector<Row> build(const TrajectorySetup& s) {
    std::vector<Row> rows;
    if (!s.settings.limits.velocities || s.settings.limit_method != TrajectoryLimitMethod::ConvexHull) return rows;
    const int p = s.settings.joint_degree;
    for (int i = 0; i + 1 < s.joint_control_points; ++i) {
      if (i + 1 < TrajectorySetup::kFixedFront) continue;  // both fixed (= q0): zero
      const double dk = s.knots_q[static_cast<std::size_t>(i + p + 1)] - s.knots_q[static_cast<std::size_t>(i + 1)];
      for (int c = 0; c < s.nq; ++c) {
        const double v = s.settings.limits.velocity_scale * s.model.velocityLimits()[c];
        if (!std::isfinite(v) || !(v > 0.0)) continue;
        rows.push_back({i, c, p / dk / v});
      }
    }
    return rows;
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    const Eigen::MatrixXd& P = e_.jointSpline().controlPoints();
    const double T = e_.duration();
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Row& w = rows_[r];
      g[static_cast<Eigen::Index>(r)] = w.factor / T * (P(w.joint, w.cp + 1) - P(w.joint, w.cp));
    }
  }
  Eigen::Index column(int cp, int joint) const {
    return cp < TrajectorySetup::kFixedFront
               ? -1
               : e_.qOffset() + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * e_.setup().nq + joint;
  }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const Row& w = rows_[r];
      if (column(w.cp, w.joint) >= 0) pattern.add(static_cast<Eigen::Index>(r), column(w.cp, w.joint));
      pattern.add(static_cast<Eigen::Index>(r), column(w.cp + 1, w.joint));
      if (e_.tColumn() >= 0) pattern.add(static_cast<Eigen::Index>(r), e_.tColumn());
    }
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override {
    Eigen::Index n = 0;
    const double T = e_.duration();
    const Eigen::MatrixXd& P = e_.jointSpline().controlPoints();
    for (const Row& w : rows_) {
      if (column(w.cp, w.joint) >= 0) values[n++] = -w.factor / T;
      values[n++] = w.factor / T;
      // d/dT of factor (P_{i+1} - P_i) / T = -row / T
      if (e_.tColumn() >= 0) values[n++] = -w.factor / (T * T) * (P(w.joint, w.cp + 1) - P(w.joint, w.cp));
    }
  }

 private:
  TrajectoryEvaluation& e_;
  std::vector<Row> rows_;
};

/// Rest at the end (P_{n-3} - P_{n-1} = 0, P_{n-2} - P_{n-1} = 0) and the CoM goal at Q(1) = P_{n-1}.
class EndRows final : public nlp::ConstraintSet {
 public:
  explicit EndRows(TrajectoryEvaluation& e)
      : nlp::ConstraintSet("end", bounds(e.setup(), -1.0), bounds(e.setup(), 1.0)),
        e_(e), data_(e.setup().model), jc_(3, e.setup().nq) {}
  static Eigen::VectorXd bounds(const TrajectorySetup& s, double sign) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(3 + 2 * s.nq);
    b.head<3>().setConstant(sign * s.settings.com_tolerance);
    return b;
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    e_.update(x);
    const TrajectorySetup& s = e_.setup();
    const Eigen::MatrixXd& P = e_.jointSpline().controlPoints();
    forwardKinematics(s.model, s.root, data_, P.col(s.joint_control_points - 1));
    com_ = centerOfMass(s.model, data_);
    centerOfMassJacobian(s.model, s.root, data_, jc_, com_work_);  // no allocation per call
  }
  Eigen::Index column(int cp, int c) const {
    return e_.qOffset() + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * e_.setup().nq + c;
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    const TrajectorySetup& s = e_.setup();
    const Eigen::MatrixXd& P = e_.jointSpline().controlPoints();
    const int n = s.joint_control_points;
    g.head<3>() = com_ - s.com_target;
    g.segment(3, s.nq) = P.col(n - 3) - P.col(n - 1);
    g.segment(3 + s.nq, s.nq) = P.col(n - 2) - P.col(n - 1);
  }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    const TrajectorySetup& s = e_.setup();
    const int n = s.joint_control_points, nq = s.nq;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < nq; ++c) pattern.add(a, column(n - 1, c));
    for (int c = 0; c < nq; ++c) pattern.add(3 + c, column(n - 3, c)), pattern.add(3 + c, column(n - 1, c));
    for (int c = 0; c < nq; ++c) pattern.add(3 + nq + c, column(n - 2, c)), pattern.add(3 + nq + c, column(n - 1, c));
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index n = 0;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < e_.setup().nq; ++c) v[n++] = jc_(a, c);
    for (int c = 0; c < 2 * e_.setup().nq; ++c) v[n++] = 1.0, v[n++] = -1.0;
  }
  bool hasHessian() const override { return gaussNewton(e_); }

 private:
  TrajectoryEvaluation& e_;
  Data<double> data_;
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd jc_;
  CenterOfMassJacobianWorkspace com_work_;
};

/// w_f int |f|^2 dt / (W^2 k) + w_tau int sum_j (tau_j / tau_max,j)^2 dt / n_tau: Gauss–Legendre
/// (4 nodes per interval) on the Taylor models; dt = T ds.
class EffortCost final : public nlp::CostTerm {
 public:
  explicit EffortCost(TrajectoryEvaluation& e) : nlp::CostTerm("effort"), e_(e) {
    const TrajectorySetup& s = e.setup();
    gaussLegendre(4, nodes_, weights_);
    force_factor_ = s.settings.weight_force / (s.force_scale * s.force_scale * static_cast<double>(s.contacts.points.size()));
    torque_weight_ = Eigen::VectorXd::Zero(s.nq);
    if (s.settings.weight_torque > 0.0 && !s.torque_joints.empty())
      for (int c : s.torque_joints) {
        const double lim = s.model.effortLimits()[c];
        torque_weight_[c] = s.settings.weight_torque / (lim * lim * static_cast<double>(s.torque_joints.size()));
      }
    const int qc = (s.settings.joint_degree + 1) * s.nq, fc = (s.settings.force_degree + 1) * s.contacts.reduced_dimension;
    const Eigen::Index n = qc + fc + s.durationVariables();  // local columns: joint, force (, T)
    local_.resize(n);
    H_.resize(n, n);
    const Eigen::Index outputs = 3 * static_cast<Eigen::Index>(s.contacts.points.size()) + s.nq;
    valid_.reserve(static_cast<std::size_t>(n));
    C_.resize(n, nodes_.size() * outputs);
    Hc_.resize(n, n);
    support_.reserve(static_cast<std::size_t>(n));
    group_mask_.reserve(static_cast<std::size_t>(outputs));
    group_of_.resize(static_cast<std::size_t>(outputs));
    if (constraintCurvature(e)) {
      probe_ = std::make_unique<TrajectoryEvaluation>(e.setupPointer());
      g0_.resize(n);
      g1_.resize(n);
      M_.resize(n, qc);
    }
  }
  void linkWithVariables(const nlp::VariableLayout& vars) override {
    e_.link(vars);
    if (probe_) probe_->link(vars);
  }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  template <class Visit>
  void forEachIntegrand(Visit&& visit) const {
    forEachIntegrand(e_, -1, visit);
  }
  /// The integrands of `ev`'s models, every interval or only interval `only` (>= 0): per quadrature
  /// node, forEachOutput's outputs evaluated there, with the node's weight.
  template <class Visit>
  void forEachIntegrand(const TrajectoryEvaluation& ev, int only, Visit&& visit) const {
    const TrajectorySetup& s = ev.setup();
    const double T = ev.duration();
    for (int i = 0; i < s.intervalCount(); ++i) {
      if (only >= 0 && i != only) continue;
      const double h = ev.kin(i).basis.half_width;
      for (Eigen::Index g = 0; g < nodes_.size(); ++g) {
        const double sig = h * nodes_[g], wg = weights_[g] * h * T;
        forEachOutput(ev, i, [&](int, double weight, const Jet<K>& y, const Eigen::MatrixXd& Jq, const Eigen::MatrixXd& Jf,
                                 const Eigen::VectorXd& JT, Eigen::Index row0) {
          visit(i, sig, wg * weight, y.eval(sig), Jq, Jf, JT, row0);
        });
      }
    }
  }
  /// The integrands' outputs of interval i of `ev` (each force component, each weighted torque):
  /// visit(output index, weight, jet of y, Jq, Jf, JT, first row) with the weight per unit dt (the
  /// quadrature nodes are the caller's).
  template <class Visit>
  void forEachOutput(const TrajectoryEvaluation& ev, int i, Visit&& visit) const {
    const TrajectorySetup& s = ev.setup();
    const auto& kin = ev.kin(i);
    const auto& F = ev.forces(i);
    int o = 0;
    if (force_factor_ > 0.0)
      for (std::size_t p = 0; p < F.world.size(); ++p)
        for (int a = 0; a < 3; ++a, ++o)
          visit(o, force_factor_, F.world[p][a], F.world_q[p], F.world_f[p], F.world_T[p], a * R);
    for (int c = 0; c < s.nq; ++c)
      if (torque_weight_[c] > 0.0) visit(o++, torque_weight_[c], kin.torque[c], kin.torque_x, F.torque_f, kin.torque_T, c * R);
  }
  double value() const override {
    double v = 0.0;
    forEachIntegrand([&](int, double, double w, double y, const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                         const Eigen::VectorXd&, Eigen::Index) { v += w * y * y; });
    return v;
  }
  // Per interval: the local gradient (matrix-vector products on the Jacobian blocks), then one
  // scatter (measured, perf on the HRP-2 squat: the element-wise global scatter was 10 % of the solve).
  void gradientValues(Eigen::Ref<Eigen::VectorXd> grad) const override {
    grad.setZero();
    for (int i = 0; i < e_.setup().intervalCount(); ++i) {
      localGradient(e_, i, local_);
      for (Eigen::Index l = 0; l < local_.size(); ++l) {
        const Eigen::Index gc = localColumn(i, l);
        if (gc >= 0) grad[gc] += local_[l];
      }
    }
  }
  /// Gauss–Newton: sum over the quadrature nodes of w * 2 g g^T, g the integrand's gradient w.r.t.
  /// the interval's local columns (exact in the force block, where the integrands are linear).
  bool hasHessian() const override { return gaussNewton(e_); }
  /// Global column of local column l of interval i (joint columns first, then force columns, then T).
  Eigen::Index localColumn(int i, Eigen::Index l) const {
    const Eigen::Index qc = (e_.setup().settings.joint_degree + 1) * e_.setup().nq;
    if (l >= qc + e_.forces(i).f_columns) return e_.tColumn();
    return l < qc ? e_.qColumn(i, static_cast<int>(l)) : e_.fColumn(i, static_cast<int>(l - qc));
  }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    // Each interval's global columns once, not localColumn per entry pair, and the entries
    // reserved: this structure, rebuilt every round, was half of a round's assembly (perf, HRP-2 squat).
    const int intervals = e_.setup().intervalCount();
    std::vector<Eigen::Index> global(static_cast<std::size_t>(intervals) * static_cast<std::size_t>(local_.size()));
    std::size_t total = 0;
    for (int i = 0; i < intervals; ++i) {
      std::size_t valid = 0;
      for (Eigen::Index a = 0; a < local_.size(); ++a) {
        const Eigen::Index g = localColumn(i, a);
        global[static_cast<std::size_t>(i) * static_cast<std::size_t>(local_.size()) + static_cast<std::size_t>(a)] = g;
        if (g >= 0) ++valid;
      }
      total += valid * (valid + 1) / 2;
    }
    pattern.reserve(pattern.size() + total);
    for (int i = 0; i < intervals; ++i) {
      const Eigen::Index* col = global.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(local_.size());
      for (Eigen::Index a = 0; a < local_.size(); ++a) {
        const Eigen::Index ga = col[a];
        if (ga < 0) continue;
        for (Eigen::Index b = 0; b <= a; ++b) {
          const Eigen::Index gb = col[b];
          if (gb >= 0) pattern.add(std::max(ga, gb), std::min(ga, gb));
        }
      }
    }
  }
  /// Gradient of interval i's part of the cost w.r.t. its local columns (joint, then force), from `ev`.
  /// Per output y: sum_g 2 w_g y(sigma_g) dy(sigma_g)/dx = J^T c with c = sum_g 2 w_g y(sigma_g) pw(sigma_g)
  /// (J: the output's rows of Taylor coefficients): one product with the Jacobian rows per output,
  /// not one per quadrature node (measured, BM_TrajNlp_RoundEvaluation: docs/benchmarks.md).
  void localGradient(const TrajectoryEvaluation& ev, int i, Eigen::VectorXd& g) const {
    const Eigen::Index qc = (e_.setup().settings.joint_degree + 1) * e_.setup().nq;
    const bool freeT = e_.tColumn() >= 0;
    const double T = ev.duration(), h = ev.kin(i).basis.half_width, W = e_.setup().force_scale;
    g.setZero();
    forEachOutput(ev, i, [&](int, double weight, const Jet<K>& y, const Eigen::MatrixXd& Jq, const Eigen::MatrixXd& Jf,
                             const Eigen::VectorXd& JT, Eigen::Index row0) {
      Eigen::Matrix<double, R, 1> c = Eigen::Matrix<double, R, 1>::Zero();
      double tsum = 0.0;
      for (Eigen::Index gi = 0; gi < nodes_.size(); ++gi) {
        const double sig = h * nodes_[gi], w = weights_[gi] * h * T * weight, yv = y.eval(sig);
        double pw = 1.0;
        for (int m = 0; m <= K; ++m, pw *= sig) c[m] += 2.0 * w * yv * pw;
        tsum += w * yv * yv / T;
      }
      g.head(qc).noalias() += Jq.middleRows(row0, R).transpose() * c;
      g.segment(qc, Jf.cols()).noalias() += Jf.middleRows(row0, R).transpose() * (c * W);  // C_f in units of W
      // d (w y^2) / dT with w proportional to T (dt = T ds): 2 w y y_T + w y^2 / T.
      if (freeT) g[g.size() - 1] += c.dot(JT.segment(row0, R)) + tsum;
    });
  }
  void hessianValues(double objective_factor, Eigen::Ref<Eigen::VectorXd> values) const override {
    const Eigen::Index qc = (e_.setup().settings.joint_degree + 1) * e_.setup().nq;
    const int nq = e_.setup().nq;
    Eigen::Index n = 0;
    for (int i = 0; i < e_.setup().intervalCount(); ++i) {
      // With ExactByDifferences: the joint columns by forward differences of the
      // exact gradient (the f~ block stays the exact Gauss–Newton one: the integrands are linear in C_f).
      if (probe_) {
        constexpr double kStep = 1e-6;
        localGradient(e_, i, g0_);
        const int first = e_.kin(i).basis.first;
        for (Eigen::Index l = 0; l < qc; ++l) {
          if (e_.qColumn(i, static_cast<int>(l)) < 0) {
            M_.col(l).setZero();
            continue;
          }
          probe_->probe(e_.point(), i, first + static_cast<int>(l) / nq, static_cast<int>(l) % nq, kStep);
          localGradient(*probe_, i, g1_);
          M_.col(l) = (g1_ - g0_) / kStep;
        }
      }
      outputHessian(i, std::max(objective_factor, 0.0), qc);
      // The interval's columns that are variables, once (not per entry: qColumn was 2.5 % of the solve).
      valid_.clear();
      for (Eigen::Index a = 0; a < local_.size(); ++a)
        if (localColumn(i, a) >= 0) valid_.push_back(a);
      // H_ holds the upper triangle: entry (a, b), a >= b, is H_(b, a), read down column a.
      for (std::size_t ia = 0; ia < valid_.size(); ++ia) {
        const Eigen::Index a = valid_[ia];
        const double* col = H_.data() + a * H_.rows();
        if (probe_)
          for (std::size_t ib = 0; ib <= ia; ++ib) {
            const Eigen::Index b = valid_[ib];
            values[n++] = b < qc ? objective_factor * (a < qc ? 0.5 * (M_(a, b) + M_(b, a)) : M_(a, b)) : col[b];
          }
        else
          for (std::size_t ib = 0; ib <= ia; ++ib) values[n++] = col[valid_[ib]];
      }
    }
  }

 private:
  /// The Gauss–Newton block of interval i into H_ (upper triangle): H = sum over outputs y and
  /// quadrature nodes g of 2 w_g of d(y_g)/dx d(y_g)/dx^T = C C^T with the columns
  /// sqrt(2 w_g of) d(y_g)/dx. An output depends only on some joints (a torque on the joints of its
  /// path to the root body and beyond it, jointTorques' backward pass; the root points' forces on
  /// the legs' joints; the moving points' forces on f~ alone, FED eq. (11)): outputs with the same
  /// joint support share one symmetric rank-k update on those columns and every force (and T)
  /// column, scattered into H_ (measured on the HRP-2 squat: docs/benchmarks.md).
  void outputHessian(int i, double of, Eigen::Index qc) const {
    const TrajectorySetup& s = e_.setup();
    const int nq = s.nq;
    const Eigen::Index n = H_.rows();
    const bool freeT = e_.tColumn() >= 0;
    const double T = e_.duration(), h = e_.kin(i).basis.half_width, W = s.force_scale;
    // Joint support of each output (bit j: a column of joint j is nonzero in its Jacobian rows).
    group_mask_.clear();
    forEachOutput(e_, i, [&](int o, double, const Jet<K>&, const Eigen::MatrixXd& Jq, const Eigen::MatrixXd&,
                             const Eigen::VectorXd&, Eigen::Index row0) {
      std::uint64_t mask = ~std::uint64_t{0};  // more than 64 coordinates: one group, every column
      if (nq <= 64) {
        mask = 0;
        for (Eigen::Index col = 0; col < qc; ++col) {
          const std::uint64_t bit = std::uint64_t{1} << (col % nq);
          if (!(mask & bit) && !Jq.block(row0, col, R, 1).isZero(0.0)) mask |= bit;
        }
      }
      int g = 0;
      while (g < static_cast<int>(group_mask_.size()) && group_mask_[static_cast<std::size_t>(g)] != mask) ++g;
      if (g == static_cast<int>(group_mask_.size())) group_mask_.push_back(mask);
      group_of_[static_cast<std::size_t>(o)] = g;
    });
    for (Eigen::Index a = 0; a < n; ++a) H_.col(a).head(a + 1).setZero();  // the upper triangle: all that is read
    for (std::size_t g = 0; g < group_mask_.size(); ++g) {
      support_.clear();  // local rows of the group: its joints' columns, then every force (and T) column
      for (Eigen::Index col = 0; col < qc; ++col)
        if (nq > 64 || (group_mask_[g] >> (col % nq) & 1U)) support_.push_back(col);
      for (Eigen::Index col = qc; col < n; ++col) support_.push_back(col);
      const Eigen::Index m = static_cast<Eigen::Index>(support_.size()), nqs = m - (n - qc);
      Eigen::Index k = 0;
      forEachOutput(e_, i, [&](int o, double weight, const Jet<K>& y, const Eigen::MatrixXd& Jq, const Eigen::MatrixXd& Jf,
                               const Eigen::VectorXd& JT, Eigen::Index row0) {
        if (group_of_[static_cast<std::size_t>(o)] != static_cast<int>(g)) return;
        for (Eigen::Index gi = 0; gi < nodes_.size(); ++gi) {
          const double sig = h * nodes_[gi], w = weights_[gi] * h * T * weight;
          Eigen::Matrix<double, R, 1> pw;
          pw[0] = 1.0;
          for (int mm = 1; mm <= K; ++mm) pw[mm] = pw[mm - 1] * sig;
          const double cf = std::sqrt(2.0 * w * of);
          const Eigen::Matrix<double, R, 1> cp = cf * pw;
          double* Ck = C_.col(k).data();
          for (Eigen::Index r = 0; r < nqs; ++r)
            Ck[r] = Jq.block(row0, support_[static_cast<std::size_t>(r)], R, 1).col(0).dot(cp);
          C_.col(k).segment(nqs, Jf.cols()).noalias() = Jf.middleRows(row0, R).transpose() * (cp * W);
          // The residual sqrt(w) y with w proportional to T: d/dT = sqrt(w) (y_T + y / (2 T)).
          if (freeT) Ck[m - 1] = cf * (pw.dot(JT.segment(row0, R)) + 0.5 * y.eval(sig) / T);
          ++k;
        }
      });
      if (k == 0) continue;  // w_f = w_tau = 0
      if (m == n) {  // every column: straight into H_
        rankUpdateUpper(C_, m, k, H_);
        continue;
      }
      Hc_.topLeftCorner(m, m).setZero();
      rankUpdateUpper(C_, m, k, Hc_);
      for (Eigen::Index b = 0; b < m; ++b) {
        double* Hb = H_.data() + support_[static_cast<std::size_t>(b)] * n;
        const double* Hcb = Hc_.data() + b * Hc_.rows();
        for (Eigen::Index a = 0; a <= b; ++a) Hb[support_[static_cast<std::size_t>(a)]] += Hcb[a];
      }
    }
  }

  TrajectoryEvaluation& e_;
  std::unique_ptr<TrajectoryEvaluation> probe_;  // ExactByDifferences only
  mutable Eigen::VectorXd g0_, g1_;              // scratch
  mutable Eigen::MatrixXd M_;                    // scratch
  Eigen::VectorXd nodes_, weights_, torque_weight_;
  double force_factor_ = 0.0;
  mutable Eigen::VectorXd local_;  // scratch
  mutable Eigen::MatrixXd H_;  // scratch: the interval's block (upper triangle)
  mutable std::vector<Eigen::Index> valid_;  // scratch: local columns that are variables
  mutable Eigen::MatrixXd C_, Hc_;            // scratch: one group's columns and its block
  mutable std::vector<Eigen::Index> support_; // scratch: the group's local rows
  mutable std::vector<std::uint64_t> group_mask_;  // scratch: joint support of each group
  mutable std::vector<int> group_of_;              // scratch: group of each output (forEachOutput order)
};

/// w_jerk int |q'''|^2 dt, exact (Gram matrix of the third derivatives).
class JerkCost final : public nlp::CostTerm {
 public:
  explicit JerkCost(TrajectoryEvaluation& e)
      : nlp::CostTerm("jerk"), e_(e),
        cost_(SplineQuadraticCost::jerk(e.jointSpline(), Eigen::VectorXd::Ones(e.setup().nq))),
        d_p_(e.setup().nq, e.setup().joint_control_points) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  double value() const override {
    return e_.setup().settings.weight_jerk * cost_.value(e_.jointSpline().controlPoints(), e_.duration());
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> grad) const override {
    const TrajectorySetup& s = e_.setup();
    grad.setZero();
    double dT = 0.0;
    cost_.gradient(e_.jointSpline().controlPoints(), e_.duration(), d_p_, dT);
    for (int cp = TrajectorySetup::kFixedFront; cp < s.joint_control_points; ++cp)
      grad.segment(e_.qOffset() + static_cast<Eigen::Index>(cp - TrajectorySetup::kFixedFront) * s.nq, s.nq) =
          s.settings.weight_jerk * d_p_.col(cp);
    if (e_.tColumn() >= 0) grad[e_.tColumn()] = s.settings.weight_jerk * dT;
  }
  /// Exact and constant: 2 w T^-5 G(i, j) per joint (the Gram matrix of the third derivatives).
  bool hasHessian() const override { return gaussNewton(e_); }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    forEachEntry([&](Eigen::Index r, Eigen::Index c, double) { pattern.add(r, c); });
    if (e_.tColumn() >= 0)
      forEachDurationEntry(e_, cost_, 0.0, d_p_, [&](Eigen::Index r, Eigen::Index c, double) { pattern.add(r, c); });
  }
  void hessianValues(double objective_factor, Eigen::Ref<Eigen::VectorXd> values) const override {
    Eigen::Index n = 0;
    forEachEntry([&](Eigen::Index, Eigen::Index, double v) { values[n++] = objective_factor * v; });
    if (e_.tColumn() >= 0)
      forEachDurationEntry(e_, cost_, objective_factor * e_.setup().settings.weight_jerk, d_p_,
                           [&](Eigen::Index, Eigen::Index, double v) { values[n++] = v; });
  }
  template <class Visit>
  void forEachEntry(Visit&& visit) const {
    const TrajectorySetup& s = e_.setup();
    const int F = TrajectorySetup::kFixedFront;
    const double factor = 2.0 * s.settings.weight_jerk * std::pow(e_.duration(), cost_.exponent());
    for (int i = F; i < s.joint_control_points; ++i)
      for (int j = F; j <= i; ++j) {
        const double g = cost_.gram()(i, j);
        if (g == 0.0) continue;
        for (int c = 0; c < s.nq; ++c)
          visit(e_.qOffset() + static_cast<Eigen::Index>(i - F) * s.nq + c,
                e_.qOffset() + static_cast<Eigen::Index>(j - F) * s.nq + c, factor * g);
      }
  }

 private:
  TrajectoryEvaluation& e_;
  SplineQuadraticCost cost_;
  mutable Eigen::MatrixXd d_p_;
};

}  // namespace

// ---- subproblem and solve -----------------------------------------------------------------------

TrajectorySubproblem::TrajectorySubproblem(TrajectoryEvaluation& evaluation, std::vector<const TrajectoryFamily*> families)
    : evaluation_(evaluation), families_(std::move(families)) {}

nlp::Problem& TrajectorySubproblem::assemble(const sip::CutSet& cuts, const Eigen::VectorXd& x) {
  const TrajectorySetup& s = evaluation_.setup();
  problem_ = std::make_unique<nlp::Problem>();
  const Eigen::Index nQ = s.jointVariables(), nF = s.forceVariables();
  Eigen::VectorXd lq = Eigen::VectorXd::Constant(nQ, -kInf), uq = Eigen::VectorXd::Constant(nQ, kInf);
  // Hull limits: the control points within the limits less limit_margin, as the exact rows hold
  // them (IPOPT relaxes bounds by bound_relax_factor, 1e-8 relative).
  if (s.settings.limits.positions && s.settings.limit_method == TrajectoryLimitMethod::ConvexHull)
    for (int cp = 0; cp < s.joint_control_points - TrajectorySetup::kFixedFront; ++cp) {
      lq.segment(static_cast<Eigen::Index>(cp) * s.nq, s.nq) = s.model.lowerLimits().array() + s.settings.limit_margin;
      uq.segment(static_cast<Eigen::Index>(cp) * s.nq, s.nq) = s.model.upperLimits().array() - s.settings.limit_margin;
    }
  problem_->addVariableSet(nlp::VariableSet("C_q", lq, uq, x.head(nQ)));
  problem_->addVariableSet(nlp::VariableSet("C_f", Eigen::VectorXd::Constant(nF, -kInf),
                                            Eigen::VectorXd::Constant(nF, kInf), x.segment(nQ, nF)));
  if (s.settings.duration_free)
    problem_->addVariableSet(nlp::VariableSet("T", Eigen::VectorXd::Constant(1, s.settings.duration_min),
                                              Eigen::VectorXd::Constant(1, s.settings.duration_max), x.segment(nQ + nF, 1)));
  if (usesFixedRows(s.settings.formulation)) {  // sampled / hull: fixed rows, no cuts (trajectory_formulation.hpp)
    problem_->addConstraintSet(makeFormulationRows(evaluation_, families_));
  } else {
    std::vector<CutRows::Row> rows;
    for (std::size_t f = 0; f < families_.size(); ++f)
      for (std::size_t slot = 0; slot < families_[f]->slotCount(); ++slot)
        for (const sip::Cut& cut : cuts.cuts(f, slot)) rows.push_back({families_[f], families_[f]->slots()[slot], cut});
    problem_->addConstraintSet(std::make_unique<CutRows>(evaluation_, std::move(rows)));
  }
  if (std::vector<VelocityRows::Row> v = VelocityRows::build(s); !v.empty())
    problem_->addConstraintSet(std::make_unique<VelocityRows>(evaluation_, std::move(v)));
  problem_->addConstraintSet(std::make_unique<EndRows>(evaluation_));
  problem_->addCostTerm(std::make_unique<EffortCost>(evaluation_));
  if (s.settings.duration_free && s.settings.weight_duration > 0.0) problem_->addCostTerm(makeDurationCost(evaluation_));
  if (s.settings.weight_jerk > 0.0) problem_->addCostTerm(std::make_unique<JerkCost>(evaluation_));
  addTrackingComponents(*problem_, evaluation_);  // reference cost, pose goals (tracking.hpp)
  problem_->finalize();
  return *problem_;
}

TrajectoryResult optimizeTrajectory(std::shared_ptr<const TrajectorySetup> setup, const nlp::ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  TrajectoryEvaluation evaluation(setup);
  std::vector<std::unique_ptr<TrajectoryFamily>> families = makeTrajectoryFamilies(evaluation);
  std::vector<const TrajectoryFamily*> fam;
  std::vector<const sip::SemiInfiniteFamily*> sipFamilies;
  TrajectoryResult result;
  for (const auto& f : families) {
    fam.push_back(f.get());
    sipFamilies.push_back(f.get());
    result.family_names.emplace_back(f->name());
  }
  TrajectorySubproblem subproblem(evaluation, fam);
  nlp::SolverSettings solver = setup->settings.solver;
  solver.hessian = setup->settings.hessian == TrajectoryHessian::LimitedMemory ? nlp::HessianMode::LimitedMemory
                                                                                : nlp::HessianMode::Exact;
  // MUMPS's default 1000 % workspace is a large zeroed allocation per factorization (measured:
  // a quarter of the time of an iteration in memset and page faults).
  if (!solver.mumps_mem_percent) solver.mumps_mem_percent = setup->settings.default_mumps_mem_percent;
  if (!solver.warm_start_bound_push) solver.warm_start_bound_push = setup->settings.default_warm_start_bound_push;
  // IPOPT's constr_viol_tol (1e-4, unscaled) would accept rows violated beyond the exchange's
  // tolerance (measured on JVRC-1: a drift row at -3.4e-6 ended the exchange with "violated at its
  // own rows"): ask for a tenth of it.
  if (!solver.extra_options.count("constr_viol_tol")) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", 0.1 * setup->settings.exchange_tolerance);
    solver.extra_options["constr_viol_tol"] = buf;
  }
  // MUMPS's fill-reducing ordering: approximate minimum degree (ICNTL(7) = 0) instead of the
  // automatic choice. Measured (taskset -c 1, --no-figures, user CPU): HRP-2 squat 12.2 -> 8.6 s,
  // JVRC-1 squat 13.2 -> 9.3 s, hrp2_fast_squat 9.3 -> 7.2 s, same iterations (docs/benchmarks.md).
  if (!solver.extra_options.count("mumps_pivot_order")) solver.extra_options["mumps_pivot_order"] = "0";
  // mumps_pivtol stays IPOPT's 1e-6: 1e-12 (fewer delayed pivots) gains < 2 % on the squats with the
  // cut rows' kinematic-tree supports and sends the sway repair from 186 to ~400 iterations
  // (docs/benchmarks.md "Whole trajectory solves"); a caller may set it in solver.extra_options.
  // MUMPS's scaling: the automatic choice computed a weighted matching (dmumps_mtransw, 11 % of the
  // HRP-2 squat's CPU) and a scaling at every factorization. A cardinality matching
  // (mumps_permuting_scaling 1) without scaling (mumps_scaling 0) gave the same iterations and
  // objectives (to 1e-11) with less CPU: HRP-2 squat 3.22 -> 2.97 s, JVRC-1 4.17 -> 3.47 s, fast
  // squat 2.92 -> 2.36 s (taskset -c 1, user time; docs/benchmarks.md).
  if (!solver.extra_options.count("mumps_permuting_scaling")) solver.extra_options["mumps_permuting_scaling"] = "1";
  if (!solver.extra_options.count("mumps_scaling")) solver.extra_options["mumps_scaling"] = "0";
  sip::ExchangeSettings exchange = setup->settings.exchange;
  if (!exchange.intermediate_tolerance) exchange.intermediate_tolerance = setup->settings.default_intermediate_tolerance;
  if (!exchange.tail_mu) exchange.tail_mu = setup->settings.default_tail_mu;
  if (!exchange.new_cut_multiplier) exchange.new_cut_multiplier = setup->settings.default_new_cut_multiplier;
  const Eigen::VectorXd x0 = evaluation.initialPoint();
  result.setup_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (usesFixedRows(setup->settings.formulation)) {
    result.exchange = solveFixedRows(sipFamilies, subproblem, x0, setup->settings.exchange, solver, progress);
  } else {
    result.exchange = sip::solveByExchange(sipFamilies, subproblem, x0, exchange, solver, progress);
  }
  evaluation.update(result.exchange.x);
  result.q = evaluation.jointSpline();
  result.ftilde = evaluation.forceSpline();
  result.duration = evaluation.duration();
  return result;
}

}  // namespace contacto

#include "contacto/trajectory/trajectory_formulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>

#include <Eigen/LU>

#include "contacto/core/error.hpp"
#include "contacto/nlp/constraint_set.hpp"
#include "contacto/nlp/solver_status.hpp"
#include "contacto/poly/bernstein.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto {

namespace {
constexpr int K = kTrajectoryOrder;
constexpr int R = K + 1;
constexpr int RC = 2 * K + 1;  // coefficients of the cone's product polynomial

bool isCone(const TrajectoryFamily& f, const TrajectoryFamily::Slot& slot) {
  return f.kind() == TrajectoryFamilyKind::Friction && static_cast<FrictionFunction>(slot.function) == FrictionFunction::Cone;
}

/// Rows of one slot: `rows` consecutive rows from `first`.
struct SlotRows {
  const TrajectoryFamily* family;
  TrajectoryFamily::Slot slot;
  bool cone;
  Eigen::Index first;
  int rows;
};

class FormulationRows final : public nlp::ConstraintSet {
 public:
  FormulationRows(TrajectoryEvaluation& e, std::vector<SlotRows> slots, Eigen::Index rows)
      : nlp::ConstraintSet("formulation_rows", Eigen::VectorXd::Zero(rows),
                           Eigen::VectorXd::Constant(rows, std::numeric_limits<double>::infinity())),
        e_(e), slots_(std::move(slots)) {
    const TrajectorySetup& s = e.setup();
    formulation_ = s.settings.formulation;
    const int qc = (s.settings.joint_degree + 1) * s.nq, fc = (s.settings.force_degree + 1) * s.contacts.reduced_dimension;
    gq_.resize(qc);
    gf_.resize(fc);
    point_gq_.resize(qc, R);
    point_gf_.resize(fc, R);
    point_gT_.resize(R);
    cone_w_.resize(3 * R);
    cone_slots_.resize(static_cast<std::size_t>(s.intervalCount()));
    for (std::size_t k = 0; k < slots_.size(); ++k)
      if (slots_[k].cone) cone_slots_[static_cast<std::size_t>(slots_[k].slot.interval)].push_back(k);
    H_.resize(fc, fc);
    M_.resize(3 * R, 3 * R);
    LM_.resize(3 * R, fc);
    // Every interval has the same half-width (uniform cuts in normalized time): one set of weights.
    const double h = e.kin(0).basis.half_width;
    for (int i = 0; i < s.intervalCount(); ++i)
      if (std::abs(e.kin(i).basis.half_width - h) > 1e-12 * h)
        throw LogicError("trajectory formulation rows: non-uniform intervals");
    if (formulation_ == ConstraintFormulation::Sampled) {
      const int S = s.settings.samples_per_interval;
      for (int r = 0; r < S; ++r) samples_.push_back(S == 1 ? 0.0 : -h + 2.0 * h * r / (S - 1));
    } else {
      // Linear margins: Bernstein = M V^-1 g(points), points Chebyshev on [-h, h] (exact: the margin
      // is a polynomial of degree K in tau; V is well conditioned there).
      for (int j = 0; j < R; ++j) points_.push_back(h * std::cos(std::numbers::pi * (2.0 * j + 1.0) / (2.0 * R)));
      Eigen::MatrixXd V(R, R);
      for (int j = 0; j < R; ++j)
        for (int m = 0; m < R; ++m) V(j, m) = std::pow(points_[static_cast<std::size_t>(j)], m);
      bernstein_from_points_ = poly::powerToBernsteinMatrix(K, -h, h) * V.inverse();
      cone_bernstein_ = poly::powerToBernsteinMatrix(2 * K, -h, h);  // rows: the 2K + 1 coefficients
    }
  }

  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }

  bool usesColumn(const SlotRows& r, Eigen::Index local) const {
    return e_.qColumn(r.slot.interval, static_cast<int>(local)) >= 0 &&
           r.family->usesJointColumn(r.slot, static_cast<int>(local));
  }

  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    for (const SlotRows& r : slots_) slotRows(r, g.data() + r.first, nullptr);
  }
  void jacobianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    for (const SlotRows& r : slots_)
      for (int k = 0; k < r.rows; ++k) {
        const Eigen::Index row = r.first + k;
        for (Eigen::Index c = 0; c < gq_.size(); ++c)
          if (usesColumn(r, c)) pattern.add(row, e_.qColumn(r.slot.interval, static_cast<int>(c)));
        if (r.family->dependsOnForces())
          for (Eigen::Index c = 0; c < gf_.size(); ++c) pattern.add(row, e_.fColumn(r.slot.interval, static_cast<int>(c)));
        if (r.family->dependsOnDuration()) pattern.add(row, e_.tColumn());  // free T: friction, torque, velocity
      }
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const override {
    Eigen::Index n = 0;
    for (const SlotRows& r : slots_)
      slotRows(r, nullptr, [&](int, const Eigen::VectorXd& gq, const Eigen::VectorXd& gf, double gT) {
        for (Eigen::Index c = 0; c < gq.size(); ++c)
          if (usesColumn(r, c)) values[n++] = gq[c];
        if (r.family->dependsOnForces())
          for (Eigen::Index c = 0; c < gf.size(); ++c) values[n++] = gf[c];
        if (r.family->dependsOnDuration()) values[n++] = gT;
      });
  }
  // Gauss–Newton strategy (trajectory_problem.hpp): the rows' curvature is neglected, except the
  // cone's in the f~ block, which is exact and cheap: u is linear in C_f (u = Y d_f + Z W C_f), so
  // d^2 g_r / dC_f^2 = 2 sum_a c_a L_a^T Hankel(w_r) L_a with L_a = du_a / dC_f (R x f columns) and
  // Hankel(w)_ij = w_{i+j}. Without it IPOPT did not converge on the HRP-2 squat (sampled, S = 2:
  // 3000 iterations, objective 6.78 against continuous-min's 2.216): the cone's negative curvature
  // along u_n and positive along u_t are what the quadratic rows are about.
  bool hasHessian() const override { return e_.setup().settings.hessian != TrajectoryHessian::LimitedMemory; }
  void hessianStructure(const nlp::VariableLayout&, nlp::SparsityPattern& pattern) const override {
    for (std::size_t i = 0; i < cone_slots_.size(); ++i) {
      if (cone_slots_[i].empty()) continue;
      for (Eigen::Index a = 0; a < gf_.size(); ++a)
        for (Eigen::Index b = 0; b <= a; ++b)
          pattern.add(e_.fColumn(static_cast<int>(i), static_cast<int>(a)), e_.fColumn(static_cast<int>(i), static_cast<int>(b)));
    }
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> values) const override {
    const TrajectorySetup& s = e_.setup();
    Eigen::Index n = 0;
    for (std::size_t i = 0; i < cone_slots_.size(); ++i) {
      if (cone_slots_[i].empty()) continue;
      H_.setZero();
      const TrajectoryEvaluation::Forces& F = e_.forces(static_cast<int>(i));
      for (std::size_t k : cone_slots_[i]) {
        const SlotRows& r = slots_[k];
        const auto p = static_cast<std::size_t>(r.slot.item);
        const double mu = s.contacts.mu[p];
        const double c[3] = {-1.0, -1.0, mu * mu};
        M_.setZero();
        for (int row = 0; row < r.rows; ++row) {
          const double l = lambda[r.first + row];
          if (l == 0.0) continue;
          double w[RC];
          coneWeights(row, w);
          for (int a = 0; a < 3; ++a)
            for (int ii = 0; ii < R; ++ii)
              for (int jj = 0; jj < R; ++jj) M_(a * R + ii, a * R + jj) += 2.0 * l * c[a] * w[ii + jj];
        }
        // (W C_f units: du / dC_f = W local_f, and g is scaled by 1 / W^2: the factors cancel.)
        LM_.noalias() = M_ * F.local_f[p];
        H_.noalias() += F.local_f[p].transpose() * LM_;
      }
      for (Eigen::Index a = 0; a < gf_.size(); ++a)
        for (Eigen::Index b = 0; b <= a; ++b) values[n++] = H_(a, b);
    }
  }

 private:
  template <class Gradient = std::nullptr_t>
  void slotRows(const SlotRows& r, double* values, Gradient&& gradient) const {
    constexpr bool withGradient = !std::is_same_v<std::decay_t<Gradient>, std::nullptr_t>;
    if (r.cone) return coneRows<withGradient>(r, values, gradient);
    if (formulation_ == ConstraintFormulation::Sampled) {
      for (int k = 0; k < r.rows; ++k) {
        const sip::Cut cut{samples_[static_cast<std::size_t>(k)]};
        if constexpr (withGradient) {
          r.family->rowGradient(r.slot, cut, gq_, gf_);
          gradient(k, gq_, gf_, durationDerivative(r, cut));
        } else {
          r.family->rowValue(r.slot, cut, values[k]);
        }
      }
      return;
    }
    // Hull: beta = (M V^-1) g(points), and the same combination of the points' gradients.
    if constexpr (withGradient) {
      for (int j = 0; j < R; ++j) {
        const sip::Cut cut{points_[static_cast<std::size_t>(j)]};
        r.family->rowGradient(r.slot, cut, gq_, gf_);
        point_gq_.col(j) = gq_;
        point_gf_.col(j) = gf_;
        point_gT_[j] = durationDerivative(r, cut);
      }
      for (int k = 0; k < R; ++k) {
        gq_.noalias() = point_gq_ * bernstein_from_points_.row(k).transpose();
        gf_.noalias() = point_gf_ * bernstein_from_points_.row(k).transpose();
        // The points are fixed in tau (normalized time): the same combination holds for d / dT.
        gradient(k, gq_, gf_, bernstein_from_points_.row(k).dot(point_gT_));
      }
    } else {
      Eigen::Matrix<double, R, 1> v;
      for (int j = 0; j < R; ++j) r.family->rowValue(r.slot, sip::Cut{points_[static_cast<std::size_t>(j)]}, v[j]);
      for (int k = 0; k < R; ++k) values[k] = bernstein_from_points_.row(k).dot(v);
    }
  }

  /// d row / dT of a linear family's row at a cut (0 with a fixed duration or a T-free family):
  /// TrajectoryFamily::rowDurationDerivative (free_duration.cpp), exact.
  double durationDerivative(const SlotRows& r, const sip::Cut& cut) const {
    return r.family->dependsOnDuration() ? r.family->rowDurationDerivative(r.slot, cut) : 0.0;
  }

  /// The cone g_c / W^2 = (mu^2 u_n^2 - u_1^2 - u_2^2) / W^2, the full product of the truncated
  /// Taylor models u_a(tau) = sum_m u_am tau^m (degree 2K). A row is sum_m w_m g_cm with w the
  /// sample's powers (sampled) or a row of the degree-2K Bernstein matrix (hull); its gradient is
  /// sum_{a, i} 2 c_a (sum_j w_{i+j} u_aj) d u_ai / dx (c = (-1, -1, mu^2)), x = C_q, C_f and T
  /// (a free duration: d u_ai / dT = IntervalForces::local_T, through d_f's inertial part).
  template <bool withGradient, class Gradient>
  void coneRows(const SlotRows& r, double* values, Gradient& gradient) const {
    const TrajectorySetup& s = e_.setup();
    const auto p = static_cast<std::size_t>(r.slot.item);
    const TrajectoryEvaluation::Forces& F = e_.forces(r.slot.interval);
    const double mu = s.contacts.mu[p], W2 = s.force_scale * s.force_scale;
    const double c[3] = {-1.0, -1.0, mu * mu};
    double u[3][R];
    for (int a = 0; a < 3; ++a)
      for (int m = 0; m < R; ++m) u[a][m] = F.local[p][a][m];
    for (int k = 0; k < r.rows; ++k) {
      double w[RC];
      coneWeights(k, w);
      if constexpr (withGradient) {
        for (int a = 0; a < 3; ++a)
          for (int i = 0; i < R; ++i) {
            double acc = 0.0;
            for (int j = 0; j < R; ++j) acc += w[i + j] * u[a][j];
            cone_w_[a * R + i] = 2.0 * c[a] * acc / W2;
          }
        gq_.noalias() = F.local_q[p].transpose() * cone_w_;
        gf_.noalias() = F.local_f[p].transpose() * (cone_w_ * s.force_scale);  // C_f in units of W
        gradient(k, gq_, gf_, r.family->dependsOnDuration() ? F.local_T[p].dot(cone_w_) : 0.0);
      } else {
        double v = 0.0;
        for (int a = 0; a < 3; ++a)
          for (int i = 0; i < R; ++i)
            for (int j = 0; j < R; ++j) v += c[a] * w[i + j] * u[a][i] * u[a][j];
        values[k] = v / W2;
      }
    }
  }

  /// Weights of cone row k on the product's 2K + 1 coefficients: the sample's powers or a row of
  /// the degree-2K Bernstein matrix.
  void coneWeights(int k, double* w) const {
    if (formulation_ == ConstraintFormulation::Sampled) {
      double pw = 1.0;
      for (int m = 0; m < RC; ++m, pw *= samples_[static_cast<std::size_t>(k)]) w[m] = pw;
    } else {
      for (int m = 0; m < RC; ++m) w[m] = cone_bernstein_(k, m);
    }
  }

  TrajectoryEvaluation& e_;
  std::vector<SlotRows> slots_;
  std::vector<std::vector<std::size_t>> cone_slots_;  // per interval: its cone slots (indices into slots_)
  mutable Eigen::MatrixXd H_, M_, LM_;                // Hessian scratch
  ConstraintFormulation formulation_ = ConstraintFormulation::Sampled;
  std::vector<double> samples_, points_;
  Eigen::MatrixXd bernstein_from_points_, cone_bernstein_;
  mutable Eigen::VectorXd gq_, gf_, cone_w_, point_gT_;  // scratch
  mutable Eigen::MatrixXd point_gq_, point_gf_;  // scratch
};

}  // namespace

std::unique_ptr<nlp::ConstraintSet> makeFormulationRows(TrajectoryEvaluation& evaluation,
                                                       const std::vector<const TrajectoryFamily*>& families) {
  const TrajectorySetup& s = evaluation.setup();
  const ConstraintFormulation f = s.settings.formulation;
  if (!usesFixedRows(f)) throw LogicError("makeFormulationRows: " + toString(f) + " is held by the exchange");
  std::vector<SlotRows> slots;
  Eigen::Index rows = 0;
  for (const TrajectoryFamily* family : families)
    for (const TrajectoryFamily::Slot& slot : family->slots()) {
      const bool cone = isCone(*family, slot);
      const int n = f == ConstraintFormulation::Sampled ? s.settings.samples_per_interval : cone ? RC : R;
      slots.push_back({family, slot, cone, rows, n});
      rows += n;
    }
  return std::make_unique<FormulationRows>(evaluation, std::move(slots), rows);
}

sip::ExchangeResult solveFixedRows(std::span<const sip::SemiInfiniteFamily* const> families,
                                   sip::ExchangeSubproblem& subproblem, const Eigen::VectorXd& x0,
                                   const sip::ExchangeSettings& settings, const nlp::SolverSettings& solver,
                                   const nlp::ProgressCallback& progress) {
  // No family goes to the driver: one round, no cuts (the rows are the formulation's).
  sip::ExchangeResult out = sip::solveByExchange({}, subproblem, x0, settings, solver, progress);
  out.worst_margins.assign(families.size(), std::numeric_limits<double>::quiet_NaN());
  if (!nlp::isSolved(out.solver.status)) return out;
  for (std::size_t f = 0; f < families.size(); ++f) {
    double worst = std::numeric_limits<double>::infinity();
    families[f]->scan(out.x, sip::ExchangeRule::WorstPoint, [&](std::size_t, std::span<const sip::Candidate> candidates) {
      for (const sip::Candidate& c : candidates) worst = std::min(worst, c.margin);
    });
    out.worst_margins[f] = worst;
  }
  return out;
}

}  // namespace contacto

#include "contacto/forces/friction_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include "contacto/core/error.hpp"

namespace contacto {
namespace {

// A cut may sit on its interval's end up to rounding of tau = t - t_mid.
constexpr double kCutOutsideInterval = 1e-12;  // relative to h

template <class Slots>
Eigen::Index countRows(const Slots& slots) {
  Eigen::Index n = 0;
  for (const auto& s : slots) n += s.rows();
  return n;
}

bool isContinuous(ConstraintFormulation f) {
  return f == ConstraintFormulation::ContinuousMin || f == ConstraintFormulation::ContinuousCritical;
}

}  // namespace

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup)
    : FrictionConstraints(setup, {}, [&] {
        const ForceProblemSettings& s = setup.input().settings;
        constraints::FormulationSettings settings;
        settings.formulation = s.formulation;
        settings.order = setup.order();
        settings.samples = std::max(1, s.samples_per_interval);
        return constraints::makeFormulation(settings);
      }()) {}

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup, const sip::CutSet& cuts, std::size_t family)
    : FrictionConstraints(setup,
                          [&] {
                            const FrictionSlots& layout = setup.slots();
                            if (family >= cuts.familyCount() || cuts.slotCount(family) != layout.size())
                              throw LogicError("FrictionConstraints: the cut set's family " + std::to_string(family) +
                                               " does not have the setup's " + std::to_string(layout.size()) +
                                               " friction slots");
                            std::vector<SlotRows> slots(layout.size());
                            std::vector<double> taus;
                            for (std::size_t k = 0; k < layout.size(); ++k) {
                              const double h = setup.intervals()[static_cast<std::size_t>(layout[k].interval)].h;
                              taus.clear();
                              for (const sip::Cut& cut : cuts.cuts(family, k)) {
                                if (!(std::abs(cut.tau) <= h * (1.0 + kCutOutsideInterval)))
                                  throw LogicError("FrictionConstraints: cut at tau = " + std::to_string(cut.tau) +
                                                   " outside its interval [-h, h], h = " + std::to_string(h));
                                taus.push_back(cut.tau);
                                slots[k].directions.push_back(cut.direction);
                              }
                              slots[k].weights = constraints::weightsAtPoints(setup.order(), taus);
                            }
                            return slots;
                          }(),
                          nullptr) {}

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup, std::vector<SlotRows> slots,
                                         std::unique_ptr<constraints::IntervalFormulation> formulation)
    : nlp::ConstraintSet("friction",
                         Eigen::VectorXd::Zero(formulation ? static_cast<Eigen::Index>(setup.slots().size()) *
                                                                 formulation->constraintsPerInterval()
                                                           : countRows(slots)),
                         Eigen::VectorXd::Constant(formulation ? static_cast<Eigen::Index>(setup.slots().size()) *
                                                                     formulation->constraintsPerInterval()
                                                               : countRows(slots),
                                                   std::numeric_limits<double>::infinity())),
      setup_(setup),
      formulation_(std::move(formulation)),
      coefficients_(setup.order() + 1),
      slots_(std::move(slots)) {
  if (formulation_) {
    slots_.resize(setup.slots().size());
    for (SlotRows& slot : slots_) slot.weights = formulation_->makeWeights();
    envelope_ = setup.input().settings.envelope_hessian && isContinuous(formulation_->kind());
  }
  // Rows and Jacobian layout: each row's nonzeros are its point's columns.
  const FrictionSlots& layout = setup.slots();
  Eigen::Index row = 0, max_columns = 0;
  bool quadratic = false;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    const FrictionSlot where = layout[k];
    const PointTaylorModel& point_model =
        setup.intervals()[static_cast<std::size_t>(where.interval)].points[static_cast<std::size_t>(where.point)];
    const auto columns = static_cast<Eigen::Index>(point_model.columns.size());
    max_columns = std::max(max_columns, columns);
    SlotRows& slot = slots_[k];
    slot.first_row = row;
    for (Eigen::Index r = 0; r < slot.rows(); ++r, ++row) {
      jacobian_offset_.push_back(jacobian_count_);
      jacobian_count_ += columns;
      row_interval_.push_back(where.interval);
      row_point_.push_back(where.point);
      quadratic = quadratic || (isQuadratic(where.function) && !slot.isPlane(r));
    }
  }
  needs_hessian_ = quadratic || envelope_;
  const auto rows = static_cast<std::size_t>(row);
  g_.setZero(row);
  jacobian_.setZero(jacobian_count_);
  u_.setZero(3, coefficients_);
  values_.assign(formulation_ ? static_cast<std::size_t>(formulation_->constraintsPerInterval()) : 0, 0.0);
  envelope_gradient_.setZero(envelope_ ? max_columns : 0, envelope_ ? row : 0);
  envelope_curvature_.assign(rows, 0.0);
  Eigen::Index local = 0;
  for (const auto& iv : setup.intervals()) local = std::max(local, iv.local_variables);
  interval_hessian_.setZero(local, local);
  point_hessian_.setZero(max_columns, max_columns);
  product_.setZero(coefficients_, max_columns);
}

void FrictionConstraints::linkWithVariables(const nlp::VariableLayout& vars) {
  const nlp::VariableBlock& block = vars.block(kForceVariables);
  if (block.size != setup_.numVariables())
    throw LogicError(std::string("FrictionConstraints: variable set '") + kForceVariables + "' has " +
                     std::to_string(block.size) + " variables, the setup " + std::to_string(setup_.numVariables()));
  variables_offset_ = block.offset;
}

void FrictionConstraints::jacobianRow(const PointTaylorModel& point_model, FrictionFunction fn, const double* w,
                                      double inv, Eigen::Ref<Eigen::VectorXd> jacobian) const {
  const Eigen::Vector3d a = frictionWeights(fn, setup_.mu(point_model.point));
  if (!isQuadratic(fn)) return linearJacobianRow(point_model, a, w, inv, jacobian);
  // d/dx sum_m w_m sum_{i+j=m} c_a u_{a,i} u_{a,j} = 2 sum_a c_a sum_j (sum_i w_{i+j} u_{a,i}) L_a.row(j)
  const int n = coefficients_;
  jacobian.setZero();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::MatrixXd& L = point_model.local_linear[static_cast<std::size_t>(axis)];
    for (int j = 0; j < n; ++j) {
      double vj = 0.0;
      for (int i = 0; i + j < n; ++i) vj += w[i + j] * u_(axis, i);
      if (vj != 0.0) jacobian.noalias() += (2.0 * a[axis] * vj * inv) * L.row(j).transpose();
    }
  }
}

void FrictionConstraints::linearJacobianRow(const PointTaylorModel& point_model, const Eigen::Vector3d& a,
                                            const double* w, double inv, Eigen::Ref<Eigen::VectorXd> jacobian) const {
  jacobian.setZero();
  for (int axis = 0; axis < 3; ++axis) {
    if (a[axis] == 0.0) continue;
    const Eigen::MatrixXd& L = point_model.local_linear[static_cast<std::size_t>(axis)];
    for (int m = 0; m < coefficients_; ++m)
      if (w[m] != 0.0) jacobian.noalias() += (a[axis] * w[m] * inv) * L.row(m).transpose();
  }
}

void FrictionConstraints::setVariables(Eigen::Ref<const Eigen::VectorXd> x) {
  const auto forces = x.segment(variables_offset_, setup_.numVariables());
  const bool recompute = formulation_ && !(frozen_ && initialized_);
  std::size_t k = 0;
  for (const auto& iv : setup_.intervals())
    for (const auto& point_model : iv.points) {
      setup_.constraintForceCoefficients(iv, point_model, forces, u_);
      for (const FrictionFunction fn : setup_.functions()) updateSlot(iv, point_model, fn, slots_[k++], recompute);
    }
  initialized_ = true;
}

void FrictionConstraints::updateSlot(const IntervalTaylorModel& iv, const PointTaylorModel& point_model,
                                     FrictionFunction fn, SlotRows& slot, bool recompute) {
  const int n = coefficients_;
  double c[kMaxTaylorOrder + 1], w[kMaxTaylorOrder + 1];
  frictionCoefficients(fn, setup_.mu(point_model.point), u_, std::span<double>(c, static_cast<std::size_t>(n)));
  constraints::IntervalWeights& weights = slot.weights;
  if (recompute)
    formulation_->evaluateValues(-iv.h, iv.h, std::span<const double>(c, static_cast<std::size_t>(n)), values_, weights);
  const auto column_count = static_cast<Eigen::Index>(point_model.columns.size());
  const double inv = 1.0 / setup_.functionScale(fn);
  for (Eigen::Index r = 0; r < slot.rows(); ++r) {
    const Eigen::Index row = slot.first_row + r;
    auto jacobian = jacobian_.segment(jacobian_offset_[static_cast<std::size_t>(row)], column_count);
    envelope_curvature_[static_cast<std::size_t>(row)] = 0.0;
    for (int m = 0; m < n; ++m) w[m] = weights.value(r, m);
    double v = 0.0;
    if (slot.isPlane(r)) {
      // Tangent plane of the cone: mu u_n - cos(theta) u_1 - sin(theta) u_2 >= 0 (linear).
      const double inv_normal = 1.0 / setup_.functionScale(FrictionFunction::Normal);
      const Eigen::Vector3d a =
          coneTangentPlaneWeights(setup_.mu(point_model.point), slot.directions[static_cast<std::size_t>(r)]);
      for (int m = 0; m < n; ++m) v += w[m] * (a[0] * u_(0, m) + a[1] * u_(1, m) + a[2] * u_(2, m));
      g_(row) = v * inv_normal;
      linearJacobianRow(point_model, a, w, inv_normal, jacobian);
      continue;
    }
    for (int m = 0; m < n; ++m) v += w[m] * c[m];
    g_(row) = v * inv;
    // Frozen tau: the fixed-point derivative (value weights); else the exact one (gradient weights).
    if (!frozen_)
      for (int m = 0; m < n; ++m) w[m] = weights.gradient(r, m);
    jacobianRow(point_model, fn, w, inv, jacobian);
    if (envelope_ && !frozen_ && weights.curvature[r] != 0.0) {
      // The critical-point term of a row at a moving interior critical point: v = d g~'(tau)/dx.
      for (int m = 0; m < n; ++m) w[m] = weights.slope(r, m);
      jacobianRow(point_model, fn, w, 1.0, envelope_gradient_.col(row).head(column_count));
      envelope_curvature_[static_cast<std::size_t>(row)] = weights.curvature[r];
    }
  }
}

void FrictionConstraints::evaluate(Eigen::Ref<Eigen::VectorXd> g) const { g = g_; }

void FrictionConstraints::jacobianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  pattern.reserve(static_cast<std::size_t>(jacobian_count_));
  const auto& intervals = setup_.intervals();
  for (std::size_t r = 0; r < row_interval_.size(); ++r) {
    const auto& iv = intervals[static_cast<std::size_t>(row_interval_[r])];
    const auto& point_model = iv.points[static_cast<std::size_t>(row_point_[r])];
    for (const Eigen::Index c : point_model.columns)
      pattern.add(static_cast<Eigen::Index>(r), variables_offset_ + iv.first_variable + c);
  }
}

void FrictionConstraints::jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const { values = jacobian_; }

void FrictionConstraints::hessianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  // Linear rows under fixed weights (sampled, hull, the exchange's planes) have no Hessian.
  if (!needs_hessian_) return;
  std::size_t count = pattern.size();
  for (const auto& iv : setup_.intervals()) count += static_cast<std::size_t>(iv.local_variables * (iv.local_variables + 1) / 2);
  pattern.reserve(count);
  for (const auto& iv : setup_.intervals()) {
    const Eigen::Index first = variables_offset_ + iv.first_variable;
    for (Eigen::Index v = 0; v < iv.local_variables; ++v)
      for (Eigen::Index u = v; u < iv.local_variables; ++u) pattern.add(first + u, first + v);
  }
}

bool FrictionConstraints::pointHessian(const PointTaylorModel& point_model, std::size_t first_slot,
                                       Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::MatrixXd> hessian) const {
  const int n = coefficients_;
  const auto column_count = static_cast<Eigen::Index>(point_model.columns.size());
  bool touched = false;
  auto touch = [&] {
    if (!touched) hessian.setZero();
    touched = true;
  };
  for (std::size_t f = 0; f < setup_.functions().size(); ++f) {
    const FrictionFunction fn = setup_.functions()[f];
    const SlotRows& slot = slots_[first_slot + f];
    const double inv = 1.0 / setup_.functionScale(fn);
    // The critical-point terms (rank one per row at a moving interior critical point).
    for (Eigen::Index r = 0; r < slot.rows(); ++r) {
      const Eigen::Index row = slot.first_row + r;
      const double curvature = envelope_curvature_[static_cast<std::size_t>(row)];
      if (lambda(row) == 0.0 || curvature == 0.0) continue;
      touch();
      constraints::addCriticalPointHessianTerm(curvature, envelope_gradient_.col(row).head(column_count), lambda(row) * inv,
                                               hessian);
    }
    if (!isQuadratic(fn)) continue;
    // The quadratic part is linear in the weights: combine the rows first,
    // w = sum_r lambda_r W_r / scale (tangent-plane rows are linear: not in it).
    double w[kMaxTaylorOrder + 1] = {};
    bool any = false;
    for (Eigen::Index r = 0; r < slot.rows(); ++r) {
      const double l = lambda(slot.first_row + r);
      if (l == 0.0 || slot.isPlane(r)) continue;
      any = true;
      for (int m = 0; m < n; ++m) w[m] += l * inv * slot.weights.value(r, m);
    }
    if (!any) continue;
    touch();
    auto product = product_.topLeftCorner(n, column_count);
    const Eigen::Vector3d c = frictionWeights(fn, setup_.mu(point_model.point));
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::MatrixXd& L = point_model.local_linear[static_cast<std::size_t>(axis)];
      // product = 2 c_a H(w) L, H(w)_ij = w_{i+j} (i + j <= K)
      for (int i = 0; i < n; ++i) {
        auto product_row = product.row(i);
        product_row.setZero();
        for (int j = 0; i + j < n; ++j)
          if (w[i + j] != 0.0) product_row.noalias() += (2.0 * c[axis] * w[i + j]) * L.row(j);
      }
      hessian.template triangularView<Eigen::Lower>() += L.transpose() * product;
    }
  }
  return touched;
}

void FrictionConstraints::hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda,
                                        Eigen::Ref<Eigen::VectorXd> values) const {
  if (!needs_hessian_) return;
  const auto& intervals = setup_.intervals();
  const std::size_t functions = setup_.functions().size();
  Eigen::Index out = 0;
  std::size_t slot = 0;
  for (const auto& iv : intervals) {
    const Eigen::Index local = iv.local_variables;
    auto interval_hessian = interval_hessian_.topLeftCorner(local, local);
    interval_hessian.setZero();
    for (const auto& point_model : iv.points) {
      const auto column_count = static_cast<Eigen::Index>(point_model.columns.size());
      auto point_hessian = point_hessian_.topLeftCorner(column_count, column_count);
      const bool touched = pointHessian(point_model, slot, lambda, point_hessian);
      slot += functions;
      if (!touched) continue;
      if (column_count == local) {
        interval_hessian.template triangularView<Eigen::Lower>() += point_hessian;
        continue;
      }
      // columns are increasing, so u >= v stays in the lower triangle
      for (Eigen::Index v = 0; v < column_count; ++v)
        for (Eigen::Index u = v; u < column_count; ++u)
          interval_hessian(point_model.columns[static_cast<std::size_t>(u)],
                           point_model.columns[static_cast<std::size_t>(v)]) += point_hessian(u, v);
    }
    for (Eigen::Index v = 0; v < local; ++v)
      for (Eigen::Index u = v; u < local; ++u) values(out++) = interval_hessian(u, v);
  }
}

}  // namespace contacto

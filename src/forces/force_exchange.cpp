#include "contacto/forces/force_exchange.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include <Eigen/SparseCore>

#include "contacto/core/error.hpp"

#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/polynomial.hpp"

namespace contacto {
namespace {

// The cone margin mu u_n - |u_t| is not a polynomial. Its minimum lies near a critical point of
// the product mu^2 u_n^2 - |u_t|^2 where the margin is close to zero (where it matters); the
// uniform samples (kConeSamples - 1 interior ones) catch a lower margin elsewhere on the interval.
constexpr int kConeSamples = 16;

// A function's value in newtons at tau: itself for the linear ones (normal force, pyramid
// faces), the cone margin mu u_n - |u_t| for the cone (u: shifted surface-frame coefficients,
// 3 x (K+1)); theta: the direction of u_t there (the cone's tangent plane), NaN for the others.
double marginAt(FrictionFunction fn, double mu, const Eigen::MatrixXd& u, std::span<const double> c, double tau,
                double& theta) {
  theta = std::numeric_limits<double>::quiet_NaN();
  if (!isQuadratic(fn)) return poly::evaluate(c, tau);
  double v[3];
  for (int axis = 0; axis < 3; ++axis) {
    double s = 0.0;
    for (Eigen::Index m = u.cols() - 1; m >= 0; --m) s = s * tau + u(axis, m);
    v[axis] = s;
  }
  theta = std::atan2(v[1], v[0]);
  return coneMargin(mu, v[2], std::hypot(v[0], v[1]));
}

}  // namespace

FrictionFamily::FrictionFamily(const ForceProblemSetup& setup, double tolerance) : setup_(setup), tolerance_(tolerance) {}

double FrictionFamily::halfWidth(std::size_t slot) const {
  return setup_.intervals()[static_cast<std::size_t>(setup_.slots()[slot].interval)].h;
}

void FrictionFamily::initialCuts(const Eigen::VectorXd& x, std::vector<sip::Cut>& cuts) const {
  cuts.clear();
  Eigen::MatrixXd u(3, setup_.order() + 1);
  for (const auto& iv : setup_.intervals())
    for (const auto& point_model : iv.points) {
      setup_.constraintForceCoefficients(iv, point_model, x, u);
      const double theta = std::atan2(u(1, 0), u(0, 0));  // u_t at the midpoint
      for (const FrictionFunction fn : setup_.functions())
        cuts.push_back({0.0, isQuadratic(fn) ? theta : std::numeric_limits<double>::quiet_NaN()});
    }
}

void FrictionFamily::scan(const Eigen::VectorXd& x, sip::ExchangeRule rule, const CandidateVisitor& visit) const {
  const bool every_critical_point = rule == sip::ExchangeRule::EveryCriticalPoint;
  const int n = setup_.order() + 1;
  const int product_size = 2 * n - 1;  // the untruncated cone polynomial: degree 2K
  std::vector<double> c(static_cast<std::size_t>(n)), critical(static_cast<std::size_t>(product_size)),
      product(static_cast<std::size_t>(product_size));
  std::vector<sip::Candidate> candidates;
  candidates.reserve(static_cast<std::size_t>(product_size + kConeSamples + 3));
  Eigen::MatrixXd u(3, n);
  std::size_t slot = 0;
  for (const IntervalTaylorModel& iv : setup_.intervals())
    for (const PointTaylorModel& point_model : iv.points) {
      setup_.constraintForceCoefficients(iv, point_model, x, u);
      const double mu = setup_.mu(point_model.point);
      for (const FrictionFunction fn : setup_.functions()) {
        candidates.clear();
        auto add = [&](double tau, bool is_critical) { candidates.push_back({sip::Cut{tau}, 0.0, is_critical}); };
        std::span<const double> model;
        if (isQuadratic(fn)) {
          frictionCoefficients(fn, mu, u, product);  // all 2K + 1 coefficients
          const int k = poly::criticalPoints(product, -iv.h, iv.h, critical);
          for (int i = 0; i < k; ++i) add(critical[static_cast<std::size_t>(i)], true);
          add(-iv.h, true);
          add(iv.h, true);
          for (int j = 1; j < kConeSamples; ++j) add(-iv.h + 2.0 * iv.h * j / kConeSamples, false);
        } else {
          frictionCoefficients(fn, mu, u, c);
          model = std::span<const double>(c.data(), c.size());
          add(poly::intervalMinimum(model, -iv.h, iv.h).argmin, true);  // eq. (15)
          if (every_critical_point) {
            const int k = poly::criticalPoints(model, -iv.h, iv.h, critical);
            for (int i = 0; i < k; ++i) add(critical[static_cast<std::size_t>(i)], true);
            add(-iv.h, true);
            add(iv.h, true);
          }
        }
        for (sip::Candidate& candidate : candidates)
          candidate.margin = marginAt(fn, mu, u, model, candidate.cut.tau, candidate.cut.direction);
        visit(slot++, candidates);
      }
    }
}

double FrictionFamily::lowestMargin(const Eigen::VectorXd& x) const {
  double lowest = std::numeric_limits<double>::infinity();
  scan(x, sip::ExchangeRule::WorstPoint, [&](std::size_t, std::span<const sip::Candidate> candidates) {
    double slot_lowest = std::numeric_limits<double>::infinity();
    for (const sip::Candidate& c : candidates) slot_lowest = std::min(slot_lowest, c.margin);
    lowest = std::min(lowest, slot_lowest);
  });
  return lowest;
}

void ForceExchangeSubproblem::quadraticCost(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& c, double& f0) const {
  // ForceCost: (x^T A x + 2 b^T x + c0) / scale, so H = 2 A / scale, c = 2 b / scale, f0 = c0 / scale.
  const ForceProblemSetup& s = *setup_;
  const double inv = 1.0 / ForceNlp::objectiveScale(s);
  double c0 = 0.0;
  s.costQuadratic(lower, c, c0);
  lower *= 2.0 * inv;
  c *= 2.0 * inv;
  f0 = c0 * inv;
}

void ForceExchangeSubproblem::linearRow(std::size_t family, std::size_t slot, const sip::Cut& cut,
                                        std::vector<Eigen::Index>& columns, std::vector<double>& values,
                                        double& offset, double& lower) const {
  // FrictionConstraints' exchange rows (updateSlot): at fixed tau, w_m = tau^m, the row is
  // inv * sum_m w_m a . u_m(x) >= 0 with u the constraint-shifted surface-frame coefficients, a the
  // function's weights (or the cone's tangent plane at cut.direction), inv 1 / its scale.
  const ForceProblemSetup& s = *setup_;
  if (family != 0 || slot >= s.slots().size())
    throw LogicError("ForceExchangeSubproblem::linearRow: family " + std::to_string(family) + ", slot " +
                     std::to_string(slot) + " of " + std::to_string(s.slots().size()));
  const FrictionSlot where = s.slots()[slot];
  const IntervalTaylorModel& iv = s.intervals()[static_cast<std::size_t>(where.interval)];
  const PointTaylorModel& point_model = iv.points[static_cast<std::size_t>(where.point)];
  const double mu = s.mu(where.point);
  if (!(std::abs(cut.tau) <= iv.h * (1.0 + 1e-12)))
    throw LogicError("ForceExchangeSubproblem::linearRow: cut at tau = " + std::to_string(cut.tau) +
                     " outside its interval [-h, h], h = " + std::to_string(iv.h));
  const bool plane = cut.hasDirection();
  if (isQuadratic(where.function) && !plane)
    throw LogicError("ForceExchangeSubproblem::linearRow: a cone cut without a direction is not a linear row");
  const Eigen::Vector3d a = plane ? coneTangentPlaneWeights(mu, cut.direction) : frictionWeights(where.function, mu);
  const double inv = 1.0 / s.functionScale(plane ? FrictionFunction::Normal : where.function);
  const int n = s.order() + 1;
  double w[kMaxTaylorOrder + 1];
  double power = 1.0;
  for (int m = 0; m < n; ++m, power *= cut.tau) w[m] = power;
  // Offset: the coefficients at x = 0 (local_offset, u_n shifted by -margin / mu).
  double value = 0.0;
  for (int m = 0; m < n; ++m) {
    double coefficient = a[0] * point_model.local_offset(0, m) + a[1] * point_model.local_offset(1, m) + a[2] * point_model.local_offset(2, m);
    if (m == 0) coefficient -= a[2] * s.input().settings.constraint_margin / mu;
    value += w[m] * coefficient;
  }
  offset = value * inv;
  lower = 0.0;
  const auto column_count = static_cast<Eigen::Index>(point_model.columns.size());
  for (Eigen::Index col = 0; col < column_count; ++col) {
    double v = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      if (a[axis] == 0.0) continue;
      const Eigen::MatrixXd& L = point_model.local_linear[static_cast<std::size_t>(axis)];
      for (int m = 0; m < n; ++m) v += a[axis] * w[m] * L(m, col);
    }
    columns.push_back(iv.first_variable + point_model.columns[static_cast<std::size_t>(col)]);
    values.push_back(v * inv);
  }
}

nlp::Problem& ForceExchangeSubproblem::assemble(const sip::CutSet& cuts, const Eigen::VectorXd& x) {
  nlp_.reset();
  nlp_.emplace(setup_, cuts, &x);
  return nlp_->problem();
}

}  // namespace contacto

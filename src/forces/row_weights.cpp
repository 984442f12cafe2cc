#include "contacto/forces/row_weights.hpp"

#include <cmath>
#include <span>
#include <string>

#include <algorithm>
#include <array>
#include <complex>

#include "contacto/core/error.hpp"
#include "contacto/poly/roots.hpp"

namespace contacto {

constraints::FormulationKind formulationKind(ConstraintFormulation f) {
  switch (f) {
    case ConstraintFormulation::ContinuousMin: return constraints::FormulationKind::ContinuousMin;
    case ConstraintFormulation::ContinuousCritical: return constraints::FormulationKind::ContinuousCritical;
    case ConstraintFormulation::Sampled: return constraints::FormulationKind::Sampled;
    case ConstraintFormulation::Hull: return constraints::FormulationKind::Hull;
  }
  return constraints::FormulationKind::ContinuousMin;
}

RowWeights::RowWeights(ConstraintFormulation formulation, int order, double h, int samples) : order_(order), h_(h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw InputError("RowWeights: interval half-width " + std::to_string(h) + ": expected a finite h > 0");
  if (formulation == ConstraintFormulation::Sampled && samples < 1)
    throw InputError("settings.samples_per_interval = " + std::to_string(samples) + ": expected >= 1");
  constraints::FormulationSettings fs;
  fs.kind = formulationKind(formulation);
  fs.order = order;
  fs.samples = samples < 1 ? 1 : samples;
  formulation_ = constraints::makeFormulation(fs);
  rows_ = formulation_->constraintsPerInterval();
  adaptive_ = formulation == ConstraintFormulation::ContinuousMin ||
              formulation == ConstraintFormulation::ContinuousCritical;
  critical_ = formulation == ConstraintFormulation::ContinuousCritical;
  if (critical_ && order > 15)
    throw InputError("RowWeights: continuous-critical supports Taylor orders up to 15, got " + std::to_string(order));
  weights_ = formulation_->makeWeights();
  values_.assign(static_cast<std::size_t>(rows_), 0.0);
}

RowWeights RowWeights::atPoints(int order, double h, const std::vector<double>& taus) {
  RowWeights w(ConstraintFormulation::Sampled, order, h, 1);
  if (taus.empty()) throw InputError("RowWeights::atPoints: expected at least one point");
  for (const double t : taus)
    if (!(std::abs(t) <= h * (1.0 + 1e-12)))
      throw InputError("RowWeights::atPoints: point " + std::to_string(t) + " outside [-h, h], h = " + std::to_string(h));
  w.fixedPoints_ = taus;
  w.rows_ = static_cast<int>(taus.size());
  w.adaptive_ = false;
  return w;
}

void RowWeights::criticalSlots(const double* c, double* w, double* gw, double* tau, unsigned char* stationary) const {
  // Continuous slots: both ends, then clamp(Re z) of EVERY root z of g~' (K - 1 of them, a complex
  // pair counted twice), sorted. Roots move continuously with the coefficients, and so do
  // clamping and sorting, so every row's value is continuous in x (no slot changes meaning).
  const int n = order_ + 1;
  const int nd = order_;  // coefficients of g~'(h u): degree K - 1
  std::array<double, 16> q{};
  double hp = 1.0;
  for (int i = 0; i < nd; ++i) {
    q[static_cast<std::size_t>(i)] = (i + 1) * c[i + 1] * hp;
    hp *= h_;
  }
  struct Slot {
    double u, im;
    int kind;  // 0: real interior root, 1: end point (clamped), 2: real part of a complex root
  };
  std::array<poly::Root, 16> roots{};
  std::array<Slot, 16> slots{};
  int ns = 0;
  const int nr = poly::roots(std::span<const double>(q.data(), static_cast<std::size_t>(nd)),
                             std::span<poly::Root>(roots.data(), roots.size()));
  for (int i = 0; i < nr && ns < nd - 1; ++i) {
    const poly::Root& z = roots[static_cast<std::size_t>(i)];
    const int copies = z.im != 0.0 ? 2 : 1;
    for (int k = 0; k < copies && ns < nd - 1; ++k) slots[static_cast<std::size_t>(ns++)] = {z.re, z.im, z.im != 0.0 ? 2 : 0};
  }
  while (ns < nd - 1) slots[static_cast<std::size_t>(ns++)] = {1.0, 0.0, 1};  // degree drop: root at infinity
  for (int i = 0; i < ns; ++i) {
    Slot& sl = slots[static_cast<std::size_t>(i)];
    if (sl.u <= -1.0 || sl.u >= 1.0) sl = {std::clamp(sl.u, -1.0, 1.0), 0.0, 1};
  }
  std::sort(slots.begin(), slots.begin() + ns, [](const Slot& a, const Slot& b) { return a.u < b.u; });
  auto powers = [&](double t, double* out) {
    double p = 1.0;
    for (int m = 0; m < n; ++m) {
      out[m] = p;
      p *= t;
    }
  };
  for (int r = 0; r < rows_; ++r) {
    double t;
    int kind = 1;
    double im = 0.0;
    if (r == 0) {
      t = -h_;
    } else if (r == 1) {
      t = h_;
    } else {
      const Slot& sl = slots[static_cast<std::size_t>(r - 2)];
      t = h_ * sl.u;
      kind = sl.kind;
      im = h_ * sl.im;
    }
    tau[r] = t;
    powers(t, w + r * n);
    for (int m = 0; m < n; ++m) gw[r * n + m] = w[r * n + m];
    if (kind == 2) {
      // tau = Re z moves with x and g~'(tau) != 0: dz/dc_j = -j z^(j-1) / g~''(z) (implicit
      // differentiation of g~'(z) = 0), so d row / dc_j = tau^j + g~'(tau) Re(dz/dc_j).
      const std::complex<double> z(t, im);
      std::complex<double> g2(0.0), zp(1.0);
      for (int m = 2; m < n; ++m) {
        g2 += static_cast<double>(m * (m - 1)) * c[m] * zp;
        zp *= z;
      }
      double g1 = 0.0, tp = 1.0;
      for (int m = 1; m < n; ++m) {
        g1 += m * c[m] * tp;
        tp *= t;
      }
      if (std::abs(g2) > 0.0) {
        std::complex<double> zj(1.0);  // z^(j-1)
        for (int j = 1; j < n; ++j) {
          gw[r * n + j] -= g1 * std::real(static_cast<double>(j) * zj / g2);
          zj *= z;
        }
      }
    }
    if (stationary) stationary[r] = kind == 0 ? 1 : 0;
  }
}

void RowWeights::compute(const double* c, double* w, double* gw, double* tau, unsigned char* stationary) const {
  const int n = order_ + 1;
  if (!fixedPoints_.empty()) {
    for (int r = 0; r < rows_; ++r) {
      const double t = fixedPoints_[static_cast<std::size_t>(r)];
      double p = 1.0;
      for (int m = 0; m < n; ++m) {
        w[r * n + m] = gw[r * n + m] = p;
        p *= t;
      }
      tau[r] = t;
      if (stationary) stationary[r] = 0;
    }
    return;
  }
  if (critical_) {
    criticalSlots(c, w, gw, tau, stationary);
    return;
  }
  formulation_->evaluateValues(-h_, h_, std::span<const double>(c, static_cast<std::size_t>(n)), values_, weights_);
  for (int r = 0; r < rows_; ++r) {
    for (int m = 0; m < n; ++m) {
      w[r * n + m] = weights_.value(r, m);
      gw[r * n + m] = weights_.gradient(r, m);
    }
    const double t = weights_.points(r);
    tau[r] = t;
    if (!stationary) continue;
    // Interior point where g~' vanishes (relative to the size of g~' on the interval).
    unsigned char flag = 0;
    if (adaptive_ && t > -h_ * (1.0 - 1e-12) && t < h_ * (1.0 - 1e-12)) {
      double d = 0.0, size = 0.0, hp = 1.0;
      for (int m = n - 1; m >= 1; --m) d = d * t + m * c[m];
      for (int m = 1; m < n; ++m) {
        size += std::abs(m * c[m]) * hp;
        hp *= h_;
      }
      flag = std::abs(d) <= 1e-8 * size ? 1 : 0;
    }
    stationary[r] = flag;
  }
}

}  // namespace contacto

#include "contacto/forces/row_weights.hpp"

#include <cmath>
#include <span>
#include <string>

#include "contacto/core/error.hpp"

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
  weights_ = formulation_->makeWeights();
  values_.assign(static_cast<std::size_t>(rows_), 0.0);
}

void RowWeights::compute(const double* c, double* w, double* gw, double* tau, unsigned char* stationary) const {
  const int n = order_ + 1;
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

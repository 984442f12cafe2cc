#pragma once
/// \file
/// Duration scaling (TRAJECTORY.md, "Duration as a variable"): with s = t / T, a function of the
/// normalized time expanded as a jet in sigma = s - s_mid is, in real time tau = t - t_mid = T sigma,
/// the jet whose coefficient j is divided by T^j. d/dT of the real-time coefficient j at fixed
/// sigma-coefficients is -j / T times it.
#include <cmath>

#include "contacto/taylor/jet.hpp"

namespace contacto {

/// Real-time jet (in tau) of a normalized-time jet (in sigma), duration T > 0.
template <int K>
Jet<K> toRealTime(const Jet<K>& sigma_jet, double duration) {
  Jet<K> r;
  double scale = 1.0;
  for (int j = 0; j <= K; ++j) {
    r[j] = sigma_jet[j] * scale;
    scale /= duration;
  }
  return r;
}

/// Normalized-time jet of a real-time jet: coefficient j multiplied by T^j.
template <int K>
Jet<K> toNormalizedTime(const Jet<K>& tau_jet, double duration) {
  Jet<K> r;
  double scale = 1.0;
  for (int j = 0; j <= K; ++j) {
    r[j] = tau_jet[j] * scale;
    scale *= duration;
  }
  return r;
}

}  // namespace contacto

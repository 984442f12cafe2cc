#pragma once
// Certificate of "a set of constraints c(t) >= 0 on time intervals", for any problem that can
// evaluate its functions on Jet<N, Interval> (docs/certificate.md). The contact-force
// certificate (contact_certificate.hpp) is one instance; trajectory problems (joint, velocity,
// torque limits, contact drift) plug in the same way.
//
// A FunctionSet provides
//   int functionCount() const;                       // smooth functions g_i(t), expanded
//   int constraintCount() const;                     // constraints c_k(t) >= 0
//   template <int N> void expand(const Interval& t, std::span<Jet<N, Interval>> g);
//       // Taylor coefficients (order N) of every g_i about EVERY expansion point t* in t,
//       // enclosed: for a point interval the polynomial part, for the interval hull the
//       // (N)-th coefficient over the whole interval (the Lagrange remainder). N is K or K + 1.
//   double constraintLowerBound(int k, std::span<const FunctionRange> g) const;
//       // a proven lower bound of c_k over a piece, from the proven ranges of the g_i there
//   void sample(double t, std::span<double> c);        // exact (double) values of every c_k at t
//
// On each piece [a, b], t_mid = (a + b) / 2, tau in [a - t_mid, b - t_mid] (enclosed outwards):
//   g_i(t_mid + tau) = sum_{j <= K} g_ij tau^j + g_i^(K+1)(xi) / (K+1)! tau^(K+1),  xi in [a, b]
// (Taylor with the Lagrange remainder), so g_i(t) lies in the interval polynomial whose first
// K + 1 coefficients are the point expansion's enclosures and whose last is the hull expansion's
// enclosure of the (K+1)-th coefficient; polynomialBounds() bounds it rigorously. A piece whose
// constraints are not all proven >= 0 is bisected, up to settings.max_depth. With
// settings.tightness = r > 0 a piece is also bisected while some constraint's proven bound is
// below r times that constraint's smallest exact sample on the interval (the samples are taken
// first): the proven bound then approaches the sampled one, at the cost of more pieces (the
// tightness study; the verdict does not depend on it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "contacto/certify/polynomial_bounds.hpp"
#include "contacto/core/error.hpp"
#include "contacto/taylor/interval.hpp"
#include "contacto/taylor/jet.hpp"

namespace contacto::certify {

/// Proven range of one function over a piece.
struct FunctionRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool finite = false;
};

struct CertifySettings {
  int order = 5;          ///< K: degree of the Taylor polynomials (3..7); the remainder uses order K + 1
  int max_depth = 6;      ///< bisection depth: at most 2^max_depth pieces per interval
  int samples = 32;       ///< exact evaluations per interval (uniform, ends included) + 1
  int initial_split = 1;  ///< each interval is first cut into this many equal pieces (tightness vs piece length)
  /// 0: stop bisecting a piece once it is certified. r in (0, 1]: go on while a proven bound is
  /// below r x the constraint's smallest sample on the interval (where that sample is > 0).
  double tightness = 0.0;
  PolynomialBoundSettings bounds;
};

enum class Verdict { Certified, NotCertified, Violated };
inline const char* toString(Verdict v) {
  switch (v) {
    case Verdict::Certified: return "certified";
    case Verdict::NotCertified: return "not certified";
    default: return "violated";
  }
}

/// Per interval: the proven lower bound and the smallest sampled value of every constraint.
struct IntervalBounds {
  double t_a = 0.0, t_b = 0.0;
  int depth = 0;   ///< bisection depth reached (0: the interval itself)
  int pieces = 1;  ///< pieces evaluated in the end (leaves)
  std::vector<double> lower;    ///< per constraint: min over the leaves of the proven lower bound
  std::vector<double> sampled;  ///< per constraint: min over the samples
  std::vector<double> t_sampled;  ///< where the sampled minimum was found
  bool certified = false;       ///< every lower bound >= 0
};

struct FunctionCertificate {
  Verdict verdict = Verdict::NotCertified;
  int order = 0, max_depth = 0;
  double tightness_target = 0.0;  ///< settings.tightness
  int depth_used = 0;      ///< deepest bisection over all intervals
  int pieces = 0;          ///< leaves over all intervals
  int expansions = 0;      ///< point + hull expansions run
  int samples = 0;
  double time_s = 0.0;
  std::vector<IntervalBounds> intervals;
};

namespace detail {

template <int K, class FunctionSet>
FunctionCertificate certifyOrder(FunctionSet& fs, const std::vector<std::pair<double, double>>& intervals,
                                 const std::vector<double>& breakpoints, const CertifySettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  const int nf = fs.functionCount(), nc = fs.constraintCount();
  std::vector<Jet<K, Interval>> point(static_cast<std::size_t>(nf));
  std::vector<Jet<K + 1, Interval>> hull(static_cast<std::size_t>(nf));
  std::vector<FunctionRange> ranges(static_cast<std::size_t>(nf));
  std::vector<double> values(static_cast<std::size_t>(nc));
  std::vector<Interval> coefficients(K + 2);
  FunctionCertificate out;
  out.order = K;
  out.max_depth = settings.max_depth;
  out.tightness_target = settings.tightness;
  bool any_violation = false, all_certified = true;
  struct Piece {
    double a, b;
    int depth;
  };
  std::vector<Piece> stack;
  for (const auto& [ta, tb] : intervals) {
    IntervalBounds ib;
    ib.t_a = ta;
    ib.t_b = tb;
    ib.lower.assign(static_cast<std::size_t>(nc), std::numeric_limits<double>::infinity());
    ib.sampled.assign(static_cast<std::size_t>(nc), std::numeric_limits<double>::infinity());
    ib.t_sampled.assign(static_cast<std::size_t>(nc), ta);
    ib.pieces = 0;
    // Exact samples: uniform, both ends included (first: the tightness target needs them).
    const int ns = std::max(1, settings.samples);
    for (int s = 0; s <= ns; ++s) {
      const double t = s == ns ? tb : ta + (tb - ta) * s / ns;
      fs.sample(t, std::span<double>(values));
      ++out.samples;
      for (int k = 0; k < nc; ++k)
        if (values[static_cast<std::size_t>(k)] < ib.sampled[static_cast<std::size_t>(k)] ||
            std::isnan(values[static_cast<std::size_t>(k)])) {
          ib.sampled[static_cast<std::size_t>(k)] = values[static_cast<std::size_t>(k)];
          ib.t_sampled[static_cast<std::size_t>(k)] = t;
        }
    }
    // Initial pieces: the interval cut at every breakpoint strictly inside it (where a function
    // may not be smooth, e.g. a knot closer to an interval end than the interval code's merge
    // tolerance), in time order on the stack (last = first in time).
    stack.clear();
    {
      std::vector<double> cuts;
      for (double b : breakpoints)
        if (b > ta && b < tb) cuts.push_back(b);
      const int split = std::max(1, settings.initial_split);
      for (int i = 1; i < split; ++i) cuts.push_back(ta + (tb - ta) * i / split);
      std::sort(cuts.begin(), cuts.end());
      double hi = tb;
      for (auto it = cuts.rbegin(); it != cuts.rend(); ++it)
        if (*it > ta && *it < hi) {
          stack.push_back(Piece{*it, hi, 0});
          hi = *it;
        }
      stack.push_back(Piece{ta, hi, 0});
    }
    while (!stack.empty()) {
      const Piece piece = stack.back();
      stack.pop_back();
      const double t_mid = 0.5 * piece.a + 0.5 * piece.b;
      const Interval tau_a = Interval(piece.a) - t_mid, tau_b = Interval(piece.b) - t_mid;
      fs.template expand<K>(Interval(t_mid), std::span<Jet<K, Interval>>(point));
      fs.template expand<K + 1>(Interval(piece.a, piece.b), std::span<Jet<K + 1, Interval>>(hull));
      out.expansions += 2;
      for (int i = 0; i < nf; ++i) {
        for (int j = 0; j <= K; ++j) coefficients[static_cast<std::size_t>(j)] = point[static_cast<std::size_t>(i)][j];
        coefficients[K + 1] = hull[static_cast<std::size_t>(i)][K + 1];
        const PolynomialBounds pb = polynomialBounds(coefficients, tau_a.lower(), tau_b.upper(), settings.bounds);
        ranges[static_cast<std::size_t>(i)] = FunctionRange{pb.lower, pb.upper, pb.finite};
      }
      double worst = std::numeric_limits<double>::infinity();
      for (int k = 0; k < nc; ++k) values[static_cast<std::size_t>(k)] = fs.constraintLowerBound(k, ranges);
      for (double v : values) worst = std::min(worst, std::isnan(v) ? -std::numeric_limits<double>::infinity() : v);
      bool loose = false;  // some bound below the tightness target
      if (settings.tightness > 0.0)
        for (int k = 0; k < nc && !loose; ++k) {
          const double smp = ib.sampled[static_cast<std::size_t>(k)];
          loose = smp > 0.0 && !(values[static_cast<std::size_t>(k)] >= settings.tightness * smp);
        }
      const double half = 0.5 * piece.a + 0.5 * piece.b;
      if ((!(worst >= 0.0) || loose) && piece.depth < settings.max_depth && half > piece.a && half < piece.b) {
        stack.push_back(Piece{half, piece.b, piece.depth + 1});
        stack.push_back(Piece{piece.a, half, piece.depth + 1});
        continue;
      }
      ++ib.pieces;
      ib.depth = std::max(ib.depth, piece.depth);
      for (int k = 0; k < nc; ++k) {
        const double v = std::isnan(values[static_cast<std::size_t>(k)]) ? -std::numeric_limits<double>::infinity()
                                                                           : values[static_cast<std::size_t>(k)];
        ib.lower[static_cast<std::size_t>(k)] = std::min(ib.lower[static_cast<std::size_t>(k)], v);
      }
    }
    ib.certified = true;
    for (int k = 0; k < nc; ++k) {
      if (!(ib.lower[static_cast<std::size_t>(k)] >= 0.0)) ib.certified = false;
      if (!(ib.sampled[static_cast<std::size_t>(k)] >= 0.0)) any_violation = true;
    }
    all_certified = all_certified && ib.certified;
    out.depth_used = std::max(out.depth_used, ib.depth);
    out.pieces += ib.pieces;
    out.intervals.push_back(std::move(ib));
  }
  out.verdict = any_violation ? Verdict::Violated : (all_certified ? Verdict::Certified : Verdict::NotCertified);
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace detail

/// Runs the certificate with the order settings.order (3, 4, 5, 6 or 7; InputError otherwise).
/// Every function must be smooth on each interval cut at the sorted `breakpoints` (for splines:
/// their knots), i.e. each piece handed to expand() lies in one knot span.
template <class FunctionSet>
FunctionCertificate certifyFunctions(FunctionSet& fs, const std::vector<std::pair<double, double>>& intervals,
                                     const std::vector<double>& breakpoints, const CertifySettings& settings) {
  switch (settings.order) {
    case 3: return detail::certifyOrder<3>(fs, intervals, breakpoints, settings);
    case 4: return detail::certifyOrder<4>(fs, intervals, breakpoints, settings);
    case 5: return detail::certifyOrder<5>(fs, intervals, breakpoints, settings);
    case 6: return detail::certifyOrder<6>(fs, intervals, breakpoints, settings);
    case 7: return detail::certifyOrder<7>(fs, intervals, breakpoints, settings);
    default: throw InputError("certify: order " + std::to_string(settings.order) + ": expected 3..7");
  }
}

}  // namespace contacto::certify

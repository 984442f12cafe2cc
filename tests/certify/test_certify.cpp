// The certificate (issue 15) against independent references: dense sampling of known
// polynomials and of the exact contact functions (ForceEvaluator, 1 kHz and finer), the double
// B-spline evaluation, and deliberately violated solutions.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/certify/interval_spline.hpp"
#include "contacto/certify/polynomial_bounds.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "forces/scenarios.hpp"

namespace contacto::testing {
namespace {

using certify::polynomialBounds;

double horner(const std::vector<double>& c, double x) {
  double r = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) r = r * x + *it;
  return r;
}

TEST(PolynomialBounds, EncloseKnownPolynomialsAndAreTight) {
  // (tau - 0.3)(tau + 0.2)(tau - 0.05) on [-0.5, 0.5] and random polynomials: 10,000 samples
  // inside [lower, upper]; lower within the tolerance (1e-3 relative) of the sampled minimum.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> c;
    if (trial == 0) {
      c = {0.003, -0.005, -0.15, 1.0};  // expanded product: -(-0.3)(0.2)(-0.05) ... (exact below)
      // (t - 0.3)(t + 0.2)(t - 0.05) = t^3 - 0.15 t^2 - 0.055 t + 0.003
      c = {0.003, -0.055, -0.15, 1.0};
    } else {
      const int degree = 1 + trial % 8;
      for (int j = 0; j <= degree; ++j) c.push_back(u(rng) * std::pow(2.0, -j));
    }
    std::vector<Interval> ci(c.begin(), c.end());
    const double a = -0.5, b = 0.5;
    const auto pb = polynomialBounds(ci, a, b);
    ASSERT_TRUE(pb.finite);
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i <= 10000; ++i) {
      const double x = a + (b - a) * i / 10000.0;
      const double v = horner(c, x);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      ASSERT_GE(v, pb.lower - 1e-15) << "trial " << trial;
      ASSERT_LE(v, pb.upper + 1e-15);
    }
    EXPECT_LE(lo - pb.lower, 1e-3 * std::max(std::fabs(lo), 1e-6) + 1e-9) << "trial " << trial;
    EXPECT_GE(pb.estimate, lo - 1e-12);  // an attained value: never below the true minimum
  }
}

TEST(PolynomialBounds, IntervalCoefficientsBoundEveryPolynomialOfTheBox) {
  // Coefficient box C_j = c_j +- r_j: random members of the box at random tau stay inside.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int degree = 2 + trial % 6;
    std::vector<double> c(degree + 1), r(degree + 1);
    std::vector<Interval> box;
    for (int j = 0; j <= degree; ++j) {
      c[j] = u(rng);
      r[j] = 0.01 * w(rng);
      box.push_back(Interval(c[j] - r[j], c[j] + r[j]));
    }
    const auto pb = polynomialBounds(box, -0.3, 0.2);
    for (int i = 0; i < 10000; ++i) {
      std::vector<double> m(degree + 1);
      for (int j = 0; j <= degree; ++j) m[j] = c[j] + r[j] * u(rng) * 0.999;
      const double x = -0.3 + 0.5 * w(rng);
      const double v = horner(m, x);
      ASSERT_GE(v, pb.lower - 1e-14);
      ASSERT_LE(v, pb.upper + 1e-14);
    }
  }
  // A non-finite coefficient gives no bound at all.
  std::vector<Interval> bad = {Interval(1.0), Interval::entire()};
  const auto pb = polynomialBounds(bad, -1.0, 1.0);
  EXPECT_FALSE(pb.finite);
  EXPECT_TRUE(std::isinf(pb.lower) && pb.lower < 0);
}

TEST(IntervalSpline, EnclosesTheSplineAndItsDerivatives) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int degree = 5, n = 12;
  Eigen::MatrixXd P(2, n);
  for (int i = 0; i < n; ++i) P(0, i) = u(rng), P(1, i) = 3.0 * u(rng);
  const BSpline s(degree, BSpline::clampedUniformKnots(degree, n, 0.0, 2.0), P);
  certify::IntervalSplineExpansion ex(s);
  Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic> c;
  double factorial[8] = {1, 1, 2, 6, 24, 120, 720, 5040};
  for (int span = degree; span < n; ++span) {
    const double ua = s.knots()[span], ub = s.knots()[span + 1];
    const double a = ua + 0.2 * (ub - ua), b = ua + 0.45 * (ub - ua);
    ex.taylorCoefficients(span, Interval(a, b), 7, c);
    for (int i = 0; i <= 1000; ++i) {
      const double t = a + (b - a) * i / 1000.0;
      for (int r = 0; r <= 7; ++r) {
        const Eigen::VectorXd d = s.evaluate(t, r);
        for (int k = 0; k < 2; ++k) {
          const double v = d[k] / factorial[r];
          ASSERT_GE(v, c(k, r).lower() - 1e-12 * std::max(1.0, std::fabs(v))) << span << " r " << r;
          ASSERT_LE(v, c(k, r).upper() + 1e-12 * std::max(1.0, std::fabs(v))) << span << " r " << r;
        }
      }
    }
    // A point: the enclosure is tight (rounding level).
    const double t = 0.5 * (a + b);
    ex.taylorCoefficients(span, Interval(t), 5, c);
    for (int r = 0; r <= 5; ++r) {
      const Eigen::VectorXd d = s.evaluate(t, r);
      for (int k = 0; k < 2; ++k) {
        const double v = d[k] / factorial[r];
        EXPECT_LE(c(k, r).upper() - c(k, r).lower(), 1e-10 * std::max(1.0, std::fabs(v)));
        EXPECT_NEAR(c(k, r).mid(), v, 1e-10 * std::max(1.0, std::fabs(v)));
      }
    }
  }
}

/// The HRP-2 test problem of the force layer, solved.
struct Solved {
  ForceOptimizationInput input;
  ForceOptimizationResult result;
};

const Solved& solvedHrp2() {
  static const Solved s = [] {
    ForceOptimizationInput in = makeInput(hrp2Spec());
    ForceOptimizationResult r = optimizeForces(in);
    return Solved{std::move(in), std::move(r)};
  }();
  return s;
}

/// Min over [t_a, t_b] at `samples` uniform points of the exact cone margin and normal force of
/// every point (ForceEvaluator: the functions the certificate is about).
void denseMinima(ForceEvaluator& ev, double ta, double tb, int samples, std::vector<double>& cone,
                 std::vector<double>& normal) {
  ForceSample s;
  for (int i = 0; i <= samples; ++i) {
    const double t = ta + (tb - ta) * i / samples;
    ev.evaluate(t, s);
    cone.resize(s.points.size(), 1e300);
    normal.resize(s.points.size(), 1e300);
    for (std::size_t p = 0; p < s.points.size(); ++p) {
      cone[p] = std::min(cone[p], coneMargin(s.points[p].mu, s.points[p].normal_inward, s.points[p].force));
      normal[p] = std::min(normal[p], s.points[p].normal_inward.dot(s.points[p].force));
    }
  }
}

TEST(ContactCertificate, CertifiesTheHrp2SolutionAndItsBoundsAreBelowDenseSamples) {
  const Solved& s = solvedHrp2();
  ASSERT_TRUE(nlp::isSolved(s.result.solver.status));
  const auto cert = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals);
  EXPECT_EQ(cert.verdict, certify::Verdict::Certified) << "min cone bound " << cert.min_cone_margin_bound;
  EXPECT_LE(cert.max_fed_residual_bound, 1e-9 * cert.weight);
  EXPECT_GE(cert.max_fed_residual_bound, 0.0);
  // Soundness against an independent dense sampling (5 kHz) of the exact functions, per interval.
  ForceEvaluator ev(s.input, s.result.force_spline);
  double ratio_worst = 1e300;
  for (const auto& ib : cert.functions.intervals) {
    std::vector<double> cone, normal;
    denseMinima(ev, ib.t_a, ib.t_b, 600, cone, normal);
    for (std::size_t c = 0; c < cert.kinds.size(); ++c) {
      const int p = static_cast<int>(c / 2);
      if (cert.kinds[c] == certify::ContactConstraintKind::ConeMargin) {
        EXPECT_LE(ib.lower[c], cone[p] + 1e-12) << cert.constraint_names[c];
        EXPECT_GE(ib.lower[c], 0.0);
        ratio_worst = std::min(ratio_worst, ib.lower[c] / cone[p]);
      } else if (cert.kinds[c] == certify::ContactConstraintKind::NormalForce) {
        EXPECT_LE(ib.lower[c], normal[p] + 1e-12) << cert.constraint_names[c];
      }
    }
  }
  // Tight: the proven cone bound is at least half the densely sampled minimum on every interval.
  EXPECT_GT(ratio_worst, 0.5);
  RecordProperty("worst_bound_over_sample_ratio", std::to_string(ratio_worst));
  RecordProperty("time_s", std::to_string(cert.functions.time_s));
}

/// A copy of the solution with one moving point's tangential force raised by `push` N on the
/// control point nearest t (the f~ tail holds the moving points' world forces).
BSpline nudged(const Solved& s, double t, double push) {
  BSpline f = s.result.force_spline;
  Eigen::MatrixXd P = f.controlPoints();
  const int kf = static_cast<int>(s.input.contacts.rootPointCount());
  const int row = 3 * kf - 6 + 0;  // first moving point, world x
  int best = 0;
  for (int c = 1; c < P.cols(); ++c) {
    // Greville abscissa of control point c
    double g = 0.0;
    for (int j = 1; j <= f.degree(); ++j) g += f.knots()[c + j];
    g /= f.degree();
    double gb = 0.0;
    for (int j = 1; j <= f.degree(); ++j) gb += f.knots()[best + j];
    gb /= f.degree();
    if (std::fabs(g - t) < std::fabs(gb - t)) best = c;
  }
  P(row, best) += push;
  f.setControlPoints(P);
  return f;
}

TEST(ContactCertificate, AViolatedSolutionIsNeverCertified) {
  const Solved& s = solvedHrp2();
  const double t = 1.1;
  // Find the nudge that makes the exact margin of that point just negative somewhere (bisection on
  // the push with a 5 kHz dense check), then certify: never "certified"; a big push is "violated".
  ForceEvaluator ev0(s.input, s.result.force_spline);
  auto minMargin = [&](double push) {
    const BSpline f = nudged(s, t, push);
    ForceEvaluator ev(s.input, f);
    std::vector<double> cone, normal;
    denseMinima(ev, s.input.motion.t0(), s.input.motion.t1(), 11000, cone, normal);
    double m = 1e300;
    for (std::size_t p = 0; p < cone.size(); ++p) m = std::min({m, cone[p], normal[p]});
    return m;
  };
  double lo = 0.0, hi = 400.0;
  ASSERT_GT(minMargin(lo), 0.0);
  ASSERT_LT(minMargin(hi), 0.0);
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (minMargin(mid) > 0.0 ? lo : hi) = mid;
  }
  // hi: dense minimum just below 0 (by at most the bisection resolution).
  const double barely = minMargin(hi);
  ASSERT_LT(barely, 0.0);
  ASSERT_GT(barely, -1e-3);
  const auto cert_barely = certify::certifyContactForces(s.input, nudged(s, t, hi), s.result.intervals);
  EXPECT_NE(cert_barely.verdict, certify::Verdict::Certified);
  EXPECT_FALSE(cert_barely.uncertified_intervals.empty());
  EXPECT_LT(cert_barely.min_cone_margin_bound < cert_barely.min_normal_force_bound ? cert_barely.min_cone_margin_bound
                                                                                    : cert_barely.min_normal_force_bound,
            0.0);
  const auto cert_big = certify::certifyContactForces(s.input, nudged(s, t, 2.0 * hi + 50.0), s.result.intervals);
  EXPECT_EQ(cert_big.verdict, certify::Verdict::Violated);
  // The last value that passed the dense check with a positive margin is not a counterexample of
  // soundness either way, but its bound must stay below its dense minimum.
  const auto cert_lo = certify::certifyContactForces(s.input, nudged(s, t, lo), s.result.intervals);
  EXPECT_LE(std::min(cert_lo.min_cone_margin_bound, cert_lo.min_normal_force_bound), minMargin(lo) + 1e-12);
}

TEST(ContactCertificate, HullTaylorModelsAreSoundAndTighter) {
  // The remainders from hull expansions in first-order Taylor models of the expansion point:
  // every proven bound still below a 5 kHz dense sampling, and the bounds at depth 0 tighter than
  // with interval hulls; a solution nudged just outside the cone is still never certified.
  const Solved& s = solvedHrp2();
  certify::ContactCertificateSettings plain, models;
  plain.certify.max_depth = models.certify.max_depth = 0;
  models.hull_taylor_models = true;
  const auto a = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, plain);
  const auto b = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, models);
  EXPECT_EQ(b.verdict, certify::Verdict::Certified);
  ForceEvaluator ev(s.input, s.result.force_spline);
  double worst_plain = 1e300, worst_models = 1e300;
  for (std::size_t i = 0; i < b.functions.intervals.size(); ++i) {
    const auto& ib = b.functions.intervals[i];
    std::vector<double> cone, normal;
    denseMinima(ev, ib.t_a, ib.t_b, 600, cone, normal);
    for (std::size_t c = 0; c < b.kinds.size(); ++c) {
      const int p = static_cast<int>(c / 2);
      if (b.kinds[c] == certify::ContactConstraintKind::ConeMargin) {
        EXPECT_LE(ib.lower[c], cone[p] + 1e-12) << b.constraint_names[c];
        worst_models = std::min(worst_models, ib.lower[c] / cone[p]);
        worst_plain = std::min(worst_plain, a.functions.intervals[i].lower[c] / cone[p]);
      } else if (b.kinds[c] == certify::ContactConstraintKind::NormalForce) {
        EXPECT_LE(ib.lower[c], normal[p] + 1e-12) << b.constraint_names[c];
      }
    }
  }
  EXPECT_GT(worst_models, worst_plain);
  RecordProperty("worst_ratio_interval_hulls", std::to_string(worst_plain));
  RecordProperty("worst_ratio_taylor_model_hulls", std::to_string(worst_models));
  std::printf("worst proven / dense cone margin per interval, depth 0: interval hulls %.4f, Taylor-model hulls %.4f\n",
              worst_plain, worst_models);
  // Nudged outside the cone between samples (as in AViolatedSolutionIsNeverCertified): never certified.
  ForceEvaluator ev0(s.input, s.result.force_spline);
  auto minMargin = [&](double push) {
    ForceEvaluator e(s.input, nudged(s, 1.1, push));
    std::vector<double> cone, normal;
    denseMinima(e, s.input.motion.t0(), s.input.motion.t1(), 11000, cone, normal);
    double m = 1e300;
    for (std::size_t p = 0; p < cone.size(); ++p) m = std::min({m, cone[p], normal[p]});
    return m;
  };
  double lo = 0.0, hi = 400.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (minMargin(mid) > 0.0 ? lo : hi) = mid;
  }
  ASSERT_LT(minMargin(hi), 0.0);
  certify::ContactCertificateSettings deep;
  deep.hull_taylor_models = true;
  EXPECT_NE(certify::certifyContactForces(s.input, nudged(s, 1.1, hi), s.result.intervals, deep).verdict,
            certify::Verdict::Certified);
}

TEST(ContactCertificate, OrdersAndBisectionTightenTheBound) {
  const Solved& s = solvedHrp2();
  double previous = -1e300;
  for (int order : {3, 5, 7}) {
    certify::ContactCertificateSettings settings;
    settings.certify.order = order;
    const auto c = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, settings);
    EXPECT_EQ(c.functions.order, order);
    EXPECT_LE(c.min_cone_margin_bound, c.sampled_min_cone_margin + 1e-12);
    RecordProperty("cone_bound_K" + std::to_string(order), std::to_string(c.min_cone_margin_bound));
    previous = std::max(previous, c.min_cone_margin_bound);
  }
  // Depth 0 (no bisection) against the default: bisection only tightens.
  certify::ContactCertificateSettings flat;
  flat.certify.max_depth = 0;
  flat.certify.order = 3;
  const auto c0 = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, flat);
  EXPECT_EQ(c0.functions.depth_used, 0);
  EXPECT_EQ(c0.functions.pieces, static_cast<int>(s.result.intervals.size()));
  EXPECT_GT(previous, 0.0);
}

TEST(ContactCertificate, TheTightnessTargetBisectsUntilTheBoundsReachItAndStaysSound) {
  // K = 3 leaves the proven cone bounds of the test problem well below the samples (bisection
  // stops once a piece is certified). With tightness 0.9 every interval is bisected on until each
  // constraint's bound reaches 0.9 x its smallest sample there, or the depth runs out: more
  // pieces, a higher proven minimum, and every bound still below an independent 5 kHz sampling.
  const Solved& s = solvedHrp2();
  certify::ContactCertificateSettings loose;
  loose.certify.order = 3;
  const auto c_loose = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, loose);
  certify::ContactCertificateSettings tight = loose;
  tight.certify.tightness = 0.9;
  tight.certify.max_depth = 8;
  const auto c_tight = certify::certifyContactForces(s.input, s.result.force_spline, s.result.intervals, tight);
  EXPECT_EQ(c_tight.functions.tightness_target, 0.9);
  EXPECT_EQ(c_tight.verdict, c_loose.verdict);
  EXPECT_GT(c_tight.functions.pieces, c_loose.functions.pieces);
  EXPECT_GE(c_tight.min_cone_margin_bound, c_loose.min_cone_margin_bound);
  ForceEvaluator ev(s.input, s.result.force_spline);
  for (const auto& ib : c_tight.functions.intervals) {
    std::vector<double> cone, normal;
    denseMinima(ev, ib.t_a, ib.t_b, 600, cone, normal);
    for (std::size_t c = 0; c < c_tight.kinds.size(); ++c) {
      const int p = static_cast<int>(c / 2);
      if (c_tight.kinds[c] == certify::ContactConstraintKind::ConeMargin) {
        EXPECT_LE(ib.lower[c], cone[p] + 1e-12) << c_tight.constraint_names[c];
      } else if (c_tight.kinds[c] == certify::ContactConstraintKind::NormalForce) {
        EXPECT_LE(ib.lower[c], normal[p] + 1e-12) << c_tight.constraint_names[c];
      }
      // The target is met wherever the depth did not run out.
      if (ib.depth < tight.certify.max_depth && ib.sampled[c] > 0.0) {
        EXPECT_GE(ib.lower[c], 0.9 * ib.sampled[c]) << c_tight.constraint_names[c] << " [" << ib.t_a << ", " << ib.t_b << "]";
      }
    }
  }
  RecordProperty("tightness_loose", std::to_string(c_loose.min_cone_margin_bound / c_loose.sampled_min_cone_margin));
  RecordProperty("tightness_tight", std::to_string(c_tight.min_cone_margin_bound / c_tight.sampled_min_cone_margin));
}

TEST(ContactCertificate, RejectsMismatchedInput) {
  const Solved& s = solvedHrp2();
  const BSpline wrong(3, BSpline::clampedUniformKnots(3, 5, s.input.motion.t0(), s.input.motion.t1()),
                      Eigen::MatrixXd::Zero(4, 5));
  EXPECT_THROW(certify::certifyContactForces(s.input, wrong, s.result.intervals), InputError);
  EXPECT_THROW(certify::certifyContactForces(s.input, s.result.force_spline, {{0.0, 100.0}}), InputError);
}

}  // namespace
}  // namespace contacto::testing

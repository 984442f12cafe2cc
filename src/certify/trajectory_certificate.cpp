#include "contacto/certify/trajectory_certificate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

#include "contacto/certify/interval_spline.hpp"
#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/joint_torques.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/trajectory/trajectory_check.hpp"

namespace contacto::certify {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

template <int N>
using IJet = Jet<N, Interval>;

/// Buffers of one expansion order (allocated on first use, then reused).
template <int N>
struct Workspace {
  DataJet<N, Interval> data;
  IntervalExpansion<N, Interval> expansion;
  Eigen::Matrix<IJet<N>, 6, 1> wrench;
  Eigen::Matrix<IJet<N>, 3, Eigen::Dynamic> moving, forces;
  Eigen::Matrix<IJet<N>, Eigen::Dynamic, 1> ftilde, f, tau;
  std::vector<IJet<N>> value;  // the constrained quantity of every constraint
  explicit Workspace(const Model& model) : data(model) {}
};
}  // namespace

const char* toString(TrajectoryFamily f) {
  switch (f) {
    case TrajectoryFamily::JointPosition: return "joint_position";
    case TrajectoryFamily::JointVelocity: return "joint_velocity";
    case TrajectoryFamily::JointTorque: return "joint_torque";
    default: return "contact_drift";
  }
}

const char* marginUnit(TrajectoryFamily f) {
  switch (f) {
    case TrajectoryFamily::JointPosition: return "rad|m";
    case TrajectoryFamily::JointVelocity:
    case TrajectoryFamily::JointTorque: return "of limit";
    default: return "m";
  }
}

struct TrajectoryFunctionSet::Impl {
  TrajectoryFamily family;
  std::shared_ptr<const Model> model;
  FixedRoot root;
  FedParametrization fed;
  BSpline motion, force;
  IntervalSplineExpansion motion_expansion, force_expansion;
  ForceEvaluator evaluator;
  ForceSample force_sample;
  Data<double> data;
  std::vector<LinkPoint> links;         // parametrization order (interval torques)
  std::vector<LinkPoint> output_links;  // output order (the evaluator's points: sampled torques)
  int k = 0, kf = 0, kj = 0, nq = 0, D = 0;
  // Constraint c: lower[c] <= g_c(t) <= upper[c] (enclosures of the bounds; an infinite side is absent).
  std::vector<int> coordinate;     // joint families: the coordinate of constraint c
  std::vector<Interval> lower, upper;
  std::vector<Interval> inverse_limit;  // velocity and torque families: 1 / L (the quantity is v / L)
  std::vector<std::string> names;
  // Drift: the held point and world axis of constraint c.
  std::vector<LinkPoint> held;
  std::vector<int> held_of, axis_of;
  Eigen::VectorXd qs, qds, qdds, taus;
  Eigen::Matrix3Xd sample_forces;
  Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic> qc, fc;
  std::tuple<std::unique_ptr<Workspace<3>>, std::unique_ptr<Workspace<4>>, std::unique_ptr<Workspace<5>>,
             std::unique_ptr<Workspace<6>>, std::unique_ptr<Workspace<7>>, std::unique_ptr<Workspace<8>>>
      workspaces;

  Impl(const ForceOptimizationInput& in, const BSpline& fs, TrajectoryFamily fam, const TrajectoryLimits& limits)
      : family(fam),
        model(in.model),
        root(*in.model, in.root_link, in.root_pose),
        fed(in.contacts.rootPointsWorld(in.root_pose), in.contacts.movingPointCount()),
        motion(in.motion),
        force(fs),
        motion_expansion(motion),
        force_expansion(force),
        evaluator(in, fs),
        data(*in.model) {
    const ContactSet& cs = in.contacts;
    k = static_cast<int>(cs.pointCount());
    kf = static_cast<int>(cs.rootPointCount());
    kj = k - kf;
    nq = model->nq();
    D = static_cast<int>(cs.reducedDimension());
    links.resize(static_cast<std::size_t>(k));
    for (const Eigen::Index s : cs.order()) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i)
        links[static_cast<std::size_t>(cs.pointOffset(s) + i)] = model->linkPoint(surf.link, surf.points.col(i));
    }
    for (Eigen::Index s = 0; s < cs.surfaceCount(); ++s) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i) output_links.push_back(model->linkPoint(surf.link, surf.points.col(i)));
    }
    const auto& joint_names = model->jointNames();
    switch (family) {
      case TrajectoryFamily::JointPosition:
        if (!limits.positions) break;
        for (int c = 0; c < nq; ++c) {
          const double lo = model->lowerLimits()[c], hi = model->upperLimits()[c];
          if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
          coordinate.push_back(c);
          lower.push_back(std::isfinite(lo) ? Interval(lo) : Interval(-kInf));
          upper.push_back(std::isfinite(hi) ? Interval(hi) : Interval(kInf));
          names.push_back(joint_names[static_cast<std::size_t>(c)]);
        }
        break;
      case TrajectoryFamily::JointVelocity:
      case TrajectoryFamily::JointTorque: {
        const bool velocity = family == TrajectoryFamily::JointVelocity;
        if (velocity ? !limits.velocities : !limits.torques) break;
        for (int c = 0; c < nq; ++c) {
          const double urdf = velocity ? model->velocityLimits()[c] : model->effortLimits()[c];
          if (!std::isfinite(urdf) || !(urdf > 0.0)) continue;
          // The limit is the real product scale x URDF limit: its enclosure's lower end is the
          // conservative bound.
          // The margin is in fractions of the limit, 1 -+ v / L (the trajectory problem's rows, the
          // dense check's ratio), with L the real product scale x URDF limit, enclosed.
          const Interval lim = Interval(velocity ? limits.velocity_scale : limits.torque_scale) * urdf;
          if (!(lim.lower() > 0.0)) continue;
          coordinate.push_back(c);
          inverse_limit.push_back(Interval(1.0) / lim);
          lower.push_back(Interval(-1.0));
          upper.push_back(Interval(1.0));
          names.push_back(joint_names[static_cast<std::size_t>(c)]);
        }
        break;
      }
      case TrajectoryFamily::ContactDrift: {
        if (!(limits.drift_tolerance > 0.0)) break;
        std::vector<std::string> held_names;
        for (Eigen::Index s = 0; s < cs.surfaceCount(); ++s) {
          if (s == cs.rootIndex()) continue;
          const ContactSurface& surf = cs.surface(s);
          for (int i : driftCheckPoints(surf)) {
            held.push_back(model->linkPoint(surf.link, surf.points.col(i)));
            held_names.push_back(surf.name + "." + std::to_string(i));
          }
        }
        if (held.empty()) break;
        // p(t0), enclosed: the point expansion at t0 (coefficient 0).
        Workspace<3>& w = workspace<3>();
        jointJets<3>(Interval(motion.t0()), w.data, 0);
        contacto::detail::forwardPositions(*model, root, w.data, w.data.q);
        const char* axes = "xyz";
        for (std::size_t h = 0; h < held.size(); ++h) {
          const Vector3<IJet<3>> p = pointPosition(*model, w.data, held[h]);
          for (int a = 0; a < 3; ++a) {
            held_of.push_back(static_cast<int>(h));
            axis_of.push_back(a);
            lower.push_back(p[a][0] - limits.drift_tolerance);
            upper.push_back(p[a][0] + limits.drift_tolerance);
            names.push_back(held_names[h] + "." + axes[a]);
          }
        }
        break;
      }
    }
    qs.resize(nq);
    qds.resize(nq);
    qdds.resize(nq);
    taus.resize(nq);
    sample_forces.resize(3, k);
  }

  template <int N>
  Workspace<N>& workspace() {
    auto& w = std::get<N - 3>(workspaces);
    if (!w) {
      w = std::make_unique<Workspace<N>>(*model);
      w->moving.resize(3, kj);
      w->forces.resize(3, k);
      w->ftilde.resize(D);
      w->f.resize(3 * k);
      w->tau.resize(nq);
      w->value.resize(lower.size());
    }
    return *w;
  }

  /// data.q (and with derivatives > 0, data.qd, data.qdd) from q's enclosed Taylor coefficients on t.
  template <int N>
  void jointJets(const Interval& t, DataJet<N, Interval>& d, int derivatives) {
    motion_expansion.taylorCoefficients(motion.spanOfInterval(t.lower(), t.upper()), t, N + derivatives, qc);
    for (int i = 0; i < nq; ++i)
      for (int j = 0; j <= N; ++j) {
        d.q[static_cast<std::size_t>(i)][j] = qc(i, j);
        if (derivatives >= 2) {
          d.qd[static_cast<std::size_t>(i)][j] = qc(i, j + 1) * static_cast<double>(j + 1);
          d.qdd[static_cast<std::size_t>(i)][j] = qc(i, j + 2) * static_cast<double>((j + 1) * (j + 2));
        }
      }
  }

  /// Functions 2c and 2c + 1: the margins to the lower and to the upper side of constraint c
  /// (each bounded from below with the polynomial bounds' own tolerance relative to the margin,
  /// not to the quantity; an absent side is the constant 1, ignored by lowerBound).
  template <int N>
  void expand(const Interval& t, std::span<IJet<N>> g) {
    Workspace<N>& w = workspace<N>();
    values<N>(t, w);
    for (std::size_t c = 0; c < lower.size(); ++c) {
      IJet<N> one;
      one[0] = Interval(1.0);
      g[2 * c] = std::isfinite(lower[c].upper()) ? w.value[c] - lower[c] : one;
      g[2 * c + 1] = std::isfinite(upper[c].lower()) ? upper[c] - w.value[c] : one;
    }
  }

  template <int N>
  void values(const Interval& t, Workspace<N>& w) {
    const int nc = static_cast<int>(lower.size());
    std::vector<IJet<N>>& g = w.value;
    switch (family) {
      case TrajectoryFamily::JointPosition:
      case TrajectoryFamily::JointVelocity: {
        // q_c and q_c' are polynomials on the span: their Taylor coefficients, enclosed (zero beyond the degree).
        const int d = family == TrajectoryFamily::JointVelocity ? 1 : 0;
        motion_expansion.taylorCoefficients(motion.spanOfInterval(t.lower(), t.upper()), t, N + d, qc);
        for (int c = 0; c < nc; ++c)
          for (int j = 0; j <= N; ++j)
            g[static_cast<std::size_t>(c)][j] =
                d == 0 ? qc(coordinate[static_cast<std::size_t>(c)], j)
                       : qc(coordinate[static_cast<std::size_t>(c)], j + 1) * static_cast<double>(j + 1) *
                             inverse_limit[static_cast<std::size_t>(c)];
        return;
      }
      case TrajectoryFamily::ContactDrift: {
        jointJets<N>(t, w.data, 0);
        contacto::detail::forwardPositions(*model, root, w.data, w.data.q);
        for (std::size_t h = 0; h < held.size(); ++h) {
          const Vector3<IJet<N>> p = pointPosition(*model, w.data, held[h]);
          for (int a = 0; a < 3; ++a) g[3 * h + static_cast<std::size_t>(a)] = p[a];
        }
        return;
      }
      case TrajectoryFamily::JointTorque: {
        jointJets<N>(t, w.data, 2);
        expandJointJets(*model, root, w.data, links, w.expansion);
        force_expansion.taylorCoefficients(force.spanOfInterval(t.lower(), t.upper()), t, N, fc);
        for (int m = 0; m < D; ++m)
          for (int j = 0; j <= N; ++j) w.ftilde(m)[j] = fc(m, j);
        for (int j = 0; j < kj; ++j) w.moving.col(j) = w.expansion.points[static_cast<std::size_t>(kf + j)];
        for (int c = 0; c < 6; ++c) w.wrench(c) = w.expansion.wrench(c);
        fed.forces(w.wrench, w.moving, w.ftilde, w.f);  // eq. (11), parametrization order
        for (int p = 0; p < k; ++p)
          for (int a = 0; a < 3; ++a) w.forces(a, p) = w.f(3 * p + a);
        jointTorques(*model, root, w.data, links, w.forces, w.tau);
        for (int c = 0; c < nc; ++c)
          g[static_cast<std::size_t>(c)] = w.tau(coordinate[static_cast<std::size_t>(c)]) * inverse_limit[static_cast<std::size_t>(c)];
        return;
      }
    }
  }

  double lowerBound(int c, std::span<const FunctionRange> g) const {
    const auto i = static_cast<std::size_t>(c);
    double b = kInf;
    if (std::isfinite(lower[i].upper())) b = std::min(b, g[2 * i].finite ? g[2 * i].lower : -kInf);
    if (std::isfinite(upper[i].lower())) b = std::min(b, g[2 * i + 1].finite ? g[2 * i + 1].lower : -kInf);
    return b;
  }

  void sample(double t, std::span<double> out) {
    const int nc = static_cast<int>(lower.size());
    auto margin = [&](int c, double v) {
      const Interval& lo = lower[static_cast<std::size_t>(c)];
      const Interval& hi = upper[static_cast<std::size_t>(c)];
      double m = kInf;
      if (std::isfinite(lo.upper())) m = std::min(m, v - lo.mid());
      if (std::isfinite(hi.lower())) m = std::min(m, hi.mid() - v);
      out[static_cast<std::size_t>(c)] = m;
    };
    switch (family) {
      case TrajectoryFamily::JointPosition:
      case TrajectoryFamily::JointVelocity:
        motion.evaluate(t, family == TrajectoryFamily::JointVelocity ? 1 : 0, qs);
        for (int c = 0; c < nc; ++c)
          margin(c, family == TrajectoryFamily::JointVelocity
                        ? qs[coordinate[static_cast<std::size_t>(c)]] * inverse_limit[static_cast<std::size_t>(c)].mid()
                        : qs[coordinate[static_cast<std::size_t>(c)]]);
        return;
      case TrajectoryFamily::ContactDrift:
        motion.evaluate(t, 0, qs);
        forwardKinematics(*model, root, data, qs);
        for (int c = 0; c < nc; ++c)
          margin(c, pointPosition(*model, data, held[static_cast<std::size_t>(held_of[static_cast<std::size_t>(c)])])
                        [axis_of[static_cast<std::size_t>(c)]]);
        return;
      case TrajectoryFamily::JointTorque: {
        // The exact torques in double: the evaluator's forces (f = Y d_f + Z(q) f~) applied to the
        // motion's q, q', q'' (as torques.csv, through the force layer instead of normalized time).
        evaluator.evaluate(t, force_sample);
        for (std::size_t p = 0; p < force_sample.points.size(); ++p)
          sample_forces.col(static_cast<Eigen::Index>(p)) = force_sample.points[p].force;
        motion.evaluate(t, 0, qs);
        motion.evaluate(t, 1, qds);
        motion.evaluate(t, 2, qdds);
        forwardKinematics(*model, root, data, qs, qds, qdds);
        jointTorques(*model, root, data, output_links, sample_forces, taus);
        for (int c = 0; c < nc; ++c)
          margin(c, taus[coordinate[static_cast<std::size_t>(c)]] * inverse_limit[static_cast<std::size_t>(c)].mid());
        return;
      }
    }
  }
};

TrajectoryFunctionSet::TrajectoryFunctionSet(const ForceOptimizationInput& input, const BSpline& force_spline,
                                             TrajectoryFamily family, const TrajectoryLimits& limits) {
  if (!input.model) throw InputError("certify: input.model: expected a robot model, got none");
  if (force_spline.dimension() != input.contacts.reducedDimension())
    throw InputError("certify: force spline of dimension " + std::to_string(force_spline.dimension()) +
                     ", expected 3k - 6 = " + std::to_string(input.contacts.reducedDimension()));
  impl_ = std::make_unique<Impl>(input, force_spline, family, limits);
}
TrajectoryFunctionSet::~TrajectoryFunctionSet() = default;

int TrajectoryFunctionSet::functionCount() const { return 2 * static_cast<int>(impl_->lower.size()); }
int TrajectoryFunctionSet::constraintCount() const { return static_cast<int>(impl_->lower.size()); }

template <int N>
void TrajectoryFunctionSet::expand(const Interval& t, std::span<Jet<N, Interval>> g) {
  impl_->expand<N>(t, g);
}
template void TrajectoryFunctionSet::expand<3>(const Interval&, std::span<Jet<3, Interval>>);
template void TrajectoryFunctionSet::expand<4>(const Interval&, std::span<Jet<4, Interval>>);
template void TrajectoryFunctionSet::expand<5>(const Interval&, std::span<Jet<5, Interval>>);
template void TrajectoryFunctionSet::expand<6>(const Interval&, std::span<Jet<6, Interval>>);
template void TrajectoryFunctionSet::expand<7>(const Interval&, std::span<Jet<7, Interval>>);
template void TrajectoryFunctionSet::expand<8>(const Interval&, std::span<Jet<8, Interval>>);

double TrajectoryFunctionSet::constraintLowerBound(int k, std::span<const FunctionRange> g) const {
  return impl_->lowerBound(k, g);
}

void TrajectoryFunctionSet::sample(double t, std::span<double> c) { impl_->sample(t, c); }

std::string TrajectoryFunctionSet::constraintName(int k) const { return impl_->names[static_cast<std::size_t>(k)]; }

std::vector<double> TrajectoryFunctionSet::breakpoints() const {
  std::vector<double> b = impl_->motion.breakpoints();
  if (impl_->family == TrajectoryFamily::JointTorque) {
    const auto& fb = impl_->force.breakpoints();
    b.insert(b.end(), fb.begin(), fb.end());
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
  }
  return b;
}

TrajectoryCertificate certifyTrajectory(const ForceOptimizationInput& input, const BSpline& force_spline,
                                        const std::vector<std::pair<double, double>>& intervals,
                                        const TrajectoryLimits& limits, const CertifySettings& settings) {
  if (!input.model) throw InputError("certify: input.model: expected a robot model, got none");
  for (const auto& [a, b] : intervals)
    if (!(a < b) || a < input.motion.t0() || b > input.motion.t1())
      throw InputError("certify: interval [" + std::to_string(a) + ", " + std::to_string(b) +
                       "]: expected t_a < t_b inside the motion's [" + std::to_string(input.motion.t0()) + ", " +
                       std::to_string(input.motion.t1()) + "]");
  const auto start = std::chrono::steady_clock::now();
  TrajectoryCertificate out;
  for (const TrajectoryFamily family : {TrajectoryFamily::JointPosition, TrajectoryFamily::JointVelocity,
                                        TrajectoryFamily::JointTorque, TrajectoryFamily::ContactDrift}) {
    TrajectoryFunctionSet fs(input, force_spline, family, limits);
    const int nc = fs.constraintCount();
    if (nc == 0) continue;
    FamilyCertificate fc;
    fc.family = family;
    fc.functions = certifyFunctions(fs, intervals, fs.breakpoints(), settings);
    for (int c = 0; c < nc; ++c) fc.constraint_names.push_back(fs.constraintName(c));
    fc.verdict = fc.functions.verdict;
    fc.min_margin_bound = fc.sampled_min_margin = kInf;
    for (std::size_t i = 0; i < fc.functions.intervals.size(); ++i) {
      const IntervalBounds& ib = fc.functions.intervals[i];
      if (!ib.certified) fc.uncertified_intervals.push_back(static_cast<int>(i));
      for (int c = 0; c < nc; ++c) {
        const auto cs = static_cast<std::size_t>(c);
        if (ib.lower[cs] < fc.min_margin_bound || (std::isnan(ib.lower[cs]) && fc.worst_interval < 0)) {
          fc.min_margin_bound = ib.lower[cs];
          fc.worst_interval = static_cast<int>(i);
          fc.worst_constraint = fc.constraint_names[cs];
        }
        if (ib.sampled[cs] < fc.sampled_min_margin) {
          fc.sampled_min_margin = ib.sampled[cs];
          fc.t_sampled_min_margin = ib.t_sampled[cs];
          fc.sampled_constraint = fc.constraint_names[cs];
        }
      }
    }
    if (family == TrajectoryFamily::ContactDrift) fc.proven_max_drift = (Interval(limits.drift_tolerance) - fc.min_margin_bound).upper();
    if (fc.verdict == Verdict::Violated || (fc.verdict == Verdict::NotCertified && out.verdict == Verdict::Certified))
      out.verdict = fc.verdict;
    out.families.push_back(std::move(fc));
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace contacto::certify

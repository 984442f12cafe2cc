#include "contacto/certify/contact_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <type_traits>

#include "contacto/certify/interval_spline.hpp"
#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_evaluation.hpp"
#include "contacto/model/detail/small_ops.hpp"
#include "contacto/model/expansion.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/taylor/linear_taylor_model.hpp"

namespace contacto::certify {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

template <int N>
using IJet = Jet<N, Interval>;

/// Buffers of one expansion order and coefficient type (allocated on first use, then reused).
template <int N, class T = Interval>
struct Workspace {
  DataJet<N, T> data;
  IntervalExpansion<N, T> expansion;
  Eigen::Matrix<Jet<N, T>, 6, 1> wrench;
  Eigen::Matrix<Jet<N, T>, 3, Eigen::Dynamic> moving;
  Eigen::Matrix<Jet<N, T>, Eigen::Dynamic, 1> ftilde, f;
  std::vector<Jet<N, T>> out;  // the functions (hull expansions in Taylor models)
  explicit Workspace(const Model& model) : data(model) {}
};
}  // namespace

struct ContactFunctionSet::Impl {
  std::shared_ptr<const Model> model;
  FixedRoot root;
  FedParametrization fed;
  BSpline motion, force;
  IntervalSplineExpansion motion_expansion, force_expansion;
  ForceEvaluator evaluator;
  ForceSample sample;
  std::vector<LinkPoint> links;               // parametrization order
  std::vector<std::size_t> bodies;            // body of each point
  std::vector<Eigen::Vector3d> normal_body;   // inward normal in the body frame (constant)
  std::vector<double> friction_coefficients;  // per parametrization point
  std::vector<int> output_to_param;
  std::vector<std::string> names;             // per output point
  int point_count = 0, root_point_count = 0;
  int moving_point_count = 0;  // point_count - root_point_count
  int root_null_count = 0;     // 3 root_point_count - 6: the root forces' null-space coordinates f2 (eq. 11)
  int configuration_size = 0;  // Model::nq()
  int reduced_dimension = 0;   // 3k - 6: the force spline's dimension
  double fed_bound = 0.0, weight = 0.0;
  // Newton–Euler: residual = -E1 r + E2 f2 with r = d_f - sum_moving A(p_j) f_j (see residualBound).
  bool have_e = false;
  Eigen::Matrix<Interval, 6, 6> E1;
  Eigen::Matrix<Interval, 6, Eigen::Dynamic> E2;
  // Spline Taylor coefficients.
  Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic> motion_coefficients, force_coefficients;
  std::tuple<std::unique_ptr<Workspace<3>>, std::unique_ptr<Workspace<4>>, std::unique_ptr<Workspace<5>>,
             std::unique_ptr<Workspace<6>>, std::unique_ptr<Workspace<7>>, std::unique_ptr<Workspace<8>>>
      workspaces;
  using LTM = LinearTaylorModel;
  std::tuple<std::unique_ptr<Workspace<3, LTM>>, std::unique_ptr<Workspace<4, LTM>>, std::unique_ptr<Workspace<5, LTM>>,
             std::unique_ptr<Workspace<6, LTM>>, std::unique_ptr<Workspace<7, LTM>>, std::unique_ptr<Workspace<8, LTM>>>
      workspaces_tm;
  bool hull_taylor_models = false;
  // Point coefficients at t_mid (hull models).
  Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic> motion_mid_coefficients, force_mid_coefficients;

  Impl(const ForceOptimizationInput& in, const BSpline& fs, double bound)
      : model(in.model),
        root(*in.model, in.root_link, in.root_pose),
        fed(in.contacts.rootPointsWorld(in.root_pose), in.contacts.movingPointCount()),
        motion(in.motion),
        force(fs),
        motion_expansion(motion),
        force_expansion(force),
        evaluator(in, fs),
        fed_bound(bound) {
    const ContactSet& cs = in.contacts;
    point_count = static_cast<int>(cs.pointCount());
    root_point_count = static_cast<int>(cs.rootPointCount());
    moving_point_count = point_count - root_point_count;
    root_null_count = 3 * root_point_count - 6;
    configuration_size = model->nq();
    reduced_dimension = static_cast<int>(cs.reducedDimension());
    links.resize(static_cast<std::size_t>(point_count));
    bodies.resize(links.size());
    normal_body.resize(links.size());
    friction_coefficients.resize(links.size());
    for (const Eigen::Index s : cs.order()) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
        const auto p = static_cast<std::size_t>(cs.pointOffset(s) + i);
        links[p] = model->linkPoint(surf.link, surf.points.col(i));
        const LinkInfo& li = model->links()[links[p].link];
        bodies[p] = li.body;
        // The evaluator's normal is R_body (placement.linear() inward): the constant factor is
        // data, computed once in double exactly as there.
        normal_body[p] = li.placement.linear() * surf.inwardNormal();
        friction_coefficients[p] = surf.mu;
      }
    }
    for (Eigen::Index s = 0; s < cs.surfaceCount(); ++s) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
        output_to_param.push_back(static_cast<int>(cs.pointOffset(s) + i));
        names.push_back(surf.name + "." + std::to_string(i));
      }
    }
    weight = model->weight();
  }

  template <int N, class T = Interval>
  Workspace<N, T>& workspace() {
    auto& w = [&]() -> auto& {
      if constexpr (std::is_same_v<T, Interval>)
        return std::get<N - 3>(workspaces);
      else
        return std::get<N - 3>(workspaces_tm);
    }();
    if (!w) {
      w = std::make_unique<Workspace<N, T>>(*model);
      w->moving.resize(3, moving_point_count);
      w->ftilde.resize(reduced_dimension);
      w->f.resize(3 * point_count);
      w->out.resize(static_cast<std::size_t>(4 * point_count + 6 + root_null_count));
    }
    return *w;
  }

  /// E1 = I - J^T Yf and E2 = J^T N with J^T = [A(p_1) .. A(p_kf)] at the root points' FK positions
  /// (constant: the root body is fixed), enclosed.
  template <int N>
  void computeResidualMatrices(const IntervalExpansion<N, Interval>& e) {
    const Eigen::MatrixXd& Yf = fed.rootParticular();
    const Eigen::MatrixXd& Nb = fed.rootNullBlock();
    E1.setConstant(Interval(0.0));
    E2.resize(6, root_null_count);
    E2.setConstant(Interval(0.0));
    for (int i = 0; i < root_point_count; ++i) {
      const Interval px = e.points[static_cast<std::size_t>(i)][0][0], py = e.points[static_cast<std::size_t>(i)][1][0],
                     pz = e.points[static_cast<std::size_t>(i)][2][0];
      // A(p) rows applied to a 3-vector v: [v; p x v].
      auto apply = [&](const Interval& vx, const Interval& vy, const Interval& vz, auto& M, int col) {
        M(0, col) += vx;
        M(1, col) += vy;
        M(2, col) += vz;
        M(3, col) += py * vz - pz * vy;
        M(4, col) += pz * vx - px * vz;
        M(5, col) += px * vy - py * vx;
      };
      for (int c = 0; c < 6; ++c)
        apply(Interval(Yf(3 * i, c)), Interval(Yf(3 * i + 1, c)), Interval(Yf(3 * i + 2, c)), E1, c);
      for (int c = 0; c < root_null_count; ++c)
        apply(Interval(Nb(3 * i, c)), Interval(Nb(3 * i + 1, c)), Interval(Nb(3 * i + 2, c)), E2, c);
    }
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) E1(r, c) = (r == c ? Interval(1.0) : Interval(0.0)) - E1(r, c);
    have_e = true;
  }

  /// Taylor coefficient j about t* = t_mid + d of the polynomial with coefficients a (about t_mid),
  /// for every d in [-h, h], as a first-order Taylor model: a_j + (j + 1) a_(j+1) d + the rest.
  static LTM coefficientModel(const Eigen::Matrix<Interval, Eigen::Dynamic, Eigen::Dynamic>& a, int row, int j, double h) {
    const int p = static_cast<int>(a.cols()) - 1;
    const Interval x0 = j <= p ? a(row, j) : Interval(0.0);
    const Interval x1 = j + 1 <= p ? a(row, j + 1) * static_cast<double>(j + 1) : Interval(0.0);
    Interval r(0.0);
    double binom = (j + 1.0);  // C(m, j) for m = j + 1
    for (int m = j + 2; m <= p; ++m) {
      binom = binom * m / (m - j);  // C(m, j) = C(m - 1, j) m / (m - j): exact small integers
      Interval he(1.0);  // h^e, enclosed
      for (int e = 0; e < m - j; ++e) he = he * h;
      const Interval De = (m - j) % 2 == 0 ? Interval(0.0, he.upper()) : Interval(-he.upper(), he.upper());
      r += a(row, m) * binom * De;
    }
    return LTM(x0, x1, r, h);
  }

  template <int N>
  void expand(const Interval& t, std::span<IJet<N>> g) {
    const int motion_span = motion.spanOfInterval(t.lower(), t.upper());
    const int force_span = force.spanOfInterval(t.lower(), t.upper());
    if (hull_taylor_models && !t.isPoint()) {
      // The hull expansion with first-order Taylor models in the expansion point (d = t* - t_mid).
      Workspace<N, LTM>& w = workspace<N, LTM>();
      const double t_mid = 0.5 * t.lower() + 0.5 * t.upper();
      const double h = rounding::up(std::max(t.upper() - t_mid, t_mid - t.lower()));
      motion_expansion.taylorCoefficients(motion_span, Interval(t_mid), std::max(N + 2, motion.degree()),
                                          motion_mid_coefficients);
      force_expansion.taylorCoefficients(force_span, Interval(t_mid), std::max(N, force.degree()),
                                         force_mid_coefficients);
      for (int i = 0; i < configuration_size; ++i)
        for (int j = 0; j <= N; ++j) {
          w.data.q[static_cast<std::size_t>(i)][j] = coefficientModel(motion_mid_coefficients, i, j, h);
          w.data.qd[static_cast<std::size_t>(i)][j] =
              coefficientModel(motion_mid_coefficients, i, j + 1, h) * LTM(static_cast<double>(j + 1));
          w.data.qdd[static_cast<std::size_t>(i)][j] =
              coefficientModel(motion_mid_coefficients, i, j + 2, h) * LTM(static_cast<double>((j + 1) * (j + 2)));
        }
      for (int m = 0; m < reduced_dimension; ++m)
        for (int j = 0; j <= N; ++j) w.ftilde(m)[j] = coefficientModel(force_mid_coefficients, m, j, h);
      functions<N, LTM>(w, std::span<Jet<N, LTM>>(w.out));
      for (std::size_t i = 0; i < w.out.size(); ++i)
        for (int j = 0; j <= N; ++j) g[i][j] = w.out[i][j].range();
      return;
    }
    Workspace<N>& w = workspace<N>();
    DataJet<N, Interval>& data = w.data;
    motion_expansion.taylorCoefficients(motion_span, t, N + 2, motion_coefficients);
    force_expansion.taylorCoefficients(force_span, t, N, force_coefficients);
    for (int i = 0; i < configuration_size; ++i) {
      IJet<N>& q = data.q[static_cast<std::size_t>(i)];
      IJet<N>& qd = data.qd[static_cast<std::size_t>(i)];
      IJet<N>& qdd = data.qdd[static_cast<std::size_t>(i)];
      for (int j = 0; j <= N; ++j) {
        q[j] = motion_coefficients(i, j);
        qd[j] = motion_coefficients(i, j + 1) * static_cast<double>(j + 1);
        qdd[j] = motion_coefficients(i, j + 2) * static_cast<double>((j + 1) * (j + 2));
      }
    }
    for (int m = 0; m < reduced_dimension; ++m)
      for (int j = 0; j <= N; ++j) w.ftilde(m)[j] = force_coefficients(m, j);
    functions<N, Interval>(w, g);
  }

  /// The functions from the joint jets (w.data.q, qd, qdd) and f~'s jets (w.ftilde).
  template <int N, class T>
  void functions(Workspace<N, T>& w, std::span<Jet<N, T>> g) {
    using J = Jet<N, T>;
    DataJet<N, T>& data = w.data;
    expandJointJets(*model, root, data, links, w.expansion);
    if constexpr (std::is_same_v<T, Interval>)
      if (!have_e) computeResidualMatrices<N>(w.expansion);
    for (int j = 0; j < moving_point_count; ++j)
      w.moving.col(j) = w.expansion.points[static_cast<std::size_t>(root_point_count + j)];
    for (int c = 0; c < 6; ++c) w.wrench(c) = w.expansion.wrench(c);
    fed.forces(w.wrench, w.moving, w.ftilde, w.f);  // eq. (11)
    // Per point: f_n, g_c, m, |f_t|^2.
    for (int p = 0; p < point_count; ++p) {
      const Vector3<J> n = contacto::detail::mulConst(data.rotation[bodies[static_cast<std::size_t>(p)]],
                                                  normal_body[static_cast<std::size_t>(p)]);
      const J& fx = w.f(3 * p);
      const J& fy = w.f(3 * p + 1);
      const J& fz = w.f(3 * p + 2);
      const J fn = fx * n[0] + fy * n[1] + fz * n[2];
      const J tx = fx - fn * n[0], ty = fy - fn * n[1], tz = fz - fn * n[2];
      const J ft2 = square(tx) + square(ty) + square(tz);
      const double m = friction_coefficients[static_cast<std::size_t>(p)];
      g[static_cast<std::size_t>(4 * p)] = fn;
      g[static_cast<std::size_t>(4 * p + 1)] = square(fn) * (m * m) - ft2;
      g[static_cast<std::size_t>(4 * p + 2)] = fn * m - sqrt(ft2);
      g[static_cast<std::size_t>(4 * p + 3)] = ft2;
    }
    // r = d_f - sum_moving [f_j; p_j x f_j] (as in FedParametrization::forces), and f2.
    J r[6];
    for (int c = 0; c < 6; ++c) r[c] = w.wrench(c);
    for (int j = 0; j < moving_point_count; ++j) {
      const J& fx = w.f(3 * (root_point_count + j));
      const J& fy = w.f(3 * (root_point_count + j) + 1);
      const J& fz = w.f(3 * (root_point_count + j) + 2);
      const J& px = w.moving(0, j);
      const J& py = w.moving(1, j);
      const J& pz = w.moving(2, j);
      r[0] -= fx;
      r[1] -= fy;
      r[2] -= fz;
      r[3] -= py * fz - pz * fy;
      r[4] -= pz * fx - px * fz;
      r[5] -= px * fy - py * fx;
    }
    for (int c = 0; c < 6; ++c) g[static_cast<std::size_t>(4 * point_count + c)] = r[c];
    for (int m = 0; m < root_null_count; ++m) g[static_cast<std::size_t>(4 * point_count + 6 + m)] = w.ftilde(m);
  }

  double coneBound(int p, std::span<const FunctionRange> g) const {
    const FunctionRange& fn = g[static_cast<std::size_t>(4 * p)];
    const FunctionRange& gc = g[static_cast<std::size_t>(4 * p + 1)];
    const FunctionRange& m = g[static_cast<std::size_t>(4 * p + 2)];
    const FunctionRange& ft2 = g[static_cast<std::size_t>(4 * p + 3)];
    const double mu_p = friction_coefficients[static_cast<std::size_t>(p)];
    double best = -kInf;
    if (m.finite) best = m.lower;  // the margin's own Taylor model
    if (!fn.finite || !gc.finite || !ft2.finite) return best;
    // From the squared form, with |f_t| <= sqrt(U(|f_t|^2)):
    //  f_n >= 0, g_c >= L >= 0:  m = g_c / (mu f_n + |f_t|) >= L / (mu U(f_n) + sqrt(U(|f_t|^2)));
    //  f_n >= 0, g_c >= L < 0:   |f_t| <= sqrt(mu^2 f_n^2 - L) <= mu f_n + sqrt(-L), so m >= -sqrt(-L);
    //  otherwise:                m >= mu L(f_n) - sqrt(U(|f_t|^2)).
    const Interval ft_upper = sqrt(Interval(std::max(0.0, ft2.upper)));
    double implied;
    if (fn.lower >= 0.0 && gc.lower >= 0.0) {
      const Interval denominator = Interval(fn.upper) * mu_p + ft_upper.upper();
      implied = denominator.upper() > 0.0 ? (Interval(gc.lower) / Interval(denominator.upper())).lower() : 0.0;
    } else if (fn.lower >= 0.0) {
      implied = -sqrt(Interval(-gc.lower)).upper();
    } else {
      implied = (Interval(fn.lower) * mu_p - ft_upper.upper()).lower();
    }
    // Always true as well (m = mu f_n - |f_t| >= mu L(f_n) - sqrt(U(|f_t|^2))): the better bound
    // near the apex, where f_n and |f_t|^2 are tight on a short piece but g_c's conversion is not.
    const double direct = (Interval(fn.lower) * mu_p - ft_upper.upper()).lower();
    return std::max({best, implied, direct});
  }

  /// Proven sup |residual|_inf over a piece: residual = sum_k A(p_k) f_k - d_f with the root forces
  /// f_root = Yf r + N f2 (eq. 11) is, exactly, J^T (Yf r + N f2) - r = -E1 r + E2 f2.
  double residualBound(std::span<const FunctionRange> g) const {
    if (!have_e) return kInf;
    Interval rr[6];
    for (int c = 0; c < 6; ++c) {
      const FunctionRange& f = g[static_cast<std::size_t>(4 * point_count + c)];
      if (!f.finite) return kInf;
      rr[c] = Interval(f.lower, f.upper);
    }
    std::vector<Interval> f2(static_cast<std::size_t>(root_null_count));
    for (int m = 0; m < root_null_count; ++m) {
      const FunctionRange& f = g[static_cast<std::size_t>(4 * point_count + 6 + m)];
      if (!f.finite) return kInf;
      f2[static_cast<std::size_t>(m)] = Interval(f.lower, f.upper);
    }
    double sup = 0.0;
    for (int row = 0; row < 6; ++row) {
      Interval s(0.0);
      for (int c = 0; c < 6; ++c) s -= E1(row, c) * rr[c];
      for (int m = 0; m < root_null_count; ++m) s += E2(row, m) * f2[static_cast<std::size_t>(m)];
      sup = std::max(sup, s.mag());
    }
    return sup;
  }
};

ContactFunctionSet::ContactFunctionSet(const ForceOptimizationInput& input, const BSpline& force_spline, double fed_bound) {
  if (!input.model) throw InputError("certify: input.model: expected a robot model, got none");
  if (force_spline.dimension() != input.contacts.reducedDimension())
    throw InputError("certify: force spline of dimension " + std::to_string(force_spline.dimension()) +
                     ", expected 3k - 6 = " + std::to_string(input.contacts.reducedDimension()));
  impl_ = std::make_unique<Impl>(input, force_spline, fed_bound);
}
ContactFunctionSet::~ContactFunctionSet() = default;

int ContactFunctionSet::functionCount() const { return 4 * impl_->point_count + 6 + impl_->root_null_count; }
int ContactFunctionSet::constraintCount() const { return 2 * impl_->point_count + 1; }

template <int N>
void ContactFunctionSet::expand(const Interval& t, std::span<Jet<N, Interval>> g) {
  impl_->expand<N>(t, g);
}
template void ContactFunctionSet::expand<3>(const Interval&, std::span<Jet<3, Interval>>);
template void ContactFunctionSet::expand<4>(const Interval&, std::span<Jet<4, Interval>>);
template void ContactFunctionSet::expand<5>(const Interval&, std::span<Jet<5, Interval>>);
template void ContactFunctionSet::expand<6>(const Interval&, std::span<Jet<6, Interval>>);
template void ContactFunctionSet::expand<7>(const Interval&, std::span<Jet<7, Interval>>);
template void ContactFunctionSet::expand<8>(const Interval&, std::span<Jet<8, Interval>>);

ContactConstraintKind ContactFunctionSet::kind(int k) const {
  if (k == 2 * impl_->point_count) return ContactConstraintKind::NewtonEuler;
  return k % 2 == 0 ? ContactConstraintKind::NormalForce : ContactConstraintKind::ConeMargin;
}

int ContactFunctionSet::pointOf(int k) const { return k == 2 * impl_->point_count ? -1 : k / 2; }

std::string ContactFunctionSet::constraintName(int k) const {
  if (k == 2 * impl_->point_count) return "newton_euler";
  return impl_->names[static_cast<std::size_t>(k / 2)];
}

double ContactFunctionSet::fedBound() const { return impl_->fed_bound; }
void ContactFunctionSet::setHullTaylorModels(bool on) { impl_->hull_taylor_models = on; }
double ContactFunctionSet::weight() const { return impl_->weight; }

std::vector<double> ContactFunctionSet::breakpoints() const {
  std::vector<double> b = impl_->motion.breakpoints();
  const auto& fb = impl_->force.breakpoints();
  b.insert(b.end(), fb.begin(), fb.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

double ContactFunctionSet::constraintLowerBound(int k, std::span<const FunctionRange> g) const {
  const Impl& m = *impl_;
  if (k == 2 * m.point_count) return (Interval(m.fed_bound) - m.residualBound(g)).lower();
  const int p = m.output_to_param[static_cast<std::size_t>(k / 2)];
  if (k % 2 == 0) {
    const FunctionRange& fn = g[static_cast<std::size_t>(4 * p)];
    return fn.finite ? fn.lower : -kInf;
  }
  return m.coneBound(p, g);
}

void ContactFunctionSet::sample(double t, std::span<double> c) {
  Impl& m = *impl_;
  m.evaluator.evaluate(t, m.sample);
  for (std::size_t o = 0; o < m.sample.points.size(); ++o) {
    const PointSample& ps = m.sample.points[o];
    c[2 * o] = ps.normal_inward.dot(ps.force);
    c[2 * o + 1] = coneMargin(ps.mu, ps.normal_inward, ps.force);
  }
  c[static_cast<std::size_t>(2 * m.point_count)] = m.fed_bound - m.sample.fed_residual.cwiseAbs().maxCoeff();
}

ContactCertificate certifyContactForces(const ForceOptimizationInput& input, const BSpline& force_spline,
                                        const std::vector<std::pair<double, double>>& intervals,
                                        const ContactCertificateSettings& settings) {
  if (!input.model) throw InputError("certify: input.model: expected a robot model, got none");
  const double weight = input.model->weight();
  ContactFunctionSet fs(input, force_spline, settings.fed_relative * weight);
  fs.setHullTaylorModels(settings.hull_taylor_models);
  for (const auto& [a, b] : intervals)
    if (!(a < b) || a < input.motion.t0() || b > input.motion.t1())
      throw InputError("certify: interval [" + std::to_string(a) + ", " + std::to_string(b) +
                       "]: expected t_a < t_b inside the motion's [" + std::to_string(input.motion.t0()) + ", " +
                       std::to_string(input.motion.t1()) + "]");
  ContactCertificate out;
  out.functions = certifyFunctions(fs, intervals, fs.breakpoints(), settings.certify);
  const int nc = fs.constraintCount();
  for (int c = 0; c < nc; ++c) {
    out.constraint_names.push_back(fs.constraintName(c));
    out.kinds.push_back(fs.kind(c));
  }
  out.verdict = out.functions.verdict;
  out.weight = weight;
  out.fed_residual_limit = fs.fedBound();
  out.min_cone_margin_bound = out.min_normal_force_bound = kInf;
  out.sampled_min_cone_margin = out.sampled_min_normal_force = kInf;
  out.max_fed_residual_bound = 0.0;
  for (std::size_t i = 0; i < out.functions.intervals.size(); ++i) {
    const IntervalBounds& ib = out.functions.intervals[i];
    if (!ib.certified) out.uncertified_intervals.push_back(static_cast<int>(i));
    for (int c = 0; c < nc; ++c) {
      const double lb = ib.lower[static_cast<std::size_t>(c)], smp = ib.sampled[static_cast<std::size_t>(c)];
      switch (out.kinds[static_cast<std::size_t>(c)]) {
        case ContactConstraintKind::NormalForce:
          if (lb < out.min_normal_force_bound) {
            out.min_normal_force_bound = lb;
            out.normal_interval = static_cast<int>(i);
            out.normal_point = out.constraint_names[static_cast<std::size_t>(c)];
          }
          out.sampled_min_normal_force = std::min(out.sampled_min_normal_force, smp);
          break;
        case ContactConstraintKind::ConeMargin:
          if (lb < out.min_cone_margin_bound) {
            out.min_cone_margin_bound = lb;
            out.cone_interval = static_cast<int>(i);
            out.cone_point = out.constraint_names[static_cast<std::size_t>(c)];
          }
          if (smp < out.sampled_min_cone_margin) {
            out.sampled_min_cone_margin = smp;
            out.t_sampled_min_cone_margin = ib.t_sampled[static_cast<std::size_t>(c)];
          }
          break;
        case ContactConstraintKind::NewtonEuler:
          out.max_fed_residual_bound = std::max(out.max_fed_residual_bound, (Interval(fs.fedBound()) - lb).upper());
          break;
      }
    }
  }
  return out;
}

}  // namespace contacto::certify

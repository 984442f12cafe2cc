#include "contacto/forces/force_optimization.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/contact/wrench.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_nlp.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/nlp/solve.hpp"
#include "contacto/poly/interval_minimum.hpp"
#include "contacto/poly/polynomial.hpp"

namespace contacto {

// ---- assembled NLP -------------------------------------------------------------------------

ForceNlp::ForceNlp(const ForceOptimizationInput& input) : ForceNlp(std::make_shared<const ForceProblemSetup>(input)) {}

ForceNlp::ForceNlp(std::shared_ptr<const ForceProblemSetup> setup, std::vector<RowWeights> weights,
                   std::vector<std::vector<double>> cone_faces, const Eigen::VectorXd* x0)
    : setup_(std::move(setup)) {
  const ForceProblemSetup& s = *setup_;
  x0_ = x0 ? *x0 : s.unconstrainedMinimizer();
  const Eigen::Index n = s.numVariables();
  const double inf = std::numeric_limits<double>::infinity();
  problem_.addVariableSet(nlp::VariableSet("force_control_points", Eigen::VectorXd::Constant(n, -inf),
                                           Eigen::VectorXd::Constant(n, inf), x0_));
  auto c = std::make_unique<FrictionConstraints>(s, std::move(weights), std::move(cone_faces));
  constraints_ = c.get();
  problem_.addConstraintSet(std::move(c));
  // Objective scale W^2 T k: the cost of carrying the average load over the motion.
  const double duration = s.input().motion.t1() - s.input().motion.t0();
  const double scale = s.referenceForce() * s.referenceForce() * duration * s.pointCount();
  auto cost = std::make_unique<ForceCost>(s, scale);
  cost_ = cost.get();
  problem_.addCostTerm(std::move(cost));
  problem_.finalize();
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

bool isContinuous(ConstraintFormulation f) {
  return f == ConstraintFormulation::ContinuousMin || f == ConstraintFormulation::ContinuousCritical;
}

// A constraint function's value in newtons at tau: itself for the linear ones (normal force,
// pyramid faces), the cone margin mu u_n - |u_t| for the cone (u: shifted surface-frame
// coefficients, 3 x (K+1)); theta: the direction of u_t there (the cone's tangent plane).
double marginAt(PointFunction fn, double mu, const Eigen::Ref<const Eigen::MatrixXd>& u, const double* c, int n,
                double tau, double& theta) {
  theta = 0.0;
  if (fn != PointFunction::Cone) return poly::evaluate(std::span<const double>(c, static_cast<std::size_t>(n)), tau);
  double v[3];
  for (int a = 0; a < 3; ++a) {
    double s = 0.0;
    for (int m = n - 1; m >= 0; --m) s = s * tau + u(a, m);
    v[a] = s;
  }
  theta = std::atan2(v[1], v[0]);
  return mu * v[2] - std::hypot(v[0], v[1]);
}

// One violated spot of the Taylor models at x.
struct Violation {
  std::size_t slot;  // (interval, point, function) in row order
  double tau, theta, margin;
};

// Analytic minima (eq. 15) of every constraint function's Taylor model on every interval at x.
// continuous-min: the global minimizer of each function; continuous-critical: also every interior
// local minimum and both ends. Fills `violations` with those whose margin [N] is below
// -tolerance and returns the worst margin over all functions and intervals.
double taylorViolations(const ForceProblemSetup& setup, const Eigen::VectorXd& x, bool all_local_minima,
                        double tolerance, std::vector<Violation>& violations) {
  const int n = setup.order() + 1;
  const int n2 = 2 * n - 1;  // the untruncated cone polynomial mu^2 u_n^2 - |u_t|^2: degree 2K
  constexpr int kSamples = 16;
  std::vector<double> c(static_cast<std::size_t>(n)), crit(static_cast<std::size_t>(n2)), full(static_cast<std::size_t>(n2));
  std::vector<double> candidates;
  candidates.reserve(static_cast<std::size_t>(n2 + kSamples + 3));
  Eigen::MatrixXd u(3, n);
  double worst = std::numeric_limits<double>::infinity();
  violations.clear();
  std::size_t slot = 0;
  for (const IntervalTaylorModel& iv : setup.intervals()) {
    for (const PointTaylorModel& pm : iv.points) {
      setup.constraintForceCoefficients(iv, pm, x, u);
      for (const PointFunction fn : setup.functions()) {
        const std::size_t here = slot++;
        // Candidates for the minimum of the margin on [-h, h]. Linear functions (normal force,
        // pyramid faces): their Taylor model's exact minimum (eq. 15). The cone: the critical
        // points of the UNTRUNCATED product (the order-K truncation the direct rows use can be
        // off by a fraction of a newton near an unloaded point), both ends and uniform samples,
        // the margin mu u_n - |u_t| evaluated at each.
        candidates.clear();
        std::size_t structural = 0;  // candidates[structural..]: samples (never rows of continuous-critical)
        std::span<const double> cs;
        if (fn == PointFunction::Cone) {
          std::fill(full.begin(), full.end(), 0.0);
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
              full[static_cast<std::size_t>(i + j)] +=
                  pm.mu * pm.mu * u(2, i) * u(2, j) - u(0, i) * u(0, j) - u(1, i) * u(1, j);
          cs = std::span<const double>(full.data(), full.size());
          const int k = poly::criticalPoints(cs, -iv.h, iv.h, std::span<double>(crit.data(), crit.size()));
          candidates.insert(candidates.end(), crit.begin(), crit.begin() + k);
          candidates.push_back(-iv.h);
          candidates.push_back(iv.h);
          structural = candidates.size();
          for (int j = 1; j < kSamples; ++j) candidates.push_back(-iv.h + 2.0 * iv.h * j / kSamples);
        } else {
          functionFromSurfaceForce(fn, pm.mu, u, c.data());
          cs = std::span<const double>(c.data(), c.size());
          candidates.push_back(poly::intervalMinimum(cs, -iv.h, iv.h).argmin);
          if (all_local_minima) {
            const int k = poly::criticalPoints(cs, -iv.h, iv.h, std::span<double>(crit.data(), crit.size()));
            candidates.insert(candidates.end(), crit.begin(), crit.begin() + k);
            candidates.push_back(-iv.h);
            candidates.push_back(iv.h);
          }
          structural = candidates.size();
        }
        double best = std::numeric_limits<double>::infinity(), bestTau = 0.0, bestTheta = 0.0;
        for (std::size_t ci = 0; ci < candidates.size(); ++ci) {
          const double tau = candidates[ci];
          double theta = 0.0;
          const double m = marginAt(fn, pm.mu, u, c.data(), n, tau, theta);
          if (m < best) {
            best = m;
            bestTau = tau;
            bestTheta = theta;
          }
          // continuous-critical: every violated candidate (critical points and ends) becomes a row.
          if (all_local_minima && ci < structural && m < -tolerance) violations.push_back({here, tau, theta, m});
        }
        worst = std::min(worst, best);
        const bool covered = all_local_minima && !violations.empty() && violations.back().slot == here;
        if (!covered && best < -tolerance) violations.push_back({here, bestTau, bestTheta, best});
      }
    }
  }
  return worst;
}

void applyUserDefaults(SolverSettings& solver, bool warm) {
  // Force-problem default: a small initial barrier parameter. The initial point is the
  // unconstrained optimum or a previous solution and the objective is scaled to O(1), so IPOPT's
  // default mu_init = 0.1 only pushes it away first (docs/forces.md). A user value wins.
  if (!solver.extra_options.count("mu_init") && !warm) solver.extra_options["mu_init"] = "1e-4";
}

ForceOptimizationResult single(std::shared_ptr<const ForceProblemSetup> setup, const ForceOptimizationInput& input,
                               const ForceOptimizationResult* warm, const ProgressCallback& progress, Clock::time_point t0) {
  ForceNlp nlp(setup);
  if (warm) nlp.problem().setInitialValues(setup->variablesOf(warm->force_spline));
  SolverSettings solver = input.solver;
  applyUserDefaults(solver, solver.warm_start);
  const auto t1 = Clock::now();
  SolverResults res = nlp::solve(nlp.problem(), solver, warm ? &warm->solver : nullptr, progress);
  const auto t2 = Clock::now();
  res.objective *= nlp.cost().scale();  // report the integral itself, not IPOPT's scaled objective
  const Eigen::VectorXd x = res.x.size() == setup->numVariables() ? res.x : nlp.problem().initialValues();
  ForceOptimizationResult out{res, setup->forceSpline(x)};
  out.intervals = setup->intervalBounds();
  out.variables = static_cast<int>(setup->numVariables());
  out.constraints = static_cast<int>(nlp.problem().numConstraints());
  out.setup_time_s = seconds(t0, t1);
  out.solve_time_s = seconds(t1, t2);
  std::vector<Violation> v;
  out.taylor_min_margin = taylorViolations(*setup, x, false, std::numeric_limits<double>::infinity(), v);
  return out;
}

// Semi-infinite exchange (ContinuousStrategy::Exchange, docs/forces.md): every IPOPT solve has
// rows at fixed tau, linear in x: u_n >= 0 (or the pyramid's faces) and, for the exact cone, its
// tangent planes mu u_n - cos(theta) u_1 - sin(theta) u_2 >= 0. After each solve the analytic
// minimum of every Taylor model (eq. 15) is computed; where the margin is below -tolerance, a row
// at that tau (and, for the cone, the tangent plane in the direction of u_t there) is added.
// Stops when no Taylor model is violated: the solution then satisfies every constraint function
// on every whole interval, to the tolerance.
ForceOptimizationResult exchange(std::shared_ptr<const ForceProblemSetup> setup, const ForceOptimizationInput& input,
                                 const ForceOptimizationResult* warm, const ProgressCallback& progress,
                                 Clock::time_point t0) {
  const ForceProblemSettings& fs = input.settings;
  const bool critical = fs.formulation == ConstraintFormulation::ContinuousCritical;
  const auto& ivs = setup->intervals();
  const std::size_t nf = setup->functions().size();
  Eigen::VectorXd x = warm ? setup->variablesOf(warm->force_spline) : setup->unconstrainedMinimizer();
  std::size_t slots = 0;
  std::vector<std::size_t> slotInterval;
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    slots += ivs[i].points.size() * nf;
    slotInterval.insert(slotInterval.end(), ivs[i].points.size() * nf, i);
  }
  auto isCone = [&](std::size_t k) { return setup->functions()[k % nf] == PointFunction::Cone; };
  // Start: each slot's midpoint (the cone's tangent plane in the direction of u_t there), plus
  // the spots violated at the initial point. A warm start from an exchange run of the same
  // problem keeps its rows (so IPOPT can reuse its multipliers).
  const bool keepRows = warm && warm->exchange_points.size() == slots && warm->exchange_faces.size() == slots;
  std::vector<std::vector<double>> points(slots), faces(slots);
  std::vector<Violation> viol;
  if (keepRows) {
    points = warm->exchange_points;
    faces = warm->exchange_faces;
  } else {
    std::vector<double> midTheta(slots, 0.0);
    {
      // theta at the midpoint: from the same evaluation as taylorViolations, at tau = 0.
      const int n = setup->order() + 1;
      Eigen::MatrixXd u(3, n);
      std::size_t k = 0;
      for (const auto& iv : ivs)
        for (const auto& pm : iv.points) {
          setup->constraintForceCoefficients(iv, pm, x, u);
          for (std::size_t f = 0; f < nf; ++f, ++k) midTheta[k] = std::atan2(u(1, 0), u(0, 0));
        }
    }
    for (std::size_t k = 0; k < slots; ++k) {
      points[k] = {0.0};
      if (isCone(k)) faces[k] = {midTheta[k]};
    }
    std::vector<Violation> v0;
    taylorViolations(*setup, x, critical, fs.exchange_tolerance, v0);
    viol = std::move(v0);
  }
  auto addRows = [&](const std::vector<Violation>& vs) {
    int added = 0;
    for (const Violation& v : vs) {
      std::vector<double>& p = points[v.slot];
      std::vector<double>& a = faces[v.slot];
      const double dup = 1e-6 * ivs[slotInterval[v.slot]].h;  // the same row: IPOPT's tolerance, not a new spot
      bool known = false;
      for (std::size_t r = 0; r < p.size() && !known; ++r)
        known = std::abs(p[r] - v.tau) <= dup && (!isCone(v.slot) || std::abs(std::remainder(a[r] - v.theta, 2 * M_PI)) <= 1e-6);
      if (known) continue;
      p.push_back(v.tau);
      if (isCone(v.slot)) a.push_back(v.theta);
      ++added;
    }
    return added;
  };
  addRows(viol);

  ForceOptimizationResult out{SolverResults{}, setup->forceSpline(x)};
  out.intervals = setup->intervalBounds();
  out.variables = static_cast<int>(setup->numVariables());
  out.exchange_rounds = 0;
  const double setup_time = seconds(t0, Clock::now());
  double solve_time = 0.0;
  int iterations = 0;
  const SolverSettings& base = input.solver;
  const auto tSolve = Clock::now();
  std::vector<std::size_t> rowsBefore(slots, 0);  // rows of each slot in the previous round
  for (int round = 0; round < fs.max_exchange_rounds; ++round) {
    std::vector<RowWeights> weights;
    weights.reserve(slots);
    for (std::size_t k = 0; k < slots; ++k)
      weights.push_back(RowWeights::atPoints(setup->order(), ivs[slotInterval[k]].h, points[k]));
    ForceNlp nlp(setup, std::move(weights), faces, &x);
    SolverSettings solver = base;
    solver.max_iterations = std::max(0, base.max_iterations - iterations);
    solver.max_cpu_time = std::max(1e-3, base.max_cpu_time - seconds(tSolve, Clock::now()));
    // Later rounds restart from the previous primal-dual point: the old rows keep their
    // multipliers, the new ones start at 0 (IPOPT warm start with a small barrier parameter).
    const SolverResults* start = nullptr;
    SolverResults previous;
    if (round == 0 && warm && base.warm_start && warm->solver.lambda.size() == nlp.problem().numConstraints()) {
      start = &warm->solver;
    } else if (round > 0 && fs.exchange_warm_start) {
      previous.x = x;
      previous.z_lower = Eigen::VectorXd::Zero(x.size());
      previous.z_upper = Eigen::VectorXd::Zero(x.size());
      previous.lambda = Eigen::VectorXd::Zero(nlp.problem().numConstraints());
      Eigen::Index from = 0, to = 0;
      for (std::size_t k = 0; k < slots; ++k) {
        const Eigen::Index old = static_cast<Eigen::Index>(rowsBefore[k]);
        previous.lambda.segment(to, old) = out.solver.lambda.segment(from, old);
        from += old;
        to += static_cast<Eigen::Index>(points[k].size());
      }
      start = &previous;
    }
    solver.warm_start = start != nullptr;
    applyUserDefaults(solver, start != nullptr);
    // Every exchange row is linear and the cost quadratic: IPOPT may evaluate the constraint
    // Jacobian and the Hessian once (a user value wins).
    solver.extra_options.emplace("jac_d_constant", "yes");
    solver.extra_options.emplace("hessian_constant", "yes");
    const int offset = iterations;
    const long rows = static_cast<long>(nlp.problem().numConstraints());
    ProgressCallback shifted;
    if (progress)
      shifted = [&progress, offset, round, rows](const IterationInfo& info) {
        IterationInfo i = info;
        i.iteration += offset;
        i.round = round + 1;
        i.constraints = rows;
        return progress(i);
      };
    const auto a = Clock::now();
    for (std::size_t k = 0; k < slots; ++k) rowsBefore[k] = points[k].size();
    SolverResults res = nlp::solve(nlp.problem(), solver, start, shifted);
    solve_time += seconds(a, Clock::now());
    iterations += res.iterations;
    res.iterations = iterations;
    res.objective *= nlp.cost().scale();
    ++out.exchange_rounds;
    if (res.x.size() == setup->numVariables()) x = res.x;
    out.constraints = static_cast<int>(nlp.problem().numConstraints());
    out.solver = std::move(res);
    if (!nlp::isSolved(out.solver.status)) break;  // infeasible, limits, errors: reported as such
    out.taylor_min_margin = taylorViolations(*setup, x, critical, fs.exchange_tolerance, viol);
    if (viol.empty()) break;  // no Taylor model violated
    if (addRows(viol) == 0) {
      // Violated only at its own rows at the user's tolerance: not a missing row.
      out.solver.status = SolverStatus::Error;
      out.solver.message = "exchange: violated at its own rows by " + std::to_string(-out.taylor_min_margin) +
                           " N (tighten solver.tolerance or raise constraints.margin)";
      break;
    }
    if (round + 1 == fs.max_exchange_rounds) {
      out.solver.status = SolverStatus::IterationLimit;
      out.solver.message = "exchange: " + std::to_string(fs.max_exchange_rounds) +
                           " rounds, Taylor-model margin still " + std::to_string(out.taylor_min_margin) + " N";
    }
  }
  out.force_spline = setup->forceSpline(x);
  out.exchange_points = std::move(points);
  out.exchange_faces = std::move(faces);
  out.setup_time_s = setup_time;
  out.solve_time_s = solve_time;
  return out;
}

ForceOptimizationResult run(const ForceOptimizationInput& input, const ForceOptimizationResult* warm,
                            const ProgressCallback& progress) {
  const auto t0 = Clock::now();
  auto setup = std::make_shared<const ForceProblemSetup>(input);
  if (warm && warm->solver.x.size() != setup->numVariables())
    throw InputError("warm start: " + std::to_string(warm->solver.x.size()) + " variables, expected " +
                     std::to_string(setup->numVariables()));
  if (isContinuous(input.settings.formulation) && input.settings.strategy == ContinuousStrategy::Exchange)
    return exchange(setup, input, warm, progress, t0);
  return single(setup, input, warm, progress, t0);
}

}  // namespace

ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ProgressCallback& progress) {
  return run(input, nullptr, progress);
}

ForceOptimizationResult optimizeForces(const ForceOptimizationInput& input, const ForceOptimizationResult& warm_start,
                                       const ProgressCallback& progress) {
  return run(input, &warm_start, progress);
}

// ---- exact evaluation ------------------------------------------------------------------------

struct ForceEvaluator::Impl {
  std::shared_ptr<const Model> model;
  FixedRoot root;
  FedParametrization fed;
  BSpline motion, force;
  Data<double> data;
  std::vector<LinkPoint> links;          // parametrization order
  std::vector<Eigen::Vector3d> inward;   // link frame
  std::vector<int> outputToParam;        // output (set) order -> parametrization index
  std::vector<std::string> names;        // per output point
  std::vector<int> indices;
  std::vector<double> mus;
  int kf = 0;
  Eigen::VectorXd q, qd, qdd, ft, f;
  Eigen::Matrix3Xd all, moving;

  Impl(const ForceOptimizationInput& in, const BSpline& fs)
      : model(in.model),
        root(*in.model, in.root_link, in.root_pose),
        fed(in.contacts.rootPointsWorld(in.root_pose), in.contacts.movingPointCount()),
        motion(in.motion),
        force(fs),
        data(*in.model) {
    const ContactSet& cs = in.contacts;
    if (fs.dimension() != cs.reducedDimension())
      throw InputError("ForceEvaluator: force spline of dimension " + std::to_string(fs.dimension()) +
                       ", expected 3k - 6 = " + std::to_string(cs.reducedDimension()));
    if (in.motion.dimension() != model->nq())
      throw InputError("ForceEvaluator: motion of dimension " + std::to_string(in.motion.dimension()) +
                       ", expected nq = " + std::to_string(model->nq()));
    links.resize(static_cast<std::size_t>(cs.pointCount()));
    inward.resize(links.size());
    for (const Eigen::Index s : cs.order()) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
        const auto p = static_cast<std::size_t>(cs.pointOffset(s) + i);
        links[p] = model->linkPoint(surf.link, surf.points.col(i));
        inward[p] = surf.inwardNormal();
      }
    }
    for (Eigen::Index s = 0; s < cs.surfaceCount(); ++s) {
      const ContactSurface& surf = cs.surface(s);
      for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
        outputToParam.push_back(static_cast<int>(cs.pointOffset(s) + i));
        names.push_back(surf.name);
        indices.push_back(static_cast<int>(i));
        mus.push_back(surf.mu);
      }
    }
    kf = static_cast<int>(cs.rootPointCount());
    const int nq = model->nq();
    q.resize(nq);
    qd.resize(nq);
    qdd.resize(nq);
    ft.resize(fs.dimension());
    f.resize(3 * cs.pointCount());
    all.resize(3, cs.pointCount());
    moving.resize(3, cs.movingPointCount());
  }

  void evaluate(double t, ForceSample& out) {
    if (!(t >= motion.t0() && t <= motion.t1()))
      throw NumericError("ForceEvaluator::evaluate: t = " + std::to_string(t) + " outside [" +
                         std::to_string(motion.t0()) + ", " + std::to_string(motion.t1()) + "]");
    const Model& m = *model;
    motion.evaluate(t, 0, q);
    motion.evaluate(t, 1, qd);
    motion.evaluate(t, 2, qdd);
    forwardKinematics(m, root, data, q, qd, qdd);
    const Vector6<double> d = newtonEulerWrench(m, data);  // eq. (8)
    for (std::size_t p = 0; p < links.size(); ++p) all.col(static_cast<Eigen::Index>(p)) = pointPosition(m, data, links[p]);
    moving = all.rightCols(all.cols() - kf);
    force.evaluate(t, 0, ft);
    fed.forces(d, moving, ft, f);  // eq. (11)
    out.t = t;
    out.q = q;
    out.urdf_root_pose = toIsometry(urdfRootPose(m, data));
    out.wrench_df = d;
    out.fed_residual = wrenchResidual(all, f, d);
    out.points.resize(outputToParam.size());
    for (std::size_t o = 0; o < outputToParam.size(); ++o) {
      const auto p = static_cast<std::size_t>(outputToParam[o]);
      PointSample& ps = out.points[o];
      ps.contact = names[o];
      ps.index = indices[o];
      ps.position = all.col(static_cast<Eigen::Index>(p));
      ps.force = f.segment<3>(3 * static_cast<Eigen::Index>(p));
      const LinkInfo& li = m.links()[links[p].link];
      ps.normal_inward = data.rotation[li.body] * (li.placement.linear() * inward[p]);
      ps.mu = mus[o];
    }
  }
};

ForceEvaluator::ForceEvaluator(const ForceOptimizationInput& input, const BSpline& force_spline) {
  if (!input.model) throw InputError("ForceEvaluator: input.model: expected a robot model, got none");
  impl_ = std::make_unique<Impl>(input, force_spline);
}
ForceEvaluator::~ForceEvaluator() = default;
ForceEvaluator::ForceEvaluator(ForceEvaluator&&) noexcept = default;
ForceEvaluator& ForceEvaluator::operator=(ForceEvaluator&&) noexcept = default;
void ForceEvaluator::evaluate(double t, ForceSample& out) { impl_->evaluate(t, out); }
double ForceEvaluator::t0() const { return impl_->motion.t0(); }
double ForceEvaluator::t1() const { return impl_->motion.t1(); }

// ---- dense check -----------------------------------------------------------------------------

DenseCheck denseCheck(ForceEvaluator& evaluator, const ForceOptimizationInput& input,
                      const ForceOptimizationResult& result, const std::vector<double>& times) {
  std::vector<double> all = times;
  // Critical points of the Taylor models of every constraint function at the solution.
  const ForceProblemSetup setup(input);
  const Eigen::VectorXd x = setup.variablesOf(result.force_spline);
  const int n = setup.order() + 1;
  std::vector<double> c(static_cast<std::size_t>(n)), crit(static_cast<std::size_t>(n));
  std::vector<PointFunction> fns = {PointFunction::Normal, PointFunction::Cone};
  for (const auto& iv : setup.intervals()) {
    all.push_back(iv.t_a);
    all.push_back(iv.t_b);
    for (const auto& pm : iv.points)
      for (const PointFunction fn : fns) {
        setup.functionCoefficients(iv, pm, fn, x, c.data());
        const int k = poly::criticalPoints(std::span<const double>(c.data(), c.size()), -iv.h, iv.h,
                                           std::span<double>(crit.data(), crit.size()));
        for (int i = 0; i < k; ++i) all.push_back(std::clamp(iv.t_mid + crit[static_cast<std::size_t>(i)], iv.t_a, iv.t_b));
      }
  }
  DenseCheck dc;
  dc.max_fed_residual = 0.0;
  dc.min_normal_force = std::numeric_limits<double>::infinity();
  dc.min_cone_margin = std::numeric_limits<double>::infinity();
  dc.max_cone_ratio = 0.0;
  ForceSample s;
  for (const double t : all) {
    if (!(t >= evaluator.t0() && t <= evaluator.t1()))
      throw InputError("denseCheck: time " + std::to_string(t) + " outside the motion's [" +
                       std::to_string(evaluator.t0()) + ", " + std::to_string(evaluator.t1()) + "]");
    evaluator.evaluate(t, s);
    dc.max_fed_residual = std::max(dc.max_fed_residual, s.fed_residual.cwiseAbs().maxCoeff());
    for (const PointSample& p : s.points) {
      const double fn = p.normal_inward.dot(p.force);
      dc.min_normal_force = std::min(dc.min_normal_force, fn);
      const double margin = coneMargin(p.mu, p.normal_inward, p.force);
      if (margin < dc.min_cone_margin) {
        dc.min_cone_margin = margin;
        dc.t_min_cone_margin = t;
      }
      dc.max_cone_ratio = std::max(dc.max_cone_ratio, coneRatio(p.mu, p.normal_inward, p.force));
    }
    ++dc.samples;
  }
  return dc;
}

}  // namespace contacto

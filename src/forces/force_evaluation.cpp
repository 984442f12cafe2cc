// Exact evaluation of a force solution and its dense check (force_evaluation.hpp).
#include "contacto/forces/force_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/contact/wrench.hpp"
#include "contacto/core/error.hpp"
#include "contacto/forces/force_setup.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/poly/interval_minimum.hpp"

namespace contacto {

struct ForceEvaluator::Impl {
  std::shared_ptr<const Model> model;
  FixedRoot root;
  FedParametrization fed;
  BSpline motion, force;
  Data<double> data;
  std::vector<LinkPoint> links;          // parametrization order
  std::vector<Eigen::Vector3d> inward;   // link frame
  std::vector<int> output_to_param;        // output (set) order -> parametrization index
  std::vector<std::string> names;        // per output point
  std::vector<int> indices;
  std::vector<double> mus;
  int kf = 0;
  Eigen::VectorXd q, qd, qdd, ft, f;
  Eigen::Matrix3Xd all, moving;

  Impl(const ForceOptimizationInput& in, const BSpline& force_spline)
      : model(in.model),
        root(*in.model, in.root_link, in.root_pose),
        fed(in.contacts.rootPointsWorld(in.root_pose), in.contacts.movingPointCount()),
        motion(in.motion),
        force(force_spline),
        data(*in.model) {
    const ContactSet& cs = in.contacts;
    if (force_spline.dimension() != cs.reducedDimension())
      throw InputError("ForceEvaluator: force spline of dimension " + std::to_string(force_spline.dimension()) +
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
        output_to_param.push_back(static_cast<int>(cs.pointOffset(s) + i));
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
    ft.resize(force_spline.dimension());
    f.resize(3 * cs.pointCount());
    all.resize(3, cs.pointCount());
    moving.resize(3, cs.movingPointCount());
  }

  void evaluate(double t, ForceSample& out) {
    if (!(t >= motion.t0() && t <= motion.t1()))
      throw LogicError("ForceEvaluator::evaluate: t = " + std::to_string(t) + " outside the motion's [" +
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
    out.points.resize(output_to_param.size());
    for (std::size_t o = 0; o < output_to_param.size(); ++o) {
      const auto p = static_cast<std::size_t>(output_to_param[o]);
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
  // Critical points of the Taylor models of every constraint function at the solution (on the
  // solve's expansion of the motion when it serves this input).
  const ForceProblemSetup setup(input, result.expansion ? result.expansion : input.expansion);
  const Eigen::VectorXd x = setup.variablesOf(result.force_spline);
  const int n = setup.order() + 1;
  std::vector<double> c(static_cast<std::size_t>(n)), crit(static_cast<std::size_t>(n));
  // The exact cone's functions whatever the model: the dense check reports the cone's margin.
  const FrictionFunction functions[] = {FrictionFunction::Normal, FrictionFunction::Cone};
  for (const auto& iv : setup.intervals()) {
    all.push_back(iv.t_a);
    all.push_back(iv.t_b);
    for (const auto& point_model : iv.points)
      for (const FrictionFunction fn : functions) {
        setup.functionCoefficients(iv, point_model, fn, x, c.data());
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

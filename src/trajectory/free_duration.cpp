#include "contacto/trajectory/free_duration.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "contacto/core/error.hpp"
#include "contacto/trajectory/trajectory_problem.hpp"

namespace contacto {

namespace {
constexpr int K = kTrajectoryOrder;
constexpr int R = K + 1;

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

class DurationCost final : public nlp::CostTerm {
 public:
  explicit DurationCost(TrajectoryEvaluation& e) : nlp::CostTerm("duration"), e_(e) {}
  void linkWithVariables(const nlp::VariableLayout& vars) override { e_.link(vars); }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { e_.update(x); }
  double value() const override { return e_.setup().settings.weight_duration * e_.duration(); }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> grad) const override {
    grad.setZero();
    grad[e_.tColumn()] = e_.setup().settings.weight_duration;
  }
  // Linear in T: an empty Hessian block.

 private:
  TrajectoryEvaluation& e_;
};

}  // namespace

void validateFreeDuration(const TrajectorySettings& s) {
  if (!(s.weight_duration >= 0.0) || !std::isfinite(s.weight_duration))
    throw InputError("trajectory: the duration weight must be a finite number >= 0");
  if (!(s.drift_margin >= 0.0 && s.drift_margin < 0.5))
    throw InputError("trajectory: the drift margin must be in [0, 0.5)");
  if (!(s.torque_margin >= 0.0 && s.torque_margin < 0.5))
    throw InputError("trajectory: the torque margin must be in [0, 0.5)");
  if (!(s.limit_margin >= 0.0 && s.limit_margin < 1e-2))
    throw InputError("trajectory: the joint limit margin must be in [0, 0.01)");
  if (!s.duration_free) {
    if (s.weight_duration > 0.0)
      throw InputError("trajectory: a duration weight needs a free duration (bounds min < max)");
    return;
  }
  const double lo = s.duration_min, hi = s.duration_max;
  if (!(lo > 0.0) || !std::isfinite(hi) || !(lo < hi))
    throw InputError("trajectory: free duration bounds must satisfy 0 < min < max < inf (got min " + number(lo) +
                     ", max " + number(hi) + ")");
  if (!(s.duration >= lo && s.duration <= hi))
    throw InputError("trajectory: the initial duration " + number(s.duration) + " s is outside [" + number(lo) + ", " +
                     number(hi) + "]");
  if (!s.tracking.poses.empty())
    throw InputError("trajectory: pose goals need a fixed duration (their times are in seconds)");
}

std::unique_ptr<nlp::CostTerm> makeDurationCost(TrajectoryEvaluation& evaluation) {
  return std::make_unique<DurationCost>(evaluation);
}

bool TrajectoryFamily::dependsOnDuration() const {
  return evaluation_.tColumn() >= 0 && (kind_ == TrajectoryFamilyKind::Friction || kind_ == TrajectoryFamilyKind::Torque ||
                                        kind_ == TrajectoryFamilyKind::Velocity);
}

double TrajectoryFamily::rowDurationDerivative(const Slot& slot, const sip::Cut& cut) const {
  if (!dependsOnDuration()) return 0.0;
  if (kind_ == TrajectoryFamilyKind::Velocity) {  // offset + (row - offset), the second term proportional to 1 / T
    double row = 0.0;
    rowValue(slot, cut, row);
    return (form(slot, cut).offset - row) / evaluation_.duration();
  }
  // Friction and torque: the linear form of the jets' T-derivatives (at fixed C_q, C_f), at tau.
  const Form f = form(slot, cut);
  double d = 0.0;
  for (int a = 0; a < f.components; ++a) {
    const double w = f.scale * f.weights[a];
    if (w == 0.0) continue;
    const Eigen::VectorXd& jt = kind_ == TrajectoryFamilyKind::Friction
                                    ? evaluation_.forces(slot.interval).local_T[static_cast<std::size_t>(slot.item)]
                                    : evaluation_.kin(slot.interval).torque_T;
    const Eigen::Index row0 = (kind_ == TrajectoryFamilyKind::Friction ? a : slot.item) * R;
    double acc = 0.0;
    for (int m = K; m >= 0; --m) acc = acc * cut.tau + jt[row0 + m];
    d += w * acc;
  }
  return d;
}

}  // namespace contacto

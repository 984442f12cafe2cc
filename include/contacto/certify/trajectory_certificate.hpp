#pragma once
// The certificate of a trajectory-optimization solution's own constraints (issue 15 for
// motion.optimized, docs/certificate.md "Trajectory families"): a proof that on every interval,
// for ALL t,
//   - joint positions stay within their limits:      q_c(t) - q_min,c >= 0, q_max,c - q_c(t) >= 0;
//   - joint velocities within L = scale x v_max:      1 - |q_c'(t)| / L_c >= 0;
//   - joint torques within L = scale x effort:        1 - |tau_c(t)| / L_c >= 0;
//   - every non-root surface stays where it started:  eps - |p_a(t) - p_a(t0)| >= 0 for the three
//     points of the surface the problem holds (driftCheckPoints) and each world axis a.
// q is the stored B-spline: on a knot span each q_c is one polynomial, so the position and
// velocity Taylor models are exact polynomials (their order-K+1 remainder coefficient is an
// enclosure of 0 once K >= the degree) and only the rounding of their coefficients is enclosed.
// The torques are the model layer's jointTorques (the URDF convention, the contact forces of
// f = Y d_f + Z(q) f~ applied as external forces) run on Jet<N, Interval> after the same interval
// kinematics as the contact certificate; the drift is forward kinematics of the points.
//
// Each family is its own run of the generic driver (function_certificate.hpp): its own
// bisection, depth and pieces. Margins: positions in rad (m for prismatic joints), velocities and
// torques in fractions of their limit (the trajectory problem's rows 1 -+ v / L), drift in m.
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "contacto/certify/function_certificate.hpp"
#include "contacto/forces/force_optimization.hpp"

namespace contacto::certify {

/// The limits the trajectory problem enforced (TrajectorySettings: limits, drift_tolerance).
struct TrajectoryLimits {
  bool positions = true, velocities = true, torques = true;
  double velocity_scale = 1.0, torque_scale = 1.0;  ///< limit = scale x the URDF limit
  double drift_tolerance = 1e-4;                    ///< eps [m]; <= 0: no drift family
};

enum class TrajectoryFamily { JointPosition, JointVelocity, JointTorque, ContactDrift };
const char* toString(TrajectoryFamily f);
/// The margin's unit ("rad|m", "of limit", "m"), for the printed table.
const char* marginUnit(TrajectoryFamily f);

/// One family's functions as a FunctionSet (function_certificate.hpp). Constraint k uses functions
/// 2k and 2k + 1: its margins to the lower and the upper side.
class TrajectoryFunctionSet {
 public:
  TrajectoryFunctionSet(const ForceOptimizationInput& input, const BSpline& force_spline, TrajectoryFamily family,
                        const TrajectoryLimits& limits);
  ~TrajectoryFunctionSet();
  TrajectoryFunctionSet(const TrajectoryFunctionSet&) = delete;
  TrajectoryFunctionSet& operator=(const TrajectoryFunctionSet&) = delete;

  int functionCount() const;
  int constraintCount() const;
  template <int N>
  void expand(const Interval& t, std::span<Jet<N, Interval>> g);
  double constraintLowerBound(int k, std::span<const FunctionRange> g) const;
  void sample(double t, std::span<double> c);

  /// "<joint>" or "<surface>.<point>.<axis>".
  std::string constraintName(int k) const;
  /// Knots of the splines the family's functions depend on.
  std::vector<double> breakpoints() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One family's result.
struct FamilyCertificate {
  TrajectoryFamily family = TrajectoryFamily::JointPosition;
  FunctionCertificate functions;  ///< per interval, per constraint
  std::vector<std::string> constraint_names;
  Verdict verdict = Verdict::Certified;  ///< Certified when the family has no constraint
  double min_margin_bound = 0.0;         ///< proven: min over intervals and constraints (+inf if none)
  int worst_interval = -1;               ///< index into functions.intervals
  std::string worst_constraint;
  double sampled_min_margin = 0.0;  ///< the certificate's own exact samples
  double t_sampled_min_margin = 0.0;
  std::string sampled_constraint;
  std::vector<int> uncertified_intervals;
  /// Contact drift only: eps - min_margin_bound, the proven sup over t, points and axes of
  /// |p_a(t) - p_a(t0)| [m] (meaningful also when it exceeds eps: by how much); NaN otherwise.
  double proven_max_drift = std::numeric_limits<double>::quiet_NaN();
};

struct TrajectoryCertificate {
  std::vector<FamilyCertificate> families;  ///< the enforced families, in TrajectoryFamily order
  Verdict verdict = Verdict::Certified;     ///< the worst of the families'
  double time_s = 0.0;
};

/// Certifies the enforced families on the given intervals. InputError if the force spline does
/// not fit the contact set or an interval lies outside the motion.
TrajectoryCertificate certifyTrajectory(const ForceOptimizationInput& input, const BSpline& force_spline,
                                        const std::vector<std::pair<double, double>>& intervals,
                                        const TrajectoryLimits& limits, const CertifySettings& settings = {});

}  // namespace contacto::certify

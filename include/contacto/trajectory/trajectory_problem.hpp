#pragma once
/// \file
/// The trajectory optimization problem (issue 12, TRAJECTORY.md): the joint motion, the contact
/// forces and (optionally) the duration as variables of one NLP, every semi-infinite constraint held on
/// every interval through the exchange driver (sip::solveByExchange).
///
/// Variables (nlp::VariableLayout):
///   "C_q"  the free joint control points P_3 .. P_{n-1} (nq each); P_0 = P_1 = P_2 = q0 are fixed,
///          which is "start at rest from q0" exactly (Q_s(0) = Q_ss(0) = 0 on a clamped spline);
///   "C_f"  the f~ control points (D = 3k - 6 each) in units of W = weight / k (so that both
///          blocks are O(1) for the L-BFGS Hessian), f = Y d_f(q, q', q'') + Z(q) W C_f (eq. 11).
///   "T"    the duration [s], one column, only when settings.duration_free (else T = settings.duration).
///          Interval boundaries are fixed fractions of T, so the structure does not change with T;
///          every time-dependent row and cost term has its exact derivative in T (free_duration.hpp).
///
/// Semi-infinite families (one slot per interval and function; rows at the exchange's cuts, each
/// the truncated order-K Taylor model of the function at the cut's tau, scaled to O(1)):
///   friction  per point: the normal force u_n / W >= 0 and the cone through its tangent plane at
///             the cut's direction (mu u_n - cos th u_1 - sin th u_2) / W >= 0 (ExactCone), or the
///             4 faces of the inscribed pyramid (Pyramid); W = weight / k;
///   torque    per actuated joint with a finite effort limit: 1 -+ tau_j / (scale tau_max,j) >= 0;
///   drift     per non-root surface, 3 points x 3 axes: 1 -+ (p_a(t) - p_a(0)) / eps >= 0;
///   joint_position / joint_velocity (TrajectoryLimitMethod::Exact): q_max - q, q - q_min and
///             1 -+ Q_s / (scale v_max T), exact polynomials on the interval (no Taylor error).
/// Fixed rows (every round): rest at the end (P_{n-1} = P_{n-2} = P_{n-3}, exact: Q_s(1) = Q_ss(1) = 0)
/// and the CoM goal |CoM(Q(1)) - CoM(q0) - offset|_inf <= tol. With TrajectoryLimitMethod::ConvexHull
/// the joint limits are instead bounds of C_q and rows on the control points of Q_s (B-spline
/// convex hull: sufficient at every instant, conservative).
///
/// Cost (each term exact in C_f and C_q up to the Taylor truncation of the integrands):
///   w_f  int |f|^2 dt / (W^2 k)  +  w_tau int sum_j (tau_j / tau_max,j)^2 dt / nq'  +  w_jerk int |q'''|^2 dt
/// the first two by Gauss–Legendre on each interval's Taylor models, the jerk exactly (Gram matrix).
///
/// Derivatives: exact first derivatives of every row and cost term (IntervalDerivatives,
/// IntervalForces: analytic, tests against central differences). Hessian strategy (chosen by
/// measurement, docs/trajectory.md): Gauss–Newton of the cost (sum over quadrature nodes of
/// 2 w g g^T: exact in the f~ block, where the integrands are linear, and for the jerk), the
/// constraints' curvature neglected; IPOPT's L-BFGS is the alternative (TrajectoryHessian).
/// C_f is in units of W so that both blocks are O(1).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contacto/constraints/formulation.hpp"
#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/friction.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/progress.hpp"
#include "contacto/nlp/solver_settings.hpp"
#include "contacto/sip/exchange.hpp"
#include "contacto/spline/bspline.hpp"
#include "contacto/trajectory/interval_derivatives.hpp"
#include "contacto/trajectory/interval_forces.hpp"
#include "contacto/trajectory/trajectory_check.hpp"
#include "contacto/trajectory/tracking.hpp"

namespace contacto {

/// Taylor order of the trajectory problem's interval models.
inline constexpr int kTrajectoryOrder = 5;

/// How the joint position and velocity limits are held.
enum class TrajectoryLimitMethod {
  /// Semi-infinite families through the exchange: q - q_min, q_max - q and 1 -+ Q_s / (v_max T)
  /// are exact polynomials on each interval (degree p, p - 1 <= K: the row IS the function, no
  /// Taylor error), the scan finds their exact interval minimum. A motion may touch a limit between knots.
  Exact,
  /// The B-spline convex hull: bounds on the control points of Q and rows on those of Q_s
  /// (sufficient at every instant, conservative).
  ConvexHull,
};

/// The Hessian given to IPOPT.
enum class TrajectoryHessian {
  LimitedMemory,  ///< IPOPT's L-BFGS for every block
  GaussNewton,    ///< the cost's Gauss–Newton Hessian (exact for the jerk and the f~ block; the
                  ///< q-block without second derivatives of f and tau), constraint curvature neglected
  /// The Lagrangian's Hessian: exact where the problem is quadratic (the jerk, the f~-f~ block of
  /// the effort cost; the rows are linear in C_f), the joint columns (q-q and f~-q blocks of the
  /// effort cost and of every cut row) by forward differences of the exact gradients, per interval
  /// (one re-expansion of the interval per local joint column). The CoM goal's curvature is neglected.
  ExactByDifferences,
};

struct TrajectorySettings {
  int intervals = 11;      ///< intervals = knot spans of both splines (uniform in normalized time)
  int joint_degree = 5;    ///< degree of Q (>= 3: q''' is integrated)
  int force_degree = 3;    ///< degree of f~
  double duration = 2.2;   ///< T [s]: the fixed duration, or the initial value when free
  /// Duration as a variable (TRAJECTORY.md): T in [duration_min, duration_max] when duration_free.
  bool duration_free = false;
  double duration_min = 0.0, duration_max = 0.0;
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();  ///< CoM(T) - CoM(0) [m]
  double com_tolerance = 1e-3;                           ///< per axis [m]
  double drift_tolerance = 1e-4;                         ///< eps [m] of the non-root surfaces
  TrajectoryLimitSettings limits;                        ///< which limits, and their scales
  TrajectoryLimitMethod limit_method = TrajectoryLimitMethod::Exact;
  FrictionModel friction = FrictionModel::ExactCone;
  double weight_force = 1.0, weight_torque = 0.0, weight_jerk = 1e-4;
  double weight_duration = 0.0;  ///< w_T of the cost term w_T T [1/s] (free duration only)
  /// Drift rows hold (1 - drift_margin) eps on their order-K Taylor model (the exact drift differs
  /// from the model by the truncation remainder, measured 6.7e-5 eps on the HRP-2 squat).
  double drift_margin = 1e-3;
  /// The same for the torque rows: (1 - torque_margin) of the limit on the Taylor model of tau
  /// (measured on hrp2_fast_squat_trajopt without it: active torque rows certified only to -3.8e-7).
  double torque_margin = 1e-3;
  /// The exact joint position / velocity rows, and the hull method's control-point bounds and
  /// velocity rows, hold the limit less this (rad or m; fraction of v_max): the exact rows are the
  /// functions themselves, but IPOPT returns rows down to -constr_viol_tol (1e-7 here; measured -9.3e-9 rad at CHEST_JOINT1 on hrp2_fast_squat_trajopt, which
  /// `contacto certify` then calls violated).
  double limit_margin = 1e-6;
  /// Margin tolerance of every family, in its scaled units (friction: fraction of W; torque: of the
  /// limit; drift: of eps).
  double exchange_tolerance = 1e-6;
  TrajectoryHessian hessian = TrajectoryHessian::GaussNewton;
  sip::ExchangeSettings exchange;
  nlp::SolverSettings solver;  ///< its hessian field is set from `hessian`
  /// IPOPT mumps_mem_percent where solver.mumps_mem_percent is empty. MUMPS's default 1000 %
  /// workspace is a large zeroed allocation per factorization (measured: a quarter of the time of
  /// an iteration in memset and page faults); IPOPT enlarges it if MUMPS asks, but only after a
  /// failed factorization (MUMPS INFO(1) = -9), redone with twice the workspace, and every round
  /// is a new IPOPT run that starts again from this value. 10 failed 13 of the HRP-2 squat's 97
  /// factorizations, 17 of JVRC-1's 93, 21 of the sway repair's 303; 20 still 6 of JVRC-1's and 5
  /// of the sway repair's; 40 none of the four examples' (docs/benchmarks.md).
  int default_mumps_mem_percent = 40;
  /// IPOPT's warm-start bound pushes (nlp::SolverSettings::warm_start_bound_push) of the rounds
  /// after the first, where solver.warm_start_bound_push is empty. Each round adds rows violated
  /// at its start; with the default 1e-9 their slacks and multipliers start at their bounds and
  /// IPOPT went into restoration (HRP-2 squat, round 2: 46 iterations). Measured with 1e-3 / 1e-4 /
  /// 1e-5 / 1e-6 on three squats: 1e-5 the fewest iterations (docs/benchmarks.md).
  double default_warm_start_bound_push = 1e-5;
  /// Whether the torque, joint position and joint velocity families start with one row per slot
  /// (true) or without rows (false: a row joins where a round's solution violates the slot). Their
  /// slots are most of round 1's rows (HRP-2 squat: 1980 of 2357, the torque rows dense in the
  /// joint columns) and rarely active; friction and drift always start with their rows.
  /// Measured (HRP-2 squat): 7.4 -> 5.4 s CPU, same objective to 2e-11.
  bool seed_limit_cuts = false;
  /// sip::ExchangeSettings::intermediate_tolerance where exchange.intermediate_tolerance is empty:
  /// the IPOPT tol of the rounds whose rows may still change (the last round is always solved to
  /// solver.tolerance). Gauss–Newton converges linearly at the end of every round (the rows'
  /// curvature is neglected): the early rounds' tails to solver.tolerance were wasted. Measured
  /// (iterations, tight / 1e-5 / 1e-3): HRP-2 squat 105 / 83 / 94, JVRC-1 116 / 90 / 93, fast
  /// squat 115 / 104 / 83 (docs/benchmarks.md).
  double default_intermediate_tolerance = 1e-3;
  /// sip::ExchangeSettings::tail_mu where exchange.tail_mu is empty: the rounds that start within
  /// exchange.tail_violation of every model (the exchange's tail: a few rows, small violations) and
  /// the tight re-solve are solved by monotone mu from this mu_init instead of the adaptive
  /// strategy. Measured (setup + solve CPU, adaptive -> monotone 1e-9, taskset -c 1): HRP-2 squat
  /// 2.57 -> 2.07 s, JVRC-1 2.97 -> 2.32 s, fast squat 2.05 -> 1.49 s, sway repair 17.8 -> 15.4 s,
  /// objectives within 1.1e-7 relative (docs/benchmarks.md). Applying it to every warm round
  /// instead: sway repair 60.7 s (rounds with violations ~1 crawl at small mu).
  double default_tail_mu = 1e-9;
  /// sip::ExchangeSettings::new_cut_multiplier where exchange.new_cut_multiplier is empty: a new
  /// row starts with its slot's largest multiplier, at least this one (instead of IPOPT's
  /// warm-start push 1e-5). Measured (rounds / iterations, 0 -> 3e-4): HRP-2 squat 7 / 83 -> 10 / 64,
  /// JVRC-1 9 / 75 -> 9 / 47, fast squat 9 / 58 -> 10 / 52, sway repair 15 / 281 -> 16 / 186; 1e-4 and
  /// 1e-3 were each worse on one example (docs/benchmarks.md "Whole trajectory solves").
  double default_new_cut_multiplier = 3e-4;
  TrackingSettings tracking;   ///< reference cost and pose goals (tracking.hpp)
  /// How the families are held: continuous-min / continuous-critical through the exchange
  /// (exchange.rule), sampled / hull by fixed rows in one NLP (trajectory_formulation.hpp).
  ConstraintFormulation formulation = ConstraintFormulation::ContinuousMin;
  int samples_per_interval = 3;  ///< sampled only: S uniform points per interval, both ends included
  /// [N] every friction row holds its function >= this (the force problem's constraints.margin):
  /// u_n >= m, mu u_n - |u_t| >= m through the tangent planes, the pyramid's faces >= m. It absorbs
  /// the exchange tolerance (1e-6 W ~ 7e-5 N on HRP-2) and the Taylor error where a contact point is
  /// unloaded (the CoP at a sole edge), which the dense check (-1e-6 N) would otherwise see.
  double friction_margin = 0.0;
  /// Start of the solve: q0 held still (false) or the tracking reference (true; initial_guess.hpp).
  bool start_from_reference = false;
};

/// Everything that does not change during the solve (built once; shared by the components).
struct TrajectorySetup {
  TrajectorySetup(const Model& model, FixedRoot root, ContactSet contacts, Eigen::VectorXd q0,
                  const TrajectorySettings& settings);

  const Model& model;
  FixedRoot root;
  ContactSet contact_set;
  TrajectoryContacts contacts;
  Eigen::VectorXd q0;
  TrajectorySettings settings;
  int nq = 0, joint_control_points = 0, force_control_points = 0;
  static constexpr int kFixedFront = 3;  ///< P_0..P_2 = q0
  std::vector<double> knots_q, knots_f;
  std::vector<double> cuts;  ///< interval boundaries in normalized time
  double force_scale = 1.0;   ///< W = weight / k [N]
  /// Held points (indices into contacts.points) and their positions at q0 (world).
  std::vector<int> held_points;
  Eigen::Matrix3Xd held_start;
  Eigen::Vector3d com_target;
  std::vector<int> torque_joints;  ///< joints with a finite, positive effort limit (when enforced)
  /// Joints whose position (a finite bound) / velocity (finite, positive limit) is held by the exact
  /// families (limit_method Exact and the limit enforced).
  std::vector<int> position_joints, velocity_joints;
  /// Initial f~ (a static, Newton–Euler-consistent minimum-norm distribution at q0), D values.
  Eigen::VectorXd initial_force;

  int intervalCount() const { return static_cast<int>(cuts.size()) - 1; }
  Eigen::Index durationVariables() const { return settings.duration_free ? 1 : 0; }
  Eigen::Index jointVariables() const { return static_cast<Eigen::Index>(joint_control_points - kFixedFront) * nq; }
  Eigen::Index forceVariables() const {
    return static_cast<Eigen::Index>(force_control_points) * contacts.reduced_dimension;
  }
};

/// The splines and interval models at one x (the shared cache of every component and family).
class TrajectoryEvaluation {
 public:
  using Kin = IntervalDerivatives<kTrajectoryOrder>;
  using Forces = IntervalForces<kTrajectoryOrder>;
  explicit TrajectoryEvaluation(std::shared_ptr<const TrajectorySetup> setup);

  const TrajectorySetup& setup() const { return *setup_; }
  /// Offsets of C_q, C_f (and T) in x (from the layout: the components call it in linkWithVariables).
  /// The current models stay (update at the same x is a cache hit) unless an offset moved.
  void link(const nlp::VariableLayout& vars);
  /// T of the current models (x's T column when free, else settings.duration).
  double duration() const { return duration_; }
  /// Global column of T, or -1 when the duration is fixed.
  Eigen::Index tColumn() const { return t_offset_; }
  /// Recomputes every interval at x unless x is the last one. No allocation.
  void update(Eigen::Ref<const Eigen::VectorXd> x);
  /// Global column of local joint column `local` of interval i, or -1 for a fixed control point.
  Eigen::Index qColumn(int interval, int local) const;
  Eigen::Index fColumn(int interval, int local) const;
  Eigen::Index qOffset() const { return q_offset_; }
  /// The x of the current models (empty before the first update).
  const Eigen::VectorXd& point() const { return last_x_; }
  std::shared_ptr<const TrajectorySetup> setupPointer() const { return setup_; }
  /// Finite-difference probe: the splines at x with P(joint, cp) += delta and ONLY interval i
  /// re-expanded (the other intervals are stale; the next update() recomputes everything).
  void probe(Eigen::Ref<const Eigen::VectorXd> x, int interval, int cp, int joint, double delta);
  Eigen::Index fOffset() const { return f_offset_; }

  const Kin& kin(int i) const { return *kin_[static_cast<std::size_t>(i)]; }
  const Forces& forces(int i) const { return *forces_[static_cast<std::size_t>(i)]; }
  const BSpline& jointSpline() const { return Q_; }
  const BSpline& forceSpline() const { return F_; }
  /// x of the splines' current values (the solve's start point: q0 held, the static forces).
  Eigen::VectorXd initialPoint() const;
  int updates() const { return updates_; }

 private:
  std::shared_ptr<const TrajectorySetup> setup_;
  Eigen::Index q_offset_ = 0, f_offset_ = 0, t_offset_ = -1;
  double duration_ = 1.0;
  BSpline Q_, F_;
  Eigen::MatrixXd P_, PF_;
  std::vector<std::unique_ptr<Kin>> kin_;
  std::vector<std::unique_ptr<Forces>> forces_;
  Eigen::VectorXd last_x_;
  int updates_ = 0;
  void setSplines(Eigen::Ref<const Eigen::VectorXd> x);
  void expandInterval(int i);
};

/// Which semi-infinite constraint a family's slots hold.
enum class TrajectoryFamilyKind { Friction, Torque, Drift, Position, Velocity };

/// One family (friction, torque or drift) for the exchange driver: slots in (interval, item,
/// function) order; margins in the family's scaled units.
class TrajectoryFamily final : public sip::SemiInfiniteFamily {
 public:
  struct Slot {
    int interval = 0;
    int item = 0;      ///< friction: point; torque, position, velocity: joint; drift: held point * 3 + axis
    int function = 0;  ///< friction: FrictionFunction; torque / drift: +1 (upper) or -1 (lower)
  };
  TrajectoryFamily(TrajectoryFamilyKind kind, TrajectoryEvaluation& evaluation);

  TrajectoryFamilyKind kind() const { return kind_; }
  std::string_view name() const override;
  std::size_t slotCount() const override { return slots_.size(); }
  double halfWidth(std::size_t slot) const override;
  double tolerance() const override { return evaluation_.setup().settings.exchange_tolerance; }
  void initialCuts(const Eigen::VectorXd& x, std::vector<sip::Cut>& cuts) const override;
  void scan(const Eigen::VectorXd& x, sip::ExchangeRule rule, const CandidateVisitor& visit) const override;
  /// Friction and drift always; torque and joint limits only with settings.seed_limit_cuts.
  bool seedsInitialCuts() const override;
  const std::vector<Slot>& slots() const { return slots_; }

  /// The linear form of a row: value = offset + sum_a weights[a] * (jet a of the quantity)(tau),
  /// scaled. Quantities: friction u of the point (3 jets); torque tau_j (1); drift p_a (1).
  void rowValue(const Slot& slot, const sip::Cut& cut, double& value) const;
  /// Value and gradient w.r.t. the interval's local columns (joint: q_columns, force: f_columns).
  void rowGradient(const Slot& slot, const sip::Cut& cut, Eigen::Ref<Eigen::VectorXd> gq,
                   Eigen::Ref<Eigen::VectorXd> gf) const;
  /// d row / d T at fixed C_q, C_f (free_duration.cpp): friction and torque through the inertial
  /// terms (homogeneous of degree -2 in T), the velocity limits through 1 / T; 0 for the others.
  double rowDurationDerivative(const Slot& slot, const sip::Cut& cut) const;
  /// Whether the rows depend on T (always false with a fixed duration).
  bool dependsOnDuration() const;
  /// Whether the rows depend on C_f.
  bool dependsOnForces() const { return kind_ == TrajectoryFamilyKind::Friction || kind_ == TrajectoryFamilyKind::Torque; }
  /// Whether the rows are linear in x (the joint limits: zero curvature).
  bool linear() const { return kind_ == TrajectoryFamilyKind::Position || kind_ == TrajectoryFamilyKind::Velocity; }
  /// Whether a row of `slot` depends on the interval's local joint column `local` (the joint
  /// limits: only the p + 1 control points of their joint).
  bool usesJointColumn(const Slot& slot, int local) const {
    return !linear() || local % evaluation_.setup().nq == slot.item;
  }
  /// The coordinates c whose control points' columns (k nq + c) a row of `slot` can depend on, from
  /// the kinematic tree (ascending): a moving contact point's friction and a held point's drift the
  /// coordinates on its path from the root body, a torque the coordinates its derivative pairs with
  /// (DynamicsDerivatives::torque_pairs), a joint limit its joint; every coordinate for the root
  /// points' friction (through Newton–Euler). A subset of usesJointColumn's columns.
  const std::vector<int>& jointSupport(const Slot& slot) const { return joint_support_[static_cast<std::size_t>(slot.item)]; }
  /// The local force columns a row of `slot` can depend on (ascending; empty unless dependsOnForces):
  /// a moving point's friction its own f~ components, a torque those of the moving points beyond
  /// its joint, the root points' friction every column.
  const std::vector<int>& forceSupport(const Slot& slot) const { return force_support_[static_cast<std::size_t>(slot.item)]; }

 private:
  struct Form {
    double offset = 0.0, scale = 1.0;
    Eigen::Vector3d weights = Eigen::Vector3d::Zero();
    int components = 1;
  };
  Form form(const Slot& slot, const sip::Cut& cut) const;
  /// Jet coefficient (component a, order m) and the rows of its Jacobians.
  double coefficient(const Slot& slot, int a, int m) const;
  /// Scaled margin polynomial of a linear form (coefficients in tau, K + 1).
  void marginPolynomial(const Slot& slot, const sip::Cut& cut, double* c) const;
  void scanSlot(std::size_t s, sip::ExchangeRule rule, std::vector<sip::Candidate>& out) const;
  void buildSupports();

  TrajectoryFamilyKind kind_;
  TrajectoryEvaluation& evaluation_;
  std::vector<Slot> slots_;
  std::vector<std::vector<int>> joint_support_, force_support_;  // by slot item
};

/// The finite NLP of one exchange round: the cut rows of every family in CutSet order, then the
/// fixed rows (velocity limits, rest at the end, CoM goal); the cost terms.
class TrajectorySubproblem final : public sip::ExchangeSubproblem {
 public:
  TrajectorySubproblem(TrajectoryEvaluation& evaluation, std::vector<const TrajectoryFamily*> families);
  nlp::Problem& assemble(const sip::CutSet& cuts, const Eigen::VectorXd& x) override;

 private:
  TrajectoryEvaluation& evaluation_;
  std::vector<const TrajectoryFamily*> families_;
  std::unique_ptr<nlp::Problem> problem_;
};

struct TrajectoryResult {
  sip::ExchangeResult exchange;  ///< status, iterations, rounds, cuts, x
  std::optional<BSpline> q;       ///< Q(s), normalized time
  std::optional<BSpline> ftilde;  ///< f~(s), normalized time
  double duration = 0.0;
  double setup_time_s = 0.0;
  std::vector<std::string> family_names;
};

/// The families of a setup, in row order (friction, torque if enforced, drift if any non-root surface).
std::vector<std::unique_ptr<TrajectoryFamily>> makeTrajectoryFamilies(TrajectoryEvaluation& evaluation);

/// Solves the problem by exchange from q0 held still and the static forces.
TrajectoryResult optimizeTrajectory(std::shared_ptr<const TrajectorySetup> setup,
                                    const nlp::ProgressCallback& progress = {});

}  // namespace contacto

#pragma once
/// \file
/// The fixed-row formulations of the trajectory problem (issue 12, "Evidence"): the semi-infinite
/// families (friction, torque, drift, joint position / velocity) held by a FIXED set of rows per
/// interval and slot, in ONE NLP (no exchange rounds), as the force problem's sampled and hull
/// formulations do (constraints/sampled.hpp, constraints/hull.hpp; paper Sec. IV):
///
///   sampled  the margin at S fixed points tau_r = -h + 2 h r / (S - 1) of each interval (S = 1:
///            the middle): exact at the samples, blind in between (refs. [3], [8]);
///   hull     every Bernstein coefficient of the margin polynomial on [-h, h] is >= 0 (ref. [2]):
///            sufficient for the polynomial, conservative.
///
/// The polynomial is what the exchange's rows evaluate: the truncated order-K Taylor model of the
/// function on the interval (exact for the joint limits). Linear families (normal force, pyramid
/// faces, torque, drift, joint limits): row = W . c with c the margin's K + 1 coefficients; the rows
/// are formed from the family's own rowValue / rowGradient at K + 1 Chebyshev points (c = V^-1 g, so
/// Bernstein = M V^-1 g: exact, K + 1 = 6 well-conditioned points). The cone (ExactCone) is the
/// force problem's smooth quadratic g_c = mu^2 u_n^2 - |u_t|^2 (contact/friction.hpp), scaled by
/// 1 / W^2: its full product polynomial of degree 2K, sampled at the same points or through its
/// 2K + 1 Bernstein coefficients; with u_n >= 0 (the normal rows) it selects the upper nappe.
///
/// A free duration (settings.duration_free): the rows of the T-dependent families (friction,
/// torque, exact velocity limits) get their exact T column, the same combination of the family's
/// rowDurationDerivative at the samples / Chebyshev points (free_duration.hpp), and for the cone
/// 2 sum c_a (sum_j w_{i+j} u_aj) d u_ai / dT (IntervalForces::local_T). Drift and joint positions
/// do not depend on T.
///
/// Hessian: the rows' curvature is neglected, as the Gauss–Newton strategy does for every row
/// (trajectory_problem.hpp), except the cone's constant curvature in the f~ block, which is exact;
/// its T entries (f~-T, T-T) are neglected like the C_q ones.
#include <memory>
#include <span>
#include <vector>

#include "contacto/constraints/formulation.hpp"
#include "contacto/sip/exchange.hpp"

namespace contacto {

namespace nlp {
class ConstraintSet;
}
class TrajectoryEvaluation;
class TrajectoryFamily;

/// True for the formulations held by fixed rows in one NLP (sampled, hull); false for the
/// exchange's (continuous-min, continuous-critical).
inline bool usesFixedRows(ConstraintFormulation f) {
  return f == ConstraintFormulation::Sampled || f == ConstraintFormulation::Hull;
}

/// The constraint set "formulation_rows": per family (in the given order) and slot, the
/// formulation's rows of the slot's margin >= 0. Throws LogicError for a continuous formulation.
std::unique_ptr<nlp::ConstraintSet> makeFormulationRows(TrajectoryEvaluation& evaluation,
                                                       const std::vector<const TrajectoryFamily*>& families);

/// One NLP with the fixed rows (subproblem.assemble builds them for a sampled / hull setup), solved
/// by IPOPT; then every family is scanned at the solution (its exact interval minimum, as the
/// exchange would): worst_margins says how far the Taylor models are violated between the rows
/// (sampled) or how much margin the hull leaves. rounds = 1; the status is IPOPT's.
sip::ExchangeResult solveFixedRows(std::span<const sip::SemiInfiniteFamily* const> families,
                                   sip::ExchangeSubproblem& subproblem, const Eigen::VectorXd& x0,
                                   const sip::ExchangeSettings& settings, const nlp::SolverSettings& solver,
                                   const nlp::ProgressCallback& progress);

}  // namespace contacto

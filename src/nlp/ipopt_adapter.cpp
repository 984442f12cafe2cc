// Ipopt::TNLP over a Problem, following IPOPT's hs071 example contract.
#include "contacto/nlp/ipopt_adapter.hpp"

#include <algorithm>
#include <cmath>

#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>

#include "contacto/core/error.hpp"

namespace contacto::nlp {

namespace {
// IPOPT treats |bound| >= 1e19 (nlp_lower/upper_bound_inf) as absent; pass infinities as such.
constexpr double kIpoptInfinity = 2e19;
double clampBound(double b) { return std::clamp(b, -kIpoptInfinity, kIpoptInfinity); }
using Vec = Eigen::Map<const Eigen::VectorXd>;
using MutVec = Eigen::Map<Eigen::VectorXd>;
}  // namespace

SolverStatus statusFromIpopt(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return SolverStatus::Solved;
    case Ipopt::Solved_To_Acceptable_Level: return SolverStatus::SolvedToAcceptableLevel;
    case Ipopt::Infeasible_Problem_Detected: return SolverStatus::Infeasible;
    case Ipopt::Diverging_Iterates: return SolverStatus::Diverging;
    case Ipopt::User_Requested_Stop: return SolverStatus::UserStop;
    case Ipopt::Maximum_Iterations_Exceeded: return SolverStatus::IterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return SolverStatus::TimeLimit;
    case Ipopt::Restoration_Failed: return SolverStatus::RestorationFailed;
    case Ipopt::Invalid_Number_Detected: return SolverStatus::InvalidNumber;
    // Search_Direction_Becomes_Too_Small, Feasible_Point_Found (square problems only),
    // Error_In_Step_Computation, Not_Enough_Degrees_Of_Freedom, Invalid_Problem_Definition,
    // Invalid_Option, exceptions, memory and internal errors: not a solution.
    default: return SolverStatus::Error;
  }
}

SolverStatus statusFromIpopt(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS: return SolverStatus::Solved;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return SolverStatus::SolvedToAcceptableLevel;
    case Ipopt::LOCAL_INFEASIBILITY: return SolverStatus::Infeasible;
    case Ipopt::MAXITER_EXCEEDED: return SolverStatus::IterationLimit;
    case Ipopt::CPUTIME_EXCEEDED: return SolverStatus::TimeLimit;
    case Ipopt::DIVERGING_ITERATES: return SolverStatus::Diverging;
    case Ipopt::RESTORATION_FAILURE: return SolverStatus::RestorationFailed;
    case Ipopt::INVALID_NUMBER_DETECTED: return SolverStatus::InvalidNumber;
    case Ipopt::USER_REQUESTED_STOP: return SolverStatus::UserStop;
    default: return SolverStatus::Error;
  }
}

IpoptAdapter::IpoptAdapter(Problem& problem, SolverResults& results, const SolverResults* warm_start,
                           const ProgressCallback* progress)
    : problem_(problem), results_(results), warm_start_(warm_start), progress_(progress) {
  problem_.finalize();
  if (warm_start_ != nullptr) {
    const Eigen::Index n = problem_.numVariables(), m = problem_.numConstraints();
    const auto& w = *warm_start_;
    // Duals may be empty (primal-only start); when present they must fit.
    const bool duals_ok = (w.z_lower.size() == 0 || w.z_lower.size() == n) &&
                          (w.z_upper.size() == 0 || w.z_upper.size() == n) && (w.lambda.size() == 0 || w.lambda.size() == m);
    if (w.x.size() != n || !duals_ok)
      throw LogicError("IpoptAdapter: warm-start point has sizes (x " + std::to_string(w.x.size()) + ", z_lower " +
                       std::to_string(w.z_lower.size()) + ", z_upper " + std::to_string(w.z_upper.size()) +
                       ", lambda " + std::to_string(w.lambda.size()) + "), expected x and z of size " +
                       std::to_string(n) + " and lambda of size " + std::to_string(m));
  }
}

bool IpoptAdapter::update(Ipopt::Index n, const Ipopt::Number* x, bool new_x) {
  if (new_x) problem_.setVariables(Vec(x, n));
  return true;
}

bool IpoptAdapter::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                                IndexStyleEnum& index_style) {
  n = static_cast<Ipopt::Index>(problem_.numVariables());
  m = static_cast<Ipopt::Index>(problem_.numConstraints());
  nnz_jac_g = static_cast<Ipopt::Index>(problem_.jacobianNonZeros());
  nnz_h_lag = static_cast<Ipopt::Index>(problem_.hessianNonZeros());
  index_style = C_STYLE;
  return true;
}

bool IpoptAdapter::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                                   Ipopt::Number* g_l, Ipopt::Number* g_u) {
  for (Ipopt::Index i = 0; i < n; ++i) {
    x_l[i] = clampBound(problem_.variableLower()[i]);
    x_u[i] = clampBound(problem_.variableUpper()[i]);
  }
  for (Ipopt::Index i = 0; i < m; ++i) {
    g_l[i] = clampBound(problem_.constraintLower()[i]);
    g_u[i] = clampBound(problem_.constraintUpper()[i]);
  }
  return true;
}

bool IpoptAdapter::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                                      Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) MutVec(x, n) = warm_start_ ? warm_start_->x : problem_.initialValues();
  if (init_z) {
    if (!warm_start_ || warm_start_->z_lower.size() == 0 || warm_start_->z_upper.size() == 0) return false;  // IPOPT asks for duals only with warm_start_init_point
    MutVec(z_L, n) = warm_start_->z_lower;
    MutVec(z_U, n) = warm_start_->z_upper;
  }
  if (init_lambda) {
    if (!warm_start_ || warm_start_->lambda.size() != m) return false;
    MutVec(lambda, m) = warm_start_->lambda;
  }
  return true;
}

bool IpoptAdapter::eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) {
  try {
    update(n, x, new_x);
    obj_value = problem_.objective();
    return true;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

bool IpoptAdapter::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) {
  try {
    update(n, x, new_x);
    problem_.gradient(MutVec(grad_f, n));
    return true;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

bool IpoptAdapter::eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) {
  try {
    update(n, x, new_x);
    problem_.constraints(MutVec(g, m));
    return true;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

bool IpoptAdapter::eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index /*m*/,
                              Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  try {
    if (values == nullptr) {  // structure call
      const auto& s = problem_.jacobianStructure();
      for (Ipopt::Index k = 0; k < nele_jac; ++k) {
        iRow[k] = static_cast<Ipopt::Index>(s[static_cast<std::size_t>(k)].row);
        jCol[k] = static_cast<Ipopt::Index>(s[static_cast<std::size_t>(k)].col);
      }
      return true;
    }
    update(n, x, new_x);
    problem_.jacobianValues(MutVec(values, nele_jac));
    return true;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

bool IpoptAdapter::eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
                          Ipopt::Index m, const Ipopt::Number* lambda, bool /*new_lambda*/, Ipopt::Index nele_hess,
                          Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  try {
    if (values == nullptr) {  // structure call: lower triangle
      const auto& s = problem_.hessianStructure();
      for (Ipopt::Index k = 0; k < nele_hess; ++k) {
        iRow[k] = static_cast<Ipopt::Index>(s[static_cast<std::size_t>(k)].row);
        jCol[k] = static_cast<Ipopt::Index>(s[static_cast<std::size_t>(k)].col);
      }
      return true;
    }
    update(n, x, new_x);
    problem_.hessianValues(obj_factor, Vec(lambda, m), MutVec(values, nele_hess));
    return true;
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

void IpoptAdapter::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                                     const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                     const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                                     const Ipopt::IpoptData* /*ip_data*/,
                                     Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) {
  finalized_ = true;
  solver_return_ = status;
  results_.x = Vec(x, n);
  results_.z_lower = Vec(z_L, n);
  results_.z_upper = Vec(z_U, n);
  results_.lambda = Vec(lambda, m);
  // IPOPT's g and objective belong to its internal iterate, whose bounds are relaxed
  // (bound_relax_factor) and which is then projected back into the original bounds
  // (honor_original_bounds): re-evaluate at the returned x so that x, g and objective agree.
  results_.g.resize(m);
  results_.objective = obj_value;
  try {
    problem_.setVariables(results_.x);
    problem_.constraints(results_.g);
    results_.objective = problem_.objective();
  } catch (...) {
    error_ = std::current_exception();
    results_.g = Vec(g, m);
  }
  // Unscaled violation of every bound at the returned point (an independent look at feasibility).
  double viol = 0.0;
  const auto vmax = [&viol](double v) { viol = std::isnan(v) ? INFINITY : std::max(viol, v); };
  for (Ipopt::Index i = 0; i < n; ++i) {
    vmax(problem_.variableLower()[i] - x[i]);
    vmax(x[i] - problem_.variableUpper()[i]);
  }
  for (Ipopt::Index i = 0; i < m; ++i) {
    vmax(problem_.constraintLower()[i] - results_.g[i]);
    vmax(results_.g[i] - problem_.constraintUpper()[i]);
  }
  results_.max_constraint_violation = viol;
}

bool IpoptAdapter::intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                                         Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                                         Ipopt::Number d_norm, Ipopt::Number regularization_size,
                                         Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                                         const Ipopt::IpoptData* /*ip_data*/,
                                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) {
  last_iteration_ = iter;
  ++callback_count_;
  if (progress_ == nullptr || !*progress_) return true;
  IterationInfo info;
  info.iteration = iter;
  info.objective = obj_value;
  info.inf_pr = inf_pr;
  info.inf_du = inf_du;
  info.mu = mu;
  info.d_norm = d_norm;
  info.regularization = regularization_size;
  info.alpha_du = alpha_du;
  info.alpha_pr = alpha_pr;
  info.ls_trials = ls_trials;
  info.restoration = mode == Ipopt::RestorationPhaseMode;
  try {
    return (*progress_)(info);
  } catch (...) {
    error_ = std::current_exception();
    return false;
  }
}

}  // namespace contacto::nlp

#pragma once
// Ipopt::TNLP view of a Problem (hs071 contract). Most users call solve() (solve.hpp) instead.
#include <exception>

#include <IpTNLP.hpp>
#include <IpReturnCodes.hpp>

#include "contacto/nlp/problem.hpp"
#include "contacto/nlp/progress.hpp"
#include "contacto/nlp/solver_results.hpp"

namespace contacto::nlp {

/// Map IPOPT's application status / algorithm outcome to SolverStatus.
SolverStatus statusFromIpopt(Ipopt::ApplicationReturnStatus status);
SolverStatus statusFromIpopt(Ipopt::SolverReturn status);

/// TNLP forwarding to a finalized Problem. Structures are returned when values == nullptr;
/// the Hessian is the Problem's lower triangle; every eval_* forwards x to the Problem only when
/// new_x is true. finalize_solution fills `results` (x, g, multipliers, objective, violation).
/// Callbacks allocate nothing and never let an exception escape into IPOPT: it is stored
/// (error()) and the callback returns false.
class IpoptAdapter : public Ipopt::TNLP {
 public:
  /// `warm_start` (may be null): initial primal (and, if IPOPT asks for them, dual) values.
  IpoptAdapter(Problem& problem, SolverResults& results, const SolverResults* warm_start,
               const ProgressCallback* progress);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  /// Exception thrown by a component inside a callback (null if none).
  std::exception_ptr error() const { return error_; }
  /// True once finalize_solution has run.
  bool finalized() const { return finalized_; }
  /// Algorithm outcome given to finalize_solution.
  Ipopt::SolverReturn solverReturn() const { return solver_return_; }
  /// Last iteration number seen by intermediate_callback (-1 if none).
  int lastIteration() const { return last_iteration_; }
  /// Number of intermediate_callback calls.
  int callbackCount() const { return callback_count_; }

 private:
  bool update(Ipopt::Index n, const Ipopt::Number* x, bool new_x);

  Problem& problem_;
  SolverResults& results_;
  const SolverResults* warm_start_;
  const ProgressCallback* progress_;
  std::exception_ptr error_;
  bool finalized_ = false;
  Ipopt::SolverReturn solver_return_ = Ipopt::UNASSIGNED;
  int last_iteration_ = -1;
  int callback_count_ = 0;
};

}  // namespace contacto::nlp

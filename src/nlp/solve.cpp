// solve(): IPOPT application setup, options, and the mapping of its outcome to SolverResults.
#include "contacto/nlp/solve.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpRegOptions.hpp>
#include <IpSolveStatistics.hpp>

#include "contacto/core/error.hpp"
#include "contacto/nlp/ipopt_adapter.hpp"

namespace contacto::nlp {

namespace {

const char* ipoptStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown";
}

void validate(const SolverSettings& s) {
  auto fail = [](const std::string& field, const std::string& expected) {
    throw InputError("SolverSettings." + field + ": expected " + expected);
  };
  if (!(s.tolerance > 0.0) || !std::isfinite(s.tolerance)) fail("tolerance", "a finite number > 0");
  if (!(s.acceptable_tolerance > 0.0) || !std::isfinite(s.acceptable_tolerance))
    fail("acceptable_tolerance", "a finite number > 0");
  if (s.max_iterations < 0) fail("max_iterations", "an integer >= 0");
  if (!(s.max_cpu_time > 0.0)) fail("max_cpu_time", "a number > 0 (seconds)");
  if (s.print_level < 0 || s.print_level > 12) fail("print_level", "an integer in 0..12");
  if (!(s.warm_start_mu_init > 0.0)) fail("warm_start_mu_init", "a number > 0");
  if (s.mu_init && !(*s.mu_init > 0.0 && std::isfinite(*s.mu_init))) fail("mu_init", "a finite number > 0");
  if (s.warm_start_bound_push && !(*s.warm_start_bound_push > 0.0 && *s.warm_start_bound_push < 0.5))
    fail("warm_start_bound_push", "a number in (0, 0.5)");
  if (s.mumps_mem_percent && *s.mumps_mem_percent < 0) fail("mumps_mem_percent", "an integer >= 0");
  if (s.derivative_test != "none" && s.derivative_test != "first-order" && s.derivative_test != "second-order" &&
      s.derivative_test != "only-second-order")
    fail("derivative_test", "one of none, first-order, second-order, only-second-order (got '" + s.derivative_test +
                                "')");
}

// Sets IPOPT options after checking them against IPOPT's option registry, so that a bad value
// becomes an InputError naming the settings field (instead of IPOPT printing to stdout).
class OptionSetter {
 public:
  explicit OptionSetter(Ipopt::IpoptApplication& app) : app_(app) {}
  void str(const std::string& name, const std::string& value, const std::string& field) {
    const auto opt = lookup(name, field);
    if (opt->Type() != Ipopt::OT_String) wrongType(field, name, "a string");
    if (!opt->IsValidStringSetting(value)) {
      std::string valid;
      for (const auto& e : opt->GetValidStrings()) valid += (valid.empty() ? "" : ", ") + e.value_;
      reject(field, name, value, "valid: " + valid);
    }
    if (!app_.Options()->SetStringValue(name, value)) reject(field, name, value, "");
  }
  void integer(const std::string& name, int value, const std::string& field) {
    const auto opt = lookup(name, field);
    if (opt->Type() != Ipopt::OT_Integer) wrongType(field, name, "an integer");
    if (!opt->IsValidIntegerSetting(value)) reject(field, name, std::to_string(value), "out of range");
    if (!app_.Options()->SetIntegerValue(name, value)) reject(field, name, std::to_string(value), "");
  }
  void number(const std::string& name, double value, const std::string& field) {
    const auto opt = lookup(name, field);
    if (opt->Type() != Ipopt::OT_Number) wrongType(field, name, "a number");
    if (!opt->IsValidNumberSetting(value)) reject(field, name, std::to_string(value), "out of range");
    if (!app_.Options()->SetNumericValue(name, value)) reject(field, name, std::to_string(value), "");
  }
  // Free-form option: parse the text as the option's registered type.
  void any(const std::string& name, const std::string& value) {
    const std::string field = "extra_options['" + name + "']";
    const auto opt = lookup(name, field);
    char* end = nullptr;
    switch (opt->Type()) {
      case Ipopt::OT_Number: {
        const double v = std::strtod(value.c_str(), &end);
        if (value.empty() || *end != '\0')
          throw InputError("SolverSettings." + field + ": expected a number, got '" + value + "'");
        number(name, v, field);
        break;
      }
      case Ipopt::OT_Integer: {
        const long v = std::strtol(value.c_str(), &end, 10);
        if (value.empty() || *end != '\0')
          throw InputError("SolverSettings." + field + ": expected an integer, got '" + value + "'");
        integer(name, static_cast<int>(v), field);
        break;
      }
      default: str(name, value, field);
    }
  }

 private:
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> lookup(const std::string& name, const std::string& field) {
    Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt = app_.RegOptions()->GetOption(name);
    if (Ipopt::IsNull(opt)) throw InputError("SolverSettings." + field + ": unknown IPOPT option '" + name + "'");
    return opt;
  }
  [[noreturn]] static void wrongType(const std::string& field, const std::string& name, const char* expected) {
    throw InputError("SolverSettings." + field + ": IPOPT option " + name + " is not " + expected);
  }
  [[noreturn]] static void reject(const std::string& field, const std::string& name, const std::string& value,
                                  const std::string& why) {
    throw InputError("SolverSettings." + field + ": IPOPT rejected " + name + " = '" + value + "'" +
                     (why.empty() ? "" : " (" + why + ")"));
  }
  Ipopt::IpoptApplication& app_;
};

}  // namespace

void validateSettings(const SolverSettings& settings) {
  validate(settings);
  if (settings.extra_options.empty()) return;  // the typed fields are checked above
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  OptionSetter set(*app);
  for (const auto& [name, value] : settings.extra_options) set.any(name, value);
}

SolverResults solve(Problem& problem, const SolverSettings& settings, const SolverResults* warm_start,
                    const ProgressCallback& progress) {
  validate(settings);
  problem.finalize();
  const Eigen::Index n = problem.numVariables(), m = problem.numConstraints();
  if (settings.hessian == HessianMode::Exact && !problem.hasExactHessian())
    throw InputError("SolverSettings.hessian: Exact requested but a component provides no Hessian; use LimitedMemory");
  if (settings.warm_start && warm_start == nullptr)
    throw InputError("SolverSettings.warm_start: set but no previous results were given to solve()");
  if (warm_start != nullptr) {
    const bool primal_ok = warm_start->x.size() == n;
    const bool dual_ok = warm_start->z_lower.size() == n && warm_start->z_upper.size() == n &&
                         warm_start->lambda.size() == m;
    if (!primal_ok || (settings.warm_start && !dual_ok))
      throw LogicError("solve: warm-start results have sizes (x " + std::to_string(warm_start->x.size()) +
                       ", lambda " + std::to_string(warm_start->lambda.size()) + "), expected (" + std::to_string(n) +
                       ", " + std::to_string(m) + ")");
  }

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  OptionSetter set(*app);
  set.str("sb", "yes", "(banner)");
  set.integer("print_level", settings.print_level, "print_level");
  set.number("tol", settings.tolerance, "tolerance");
  set.number("acceptable_tol", settings.acceptable_tolerance, "acceptable_tolerance");
  set.integer("max_iter", settings.max_iterations, "max_iterations");
  set.number("max_cpu_time", settings.max_cpu_time, "max_cpu_time");
  set.str("hessian_approximation", settings.hessian == HessianMode::Exact ? "exact" : "limited-memory", "hessian");
  set.str("linear_solver", settings.linear_solver, "linear_solver");
  set.str("mu_strategy", settings.mu_strategy == MuStrategy::Monotone ? "monotone" : "adaptive", "mu_strategy");
  set.str("derivative_test", settings.derivative_test, "derivative_test");
  if (settings.warm_start) {
    // Start close to the previous primal-dual point: do not push it into the interior, and start
    // the barrier parameter small (a large mu_init would undo the warm start).
    set.str("warm_start_init_point", "yes", "warm_start");
    const double push = settings.warm_start_bound_push.value_or(1e-9);
    const char* field = settings.warm_start_bound_push ? "warm_start_bound_push" : "warm_start";
    for (const char* option : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                               "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      set.number(option, push, field);
    set.number("mu_init", settings.warm_start_mu_init, "warm_start_mu_init");
  } else if (settings.mu_init) {
    set.number("mu_init", *settings.mu_init, "mu_init");
  }
  if (settings.constant_inequality_jacobian) set.str("jac_d_constant", "yes", "constant_inequality_jacobian");
  if (settings.constant_hessian) set.str("hessian_constant", "yes", "constant_hessian");
  if (settings.mumps_mem_percent) set.integer("mumps_mem_percent", *settings.mumps_mem_percent, "mumps_mem_percent");
  if (settings.slack_bound_push) set.number("slack_bound_push", *settings.slack_bound_push, "slack_bound_push");
  if (settings.slack_bound_frac) set.number("slack_bound_frac", *settings.slack_bound_frac, "slack_bound_frac");
  for (const auto& [name, value] : settings.extra_options) set.any(name, value);

  // Initialize with an empty file name: no ipopt.opt from the working directory sneaks in.
  const Ipopt::ApplicationReturnStatus init = app->Initialize("");
  if (init != Ipopt::Solve_Succeeded)
    throw InputError(std::string("SolverSettings: IPOPT initialization failed (") + ipoptStatusName(init) + ")");

  SolverResults results;
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(problem, results, warm_start, &progress);
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(adapter)));
  results.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (adapter->error()) std::rethrow_exception(adapter->error());

  results.message = ipoptStatusName(status);
  results.status = statusFromIpopt(status);
  if (Ipopt::IsValid(app->Statistics()))
    results.iterations = app->Statistics()->IterationCount();
  else
    results.iterations = std::max(0, adapter->lastIteration());
  // Never call a result solved without a finite final point.
  if (isSolved(results.status)) {
    const bool finite = adapter->finalized() && results.x.allFinite() && std::isfinite(results.objective);
    if (!finite) {
      results.status = SolverStatus::Error;
      results.message += " (but no finite solution was returned)";
    }
  }
  return results;
}

}  // namespace contacto::nlp

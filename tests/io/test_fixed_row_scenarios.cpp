// Sampled and hull on every shipped force scenario: the dual active-set QP path (the default) and
// IPOPT on the direct rows (settings.fixed_rows_by_ipopt, the earlier path) are two methods for the
// same problem: same status, objectives within 1e-6 relative (docs/forces.md "Sampled and hull").
// The standing scenarios with the exact cone (no row active: the QP's check proves the
// unconstrained minimizer optimal), the sways with the pyramid (rows active: the QP solves the
// whole problem) and with the exact cone sampled once per interval (the midpoint cones, convex:
// tangent planes in the QP), the infeasible sway (the QP proves infeasibility).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "io_test_paths.hpp"

namespace contacto::testing {
namespace {

TEST(FixedRowScenarios, QpPathAgreesWithIpoptOnEveryShippedForceScenario) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(examplesDir()))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int compared = 0, with_active_rows = 0, infeasible = 0;
  for (const auto& file : files) {
    const std::string name = file.stem().string();
    const io::Scenario sc = io::loadScenario(file);
    if (sc.motion.source == io::MotionSource::Optimized) continue;  // trajectory optimization
    // IPOPT takes 9-20 s to declare the wide sway infeasible (the QP 10-30 ms): too long here.
    if (name == "hrp2_sway_wide_infeasible") continue;
    const io::ScenarioProblem pb = io::buildScenarioProblem(sc);
    const bool sway = name.find("sway") != std::string::npos;
    struct Variant {
      ConstraintFormulation formulation;
      int samples;  // 0: the scenario's own
      FrictionModel friction;
    };
    std::vector<Variant> variants;
    if (!sway) {
      variants = {{ConstraintFormulation::Sampled, 3, pb.input.settings.friction},
                  {ConstraintFormulation::Hull, 0, pb.input.settings.friction}};
    } else {
      // IPOPT on the sways' exact-cone rows with S = 3 / hull takes 8-15 s (docs/benchmarks.md):
      // the pyramid there; the exact cone with S = 1 (tangent planes at the midpoints, 1.3 s).
      const int own = pb.input.settings.formulation == ConstraintFormulation::Sampled ? 0 : 3;
      variants = {{ConstraintFormulation::Sampled, own, FrictionModel::Pyramid},
                  {ConstraintFormulation::Hull, 0, FrictionModel::Pyramid}};
      if (name.find("infeasible") == std::string::npos)
        variants.push_back({ConstraintFormulation::Sampled, 1, FrictionModel::ExactCone});
    }
    for (const Variant& v : variants) {
      ForceOptimizationInput in = pb.input;
      in.expansion = nullptr;
      in.settings.formulation = v.formulation;
      if (v.samples > 0) in.settings.samples_per_interval = v.samples;
      in.settings.friction = v.friction;
      const ConstraintFormulation formulation = v.formulation;
      ForceOptimizationInput by_ipopt = in;
      by_ipopt.settings.fixed_rows_by_ipopt = true;
      // IPOPT relaxes every bound by bound_relax_factor (1e-8 relative) by default; on the squared
      // cone at an unloaded point (g~ ~ -|u_t|^2) that admits mN of tangential force, which moved
      // the S = 1 sways' objectives by 1.6e-6 / 2.1e-6 relative below the exact optimum (measured).
      // The QP holds its rows to 1e-9: compare it with IPOPT on the unrelaxed rows there.
      if (v.friction == FrictionModel::ExactCone && v.samples == 1)
        by_ipopt.solver.extra_options["bound_relax_factor"] = "0";
      const std::string what = name + " " + toString(formulation) +
                               (formulation == ConstraintFormulation::Sampled
                                    ? " S=" + std::to_string(in.settings.samples_per_interval)
                                    : std::string()) +
                               " " + toString(in.settings.friction);
      SCOPED_TRACE(what);
      const ForceOptimizationResult a = optimizeForces(in), b = optimizeForces(by_ipopt);
      std::cout << std::setprecision(12) << "[ " << what << " ] " << toString(a.solve_path) << ": " << nlp::toString(a.solver.status) << ", "
                << a.fixed_row_qp_changes << " active-set changes, objective " << a.solver.objective << ", solve CPU "
                << 1e3 * a.solve_cpu_time_s << " ms; IPOPT: " << nlp::toString(b.solver.status) << ", "
                << b.solver.iterations << " iterations, objective " << b.solver.objective << ", solve CPU "
                << 1e3 * b.solve_cpu_time_s << " ms\n";
      EXPECT_EQ(a.solve_path, ForceSolvePath::FixedRowQp);  // conclusive on every one of these
      EXPECT_EQ(b.solve_path, ForceSolvePath::Ipopt);
      EXPECT_EQ(a.solver.status, b.solver.status) << a.solver.message << " / " << b.solver.message;
      if (nlp::isSolved(b.solver.status)) {
        EXPECT_NEAR(a.solver.objective, b.solver.objective, 1e-6 * std::abs(b.solver.objective));
      }
      if (a.fixed_row_qp_changes > 0 && nlp::isSolved(a.solver.status)) ++with_active_rows;
      if (a.solver.status == nlp::SolverStatus::Infeasible) ++infeasible;
      ++compared;
    }
  }
  EXPECT_GE(compared, 18);  // 8 scenarios x sampled, hull; the 2 feasible sways x sampled S = 1
  EXPECT_GE(with_active_rows, 6);  // hrp2_sway, jvrc1_sway: sampled S = 3 and S = 1, hull
  EXPECT_GE(infeasible, 2);        // hrp2_sway_infeasible: sampled and hull
}

}  // namespace
}  // namespace contacto::testing

// Sampled and hull on every shipped force scenario: the dual active-set QP path (the default) and
// IPOPT on the direct rows (settings.fixed_rows_by_ipopt, the earlier path) are two methods for the
// same problem: same status, objectives within 1e-6 relative (docs/forces.md "Sampled and hull").
// The standing scenarios with the exact cone (no row active: the QP's check proves the
// unconstrained minimizer optimal), the sways with the pyramid (rows active: the QP solves the
// whole problem), the infeasible sway (the QP proves infeasibility).
#include <algorithm>
#include <cmath>
#include <filesystem>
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
    for (const ConstraintFormulation formulation : {ConstraintFormulation::Sampled, ConstraintFormulation::Hull}) {
      ForceOptimizationInput in = pb.input;
      in.expansion = nullptr;
      in.settings.formulation = formulation;
      // The shipped sampled scenario keeps its own S; the others take the benchmarks' 3.
      if (pb.input.settings.formulation != ConstraintFormulation::Sampled) in.settings.samples_per_interval = 3;
      // IPOPT on the sways' exact-cone rows takes 8-15 s (docs/benchmarks.md): the pyramid there.
      if (sway) in.settings.friction = FrictionModel::Pyramid;
      ForceOptimizationInput by_ipopt = in;
      by_ipopt.settings.fixed_rows_by_ipopt = true;
      const std::string what = name + " " + toString(formulation) + " " + toString(in.settings.friction);
      SCOPED_TRACE(what);
      const ForceOptimizationResult a = optimizeForces(in), b = optimizeForces(by_ipopt);
      std::cout << "[ " << what << " ] " << toString(a.solve_path) << ": " << nlp::toString(a.solver.status) << ", "
                << a.fixed_row_qp_changes << " active-set changes, objective " << a.solver.objective << ", solve CPU "
                << 1e3 * a.solve_cpu_time_s << " ms; IPOPT: " << nlp::toString(b.solver.status) << ", "
                << b.solver.iterations << " iterations, objective " << b.solver.objective << ", solve CPU "
                << 1e3 * b.solve_cpu_time_s << " ms\n";
      EXPECT_EQ(a.solve_path, ForceSolvePath::FixedRowQp);  // conclusive on every one of these
      EXPECT_EQ(b.solve_path, ForceSolvePath::Ipopt);
      EXPECT_EQ(a.solver.status, b.solver.status) << a.solver.message << " / " << b.solver.message;
      if (nlp::isSolved(b.solver.status))
        EXPECT_NEAR(a.solver.objective, b.solver.objective, 1e-6 * std::abs(b.solver.objective));
      if (a.fixed_row_qp_changes > 0 && nlp::isSolved(a.solver.status)) ++with_active_rows;
      if (a.solver.status == nlp::SolverStatus::Infeasible) ++infeasible;
      ++compared;
    }
  }
  EXPECT_GE(compared, 16);  // 8 scenarios x sampled, hull
  EXPECT_GE(with_active_rows, 4);  // hrp2_sway, jvrc1_sway: sampled and hull
  EXPECT_GE(infeasible, 2);        // hrp2_sway_infeasible: sampled and hull
}

}  // namespace
}  // namespace contacto::testing

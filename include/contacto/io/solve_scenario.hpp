#pragma once
/// \file
/// One solve of a scenario, as `contacto solve` runs it and `contacto.solve` (Python) returns it:
/// the motion (given: generated or CSV; or optimized with the forces, motion.optimized), the
/// contact forces, the dense check and the per-instant diagnosis, the certificate when the
/// scenario asks for one, and every output table and report.json's content, in memory. Writing
/// the output folder is a separate step (writeScenarioOutputs), so that a caller can look at the
/// results without files, and write them later (or never).
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/certify/trajectory_certificate.hpp"
#include "contacto/forces/friction_diagnosis.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/figures.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/io/trajectory_run.hpp"

namespace contacto::io {

/// Where a solve is (for a caller's progress messages, e.g. the CLI's stderr lines).
enum class SolveStage {
  MotionBuilt,  ///< a given motion is built (problem set), its forces not yet optimized
  Certifying,   ///< solved, the certificate is about to be computed (scenario certify: true)
};

struct ScenarioSolve;

struct SolveScenarioOptions {
  nlp::ProgressCallback progress;  ///< once per IPOPT iteration (return false to stop)
  std::function<void(SolveStage, const ScenarioSolve&)> stage;
};

/// Wall times of the phases of solveScenario [s] (steady clock). The report's own timings
/// (setup_time_s, solve_time_s, CPU times) are the force / trajectory layer's.
struct SolveTimings {
  double problem_s = 0.0;  ///< the motion built and the problem assembled (given motions)
  double solve_s = 0.0;    ///< the force optimization, or the whole trajectory optimization
  double check_s = 0.0;    ///< dense check + per-instant diagnosis (+ the dense trajectory check)
  double certify_s = 0.0;  ///< the certificate (0 unless certify: true and solved)
  double tables_s = 0.0;   ///< the output tables and report.json's content
  double total_s = 0.0;
};

/// Everything one solve produced. Not copyable nor movable: `run` points into it.
struct ScenarioSolve {
  Scenario scenario;
  ScenarioOverrides overrides;
  /// The force problem: the given motion, or (motion.optimized) the optimized motion in real time.
  std::optional<ScenarioProblem> problem;
  /// motion.optimized only: the trajectory optimization (its problem and result moved to the fields here).
  std::optional<TrajectoryRun> trajectory;
  std::optional<ForceOptimizationResult> result;
  std::optional<FrictionDiagnosis> diagnosis;
  std::optional<certify::ContactCertificate> certificate;
  std::optional<certify::TrajectoryCertificate> trajectory_certificate;
  SolveRun run;  ///< what writeSolveOutputs needs: pointers into this struct, times, the dense check
  OutputTables tables;           ///< trajectory.csv, forces.csv, surface_forces.csv
  std::optional<CsvTable> torques;  ///< torques.csv (motion.optimized): t, one column per independent joint
  std::optional<CsvTable> com;      ///< com.csv (motion.optimized): t, com.x, com.y, com.z
  nlohmann::json report;            ///< report.json's content but its "figures" (and "view")
  SolveTimings timings;

  ScenarioSolve() = default;
  ScenarioSolve(const ScenarioSolve&) = delete;
  ScenarioSolve& operator=(const ScenarioSolve&) = delete;

  bool optimized() const { return trajectory.has_value(); }
  bool solved() const;
  /// The force layer's dense check passed (io::denseCheckPasses at the robot's weight).
  bool denseCheckPassed() const;
};

/// Solves a validated scenario (overrides already applied; kept for report.json's provenance).
/// Bad input is an InputError naming the file and the field (a motion the generator cannot build,
/// contacts the force layer rejects); an unsolved problem is a result (result->solver.status).
std::unique_ptr<ScenarioSolve> solveScenario(Scenario scenario, const ScenarioOverrides& overrides = {},
                                             const SolveScenarioOptions& options = {});

/// What writeScenarioOutputs made besides the data files.
struct ScenarioOutputsWritten {
  FigureResult figures;             ///< plot_forces.py's (cone_ratio.png, contact_forces.png)
  FigureResult trajectory_figures;  ///< plot_trajectory.py's (motion.optimized only)
};

/// Writes the output folder of a solve atomically (docs/scenarios.md, "Outputs"): the files of
/// writeSolveOutputs, and for motion.optimized torques.csv, com.csv and the trajectory figures.
/// `scripts_dir` holds plot_forces.py and plot_trajectory.py; `figures` overrides the scenario's
/// output.figures; `extra` runs last (e.g. view.html, which reads the files written before it).
ScenarioOutputsWritten writeScenarioOutputs(const std::filesystem::path& dir, const ScenarioSolve& solve,
                                            const std::filesystem::path& scripts_dir,
                                            std::optional<bool> figures = std::nullopt, const ExtraOutputs& extra = {});

}  // namespace contacto::io

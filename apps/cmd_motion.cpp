// `contacto motion NAME [--data DIR] [--csv OUT.csv] [--step 0.01]`: generates a shipped motion
// (docs/motion.md), prints its dense check (held-body drift, CoM tracking, joint limits) and
// optionally exports it as CSV. This is how data/motions/*.csv were made.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "install_paths.hpp"
#include "contacto/model/model.hpp"
#include "contacto/motion/motion_csv.hpp"
#include "contacto/motion/shipped_motions.hpp"

namespace contacto::cli {
namespace {

int runMotion(const std::string& name, const std::string& data_dir, const std::optional<std::string>& csv,
              double step) {
  // Checked before the motion is generated; an existing file is never overwritten.
  if (csv) validateNewOutputFile(*csv, "--csv");
  const std::string robot = name.substr(0, name.find('_'));
  const std::string robot_dir = data_dir + "/robots/" + robot;
  const Model model = Model::fromUrdfFile(robot_dir + "/" + robot + ".urdf");
  const MotionSpec spec = shippedMotionSpec(model, name, robot_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const GeneratedMotion g = generateMotion(model, spec);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("motion        %s (%s, %.2f s, root %s)\n", name.c_str(), toString(spec.kind), spec.duration,
              spec.root_link.c_str());
  std::printf("spline        degree %d, %d control points, %zu knot spans\n", g.motion.trajectory.degree(),
              g.motion.trajectory.numControlPoints(), g.motion.trajectory.breakpoints().size() - 1);
  std::printf("keyframes     %zu (every %.3f s), %d IK iterations, worst keyframe error %.2e\n",
              g.keyframe_times.size(), spec.keyframe_step, g.total_ik_iterations, g.max_keyframe_error);
  std::printf("generated in  %.3f s\n", seconds);
  std::printf("dense check   %d samples (%.0f Hz)\n", g.check.samples, spec.check_rate);
  for (const auto& h : g.check.held)
    std::printf("  held %-14s position drift %.2e m, orientation drift %.2e rad%s\n", h.link.c_str(), h.position,
                h.orientation, h.orientation_only ? " (orientation only)" : "");
  std::printf("  CoM tracking error %.2e m, joint limit violation %.2e\n", g.check.max_com_error,
              g.check.max_joint_limit_violation);
  if (csv) {
    const std::string text = formatMotionCsv(model, g.motion, step);
    writeNewFileAtomically(*csv, "--csv", [&](std::ostream& out) { out << text; });
    std::printf("wrote         %s (step %.3f s)\n", csv->c_str(), step);
  }
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "motion", "Generate a shipped test motion (IK keyframes + B-spline), print its dense check, export CSV",
    [](CLI::App& sub) -> std::function<int()> {
      auto name = std::make_shared<std::string>();
      auto data = std::make_shared<std::string>(shippedDataDir().string());
      auto csv = std::make_shared<std::string>();
      auto step = std::make_shared<double>(0.01);
      sub.add_option("name", *name, "Motion: <hrp2|jvrc1>_<lower_com|single_support_lower_com|sway_com>")->required();
      sub.add_option("--data", *data, "Data folder holding robots/<robot>/ (default: the shipped data/)");
      CLI::Option* csv_option = sub.add_option("--csv", *csv, "Write the motion as CSV (t, joints, base pose) to this new file (never overwritten)");
      sub.add_option("--step", *step, "CSV sampling step [s]")->check(CLI::PositiveNumber);
      return [=] {
        return runMotion(*name, *data, csv_option->count() > 0 ? std::optional<std::string>(*csv) : std::nullopt, *step);
      };
    }}};

}  // namespace
}  // namespace contacto::cli

// `contacto certify DIR [--order K] [--max-depth D] [--split N] [--tightness R]`: a rigorous
// proof that the solution of a `contacto solve` output satisfies every constraint for all t
// (docs/certificate.md): interval Taylor models of the exact cone margin, normal force and
// Newton–Euler residual on every interval, bisected where needed; for a motion.optimized run also
// the joint position / velocity / torque limits and the contact drift it enforced. Prints the verdict and the
// figures; writes nothing unless --json NEW_FILE (never overwritten; `--json -` prints the JSON
// instead of the summary). Exit codes: 0 certified, 6 not certified or violated, 2 bad or
// missing files.
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/io/certify_outputs.hpp"
#include "contacto/io/solution_folder.hpp"

namespace contacto::cli {
namespace {

struct CertifyOptions {
  std::string dir;
  int order = 0, max_depth = -1, split = 1;
  double tightness = 0.0;
  std::string json;
};

int runCertify(const CertifyOptions& o) {
  if (!o.json.empty() && o.json != "-") validateNewOutputFile(o.json, "--json");
  const io::SolutionFolder loaded = io::loadSolutionFolder(o.dir);
  if (loaded.intervals.empty()) throw InputError(loaded.solution_file + ": intervals: expected at least one interval");
  io::ScenarioCertify sc = loaded.scenario.certify;
  if (o.order > 0) sc.order = o.order;
  if (o.max_depth >= 0) sc.max_depth = o.max_depth;
  certify::ContactCertificateSettings settings = io::certifySettings(sc);
  settings.certify.initial_split = o.split;
  settings.certify.tightness = o.tightness;
  const certify::ContactCertificate c =
      certify::certifyContactForces(loaded.input, loaded.force_spline, loaded.intervals, settings);
  // motion.optimized: the trajectory problem's own constraints too (joint limits, torques, drift).
  std::optional<certify::TrajectoryCertificate> trajectory;
  if (const auto limits = io::trajectoryLimits(loaded.scenario))
    trajectory = certify::certifyTrajectory(loaded.input, loaded.force_spline, loaded.intervals, *limits, settings.certify);
  const certify::Verdict verdict = trajectory ? io::worseVerdict(c.verdict, trajectory->verdict) : c.verdict;
  const auto json = [&] {
    nlohmann::json j = io::certificateJson(c);
    if (trajectory) io::addTrajectoryCertificate(j, *trajectory);
    return j;
  };
  const int code = verdict == certify::Verdict::Certified ? kExitSolved : kExitCheckFailed;
  if (o.json == "-") {  // the certificate as JSON on stdout, nothing else (for scripts)
    std::printf("%s\n", json().dump(1).c_str());
    return code;
  }
  if (!o.json.empty()) {
    const std::string text = json().dump(2) + "\n";
    writeNewFileAtomically(o.json, "--json", [&](std::ostream& os) { os << text; });  // a new file only
  }
  std::printf("solution      %s (status %s)\n", o.dir.c_str(), loaded.status.c_str());
  std::printf("%s", io::formatCertificate(c).c_str());
  if (trajectory) std::printf("%s", io::formatTrajectoryCertificate(*trajectory).c_str());
  if (verdict == certify::Verdict::Certified) {
    std::printf("certified: every constraint holds for all t on every interval\n");
    return kExitSolved;
  }
  std::printf("%s\n", verdict == certify::Verdict::Violated ? "VIOLATED: an exact sample is below zero"
                                                             : "not certified: some proven bound is below zero (see above)");
  return kExitCheckFailed;
}

const CommandRegistrar registrar{Command{
    "certify", "Prove that a `contacto solve` output satisfies every constraint for all t (interval Taylor models)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<CertifyOptions>();
      sub.add_option("dir", o->dir, "Output directory written by `contacto solve`")->required();
      sub.add_option("--order", o->order, "Taylor order K of the certificate, 3..7 (default: the scenario's certify.order, 5)")
          ->check(CLI::Range(3, 7));
      sub.add_option("--max-depth", o->max_depth, "Bisection depth (default: the scenario's certify.max_depth, 6)")
          ->check(CLI::Range(0, 20));
      sub.add_option("--split", o->split, "Cut every interval into N equal pieces first (tightness study; default 1)")
          ->check(CLI::Range(1, 1000));
      sub.add_option("--tightness", o->tightness,
                     "Also bisect (up to --max-depth) while a proven bound is below R x its smallest sample on the interval, "
                     "0 < R <= 1 (tightness study; default 0: stop once certified)")
          ->check(CLI::Range(0.0, 1.0));
      sub.add_option("--json", o->json, "Also write the certificate (report.json's `certificate`) to this new file; - : print only that JSON");
      return [o] { return runCertify(*o); };
    }}};

}  // namespace
}  // namespace contacto::cli

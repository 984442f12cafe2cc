#pragma once
// `contacto certify DIR` and `certify: true` (docs/certificate.md): the certificate of a solve
// output, loaded back as `contacto check` does (solution.json: the embedded scenario, overrides,
// motion and f~ splines, root pose, intervals), and its report.json / text forms.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/forces/force_optimization.hpp"
#include "contacto/io/scenario.hpp"

namespace contacto::io {

/// A solve output folder read back: enough to recompute its exact functions.
struct LoadedSolution {
  Scenario scenario;
  ForceOptimizationInput input;
  BSpline force_spline;
  std::vector<std::pair<double, double>> intervals;
  std::string status;  ///< report.json status
};

/// Reads DIR/solution.json and DIR/report.json. InputError naming the file and field.
LoadedSolution loadSolution(const std::filesystem::path& dir);

/// The certificate settings a scenario asks for (`certify:`).
certify::ContactCertificateSettings certifySettings(const ScenarioCertify& c);

/// report.json's `certificate`: verdict, settings, proven and sampled figures with where they
/// are attained, per-interval bounds.
nlohmann::json certificateJson(const certify::ContactCertificate& c);

/// A human-readable summary (what `contacto certify` prints).
std::string formatCertificate(const certify::ContactCertificate& c);

}  // namespace contacto::io

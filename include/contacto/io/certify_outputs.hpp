#pragma once
// `contacto certify DIR` and `certify: true` (docs/certificate.md): the certificate's settings
// from a scenario, and its report.json / text forms. A solve output is read back by
// loadSolutionFolder (solution_folder.hpp), as `contacto check` reads it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/io/scenario.hpp"

namespace contacto::io {

/// The certificate settings a scenario asks for (`certify:`).
certify::ContactCertificateSettings certifySettings(const ScenarioCertify& c);

/// report.json's `certificate`: verdict, settings, proven and sampled figures with where they
/// are attained, per-interval bounds.
nlohmann::json certificateJson(const certify::ContactCertificate& c);

/// A human-readable summary (what `contacto certify` prints).
std::string formatCertificate(const certify::ContactCertificate& c);

}  // namespace contacto::io

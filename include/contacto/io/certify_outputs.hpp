#pragma once
// `contacto certify DIR` and `certify: true` (docs/certificate.md): the certificate's settings
// from a scenario, and its report.json / text forms. A solve output is read back by
// loadSolutionFolder (solution_folder.hpp), as `contacto check` reads it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "contacto/certify/contact_certificate.hpp"
#include "contacto/certify/trajectory_certificate.hpp"
#include "contacto/io/scenario.hpp"

namespace contacto::io {

/// The certificate settings a scenario asks for (`certify:`).
certify::ContactCertificateSettings certifySettings(const ScenarioCertify& c);

/// report.json's `certificate`: verdict, settings, proven and sampled figures with where they
/// are attained, per-interval bounds.
nlohmann::json certificateJson(const certify::ContactCertificate& c);

/// A human-readable summary (what `contacto certify` prints).
std::string formatCertificate(const certify::ContactCertificate& c);

/// The trajectory families a motion.optimized scenario enforced (its limits and contact drift);
/// nullopt for a given motion.
std::optional<certify::TrajectoryLimits> trajectoryLimits(const Scenario& scenario);

/// The worse of two verdicts (violated > not certified > certified).
certify::Verdict worseVerdict(certify::Verdict a, certify::Verdict b);

/// report.json `certificate.trajectory`: verdict, time, per family {family, unit, verdict,
/// min_margin_bound {value, interval, constraint}, sampled_min_margin {value, t, constraint},
/// depth_used, pieces, uncertified_intervals, per_interval [{interval, certified, depth, pieces,
/// margin_bound, sampled_margin}]}.
nlohmann::json trajectoryCertificateJson(const certify::TrajectoryCertificate& c);

/// Adds `trajectory` to a contact certificate's JSON; its `verdict` / `certified` become the
/// verdict of both (`contact_verdict` keeps the contact part's).
void addTrajectoryCertificate(nlohmann::json& certificate, const certify::TrajectoryCertificate& c);

/// The per-family table `contacto certify` prints for a trajectory run.
std::string formatTrajectoryCertificate(const certify::TrajectoryCertificate& c);

}  // namespace contacto::io

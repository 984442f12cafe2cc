#include "contacto/io/certify_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "contacto/core/error.hpp"

namespace contacto::io {

namespace {

/// JSON has no infinity: null stands for a non-finite figure.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

certify::ContactCertificateSettings certifySettings(const ScenarioCertify& c) {
  certify::ContactCertificateSettings s;
  s.certify.order = c.order;
  s.certify.max_depth = c.max_depth;
  s.fed_relative = c.fed_relative;
  return s;
}

nlohmann::json certificateJson(const certify::ContactCertificate& c) {
  const auto& f = c.functions;
  nlohmann::json j;
  j["verdict"] = certify::toString(c.verdict);
  j["certified"] = c.verdict == certify::Verdict::Certified;
  j["order"] = f.order;
  j["max_depth"] = f.max_depth;
  j["tightness_target"] = f.tightness_target;
  j["depth_used"] = f.depth_used;
  j["intervals"] = f.intervals.size();
  j["pieces"] = f.pieces;
  j["expansions"] = f.expansions;
  j["samples"] = f.samples;
  j["time_s"] = f.time_s;
  auto where = [&](int i) {
    if (i < 0) return nlohmann::json(nullptr);
    return nlohmann::json({f.intervals[static_cast<std::size_t>(i)].t_a, f.intervals[static_cast<std::size_t>(i)].t_b});
  };
  j["min_cone_margin_bound"] = {{"value", number(c.min_cone_margin_bound)},
                                {"interval", where(c.cone_interval)},
                                {"point", c.cone_point}};
  j["min_normal_force_bound"] = {{"value", number(c.min_normal_force_bound)},
                                 {"interval", where(c.normal_interval)},
                                 {"point", c.normal_point}};
  j["max_fed_residual_bound"] = number(c.max_fed_residual_bound);
  j["fed_residual_limit"] = c.fed_residual_limit;
  j["weight_n"] = c.weight;
  j["sampled_min_cone_margin"] = number(c.sampled_min_cone_margin);
  j["t_sampled_min_cone_margin"] = c.t_sampled_min_cone_margin;
  j["sampled_min_normal_force"] = number(c.sampled_min_normal_force);
  j["tightness"] = number(c.sampled_min_cone_margin != 0.0 ? c.min_cone_margin_bound / c.sampled_min_cone_margin
                                                           : std::nan(""));
  nlohmann::json uncertified = nlohmann::json::array();
  for (int i : c.uncertified_intervals) uncertified.push_back(where(i));
  j["uncertified_intervals"] = uncertified;
  nlohmann::json per = nlohmann::json::array();
  for (const auto& ib : f.intervals) {
    double cone = INFINITY, normal = INFINITY, s_cone = INFINITY, s_normal = INFINITY, fed = 0.0;
    for (std::size_t k = 0; k < c.kinds.size(); ++k) {
      switch (c.kinds[k]) {
        case certify::ContactConstraintKind::ConeMargin:
          cone = std::min(cone, ib.lower[k]);
          s_cone = std::min(s_cone, ib.sampled[k]);
          break;
        case certify::ContactConstraintKind::NormalForce:
          normal = std::min(normal, ib.lower[k]);
          s_normal = std::min(s_normal, ib.sampled[k]);
          break;
        case certify::ContactConstraintKind::NewtonEuler:
          fed = c.fed_residual_limit - ib.lower[k];
          break;
      }
    }
    per.push_back({{"interval", {ib.t_a, ib.t_b}},
                   {"certified", ib.certified},
                   {"depth", ib.depth},
                   {"pieces", ib.pieces},
                   {"cone_margin_bound", number(cone)},
                   {"normal_force_bound", number(normal)},
                   {"fed_residual_bound", number(fed)},
                   {"sampled_cone_margin", number(s_cone)},
                   {"sampled_normal_force", number(s_normal)}});
  }
  j["per_interval"] = per;
  return j;
}

std::string formatCertificate(const certify::ContactCertificate& c) {
  const auto& f = c.functions;
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line, "certificate   %s: %zu intervals, K = %d (remainder from order %d), bisection depth %d used of %d, %d pieces, %.1f ms\n",
                certify::toString(c.verdict), f.intervals.size(), f.order, f.order + 1, f.depth_used, f.max_depth, f.pieces,
                1e3 * f.time_s);
  s += line;
  auto iv = [&](int i) {
    char b[96];
    if (i < 0) return std::string("-");
    std::snprintf(b, sizeof b, "[%.4f, %.4f] s", f.intervals[static_cast<std::size_t>(i)].t_a,
                  f.intervals[static_cast<std::size_t>(i)].t_b);
    return std::string(b);
  };
  std::snprintf(line, sizeof line, "  proven      min cone margin mu f_n - |f_t| >= %.6g N (%s, %s); min f_n >= %.6g N (%s, %s)\n",
                c.min_cone_margin_bound, c.cone_point.c_str(), iv(c.cone_interval).c_str(), c.min_normal_force_bound,
                c.normal_point.c_str(), iv(c.normal_interval).c_str());
  s += line;
  std::snprintf(line, sizeof line, "  proven      Newton-Euler residual <= %.3g (limit %.3g = %.0e of the weight %.1f N)\n",
                c.max_fed_residual_bound, c.fed_residual_limit, c.fed_residual_limit / c.weight, c.weight);
  s += line;
  std::snprintf(line, sizeof line, "  sampled     min cone margin %.6g N (t = %.4f s), min f_n %.6g N (%d exact samples); proven / sampled = %.3f\n",
                c.sampled_min_cone_margin, c.t_sampled_min_cone_margin, c.sampled_min_normal_force, f.samples,
                c.sampled_min_cone_margin != 0.0 ? c.min_cone_margin_bound / c.sampled_min_cone_margin : NAN);
  s += line;
  for (int i : c.uncertified_intervals) {
    const auto& ib = f.intervals[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < c.kinds.size(); ++k)
      if (!(ib.lower[k] >= 0.0)) {
        std::snprintf(line, sizeof line, "  %s %s: %s proven >= %.6g, sampled min %.6g (t = %.4f s), after %d bisections\n",
                      ib.sampled[k] < 0.0 ? "VIOLATED     " : "not certified", iv(i).c_str(), c.constraint_names[k].c_str(),
                      ib.lower[k], ib.sampled[k], ib.t_sampled[k], ib.depth);
        s += line;
      }
  }
  return s;
}

std::optional<certify::TrajectoryLimits> trajectoryLimits(const Scenario& scenario) {
  if (scenario.motion.source != MotionSource::Optimized) return std::nullopt;
  const OptimizedMotionParams& p = scenario.motion.optimized;
  certify::TrajectoryLimits l;
  l.positions = p.position_limits;
  l.velocities = p.velocity_limits;
  l.torques = p.torque_limits;
  l.velocity_scale = p.velocity_scale;
  l.torque_scale = p.torque_scale;
  l.drift_tolerance = p.contact_drift;
  return l;
}

certify::Verdict worseVerdict(certify::Verdict a, certify::Verdict b) {
  auto rank = [](certify::Verdict v) {
    return v == certify::Verdict::Violated ? 2 : (v == certify::Verdict::NotCertified ? 1 : 0);
  };
  return rank(a) >= rank(b) ? a : b;
}

nlohmann::json trajectoryCertificateJson(const certify::TrajectoryCertificate& c) {
  nlohmann::json j;
  j["verdict"] = certify::toString(c.verdict);
  j["certified"] = c.verdict == certify::Verdict::Certified;
  j["time_s"] = c.time_s;
  nlohmann::json families = nlohmann::json::array();
  for (const certify::FamilyCertificate& f : c.families) {
    const auto& fc = f.functions;
    auto where = [&](int i) {
      if (i < 0) return nlohmann::json(nullptr);
      return nlohmann::json({fc.intervals[static_cast<std::size_t>(i)].t_a, fc.intervals[static_cast<std::size_t>(i)].t_b});
    };
    nlohmann::json fj;
    fj["family"] = certify::toString(f.family);
    fj["unit"] = certify::marginUnit(f.family);
    fj["verdict"] = certify::toString(f.verdict);
    fj["constraints"] = f.constraint_names.size();
    fj["order"] = fc.order;
    fj["max_depth"] = fc.max_depth;
    fj["depth_used"] = fc.depth_used;
    fj["pieces"] = fc.pieces;
    fj["expansions"] = fc.expansions;
    fj["samples"] = fc.samples;
    fj["time_s"] = fc.time_s;
    fj["min_margin_bound"] = {{"value", number(f.min_margin_bound)},
                              {"interval", where(f.worst_interval)},
                              {"constraint", f.worst_constraint}};
    fj["sampled_min_margin"] = {{"value", number(f.sampled_min_margin)},
                                {"t", f.t_sampled_min_margin},
                                {"constraint", f.sampled_constraint}};
    nlohmann::json uncertified = nlohmann::json::array();
    for (int i : f.uncertified_intervals) uncertified.push_back(where(i));
    fj["uncertified_intervals"] = uncertified;
    if (f.family == certify::TrajectoryFamily::ContactDrift) fj["proven_max_drift_m"] = number(f.proven_max_drift);
    nlohmann::json per = nlohmann::json::array();
    for (const auto& ib : fc.intervals) {
      double bound = INFINITY, sampled = INFINITY;
      for (std::size_t k = 0; k < ib.lower.size(); ++k) {
        bound = std::min(bound, std::isnan(ib.lower[k]) ? -INFINITY : ib.lower[k]);
        sampled = std::min(sampled, ib.sampled[k]);
      }
      per.push_back({{"interval", {ib.t_a, ib.t_b}},
                     {"certified", ib.certified},
                     {"depth", ib.depth},
                     {"pieces", ib.pieces},
                     {"margin_bound", number(bound)},
                     {"sampled_margin", number(sampled)}});
    }
    fj["per_interval"] = per;
    families.push_back(fj);
  }
  j["families"] = families;
  return j;
}

void addTrajectoryCertificate(nlohmann::json& certificate, const certify::TrajectoryCertificate& c) {
  const std::string contact = certificate.at("verdict").get<std::string>();
  const certify::Verdict contact_verdict = contact == "certified"       ? certify::Verdict::Certified
                                           : contact == "not certified" ? certify::Verdict::NotCertified
                                                                        : certify::Verdict::Violated;
  const certify::Verdict both = worseVerdict(contact_verdict, c.verdict);
  certificate["contact_verdict"] = contact;
  certificate["verdict"] = certify::toString(both);
  certificate["certified"] = both == certify::Verdict::Certified;
  certificate["trajectory"] = trajectoryCertificateJson(c);
}

std::string formatTrajectoryCertificate(const certify::TrajectoryCertificate& c) {
  std::string s;
  char line[640];
  std::snprintf(line, sizeof line, "trajectory    %s: %zu families, %.1f ms\n", certify::toString(c.verdict), c.families.size(),
                1e3 * c.time_s);
  s += line;
  std::snprintf(line, sizeof line, "  %-15s %-13s %-10s %13s  %-34s %13s %6s %7s\n", "family", "verdict", "unit",
                "proven min", "where", "sampled min", "depth", "pieces");
  s += line;
  for (const certify::FamilyCertificate& f : c.families) {
    const auto& fc = f.functions;
    char where[160] = "-";
    if (f.worst_interval >= 0)
      std::snprintf(where, sizeof where, "%s [%.4f, %.4f] s", f.worst_constraint.c_str(),
                    fc.intervals[static_cast<std::size_t>(f.worst_interval)].t_a,
                    fc.intervals[static_cast<std::size_t>(f.worst_interval)].t_b);
    std::snprintf(line, sizeof line, "  %-15s %-13s %-10s %13.6g  %-34s %13.6g %6d %7d\n", certify::toString(f.family),
                  certify::toString(f.verdict), certify::marginUnit(f.family), f.min_margin_bound, where,
                  f.sampled_min_margin, fc.depth_used, fc.pieces);
    s += line;
    if (f.family == certify::TrajectoryFamily::ContactDrift) {
      std::snprintf(line, sizeof line, "    proven: every held point within %.9g m of where it starts (the bound eps is the margin's zero)\n",
                    f.proven_max_drift);
      s += line;
    }
    for (int i : f.uncertified_intervals) {
      const auto& ib = fc.intervals[static_cast<std::size_t>(i)];
      for (std::size_t k = 0; k < ib.lower.size(); ++k)
        if (!(ib.lower[k] >= 0.0)) {
          std::snprintf(line, sizeof line, "    %s [%.4f, %.4f] s: %s proven >= %.6g, sampled min %.6g (t = %.4f s), after %d bisections\n",
                        ib.sampled[k] < 0.0 ? "VIOLATED     " : "not certified", ib.t_a, ib.t_b, f.constraint_names[k].c_str(),
                        ib.lower[k], ib.sampled[k], ib.t_sampled[k], ib.depth);
          s += line;
        }
    }
  }
  return s;
}

}  // namespace contacto::io

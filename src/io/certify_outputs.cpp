#include "contacto/io/certify_outputs.hpp"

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

}  // namespace contacto::io

#include "contacto/viewer/view_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/viewer/support_polygon.hpp"

namespace contacto::viewer {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// forces.csv's points from its columns "<contact>.<i>.px" (the order every other column follows).
std::vector<std::pair<std::string, int>> pointsFromColumns(const io::CsvTable& forces, const std::string& file) {
  std::vector<std::pair<std::string, int>> points;
  for (const std::string& c : forces.columns) {
    if (c.size() < 4 || c.compare(c.size() - 3, 3, ".px") != 0) continue;
    const std::string stem = c.substr(0, c.size() - 3);
    const auto dot = stem.rfind('.');
    if (dot == std::string::npos) throw InputError(file + ": column '" + c + "': expected <contact>.<index>.px");
    try {
      points.emplace_back(stem.substr(0, dot), std::stoi(stem.substr(dot + 1)));
    } catch (const std::exception&) {
      throw InputError(file + ": column '" + c + "': expected <contact>.<index>.px");
    }
  }
  if (points.empty()) throw InputError(file + ": no contact point columns (<contact>.<index>.px)");
  if (forces.columns != io::forceColumns(points))
    throw InputError(file + ": columns: expected t then, per point, px, py, pz, fx, fy, fz, nx, ny, nz");
  return points;
}

std::vector<std::size_t> frameRows(const Eigen::VectorXd& t, double frame_rate) {
  std::vector<std::size_t> rows;
  const auto n = static_cast<std::size_t>(t.size());
  const double step = 1.0 / frame_rate;
  for (std::size_t r = 0; r < n; ++r)
    if (rows.empty() || t[static_cast<Eigen::Index>(r)] - t[static_cast<Eigen::Index>(rows.back())] >= step * (1.0 - 1e-9) ||
        r + 1 == n)
      rows.push_back(r);
  return rows;
}

}  // namespace

ViewData loadViewData(const fs::path& dir, const ViewOptions& options) {
  if (!(options.frame_rate > 0.0) || !std::isfinite(options.frame_rate))
    throw InputError("--frame-rate: expected a number > 0, got " + std::to_string(options.frame_rate));
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a directory (expected a `contacto solve` output)");
  const fs::path report_path = dir / "report.json", solution_path = dir / "solution.json";
  const fs::path trajectory_path = dir / "trajectory.csv", forces_path = dir / "forces.csv";
  const std::string rp = report_path.string(), sp = solution_path.string();
  const std::string tp = trajectory_path.string(), fp = forces_path.string();
  const nlohmann::json report = io::readJson(report_path);
  const nlohmann::json solution = io::readJson(solution_path);
  if (io::requireField(solution, "format", sp) != "contacto-solution-1")
    throw InputError(sp + ": format: expected contacto-solution-1");

  io::Scenario scenario;
  try {
    scenario = io::parseScenario(io::requireField(solution, "scenario_yaml", sp).get<std::string>(),
                                 io::requireField(solution, "scenario_file", sp).get<std::string>(),
                                 io::requireField(solution, "scenario_dir", sp).get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(sp + ": " + e.what());
  }
  const Model model = Model::fromUrdfFile(scenario.robot.urdf.string());

  ViewData v;
  try {
    v.scenario_name = report.value("scenario_name", scenario.name);
    v.description = scenario.description;
    v.robot_name = model.name();
    v.status = io::requireField(report, "status", rp).get<std::string>();
    v.formulation = report.value("method", std::string());
    v.dense_check = report.value("dense_check", nlohmann::json::object());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(rp + ": " + e.what());
  }
  v.mass_kg = model.totalMass();
  for (const LinkInfo& l : model.links()) v.link_names.push_back(l.name);

  // Contact points (forces.csv's order) and their mu (report.json).
  const io::CsvTable trajectory = io::readCsv(trajectory_path);
  const io::CsvTable forces = io::readCsv(forces_path);
  if (trajectory.columns != io::trajectoryColumns(model))
    throw InputError(tp + ": the columns do not match the joints of " + scenario.robot.urdf.string());
  const auto points = pointsFromColumns(forces, fp);
  std::map<std::string, double> mu;
  std::map<std::string, const nlohmann::json*> report_contacts;
  for (const auto& c : io::requireField(report, "contacts", rp)) {
    if (!c.is_object() || !c.contains("name") || !c.contains("mu") || !c.at("mu").is_number())
      throw InputError(rp + ": contacts: expected objects with a name and a mu");
    mu[c.at("name").get<std::string>()] = c.at("mu").get<double>();
    report_contacts[c.at("name").get<std::string>()] = &c;
  }
  for (const auto& [name, i] : points) {
    if (!mu.count(name)) throw InputError(rp + ": contacts: no entry for contact '" + name + "' of forces.csv");
    if (!(mu[name] > 0.0)) throw InputError(rp + ": contacts." + name + ".mu: expected a number > 0");
    v.points.push_back({name, i, mu[name]});
  }
  const auto P = static_cast<Eigen::Index>(points.size());

  // Sole outlines: every surface of the contacts file (the lifted foot too), scaled like the run's.
  for (const ContactSurface& s : loadContactSurfaces(scenario.contacts.file.string(), 1.0)) {
    const ContactSurface scaled = scaledAboutCentroid(s, scenario.contacts.scale);
    if (!model.hasLink(s.link)) throw InputError(scenario.contacts.file.string() + ": " + s.name + ".link: unknown link '" + s.link + "'");
    v.soles.push_back({s.name, model.linkIndex(s.link), scaled.points, s.inwardNormal(), report_contacts.count(s.name) != 0});
  }

  std::vector<SoleOutline> outlines;
  for (const SoleView& s : v.soles) outlines.push_back({s.link, s.corners_in_link, s.inward_normal_in_link});
  v.geometry = buildRobotGeometryFromFile(model, scenario.robot.urdf.string(), outlines);

  // Rows: the two CSV files must describe the same times.
  const Eigen::Index rows = trajectory.values.rows();
  if (rows < 1) throw InputError(tp + ": no rows");
  if (forces.values.rows() != rows)
    throw InputError(fp + ": " + std::to_string(forces.values.rows()) + " rows, but trajectory.csv has " + std::to_string(rows));
  const Eigen::VectorXd t = trajectory.values.col(0);
  for (Eigen::Index r = 0; r < rows; ++r) {
    if (std::abs(forces.values(r, 0) - t[r]) > 1e-12 * std::max(1.0, std::abs(t[r])))
      throw InputError(fp + ": row " + std::to_string(r + 2) + ": t = " + std::to_string(forces.values(r, 0)) +
                       " but trajectory.csv has " + std::to_string(t[r]));
    if (r > 0 && !(t[r] > t[r - 1])) throw InputError(tp + ": row " + std::to_string(r + 2) + ": t must increase");
  }
  v.duration_s = t[rows - 1] - t[0];

  // Cone ratio at every row (the plot) and at the frames.
  auto ratioAt = [&](Eigen::Index r, Eigen::Index k, double* margin) {
    const auto o = 1 + 9 * k;
    const Eigen::Vector3d f = forces.values.row(r).segment<3>(o + 3).transpose();
    const Eigen::Vector3d n = forces.values.row(r).segment<3>(o + 6).transpose();
    const double fn = f.dot(n), ft = (f - fn * n).norm(), m = v.points[static_cast<std::size_t>(k)].mu;
    if (margin) *margin = m * fn - ft;
    return fn > 0.0 ? ft / (m * fn) : kInf;
  };
  v.plot_times.assign(t.data(), t.data() + rows);
  v.plot_ratio.resize(rows, P);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index k = 0; k < P; ++k) v.plot_ratio(r, k) = ratioAt(r, k, nullptr);

  const std::vector<std::size_t> frame_rows = frameRows(t, options.frame_rate);
  const auto F = static_cast<Eigen::Index>(frame_rows.size());
  const auto A = static_cast<Eigen::Index>(v.geometry.anchors.size());
  const auto V = static_cast<Eigen::Index>(v.geometry.visual_links.size());
  Eigen::Index C = 0;
  for (const SoleView& s : v.soles) C += s.corners_in_link.cols();
  v.anchors.resize(F, 3 * A);
  v.visual_poses.resize(F, 7 * V);
  v.com.resize(F, 3);
  v.sole_corners.resize(F, 3 * C);
  v.positions.resize(F, 3 * P);
  v.forces.resize(F, 3 * P);
  v.normals.resize(F, 3 * P);
  v.cone_ratio.resize(F, P);
  v.cone_margin.resize(F, P);

  std::vector<Eigen::Index> joint_columns;
  for (const std::string& name : model.jointNames()) joint_columns.push_back(trajectory.require(name, tp));
  Data<double> data(model);
  Eigen::VectorXd q(model.nq());
  for (Eigen::Index f = 0; f < F; ++f) {
    const auto r = static_cast<Eigen::Index>(frame_rows[static_cast<std::size_t>(f)]);
    v.frame_times.push_back(t[r]);
    const auto row = trajectory.values.row(r);
    Eigen::Quaterniond qb(row(4), row(5), row(6), row(7));
    if (std::abs(qb.norm() - 1.0) > 1e-6)
      throw InputError(tp + ": row " + std::to_string(r + 2) + ": base quaternion of norm " + std::to_string(qb.norm()) +
                       ", expected 1");
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = qb.normalized().toRotationMatrix();
    base.translation() = row.segment<3>(1).transpose();
    for (int i = 0; i < model.nq(); ++i) q[i] = row(joint_columns[static_cast<std::size_t>(i)]);
    const FixedRoot root(model, model.urdfRootLinkIndex(), base);
    forwardKinematics(model, root, data, q);

    std::vector<Pose<double>> link_pose(model.nlinks());
    for (std::size_t l = 0; l < model.nlinks(); ++l) link_pose[l] = framePose(model, data, l);
    for (Eigen::Index a = 0; a < A; ++a) {
      const AnchorPoint& ap = v.geometry.anchors[static_cast<std::size_t>(a)];
      const Pose<double>& T = link_pose[ap.link];
      v.anchors.row(f).segment<3>(3 * a) = (T.translation + T.rotation * ap.in_link).transpose();
    }
    for (Eigen::Index i = 0; i < V; ++i) {
      const Pose<double>& T = link_pose[v.geometry.visual_links[static_cast<std::size_t>(i)]];
      const Eigen::Quaterniond qr(T.rotation);
      v.visual_poses.row(f).segment<3>(7 * i) = T.translation.transpose();
      v.visual_poses.row(f).segment<4>(7 * i + 3) << qr.w(), qr.x(), qr.y(), qr.z();
    }
    v.com.row(f) = centerOfMass(model, data).transpose();
    Eigen::Index c = 0;
    for (const SoleView& s : v.soles)
      for (Eigen::Index k = 0; k < s.corners_in_link.cols(); ++k, ++c) {
        const Pose<double>& T = link_pose[s.link];
        v.sole_corners.row(f).segment<3>(3 * c) = (T.translation + T.rotation * s.corners_in_link.col(k)).transpose();
      }
    std::vector<Eigen::Vector3d> contact_positions;
    for (Eigen::Index k = 0; k < P; ++k) {
      const auto o = 1 + 9 * k;
      v.positions.row(f).segment<3>(3 * k) = forces.values.row(r).segment<3>(o);
      v.forces.row(f).segment<3>(3 * k) = forces.values.row(r).segment<3>(o + 3);
      v.normals.row(f).segment<3>(3 * k) = forces.values.row(r).segment<3>(o + 6);
      double margin = 0.0;
      v.cone_ratio(f, k) = ratioAt(r, k, &margin);
      v.cone_margin(f, k) = margin;
      contact_positions.push_back(forces.values.row(r).segment<3>(o).transpose());
    }
    if (f == 0) {
      v.ground_z = kInf;
      for (const auto& p : contact_positions) v.ground_z = std::min(v.ground_z, p.z());
    }
    v.support_hull.push_back(convexHullXY(contact_positions));
    v.com_support_distance.push_back(signedDistanceToHullXY(contact_positions, v.support_hull.back(), v.com.row(f).transpose()));
  }
  return v;
}

namespace {

/// Rounded to `step` so that the page carries no digits a screen cannot show; non-finite -> null.
nlohmann::json rounded(double x, double step) {
  if (!std::isfinite(x)) return nullptr;
  // Divided by an integer power of ten: the nearest double to the decimal, printed short.
  const double inv = std::round(1.0 / step);
  const double r = std::round(x * inv) / inv;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

nlohmann::json matrixRows(const Eigen::MatrixXd& m, double step) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(rounded(m(r, c), step));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json roundedList(const std::vector<double>& values, double step) {
  nlohmann::json list = nlohmann::json::array();
  for (double x : values) list.push_back(rounded(x, step));
  return list;
}

nlohmann::json vec3(const Eigen::Vector3d& p, double step) {
  return {rounded(p.x(), step), rounded(p.y(), step), rounded(p.z(), step)};
}

const char* shapeName(ShapeKind k) {
  switch (k) {
    case ShapeKind::Box: return "box";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Sphere: return "sphere";
  }
  return "?";
}

}  // namespace

nlohmann::json viewJson(const ViewData& v) {
  constexpr double kLength = 1e-5, kForce = 1e-3, kRatio = 1e-4, kUnit = 1e-6, kTime = 1e-6;
  nlohmann::json j;
  j["format"] = "contacto-view-1";
  j["scenario"] = v.scenario_name;
  j["description"] = v.description;
  j["robot"] = v.robot_name;
  j["status"] = v.status;
  j["formulation"] = v.formulation;
  j["mass_kg"] = v.mass_kg;
  j["duration_s"] = v.duration_s;
  j["dense_check"] = v.dense_check;
  j["ground_z"] = rounded(v.ground_z, kLength);

  nlohmann::json solids = nlohmann::json::array();
  for (const Solid& c : v.geometry.solids)
    solids.push_back({{"anchors", c.anchors}, {"r", rounded(c.radius, kLength)}, {"link", v.link_names[c.owner_link]}});
  j["solids"] = solids;
  nlohmann::json visuals = nlohmann::json::array();
  for (const VisualShape& s : v.geometry.visuals) {
    const auto it = std::find(v.geometry.visual_links.begin(), v.geometry.visual_links.end(), s.link);
    const Eigen::Quaterniond q(s.origin.linear());
    nlohmann::json o = {{"link", v.link_names[s.link]},
                        {"pose_index", it - v.geometry.visual_links.begin()},
                        {"shape", shapeName(s.kind)},
                        {"size", vec3(s.size, kLength)},
                        {"xyz", vec3(s.origin.translation(), kLength)},
                        {"quat", {rounded(q.w(), kUnit), rounded(q.x(), kUnit), rounded(q.y(), kUnit), rounded(q.z(), kUnit)}}};
    if (s.rgba) o["rgba"] = {(*s.rgba)[0], (*s.rgba)[1], (*s.rgba)[2], (*s.rgba)[3]};
    visuals.push_back(o);
  }
  j["visuals"] = visuals;
  j["mesh_links"] = v.geometry.mesh_links;
  nlohmann::json soles = nlohmann::json::array();
  for (const SoleView& s : v.soles)
    soles.push_back({{"name", s.name}, {"link", v.link_names[s.link]}, {"corners", s.corners_in_link.cols()}, {"in_contact", s.in_contact}});
  j["soles"] = soles;
  nlohmann::json points = nlohmann::json::array();
  for (const ContactPointView& p : v.points) points.push_back({{"contact", p.contact}, {"index", p.index}, {"mu", p.mu}});
  j["points"] = points;

  nlohmann::json frames;
  frames["t"] = roundedList(v.frame_times, kTime);
  frames["anchors"] = matrixRows(v.anchors, kLength);
  frames["visual_poses"] = matrixRows(v.visual_poses, kUnit);
  frames["com"] = matrixRows(v.com, kLength);
  frames["sole_corners"] = matrixRows(v.sole_corners, kLength);
  frames["positions"] = matrixRows(v.positions, kLength);
  frames["forces"] = matrixRows(v.forces, kForce);
  frames["normals"] = matrixRows(v.normals, kUnit);
  frames["cone_ratio"] = matrixRows(v.cone_ratio, kRatio);
  frames["cone_margin"] = matrixRows(v.cone_margin, kForce);
  frames["support_hull"] = v.support_hull;
  frames["com_support_distance"] = roundedList(v.com_support_distance, kLength);
  j["frames"] = frames;

  nlohmann::json plot;
  plot["t"] = roundedList(v.plot_times, kTime);
  plot["ratio"] = matrixRows(v.plot_ratio, kRatio);
  j["plot"] = plot;
  return j;
}

}  // namespace contacto::viewer

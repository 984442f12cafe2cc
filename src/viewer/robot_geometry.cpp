#include "contacto/viewer/robot_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/SVD>

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "contacto/core/error.hpp"
#include "contacto/viewer/support_polygon.hpp"

namespace contacto::viewer {

namespace {

constexpr double kMinLength = 1e-3;  // m: shorter joint offsets draw no capsule
constexpr double kMinComOffset = 1e-2;

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

double clampRadius(double r) { return std::clamp(r, kMinRadius, kMaxRadius); }

void requireSize(double v, const std::string& source, const std::string& link, const char* what) {
  if (!std::isfinite(v) || v < 0.0)
    throw InputError(source + ": link '" + link + "': visual " + what + ": expected a finite number >= 0");
}

}  // namespace

double solidRadius(double mass, const std::vector<Eigen::Vector3d>& points) {
  if (!(mass > 0.0) || points.empty()) return 0.0;
  // The anchors in their best-fit plane: area and perimeter of their 2D convex hull.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3Xd centred(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = points[i] - centroid;
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(centred, Eigen::ComputeThinU);
  std::vector<Eigen::Vector3d> planar;
  for (Eigen::Index i = 0; i < centred.cols(); ++i)
    planar.emplace_back(svd.matrixU().col(0).dot(centred.col(i)), svd.matrixU().col(1).dot(centred.col(i)), 0.0);
  const std::vector<int> hull = convexHullXY(planar);
  double area = 0.0, perimeter = 0.0;
  for (std::size_t i = 0; i < hull.size() && hull.size() >= 2; ++i) {
    const Eigen::Vector3d& a = planar[hull[i]];
    const Eigen::Vector3d& b = planar[hull[(i + 1) % hull.size()]];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
    perimeter += (b - a).norm();
  }
  // Steiner: the volume within r of a flat convex set, increasing in r; bisection.
  const double volume = mass / kDensity;
  auto steiner = [&](double r) { return 2.0 * r * area + 0.5 * std::numbers::pi * r * r * perimeter + 4.0 / 3.0 * std::numbers::pi * r * r * r; };
  double lo = 0.0, hi = 1.0;
  while (steiner(hi) < volume) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (steiner(mid) < volume ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

RobotGeometry buildRobotGeometry(const Model& model, const std::string& urdf_xml, const std::string& source,
                                 const std::vector<SoleOutline>& soles) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) throw InputError(source + ": invalid URDF (the viewer could not parse it)");

  RobotGeometry g;
  std::map<std::pair<std::size_t, std::array<double, 3>>, std::size_t> anchor_index;
  auto anchor = [&](std::size_t link, const Eigen::Vector3d& p) {
    const auto key = std::make_pair(link, std::array<double, 3>{p.x(), p.y(), p.z()});
    if (auto it = anchor_index.find(key); it != anchor_index.end()) return it->second;
    anchor_index[key] = g.anchors.size();
    g.anchors.push_back({link, p});
    return g.anchors.size() - 1;
  };

  // Primitive visuals per link; links with only meshes are remembered.
  std::vector<bool> drawn(model.nlinks(), false);
  for (std::size_t l = 0; l < model.nlinks(); ++l) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(model.linkName(l));
    if (!link) continue;
    bool has_mesh = false;
    for (const urdf::VisualSharedPtr& v : link->visual_array) {
      if (!v || !v->geometry) continue;
      VisualShape s;
      s.link = l;
      s.origin = toIsometry(v->origin);
      const std::string& name = model.linkName(l);
      switch (v->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& d = static_cast<const urdf::Box&>(*v->geometry).dim;
          for (double x : {d.x, d.y, d.z}) requireSize(x, source, name, "box size");
          s.kind = ShapeKind::Box;
          s.size << d.x, d.y, d.z;
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
          requireSize(c.radius, source, name, "cylinder radius");
          requireSize(c.length, source, name, "cylinder length");
          s.kind = ShapeKind::Cylinder;
          s.size << c.radius, c.length, 0.0;
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sp = static_cast<const urdf::Sphere&>(*v->geometry);
          requireSize(sp.radius, source, name, "sphere radius");
          s.kind = ShapeKind::Sphere;
          s.size << sp.radius, 0.0, 0.0;
          break;
        }
        default:
          has_mesh = true;
          continue;
      }
      if (v->material) {
        const urdf::Color& c = v->material->color;
        const Eigen::Vector4d rgba(c.r, c.g, c.b, c.a);
        if (rgba.allFinite() && (rgba.head<3>().array() > 0).any()) s.rgba = rgba.cwiseMax(0.0).cwiseMin(1.0);
      }
      g.visuals.push_back(s);
      drawn[l] = true;
    }
    if (has_mesh && !drawn[l]) g.mesh_links.push_back(model.linkName(l));
  }
  for (std::size_t l = 0; l < model.nlinks(); ++l)
    if (drawn[l]) g.visual_links.push_back(l);

  // Subtree masses: a child whose subtree has no mass is a sensor frame, not drawn.
  std::vector<std::vector<const JointInfo*>> children(model.nlinks());
  for (const JointInfo& j : model.joints()) children[model.linkIndex(j.parent_link)].push_back(&j);
  std::vector<double> subtree(model.nlinks(), -1.0);
  std::function<double(std::size_t)> subtreeMass = [&](std::size_t l) {
    if (subtree[l] >= 0.0) return subtree[l];
    double m = model.links()[l].mass;
    for (const JointInfo* j : children[l]) m += subtreeMass(model.linkIndex(j->child_link));
    return subtree[l] = m;
  };
  // A solid over `points` (anchors), its radius from `mass` and the points' coordinates in the
  // owner's frame at q = 0 (`shape`: the solid's size).
  auto addSolid = [&](std::size_t owner, const std::vector<AnchorPoint>& points, const std::vector<Eigen::Vector3d>& shape,
                      double mass) {
    Solid solid;
    solid.owner_link = owner;
    for (const AnchorPoint& p : points) solid.anchors.push_back(anchor(p.link, p.in_link));
    solid.radius = clampRadius(solidRadius(mass, shape));
    g.solids.push_back(std::move(solid));
  };

  for (std::size_t l = 0; l < model.nlinks(); ++l) {
    if (drawn[l]) continue;
    const double mass = model.links()[l].mass;
    std::vector<AnchorPoint> ends = {{l, Eigen::Vector3d::Zero()}};
    std::vector<Eigen::Vector3d> ends_shape = {Eigen::Vector3d::Zero()};
    bool has_massive_child = false;
    for (const JointInfo* j : children[l]) {
      const std::size_t child = model.linkIndex(j->child_link);
      if (subtreeMass(child) <= 0.0) continue;
      has_massive_child = true;
      if (j->origin.translation().norm() >= kMinLength) {
        ends.push_back({child, Eigen::Vector3d::Zero()});
        ends_shape.push_back(j->origin.translation());
      }
    }
    bool has_sole = false;
    for (const SoleOutline& sole : soles) {
      if (sole.link != l || sole.corners.cols() == 0) continue;
      has_sole = true;
      // The slab first (its radius sets its height above the sole), then the post down to it.
      std::vector<Eigen::Vector3d> corners;
      for (Eigen::Index k = 0; k < sole.corners.cols(); ++k) corners.push_back(sole.corners.col(k));
      const double r = clampRadius(solidRadius(mass, corners));
      const Eigen::Vector3d n = sole.inward_normal.normalized();
      std::vector<AnchorPoint> slab;
      for (const auto& c : corners) slab.push_back({l, c + r * n});
      addSolid(l, slab, corners, mass);
      const Eigen::Vector3d top = sole.corners.rowwise().mean() + r * n;
      if (top.norm() >= kMinComOffset) {
        Solid post{{anchor(l, Eigen::Vector3d::Zero()), anchor(l, top)}, r, l};
        g.solids.push_back(post);
      }
    }
    if (has_sole) continue;
    if (ends.size() >= 2) {
      addSolid(l, ends, ends_shape, mass);
      continue;
    }
    if (has_massive_child || mass <= 0.0) continue;  // zero-length joint chains (shoulders, hips): drawn by their neighbours
    const urdf::LinkConstSharedPtr link = urdf->getLink(model.linkName(l));
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    if (link && link->inertial) {
      const auto& p = link->inertial->origin.position;
      com << p.x, p.y, p.z;
    }
    if (!com.allFinite()) com.setZero();
    if (com.norm() >= kMinComOffset)
      addSolid(l, {{l, Eigen::Vector3d::Zero()}, {l, 2.0 * com}}, {Eigen::Vector3d::Zero(), 2.0 * com}, mass);
    else
      addSolid(l, {{l, com}}, {com}, mass);
  }
  return g;
}

RobotGeometry buildRobotGeometryFromFile(const Model& model, const std::string& urdf_path,
                                         const std::vector<SoleOutline>& soles) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw InputError(urdf_path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return buildRobotGeometry(model, text.str(), urdf_path, soles);
}

}  // namespace contacto::viewer

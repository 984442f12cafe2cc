#pragma once
// What the viewer draws of a robot: the URDF's own visual geometry where a link has some
// (box, cylinder, sphere), and capsules between joint origins otherwise. Everything is attached
// to link frames, so a motion only needs the link poses.
//
// A link without drawable visuals is drawn as "solids": the points within `radius` of the convex
// hull of a few anchor points (1 anchor: a sphere, 2: a capsule, 3 or more: a rounded slab):
//  - one child joint (at least 1 mm away, whose subtree carries mass; massless leaves are sensor
//    frames): a capsule from the link's origin to the child joint's origin;
//  - several such children (pelvis, chest): the rounded hull of the origin and the child origins;
//  - a link carrying a contact sole (a foot): a slab on the sole (its corners raised by the
//    radius along the inward normal, so that it rests on the sole plane) and a capsule from the
//    link's origin down to it;
//  - a leaf with mass (hand, head): a capsule from its origin to twice its CoM offset (a sphere at
//    the CoM when the offset is under 1 cm).
// Radii make each solid weigh the link's mass at a density of 1000 kg/m^3 (a humanoid's mean
// density; Steiner's formula for hulls, V = 2 r A + (pi / 2) r^2 P + (4 / 3) pi r^3 with A, P the
// area and perimeter of the anchors' hull in their best-fit plane), clamped to [kMinRadius, kMaxRadius].
// Mesh visuals are not drawn (no mesh loader): such links fall back to solids and are listed.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/model/model.hpp"

namespace contacto::viewer {

inline constexpr double kMinRadius = 0.012;  ///< m
inline constexpr double kMaxRadius = 0.15;   ///< m
inline constexpr double kDensity = 1000.0;   ///< kg/m^3

/// A point fixed in a link frame; capsules are drawn between two of them.
struct AnchorPoint {
  std::size_t link = 0;
  Eigen::Vector3d in_link = Eigen::Vector3d::Zero();
};

/// Points within `radius` of the convex hull of `anchors` (indices into RobotGeometry::anchors).
struct Solid {
  std::vector<std::size_t> anchors;
  double radius = kMinRadius;
  std::size_t owner_link = 0;  ///< the link this solid stands for
};

/// A contact sole on a link, the input of the foot slab (corners and normal in the link frame).
struct SoleOutline {
  std::size_t link = 0;
  Eigen::Matrix3Xd corners;
  Eigen::Vector3d inward_normal = Eigen::Vector3d::UnitZ();  ///< out of the ground, into the foot
};

enum class ShapeKind { Box, Cylinder, Sphere };

/// One URDF <visual> with primitive geometry, in its link frame.
struct VisualShape {
  std::size_t link = 0;
  ShapeKind kind = ShapeKind::Box;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
  /// Box: edge lengths x, y, z. Cylinder: (radius, length, 0), axis = shape z. Sphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector4d> rgba;  ///< the URDF material colour, if given
};

struct RobotGeometry {
  std::vector<AnchorPoint> anchors;  ///< deduplicated
  std::vector<Solid> solids;
  std::vector<VisualShape> visuals;
  std::vector<std::size_t> visual_links;       ///< links with at least one drawn visual (sorted)
  std::vector<std::string> mesh_links;         ///< links whose mesh visuals were not drawn
};

/// Builds the geometry of `model` from the URDF text it was loaded from (`source` names it in
/// errors). InputError if the XML does not parse or a primitive has a non-finite or negative size.
RobotGeometry buildRobotGeometry(const Model& model, const std::string& urdf_xml, const std::string& source,
                                 const std::vector<SoleOutline>& soles = {});

/// Same, reading the URDF file.
RobotGeometry buildRobotGeometryFromFile(const Model& model, const std::string& urdf_path,
                                         const std::vector<SoleOutline>& soles = {});

/// Radius r of the solid of mass m around `points` at kDensity (unclamped; 0 for m <= 0): the
/// formulas above. Exposed for the tests.
double solidRadius(double mass, const std::vector<Eigen::Vector3d>& points);

}  // namespace contacto::viewer

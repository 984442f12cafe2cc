#pragma once
// One contact surface: a set of contact points rigidly attached to a robot link (a foot sole),
// its friction coefficient and its surface frame. Bodies are identified by link NAME only, so this
// layer needs no robot model; resolving the name against a Model happens in the layers above.
//
// Normal convention (contact/friction.hpp, docs/forces.md): the contacts files give the sole's OUTWARD normal
// (out of the foot, towards the ground). The force the environment applies on the robot pushes
// along the INWARD normal n = -outward. The surface frame is (t1, t2, n): z axis = inward normal,
// t1 = the link x axis projected on the tangent plane (the link y axis if x is nearly normal),
// t2 = n x t1 (right-handed). For a flat sole with outward normal -z_link the surface axes are the
// link axes, as the contacts files state ("sole axes = link axes"). Forces "in the contact surface
// frame" (paper Figs. 6-7) are (t1.f, t2.f, n.f).
#include <string>

#include <Eigen/Core>

namespace contacto {

/// A contact surface on one link: points, friction coefficient and frame, all in the link frame.
struct ContactSurface {
  std::string name;               ///< unique name in its set (e.g. "LeftFoot")
  std::string link;               ///< name of the robot link the surface is attached to
  double mu = 0.0;                ///< Coulomb friction coefficient (> 0)
  Eigen::Matrix3Xd points;        ///< contact points (polygon corners), link frame [m], one per column
  Eigen::Vector3d outward_normal;  ///< unit normal pointing out of the body (towards the environment), link frame
  Eigen::Vector3d origin;         ///< surface frame origin, link frame [m]
  Eigen::Matrix3d axes;           ///< surface frame axes as columns (t1, t2, n), link frame; n = -outward_normal

  /// Unit normal pointing into the robot (direction of the normal contact force), link frame.
  Eigen::Vector3d inwardNormal() const { return -outward_normal; }
  Eigen::Index pointCount() const { return points.cols(); }
};

/// Builds a validated surface: mu finite and > 0, normal finite and of non-zero length (it is
/// normalized), at least one point, all entries finite. Throws InputError whose message starts with
/// `context` (e.g. the file name) and names the surface and field.
ContactSurface makeContactSurface(const std::string& name, const std::string& link, double mu,
                                  const Eigen::Matrix3Xd& points, const Eigen::Vector3d& outward_normal,
                                  const Eigen::Vector3d& origin, const std::string& context = "");

/// Surface frame axes (t1, t2, n) as columns for a given outward normal (see the header comment).
Eigen::Matrix3d surfaceAxesFromOutwardNormal(const Eigen::Vector3d& outward_normal);

/// The same surface with its points scaled by s about their vertex centroid (s = 1: unchanged;
/// s < 1 shrinks the support polygon, used for feasibility studies). The frame is unchanged.
/// Throws InputError if s is not finite and > 0.
ContactSurface scaledAboutCentroid(const ContactSurface& surface, double s);

}  // namespace contacto

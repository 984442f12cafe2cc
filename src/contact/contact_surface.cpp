#include "contacto/contact/contact_surface.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {
std::string prefix(const std::string& context, const std::string& name) {
  return (context.empty() ? std::string() : context + ": ") + "contact surface '" + name + "': ";
}
}  // namespace

Eigen::Matrix3d surfaceAxesFromOutwardNormal(const Eigen::Vector3d& outwardNormal) {
  const Eigen::Vector3d n = -outwardNormal.normalized();
  // t1: the link x axis projected on the tangent plane; the y axis if x is (nearly) normal.
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitX() - n.x() * n;
  if (t1.norm() < 0.1) t1 = Eigen::Vector3d::UnitY() - n.y() * n;
  t1.normalize();
  Eigen::Matrix3d axes;
  axes.col(0) = t1;
  axes.col(1) = n.cross(t1);
  axes.col(2) = n;
  return axes;
}

ContactSurface makeContactSurface(const std::string& name, const std::string& link, double mu,
                                  const Eigen::Matrix3Xd& points, const Eigen::Vector3d& outwardNormal,
                                  const Eigen::Vector3d& origin, const std::string& context) {
  const std::string where = prefix(context, name);
  if (name.empty()) throw InputError(where + "name: expected a non-empty name");
  if (link.empty()) throw InputError(where + "link: expected a non-empty link name");
  if (!std::isfinite(mu) || !(mu > 0.0))
    throw InputError(where + "mu: expected a finite friction coefficient > 0, got " + std::to_string(mu));
  if (points.cols() < 1) throw InputError(where + "corners: expected at least one contact point");
  if (!points.allFinite()) throw InputError(where + "corners: expected finite coordinates");
  if (!outwardNormal.allFinite()) throw InputError(where + "outward_normal: expected finite coordinates");
  if (!origin.allFinite()) throw InputError(where + "surface_origin: expected finite coordinates");
  const double len = outwardNormal.norm();
  if (!(len > 1e-12)) throw InputError(where + "outward_normal: expected a vector of non-zero length");

  ContactSurface s;
  s.name = name;
  s.link = link;
  s.mu = mu;
  s.points = points;
  s.outward_normal = outwardNormal / len;
  s.origin = origin;
  s.axes = surfaceAxesFromOutwardNormal(s.outward_normal);
  return s;
}

ContactSurface scaledAboutCentroid(const ContactSurface& surface, double s) {
  if (!std::isfinite(s) || !(s > 0.0))
    throw InputError("contact surface '" + surface.name + "': scale: expected a finite factor > 0, got " +
                     std::to_string(s));
  ContactSurface out = surface;
  const Eigen::Vector3d c = surface.points.rowwise().mean();
  out.points = (s * (surface.points.colwise() - c)).colwise() + c;
  return out;
}

}  // namespace contacto

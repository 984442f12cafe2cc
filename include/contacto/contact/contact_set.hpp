#pragma once
// A set of contact surfaces, one of them the fixed ROOT body of the kinematics (paper Sec. III:
// body f is fixed and in contact). Parametrization order of the points (and of the force vector
// f, 3 entries per point): the root surface's points first, then the other surfaces' points in the
// order of the list, each surface's points in their own order.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "contacto/contact/contact_surface.hpp"

namespace contacto {

/// Contact surfaces with a designated fixed root surface. Immutable once built.
class ContactSet {
 public:
  /// Validates: at least one surface, unique names, `rootName` among them, root points finite with
  /// at least 3 non-collinear ones (otherwise J_ff^T of eq. (8) is rank-deficient). InputError
  /// messages start with `context` (e.g. a file name).
  ContactSet(std::vector<ContactSurface> surfaces, const std::string& rootName, const std::string& context = "");

  const std::vector<ContactSurface>& surfaces() const { return surfaces_; }
  const ContactSurface& surface(Eigen::Index i) const { return surfaces_[static_cast<std::size_t>(i)]; }
  Eigen::Index surfaceCount() const { return static_cast<Eigen::Index>(surfaces_.size()); }
  /// Index of the surface with this name, -1 if none.
  Eigen::Index find(const std::string& name) const;

  Eigen::Index rootIndex() const { return root_; }
  const ContactSurface& root() const { return surface(root_); }

  /// Surface indices in parametrization order: root first, then the others in list order.
  const std::vector<Eigen::Index>& order() const { return order_; }
  /// Index (in parametrization order) of the first point of surface i; its force is f.segment(3*offset, 3*count).
  Eigen::Index pointOffset(Eigen::Index i) const { return offsets_[static_cast<std::size_t>(i)]; }

  Eigen::Index pointCount() const { return point_count_; }                         ///< k
  Eigen::Index rootPointCount() const { return root().pointCount(); }              ///< k_f
  Eigen::Index movingPointCount() const { return point_count_ - rootPointCount(); }  ///< k_j
  Eigen::Index reducedDimension() const { return 3 * point_count_ - 6; }           ///< dim f~ = 3k - 6

  /// World positions of the root points for a given world pose of the root link (3 x k_f).
  Eigen::Matrix3Xd rootPointsWorld(const Eigen::Isometry3d& worldFromRootLink) const;

  /// Every surface scaled about its centroid by s (scaledAboutCentroid); validated again.
  ContactSet scaled(double s) const;

 private:
  std::vector<ContactSurface> surfaces_;
  Eigen::Index root_ = 0;
  std::vector<Eigen::Index> order_;
  std::vector<Eigen::Index> offsets_;
  Eigen::Index point_count_ = 0;
};

}  // namespace contacto

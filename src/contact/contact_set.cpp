#include "contacto/contact/contact_set.hpp"

#include <set>

#include <Eigen/SVD>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {
// Points are collinear (or coincident) when the centred cloud has rank < 2. Relative tolerance on
// the second singular value: a root "polygon" thinner than 1e-9 of its length is a line.
bool collinear(const Eigen::Matrix3Xd& p) {
  if (p.cols() < 3) return true;
  const Eigen::Matrix3Xd c = p.colwise() - p.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(c);
  const Eigen::VectorXd sv = svd.singularValues();
  return !(sv(0) > 0.0) || sv(1) <= 1e-9 * sv(0);
}
}  // namespace

ContactSet::ContactSet(std::vector<ContactSurface> surfaces, const std::string& rootName, const std::string& context)
    : surfaces_(std::move(surfaces)) {
  const std::string where = context.empty() ? std::string() : context + ": ";
  if (surfaces_.empty()) throw InputError(where + "contacts: expected at least one contact surface");
  std::set<std::string> names;
  for (const ContactSurface& s : surfaces_)
    if (!names.insert(s.name).second) throw InputError(where + "contacts: duplicate surface name '" + s.name + "'");
  root_ = find(rootName);
  if (root_ < 0) {
    std::string known;
    for (const ContactSurface& s : surfaces_) known += (known.empty() ? "" : ", ") + s.name;
    throw InputError(where + "root: unknown contact surface '" + rootName + "' (known: " + known + ")");
  }
  if (collinear(root().points))
    throw InputError(where + "root contact surface '" + rootName + "': expected at least 3 non-collinear points (got " +
                     std::to_string(root().pointCount()) +
                     " collinear or fewer); the Newton-Euler map J_ff^T would have rank < 6");

  order_.push_back(root_);
  for (Eigen::Index i = 0; i < surfaceCount(); ++i)
    if (i != root_) order_.push_back(i);
  offsets_.assign(surfaces_.size(), 0);
  for (Eigen::Index i : order_) {
    offsets_[static_cast<std::size_t>(i)] = point_count_;
    point_count_ += surface(i).pointCount();
  }
}

Eigen::Index ContactSet::find(const std::string& name) const {
  for (std::size_t i = 0; i < surfaces_.size(); ++i)
    if (surfaces_[i].name == name) return static_cast<Eigen::Index>(i);
  return -1;
}

Eigen::Matrix3Xd ContactSet::rootPointsWorld(const Eigen::Isometry3d& worldFromRootLink) const {
  return (worldFromRootLink.linear() * root().points).colwise() + worldFromRootLink.translation();
}

ContactSet ContactSet::scaled(double s) const {
  std::vector<ContactSurface> out;
  out.reserve(surfaces_.size());
  for (const ContactSurface& surf : surfaces_) out.push_back(scaledAboutCentroid(surf, s));
  return ContactSet(std::move(out), root().name);
}

}  // namespace contacto

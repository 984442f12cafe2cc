#include "contacto/trajectory/interval_forces.hpp"

namespace contacto {

namespace {
FedParametrization makeFed(const ContactSet& contacts, const Eigen::Isometry3d& root_pose) {
  return FedParametrization(contacts.rootPointsWorld(root_pose), contacts.movingPointCount());
}
}  // namespace

TrajectoryContacts::TrajectoryContacts(const Model& model, const ContactSet& contacts,
                                       const Eigen::Isometry3d& root_pose)
    : fed(makeFed(contacts, root_pose)) {
  for (const Eigen::Index s : contacts.order()) {
    const ContactSurface& surf = contacts.surface(s);
    if (!model.hasLink(surf.link))
      throw InputError("contacts: surface '" + surf.name + "': unknown link '" + surf.link + "' in model '" +
                       model.name() + "'");
    for (Eigen::Index i = 0; i < surf.pointCount(); ++i) {
      points.push_back(model.linkPoint(surf.link, surf.points.col(i)));
      axes.push_back(surf.axes);
      mu.push_back(surf.mu);
      surface.push_back(static_cast<int>(s));
    }
  }
  root_points = static_cast<int>(contacts.rootPointCount());
  moving_points = static_cast<int>(contacts.movingPointCount());
  reduced_dimension = static_cast<int>(contacts.reducedDimension());
  for (int r = 0; r < root_points; ++r) root_frames.push_back(root_pose.linear() * axes[static_cast<std::size_t>(r)]);
}

}  // namespace contacto

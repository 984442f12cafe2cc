// Traversal order of the body tree from a chosen root body (breadth first): joints between the
// root and the URDF root are walked backwards (T_parent = T_child * M(q)^-1 * placement^-1).
#include "contacto/model/fixed_root.hpp"

#include <cmath>

#include "contacto/core/error.hpp"

namespace contacto {

namespace {
bool isIdentity(const Eigen::Matrix3d& R) { return (R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-15; }
bool isZero(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff() == 0.0; }
int axisKind(const Eigen::Vector3d& a) {
  for (int k = 0; k < 3; ++k)
    if (a[k] == 1.0 && a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0) return k;
  return -1;
}
}  // namespace

FixedRoot::FixedRoot(const Model& model, const std::string& root_link, const Eigen::Isometry3d& world_pose)
    : FixedRoot(model, model.linkIndex(root_link), world_pose) {}

FixedRoot::FixedRoot(const Model& model, std::size_t root_link, const Eigen::Isometry3d& world_pose) {
  if (root_link >= model.nlinks())
    throw InputError(model.sourceName() + ": root link index " + std::to_string(root_link) + " out of range");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(world_pose.matrix()(i, j))) throw NumericError("FixedRoot: non-finite root world pose");
  root_link_ = root_link;
  root_body_ = model.links()[root_link].body;
  root_link_pose_ = world_pose;
  root_body_pose_ = world_pose * model.links()[root_link].placement.inverse();

  const std::size_t nb = model.nbodies();
  std::vector<std::vector<std::size_t>> incident(nb);
  for (std::size_t e = 0; e < model.edges().size(); ++e) {
    incident[model.edges()[e].parent_body].push_back(e);
    incident[model.edges()[e].child_body].push_back(e);
  }
  step_of_body_.assign(nb, -1);
  std::vector<bool> seen(nb, false);
  std::vector<std::size_t> queue{root_body_};
  seen[root_body_] = true;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t b = queue[head];
    for (std::size_t ei : incident[b]) {
      const Edge& e = model.edges()[ei];
      const bool reversed = e.child_body == b;
      const std::size_t next = reversed ? e.parent_body : e.child_body;
      if (seen[next]) continue;
      seen[next] = true;
      TraversalStep st;
      st.body = next;
      st.parent = b;
      st.edge = ei;
      st.reversed = reversed;
      st.prismatic = e.prismatic;
      st.coordinate = e.coordinate;
      st.axis = e.axis;
      if (!reversed) {
        st.scale = e.scale;
        st.bias = e.bias;
        st.rot_a = e.placement.linear();
        st.trans_a = e.placement.translation();
      } else {
        // Parent (URDF child) -> child (URDF parent): M(theta)^-1 = M(-theta), then placement^-1.
        st.scale = -e.scale;
        st.bias = -e.bias;
        const Eigen::Isometry3d inv = e.placement.inverse();
        st.rot_b = inv.linear();
        st.trans_b = inv.translation();
      }
      st.has_rot_a = !isIdentity(st.rot_a);
      st.has_rot_b = !isIdentity(st.rot_b);
      st.has_trans_a = !isZero(st.trans_a);
      st.has_trans_b = !isZero(st.trans_b);
      if (!st.has_rot_a) st.rot_a.setIdentity();
      if (!st.has_rot_b) st.rot_b.setIdentity();
      st.axis_kind = axisKind(st.axis);
      step_of_body_[next] = static_cast<int>(steps_.size());
      steps_.push_back(st);
      queue.push_back(next);
    }
  }
  if (steps_.size() + 1 != nb) throw NumericError("FixedRoot: the body tree is not connected");
}

}  // namespace contacto

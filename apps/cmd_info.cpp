// `contacto info ROBOT.urdf [--posture P.yaml] [--root LINK]`: what a user checks first on their
// own URDF: mass, degrees of freedom, joints with limits, links, CoM at a posture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "contacto/core/error.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"

namespace contacto::cli {
namespace {

std::string limit(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

int runInfo(const std::string& urdf, const std::optional<std::string>& posture,
            const std::optional<std::string>& root_link) {
  const Model m = Model::fromUrdfFile(urdf);
  const Eigen::VectorXd q = posture ? loadPosture(m, *posture) : m.neutral();
  const std::string root = root_link ? *root_link : m.urdfRootLink();
  if (root.empty()) throw InputError("--root: empty link name (expected a link of " + urdf + ")");
  const FixedRoot fixed(m, root, Eigen::Isometry3d::Identity());
  Data<double> data(m);
  forwardKinematics(m, fixed, data, q);

  std::size_t fixed_joints = 0, mimic_joints = 0, massive_links = 0;
  for (const JointInfo& j : m.joints()) {
    fixed_joints += j.type == JointType::Fixed;
    mimic_joints += j.is_mimic;
  }
  for (const LinkInfo& l : m.links()) massive_links += l.mass > 0;

  std::printf("robot        %s (%s)\n", m.name().c_str(), urdf.c_str());
  std::printf("mass         %.3f kg\n", m.totalMass());
  std::printf("dof          %d independent joint coordinates\n", m.nq());
  std::printf("joints       %zu (%zu moving, %zu mimic, %zu fixed)\n", m.joints().size(),
              m.joints().size() - fixed_joints, mimic_joints, fixed_joints);
  std::printf("links        %zu (%zu with mass), %zu rigid bodies after merging fixed joints\n", m.nlinks(),
              massive_links, m.nbodies());
  std::printf("urdf root    %s\n\n", m.urdfRootLink().c_str());

  int wj = 5, wl = 15, wk = 4;
  for (const JointInfo& j : m.joints()) {
    wj = std::max(wj, static_cast<int>(j.name.size()));
    wl = std::max(wl, static_cast<int>(j.parent_link.size() + j.child_link.size() + 4));
  }
  for (const LinkInfo& l : m.links()) wk = std::max(wk, static_cast<int>(l.name.size()));
  std::printf("%-4s %-*s %-10s %-*s %10s %10s %9s %9s\n", "q", wj, "joint", "type", wl, "parent -> child", "lower",
              "upper", "vel", "effort");
  for (const JointInfo& j : m.joints()) {
    std::string idx = j.type == JointType::Fixed ? "-" : std::to_string(j.coordinate);
    if (j.is_mimic) idx = "m" + idx;
    std::string type = jointTypeName(j.type);
    std::printf("%-4s %-*s %-10s %-*s %10s %10s %9s %9s", idx.c_str(), wj, j.name.c_str(), type.c_str(), wl,
                (j.parent_link + " -> " + j.child_link).c_str(), j.type == JointType::Fixed ? "" : limit(j.lower).c_str(),
                j.type == JointType::Fixed ? "" : limit(j.upper).c_str(),
                j.type == JointType::Fixed ? "" : limit(j.velocity).c_str(),
                j.type == JointType::Fixed ? "" : limit(j.effort).c_str());
    if (j.is_mimic) std::printf("  = %g * %s %+g", j.multiplier, j.mimic_joint.c_str(), j.offset);
    std::printf("\n");
  }
  std::printf("\n%-*s %10s  %s\n", wk, "link", "mass [kg]", "rigid body (top link)");
  for (const LinkInfo& l : m.links())
    std::printf("%-*s %10.4f  %s\n", wk, l.name.c_str(), l.mass, m.bodies()[l.body].name.c_str());

  const Eigen::Vector3d c = centerOfMass(m, data);
  std::printf("\nposture      %s\n", posture ? posture->c_str() : "zero (all joints at 0)");
  std::printf("CoM          (%.4f, %.4f, %.4f) m in the frame of %s\n", c.x(), c.y(), c.z(), root.c_str());
  if (root != m.urdfRootLink()) {
    const Pose<double> base = urdfRootPose(m, data);
    std::printf("%-12s (%.4f, %.4f, %.4f) m in the frame of %s\n", m.urdfRootLink().c_str(), base.translation.x(),
                base.translation.y(), base.translation.z(), root.c_str());
  }
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "info", "Robot summary from a URDF: mass, DoF, joints with limits, links, CoM at a posture",
    [](CLI::App& sub) -> std::function<int()> {
      auto urdf = std::make_shared<std::string>();
      auto posture = std::make_shared<std::string>();
      auto root = std::make_shared<std::string>();
      sub.add_option("urdf", *urdf, "Robot URDF file")->required();
      CLI::Option* posture_option = sub.add_option("--posture", *posture, "Posture YAML (flat map joint: angle [rad]); default: all zero");
      CLI::Option* root_option = sub.add_option("--root", *root, "Link whose frame the CoM is expressed in (default: the URDF root link)");
      return [urdf, posture, root, posture_option, root_option] {
        return runInfo(*urdf, posture_option->count() ? std::optional<std::string>(*posture) : std::nullopt,
                       root_option->count() ? std::optional<std::string>(*root) : std::nullopt);
      };
    }}};

}  // namespace
}  // namespace contacto::cli

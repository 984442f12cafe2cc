// URDF text: Model::fromUrdfString (XML bounds, urdfdom, inertias, the tree walk), then the
// kinematics and the centre of mass at the neutral posture.
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  contacto::fuzz::expectOnlyInputErrors([&] {
    const contacto::Model m = contacto::Model::fromUrdfString(contacto::fuzz::text(data, size), "fuzz.urdf");
    const contacto::FixedRoot root(m, m.urdfRootLink(), Eigen::Isometry3d::Identity());
    contacto::Data<double> d(m);
    contacto::forwardKinematics(m, root, d, m.neutral());
    (void)contacto::centerOfMass(m, d);
  });
  return 0;
}

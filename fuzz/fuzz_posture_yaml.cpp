// Posture YAML against the HRP-2 model (joint names, mimic joints, duplicates, numbers).
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const contacto::Model model = contacto::Model::fromUrdfFile(contacto::fuzz::dataDir() + "/robots/hrp2/hrp2.urdf");
  contacto::fuzz::expectOnlyInputErrors(
      [&] { contacto::parsePosture(model, contacto::fuzz::text(data, size), "posture.yaml"); });
  return 0;
}

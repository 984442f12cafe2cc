// Motion CSV against the HRP-2 model: parsing (parseMotionCsv) and the spline fit of the samples.
#include "contacto/model/model.hpp"
#include "contacto/motion/motion_csv.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const contacto::Model model = contacto::Model::fromUrdfFile(contacto::fuzz::dataDir() + "/robots/hrp2/hrp2.urdf");
  contacto::fuzz::expectOnlyInputErrors([&] {
    contacto::MotionCsvReadOptions read;
    read.default_posture = model.neutral();
    const contacto::MotionCsvData samples =
        contacto::parseMotionCsv(model, contacto::fuzz::text(data, size), "motion.csv", read);
    contacto::MotionCsvLoadOptions load;
    load.root_link = "RLEG_LINK5";
    load.has_root_pose = true;
    load.read = read;
    (void)contacto::motionFromCsvData(model, samples, load);
  });
  return 0;
}

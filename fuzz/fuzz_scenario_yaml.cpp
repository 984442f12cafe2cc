// Scenario YAML: io::parseScenario (fields, bounds, referenced files looked up but not read).
#include "contacto/io/scenario.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  contacto::fuzz::expectOnlyInputErrors(
      [&] { contacto::io::parseScenario(contacto::fuzz::text(data, size), "fuzz.yaml", contacto::fuzz::dataDir()); });
  return 0;
}

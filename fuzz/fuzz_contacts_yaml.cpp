// Contacts YAML: contact surfaces (parseContactSurfaces), then a contact set rooted at the first.
#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/contacts_yaml.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  contacto::fuzz::expectOnlyInputErrors([&] {
    const auto surfaces = contacto::parseContactSurfaces(contacto::fuzz::text(data, size), "contacts.yaml", 0.7);
    if (!surfaces.empty()) contacto::ContactSet set(surfaces, surfaces.front().name, "contacts.yaml");
  });
  return 0;
}

#pragma once
// Loading contact surfaces from the models' contacts.yaml format (data/robots/*/contacts.yaml):
//
//   <SurfaceName>:
//     link: <link name>
//     surface_origin: [x, y, z]     # link frame [m]
//     outward_normal: [x, y, z]     # out of the body, towards the ground, link frame
//     corners: [[x, y, z], ...]     # link frame [m]
//
// The friction coefficient is not part of the file: it is given by the caller (scenario).
#include <string>
#include <vector>

#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/contact_surface.hpp"

namespace contacto {

/// Every surface of a contacts.yaml file, in file order, with friction coefficient mu.
/// Throws InputError naming the file, the field (Surface.field[i]) and its line for: unreadable
/// file, YAML syntax error, missing/unknown field, non-numeric or non-finite entry, wrong vector
/// length, zero-length normal, mu <= 0 or non-finite, duplicate surface names.
std::vector<ContactSurface> loadContactSurfaces(const std::string& path, double mu);
/// The same from the file's text (`path` names it in messages).
std::vector<ContactSurface> parseContactSurfaces(const std::string& text, const std::string& path, double mu);

/// Options to build a ContactSet from a contacts.yaml file.
struct ContactSetOptions {
  double mu = 0.0;                    ///< friction coefficient for every surface (> 0)
  std::string root;                   ///< name of the fixed root surface
  std::vector<std::string> surfaces;  ///< surfaces to keep, in this order (empty: all, file order)
  double scale = 1.0;                 ///< scaling of every surface about its centroid (> 0)
};

/// loadContactSurfaces + selection + scaling + ContactSet validation (root non-collinear, ...).
ContactSet loadContactSet(const std::string& path, const ContactSetOptions& options);

}  // namespace contacto

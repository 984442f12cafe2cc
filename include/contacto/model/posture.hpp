#pragma once
// Joint postures from YAML: a flat map `joint_name: angle` (rad, or m for prismatic joints), as in
// data/robots/*/halfsitting.yaml. Joints not listed stay at 0. Mimic joints may be listed; their
// value must then agree with multiplier * master + offset.
#include <string>

#include <Eigen/Core>

#include "contacto/model/model.hpp"

namespace contacto {

/// Reads a posture file into q (size nq). Throws InputError naming the file and the key for an
/// unreadable file, a non-map document, an unknown or fixed joint, a non-number, or an
/// inconsistent mimic value.
Eigen::VectorXd loadPosture(const Model& model, const std::string& path);

/// Same from YAML text; source_name is used in messages.
Eigen::VectorXd parsePosture(const Model& model, const std::string& yaml, const std::string& source_name);

}  // namespace contacto

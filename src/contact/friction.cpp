#include "contacto/contact/friction.hpp"

#include "contacto/core/error.hpp"

namespace contacto {

std::string toString(FrictionModel model) { return model == FrictionModel::ExactCone ? "exact-cone" : "pyramid"; }

FrictionModel parseFrictionModel(const std::string& name) {
  if (name == "exact-cone") return FrictionModel::ExactCone;
  if (name == "pyramid") return FrictionModel::Pyramid;
  throw InputError("friction model '" + name + "': expected one of exact-cone, pyramid");
}

std::vector<FrictionFunction> frictionFunctions(FrictionModel model) {
  if (model == FrictionModel::ExactCone) return {FrictionFunction::Normal, FrictionFunction::Cone};
  return {FrictionFunction::FacePlusT1, FrictionFunction::FaceMinusT1, FrictionFunction::FacePlusT2,
          FrictionFunction::FaceMinusT2};
}

}  // namespace contacto

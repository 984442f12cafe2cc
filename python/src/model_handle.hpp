#pragma once
// The Python object behind contacto.Model: a shared immutable model (Pinocchio style: every
// computation allocates its own workspace, so a Model is safe to share).
#include <memory>

#include "contacto/model/model.hpp"

namespace contacto::python {

struct ModelHandle {
  std::shared_ptr<const Model> model;
};

}  // namespace contacto::python

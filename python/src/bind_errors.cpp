// C++ errors become Python exceptions with the same message: InputError (bad file, field or
// argument; the CLI's exit code 2) is a ValueError, NumericError an ArithmeticError.
#include "common.hpp"

namespace contacto::python {

void bindErrors(py::module_& m) {
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<NumericError>(m, "NumericError", PyExc_ArithmeticError);
}

}  // namespace contacto::python

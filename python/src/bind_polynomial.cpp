// contacto.interval_minimum: the exact minimum of a polynomial on [a, b] (paper Sec. IV, eqs. 14-15),
// the building block of the continuous friction constraints.
#include <vector>

#include "common.hpp"
#include "contacto/poly/interval_minimum.hpp"

namespace contacto::python {

void bindPolynomial(py::module_& m) {
  m.def(
      "interval_minimum",
      [](const py::object& coefficients, double a, double b) {
        py::array_t<double, py::array::forcecast> c = py::array_t<double, py::array::forcecast>::ensure(coefficients);
        if (!c || c.ndim() != 1 || c.shape(0) < 1)
          throw InputError("coefficients: expected a 1-D array c_0, c_1, ... of at least one number");
        const std::vector<double> v(c.data(), c.data() + c.shape(0));
        const poly::IntervalMinimum r = poly::intervalMinimum(v, a, b);
        return py::make_tuple(r.value, r.argmin);
      },
      py::arg("coefficients"), py::arg("a"), py::arg("b"),
      "(minimum, argmin) of p(t) = c_0 + c_1 t + c_2 t^2 + ... on [a, b]: the end points and the real critical\n"
      "points of p inside (NumericError on non-finite coefficients or b < a).");
}

}  // namespace contacto::python

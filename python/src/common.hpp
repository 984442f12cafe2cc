#pragma once
// Shared by the binding sources (python/src/*.cpp): conversions between NumPy and Eigen that say
// which argument is wrong, and the registration functions of each part of the module.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "contacto/core/error.hpp"

namespace contacto::python {

namespace py = pybind11;

/// A 1-D array of `size` finite numbers (InputError naming `what` otherwise).
Eigen::VectorXd vectorArgument(const py::handle& value, Eigen::Index size, const std::string& what);

/// A world pose from None (identity), a 4 x 4 homogeneous matrix, or 7 numbers x, y, z, qw, qx, qy, qz.
Eigen::Isometry3d poseArgument(const py::handle& value, const std::string& what);

void bindErrors(py::module_& m);
void bindModel(py::module_& m);
void bindPolynomial(py::module_& m);
void bindRuns(py::module_& m);

}  // namespace contacto::python

// The compiled part of the `contacto` Python package (python/contacto/__init__.py re-exports it).
#include "common.hpp"

#include <cmath>

namespace contacto::python {

Eigen::VectorXd vectorArgument(const py::handle& value, Eigen::Index size, const std::string& what) {
  py::array_t<double, py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1)
    throw InputError(what + ": expected a 1-D array of " + std::to_string(size) + " numbers");
  if (a.shape(0) != size)
    throw InputError(what + ": expected " + std::to_string(size) + " numbers, got " + std::to_string(a.shape(0)));
  Eigen::VectorXd v(size);
  const auto r = a.unchecked<1>();
  for (Eigen::Index i = 0; i < size; ++i) {
    v[i] = r(i);
    if (!std::isfinite(v[i])) throw InputError(what + "[" + std::to_string(i) + "]: expected a finite number");
  }
  return v;
}

Eigen::Isometry3d poseArgument(const py::handle& value, const std::string& what) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (value.is_none()) return T;
  py::array_t<double, py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (a && a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) {
    Eigen::Matrix4d M;
    const auto r = a.unchecked<2>();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) M(i, j) = r(i, j);
    if (!M.allFinite()) throw InputError(what + ": expected finite numbers");
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0 ||
        (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 0)
      throw InputError(what + ": expected a rigid transform (rotation block orthonormal, last row 0 0 0 1)");
    T.linear() = R;
    T.translation() = M.topRightCorner<3, 1>();
    return T;
  }
  const Eigen::VectorXd v = vectorArgument(value, 7, what + " (x, y, z, qw, qx, qy, qz, or a 4 x 4 matrix)");
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 1e-9) throw InputError(what + ": the quaternion must have norm 1, got " + std::to_string(q.norm()));
  T.linear() = q.toRotationMatrix();
  T.translation() = v.head<3>();
  return T;
}

}  // namespace contacto::python

PYBIND11_MODULE(_contacto, m) {
  m.doc() = "contacto: humanoid contact forces that satisfy Newton-Euler and friction at every instant";
  contacto::python::bindErrors(m);
  contacto::python::bindModel(m);
  contacto::python::bindPolynomial(m);
  contacto::python::bindRuns(m);
}

#include "contacto/trajectory/boundary_conditions.hpp"

#include <string>

#include "contacto/core/error.hpp"

namespace contacto {

std::vector<RestRow> restRows(const BSpline& q, int max_order) {
  if (max_order < 1 || max_order > q.degree())
    throw InputError("restRows: derivative order " + std::to_string(max_order) + ", expected 1.." +
                     std::to_string(q.degree()) + " (the spline degree)");
  std::vector<RestRow> rows;
  Eigen::VectorXd values(q.degree() + 1);
  for (double s : {q.t0(), q.t1()})
    for (int order = 1; order <= max_order; ++order) {
      RestRow r;
      r.s = s;
      r.order = order;
      q.basisFunctions(s, order, r.first, values);
      r.coefficients = values;
      rows.push_back(std::move(r));
    }
  return rows;
}

}  // namespace contacto

#include "contacto/viewer/support_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace contacto::viewer {

namespace {

double cross2(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double distanceToSegmentXY(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  const Eigen::Vector2d ab = (b - a).head<2>(), ap = (p - a).head<2>();
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ap - s * ab).norm();
}

}  // namespace

std::vector<int> convexHullXY(const std::vector<Eigen::Vector3d>& points) {
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return points[i].x() < points[j].x() || (points[i].x() == points[j].x() && points[i].y() < points[j].y());
  });
  order.erase(std::unique(order.begin(), order.end(),
                          [&](int i, int j) { return points[i].x() == points[j].x() && points[i].y() == points[j].y(); }),
              order.end());
  if (order.size() < 3) return order;
  std::vector<int> hull(2 * order.size());
  std::size_t k = 0;
  for (int i : order) {  // lower chain
    while (k >= 2 && cross2(points[hull[k - 2]], points[hull[k - 1]], points[i]) <= 0.0) --k;
    hull[k++] = i;
  }
  for (std::size_t n = order.size() - 1, lower = k + 1; n-- > 0;) {  // upper chain
    const int i = order[n];
    while (k >= lower && cross2(points[hull[k - 2]], points[hull[k - 1]], points[i]) <= 0.0) --k;
    hull[k++] = i;
  }
  hull.resize(k - 1);  // the last point is the first
  return hull;
}

double signedDistanceToHullXY(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& hull,
                              const Eigen::Vector3d& p) {
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  double boundary = std::numeric_limits<double>::infinity();
  bool inside = hull.size() >= 3;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector3d& a = points[hull[i]];
    const Eigen::Vector3d& b = points[hull[(i + 1) % hull.size()]];
    boundary = std::min(boundary, distanceToSegmentXY(a, b, p));
    if (cross2(a, b, p) < 0.0) inside = false;
  }
  return inside ? boundary : -boundary;
}

}  // namespace contacto::viewer

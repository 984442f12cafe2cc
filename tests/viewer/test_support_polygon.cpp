// Convex hull and signed distance against hand-computed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contacto/viewer/support_polygon.hpp"

namespace {

using contacto::viewer::convexHullXY;
using contacto::viewer::signedDistanceToHullXY;
using V = Eigen::Vector3d;

TEST(SupportPolygon, HullOfASquareDropsInteriorAndCollinearPoints) {
  // Square [0, 2] x [0, 1] with an interior point, an edge midpoint and a duplicate corner; z is ignored.
  const std::vector<V> p = {V(0, 0, 0.3), V(2, 0, 0), V(1, 0.5, 0), V(2, 1, 0), V(1, 0, 0), V(0, 1, -1), V(2, 1, 5)};
  const std::vector<int> hull = convexHullXY(p);
  ASSERT_EQ(hull.size(), 4u);
  // Counter-clockwise: positive signed area 2.
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const V& a = p[hull[i]];
    const V& b = p[hull[(i + 1) % hull.size()]];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  EXPECT_DOUBLE_EQ(area, 2.0);
  for (int i : hull) EXPECT_TRUE(i != 2 && i != 4) << "interior / collinear point " << i << " in the hull";
}

TEST(SupportPolygon, SignedDistanceInsideOutside) {
  const std::vector<V> p = {V(0, 0, 0), V(2, 0, 0), V(2, 1, 0), V(0, 1, 0)};
  const std::vector<int> hull = convexHullXY(p);
  EXPECT_NEAR(signedDistanceToHullXY(p, hull, V(1, 0.5, 9)), 0.5, 1e-15);   // centre: nearest edges at 0.5
  EXPECT_NEAR(signedDistanceToHullXY(p, hull, V(1.9, 0.5, 0)), 0.1, 1e-15);
  EXPECT_NEAR(signedDistanceToHullXY(p, hull, V(3, 0.5, 0)), -1.0, 1e-15);  // outside, facing an edge
  EXPECT_NEAR(signedDistanceToHullXY(p, hull, V(3, 2, 0)), -std::sqrt(2.0), 1e-15);  // outside a corner
}

TEST(SupportPolygon, DegenerateSetsHaveNoInside) {
  const std::vector<V> seg = {V(0, 0, 0), V(1, 0, 0), V(1, 0, 0)};
  const std::vector<int> hull = convexHullXY(seg);
  EXPECT_EQ(hull.size(), 2u);
  EXPECT_NEAR(signedDistanceToHullXY(seg, hull, V(0.5, 0.0, 0)), 0.0, 1e-15);
  EXPECT_NEAR(signedDistanceToHullXY(seg, hull, V(0.5, 0.2, 0)), -0.2, 1e-15);
  EXPECT_TRUE(std::isinf(signedDistanceToHullXY({}, {}, V::Zero())));
}

}  // namespace

#pragma once
// The support polygon of a set of contact points: the convex hull of their projections on a
// horizontal ground plane, and whether a point (the centre of mass's ground projection) lies in it.
#include <vector>

#include <Eigen/Core>

namespace contacto::viewer {

/// Indices of the convex hull of the points' (x, y), counter-clockwise, no collinear vertices
/// (Andrew's monotone chain). Fewer than 3 distinct points: the distinct ones (a point or a segment).
std::vector<int> convexHullXY(const std::vector<Eigen::Vector3d>& points);

/// Signed distance (m) from (x, y) of `p` to the boundary of the convex polygon `hull` (indices
/// into `points`, counter-clockwise): > 0 inside, < 0 outside. A hull of fewer than 3 vertices has
/// no inside: the result is minus the distance to the point or segment.
double signedDistanceToHullXY(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& hull,
                              const Eigen::Vector3d& p);

}  // namespace contacto::viewer

#pragma once
// Everything the browser viewer shows of one `contacto solve` output folder, computed in C++:
// the robot is rebuilt from the scenario embedded in solution.json (as `contacto check` does), the
// link poses follow from trajectory.csv (URDF root pose + joints) by forward kinematics, the
// contact points, forces and normals are forces.csv's, mu is report.json's. The browser only
// interpolates between frames and draws.
//
// Frames are trajectory.csv's rows thinned to at most `frame_rate` per second (the last row is
// always kept); the cone-ratio plot keeps every row.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "contacto/viewer/robot_geometry.hpp"

namespace contacto::viewer {

struct ViewOptions {
  double frame_rate = 50.0;  ///< Hz, at most this many frames per second of motion (> 0)
};

/// One contact point, in forces.csv's column order.
struct ContactPointView {
  std::string contact;
  int index = 0;
  double mu = 0.0;
};

/// A sole outline (every surface of the scenario's contacts file, in contact or not).
struct SoleView {
  std::string name;
  std::size_t link = 0;
  Eigen::Matrix3Xd corners_in_link;  ///< scaled as the scenario's contacts.scale says
  Eigen::Vector3d inward_normal_in_link = Eigen::Vector3d::UnitZ();
  bool in_contact = false;
};

struct ViewData {
  // What was solved (report.json).
  std::string scenario_name, description, robot_name, status, formulation;
  double mass_kg = 0.0, duration_s = 0.0;
  nlohmann::json dense_check;
  std::vector<std::string> link_names;
  RobotGeometry geometry;
  std::vector<SoleView> soles;
  std::vector<ContactPointView> points;
  double ground_z = 0.0;  ///< the lowest contact point at the first frame: the drawn ground plane

  // Per frame (rows of these matrices).
  std::vector<double> frame_times;
  Eigen::MatrixXd anchors;       ///< F x 3A: world positions of geometry.anchors
  Eigen::MatrixXd visual_poses;  ///< F x 7V: world pose (x, y, z, qw, qx, qy, qz) of geometry.visual_links
  Eigen::MatrixXd com;           ///< F x 3: centre of mass
  Eigen::MatrixXd sole_corners;  ///< F x 3C: every sole's corners, soles in order
  Eigen::MatrixXd positions, forces, normals;  ///< F x 3P: forces.csv
  Eigen::MatrixXd cone_ratio;    ///< F x P: |f_t| / (mu f_n), +inf where f_n <= 0
  Eigen::MatrixXd cone_margin;   ///< F x P: mu f_n - |f_t| (N)
  std::vector<std::vector<int>> support_hull;  ///< per frame: indices of points, counter-clockwise
  std::vector<double> com_support_distance;    ///< per frame: signed distance of the CoM's ground projection to the hull edge (> 0 inside)

  // Cone-ratio plot: every row of forces.csv.
  std::vector<double> plot_times;
  Eigen::MatrixXd plot_ratio;  ///< N x P, +inf where f_n <= 0
};

/// Loads an output folder of `contacto solve`. InputError naming the file (and column / field)
/// when a file is missing or malformed or the files do not fit together.
ViewData loadViewData(const std::filesystem::path& dir, const ViewOptions& options = {});

/// The JSON embedded in the page (numbers rounded to what a screen shows: 0.01 mm, 1 mN, 1e-4).
nlohmann::json viewJson(const ViewData& view);

}  // namespace contacto::viewer

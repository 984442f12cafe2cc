#pragma once
// Immutable robot model built from a URDF (urdfdom). Links joined by fixed joints are merged into
// one rigid body (masses and inertias lumped) so that kinematics only walks moving joints; every
// URDF link keeps a frame (body, placement in the body) so users can still name any link.
// Joint coordinates q (size nq) are the non-fixed, non-mimic joints in URDF document order; a
// mimic joint follows q_mimic = multiplier * q_master + offset.
#include <cstddef>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace contacto {

/// URDF joint kinds the model supports (floating/planar joints are rejected at load).
enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/// Name of a joint type as written in URDF ("revolute", ...).
const char* jointTypeName(JointType type);

/// One URDF joint as read (all joints, including fixed and mimic ones), in URDF document order.
struct JointInfo {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent_link, child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< child link frame in the parent link frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();            ///< unit axis, in the joint (child) frame
  double lower = -std::numeric_limits<double>::infinity();    ///< position limits (rad or m); +-inf if none
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();  ///< |velocity| limit; inf if none / zero in URDF
  double effort = std::numeric_limits<double>::infinity();    ///< |effort| limit; inf if none / zero in URDF
  bool is_mimic = false;
  std::string mimic_joint;   ///< master joint name (as written) if is_mimic
  double multiplier = 1.0;  ///< q = multiplier * q_master + offset (as written)
  double offset = 0.0;
  /// Index into q of the independent coordinate this joint follows (-1 for fixed joints). For a
  /// mimic joint, the master's coordinate, with coordinate_scale/coordinate_bias composed along chains.
  int coordinate = -1;
  double coordinate_scale = 1.0;
  double coordinate_bias = 0.0;
};

/// One URDF link: the frame users name. Its pose is body pose * placement.
struct LinkInfo {
  std::string name;
  std::size_t body = 0;                                          ///< rigid body holding this link
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  ///< link frame in the body frame
  double mass = 0.0;                                             ///< this link's own mass (0 without <inertial>)
};

/// A rigid body: one or more URDF links welded by fixed joints. Frame = its first (top) link's frame.
struct Body {
  std::string name;     ///< name of the top link
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< centre of mass in the body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      ///< rotational inertia about com, body axes
};

/// A moving joint between two bodies, oriented as in the URDF (parent -> child).
struct Edge {
  std::size_t parent_body = 0, child_body = 0;
  std::size_t joint = 0;  ///< index into Model::joints()
  bool prismatic = false;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  ///< joint frame (= child body frame at q = 0) in the parent body frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();              ///< unit axis in the joint frame
  int coordinate = 0;    ///< index into q
  double scale = 1.0;    ///< joint value = scale * q[coordinate] + bias (mimic joints)
  double bias = 0.0;
};

/// A point attached to a link: the contact points of the force layer, markers of the IK.
struct LinkPoint {
  std::size_t link = 0;                              ///< Model::linkIndex(name)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< coordinates in the link frame
};

/// Immutable robot model. Build with fromUrdfFile / fromUrdfString; share by const reference.
class Model {
 public:
  /// Parses a URDF file. Throws InputError (naming the file, link or joint) on bad input.
  static Model fromUrdfFile(const std::string& path);
  /// Parses URDF text; source_name is used in error messages (e.g. the file it came from).
  static Model fromUrdfString(const std::string& xml, const std::string& source_name = "<urdf string>");

  const std::string& name() const { return name_; }
  const std::string& sourceName() const { return source_; }

  /// Number of independent joint coordinates (non-fixed, non-mimic joints, URDF order).
  int nq() const { return static_cast<int>(coordinate_names_.size()); }
  /// Names of the independent joints, index = coordinate in q.
  const std::vector<std::string>& jointNames() const { return coordinate_names_; }
  /// Coordinate index of an independent joint; throws InputError for unknown, fixed or mimic joints.
  int jointIndex(const std::string& name) const;
  /// True if `name` is an independent joint (has a coordinate).
  bool hasJoint(const std::string& name) const { return coordinate_index_.count(name) != 0; }

  /// All URDF joints (fixed and mimic included), in URDF document order.
  const std::vector<JointInfo>& joints() const { return joints_; }
  /// Index into joints() of any URDF joint; throws InputError if unknown.
  std::size_t urdfJointIndex(const std::string& name) const;

  /// All URDF links (frames), in URDF document order.
  const std::vector<LinkInfo>& links() const { return links_; }
  std::size_t nlinks() const { return links_.size(); }
  /// Index of a link frame; throws InputError naming the model source if unknown.
  std::size_t linkIndex(const std::string& name) const;
  bool hasLink(const std::string& name) const { return link_index_.count(name) != 0; }
  const std::string& linkName(std::size_t link) const { return links_.at(link).name; }
  /// Convenience: a point given in the frame of the named link.
  LinkPoint linkPoint(const std::string& link, const Eigen::Vector3d& point) const {
    return {linkIndex(link), point};
  }

  /// Rigid bodies after merging fixed joints; body 0 holds the URDF root link.
  const std::vector<Body>& bodies() const { return bodies_; }
  std::size_t nbodies() const { return bodies_.size(); }
  /// Moving joints between bodies (revolute, continuous, prismatic; mimic included).
  const std::vector<Edge>& edges() const { return edges_; }

  /// Name and index of the URDF's root link (the floating-base link of the URDF).
  const std::string& urdfRootLink() const { return links_[urdf_root_].name; }
  std::size_t urdfRootLinkIndex() const { return urdf_root_; }

  /// Limits of the independent coordinates (size nq). Continuous joints: -inf / +inf.
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_; }
  const Eigen::VectorXd& effortLimits() const { return effort_; }

  double totalMass() const { return total_mass_; }
  /// Gravity acceleration in the world frame [m/s^2] (as Pinocchio's model.gravity): (0, 0, -9.81).
  const Eigen::Vector3d& gravity() const { return gravity_; }
  /// The robot's weight |g| * total mass [N] (the scale of every contact force).
  double weight() const { return total_mass_ * gravity_.norm(); }
  /// The all-zero posture (size nq).
  Eigen::VectorXd neutral() const { return Eigen::VectorXd::Zero(nq()); }

 private:
  Model() = default;
  friend struct ModelBuilder;

  std::string name_, source_;
  std::vector<JointInfo> joints_;
  std::vector<LinkInfo> links_;
  std::vector<Body> bodies_;
  std::vector<Edge> edges_;
  std::vector<std::string> coordinate_names_;
  std::unordered_map<std::string, int> coordinate_index_;
  std::unordered_map<std::string, std::size_t> joint_index_, link_index_;
  std::size_t urdf_root_ = 0;
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
  double total_mass_ = 0.0;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
};

}  // namespace contacto

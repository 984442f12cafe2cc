// Model construction from URDF: urdfdom parses, tinyxml gives the document order of links and
// joints (urdfdom keeps them in name-sorted maps), then fixed joints are merged into bodies.
#include "contacto/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"
#include "contacto/core/number_text.hpp"

namespace contacto {

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Fixed: return "fixed";
  }
  return "?";
}

namespace {

/// Collects urdfdom's console_bridge messages so they can go into the InputError text.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

struct HandlerScope {
  explicit HandlerScope(console_bridge::OutputHandler* h) { console_bridge::useOutputHandler(h); }
  ~HandlerScope() { console_bridge::restorePreviousOutputHandler(); }
  HandlerScope(const HandlerScope&) = delete;
  HandlerScope& operator=(const HandlerScope&) = delete;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond qn(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  T.linear() = qn.normalized().toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

/// Names of the top-level <link> / <joint> elements, in document order.
void documentOrder(const std::string& xml, const std::string& source, std::vector<std::string>& links,
                   std::vector<std::string>& joints) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) throw InputError(source + ": malformed XML: " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(source + ": no <robot> element");
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    if (const char* n = e->Attribute("name")) links.emplace_back(n);
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    if (const char* n = e->Attribute("name")) joints.emplace_back(n);
}

/// urdfdom silently drops an <inertial> whose numbers do not parse ("nan", "inf", "1,5": the link
/// then has no mass) or reads them as 0, so the raw attributes are checked here first.
void checkInertialNumbers(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;  // reported with the XML parser's message by documentOrder()
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const TiXmlElement* inertial = link->FirstChildElement("inertial");
    if (!inertial) continue;
    const char* name = link->Attribute("name");
    const std::string where = source + ": link '" + (name ? name : "?") + "': <inertial>";
    auto requireNumbers = [&](const TiXmlElement* e, const char* element, const char* attribute, int count) {
      if (!e) return;
      const char* text = e->Attribute(attribute);
      if (!text) return;  // a missing attribute is urdfdom's to report
      const char* p = text;
      for (int i = 0; i < count; ++i) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || !std::isfinite(v))
          throw InputError(where + " <" + element + " " + attribute + "=\"" + text + "\">: expected " +
                           (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers"));
        p = end;
      }
      while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
      if (*p != '\0')
        throw InputError(where + " <" + element + " " + attribute + "=\"" + text + "\">: expected " +
                         (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers"));
    };
    requireNumbers(inertial->FirstChildElement("mass"), "mass", "value", 1);
    for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
      requireNumbers(inertial->FirstChildElement("inertia"), "inertia", a, 1);
    requireNumbers(inertial->FirstChildElement("origin"), "origin", "xyz", 3);
    requireNumbers(inertial->FirstChildElement("origin"), "origin", "rpy", 3);
  }
}

bool finiteAll(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

std::string num(double v) { return formatDouble(v, "%.10g"); }

/// Bounds of a URDF's numbers: beyond them the numbers are not a robot's and would overflow later
/// (an inertial origin of 1e308 m made the IK's minimizer meet infinities).
constexpr double kMaxUrdfLength = 1e4;  ///< [m] joint and inertial origins
constexpr double kMaxUrdfMass = 1e6;    ///< [kg] one link
/// Element nesting a URDF may have (robot > link > visual > geometry > mesh is 5): deeper text is
/// refused before tinyxml, whose recursive parser overflowed the stack on thousands of levels.
constexpr int kMaxUrdfNesting = 64;

bool withinLength(std::initializer_list<double> xyz) {
  for (double v : xyz)
    if (!(std::abs(v) <= kMaxUrdfLength)) return false;
  return true;
}

/// Element nesting depth of XML text (comments, CDATA, declarations and quoted attribute values
/// skipped); stops counting past `limit`.
int xmlNestingDepth(const std::string& xml, int limit) {
  int depth = 0, max_depth = 0;
  std::size_t i = 0;
  const auto skipTo = [&](const char* end) {
    const std::size_t e = xml.find(end, i);
    i = e == std::string::npos ? xml.size() : e + std::strlen(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skipTo("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skipTo("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skipTo("?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skipTo(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skipTo(">");
    } else {
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      const bool self_closing = j < xml.size() && xml[j - 1] == '/';
      if (!self_closing && ++depth > max_depth) max_depth = depth;
      if (max_depth > limit) return max_depth;
      i = j + 1;
    }
  }
  return max_depth;
}

/// Bounds what tinyxml is handed: size, encoding and nesting depth.
void checkUrdfText(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxUrdfBytes)
    throw InputError(source + ": URDF text of " + std::to_string(xml.size()) + " bytes; at most " +
                     std::to_string(kMaxUrdfBytes) + " accepted");
  requireTextEncoding(xml, source);
  if (xmlNestingDepth(xml, kMaxUrdfNesting) > kMaxUrdfNesting)
    throw InputError(source + ": XML elements nested more than " + std::to_string(kMaxUrdfNesting) +
                     " deep (a URDF needs about 5)");
}

/// A link's inertia about its centre of mass must be that of a rigid body: symmetric positive
/// semi-definite (a point mass has the zero matrix; a thin rod a zero eigenvalue) with principal
/// moments obeying the triangle inequality I1 + I2 >= I3 (mass can only lie at a distance from an
/// axis if it contributes to the two others). Tolerance relative to the largest moment.
void checkInertia(const Eigen::Matrix3d& I, double mass, const std::string& where) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d e = eig.eigenvalues();  // ascending
  const double scale = std::max(e.cwiseAbs().maxCoeff(), 0.0);
  const double tol = 1e-9 * scale + 1e-15;
  if (e[0] < -tol)
    throw InputError(where + ": inertia is not positive semi-definite (smallest principal moment " + num(e[0]) +
                     " kg m^2; expected >= 0" + (mass > 0 ? ", with a mass of " + num(mass) + " kg" : "") + ")");
  if (e[0] + e[1] < e[2] - tol)
    throw InputError(where + ": principal moments " + num(e[0]) + ", " + num(e[1]) + ", " + num(e[2]) +
                     " kg m^2 violate the triangle inequality (I1 + I2 >= I3 for every rigid body)");
}

}  // namespace

/// Builds a Model from URDF text in steps that each do one thing; the order matters (each step
/// uses what the previous ones filled in). Every walk over the link tree is iterative: a chain of
/// any length is fine (a recursive walk overflowed the stack on a 20,000-link chain).
struct ModelBuilder {
  static Model build(const std::string& xml, const std::string& source);

 private:
  /// Per link: mass, centre of mass and inertia about it (link axes), validated.
  struct LinkInertia {
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  };

  static urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const std::string& source);
  static void addLinks(Model& m, const std::vector<std::string>& order, const urdf::ModelInterface& urdf,
                       const std::string& source);
  static void addJoints(Model& m, const std::vector<std::string>& order, const urdf::ModelInterface& urdf,
                        const std::string& source);
  static JointInfo jointFromUrdf(const urdf::Joint& uj, const std::string& where);
  static void assignCoordinates(Model& m, const std::string& source);
  static void collectLimits(Model& m);
  static std::vector<LinkInertia> readInertias(Model& m, const urdf::ModelInterface& urdf, const std::string& source);
  static void buildBodies(Model& m, const urdf::ModelInterface& urdf, const std::string& source);
  static void lumpInertias(Model& m, const std::vector<LinkInertia>& inertias);
};

Model ModelBuilder::build(const std::string& xml, const std::string& source) {
  checkUrdfText(xml, source);
  checkInertialNumbers(xml, source);
  const urdf::ModelInterfaceSharedPtr urdf = parse(xml, source);
  std::vector<std::string> link_order, joint_order;
  documentOrder(xml, source, link_order, joint_order);
  Model m;
  m.name_ = urdf->getName();
  m.source_ = source;
  addLinks(m, link_order, *urdf, source);
  addJoints(m, joint_order, *urdf, source);
  assignCoordinates(m, source);
  collectLimits(m);
  const std::vector<LinkInertia> inertias = readInertias(m, *urdf, source);
  buildBodies(m, *urdf, source);
  lumpInertias(m, inertias);
  return m;
}

urdf::ModelInterfaceSharedPtr ModelBuilder::parse(const std::string& xml, const std::string& source) {
  CapturingHandler handler;
  urdf::ModelInterfaceSharedPtr urdf;
  {
    HandlerScope scope(&handler);
    urdf = urdf::parseURDF(xml);
  }
  if (!urdf) {
    // tinyxml first: a plain XML error gets the XML parser's message.
    std::vector<std::string> l, j;
    documentOrder(xml, source, l, j);
    throw InputError(source + ": invalid URDF" + (handler.messages.empty() ? "" : ": " + handler.messages));
  }
  return urdf;
}

void ModelBuilder::addLinks(Model& m, const std::vector<std::string>& order, const urdf::ModelInterface& urdf,
                            const std::string& source) {
  for (const std::string& name : order) {
    if (m.link_index_.count(name)) continue;
    m.link_index_[name] = m.links_.size();
    LinkInfo info;
    info.name = name;
    m.links_.push_back(info);
  }
  for (const auto& [name, link] : urdf.links_)
    if (!m.link_index_.count(name)) throw InputError(source + ": link '" + name + "' not found in the document");
}

JointInfo ModelBuilder::jointFromUrdf(const urdf::Joint& uj, const std::string& where) {
  JointInfo j;
  j.name = uj.name;
  switch (uj.type) {
    case urdf::Joint::REVOLUTE: j.type = JointType::Revolute; break;
    case urdf::Joint::CONTINUOUS: j.type = JointType::Continuous; break;
    case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
    case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
    default: throw InputError(where + ": unsupported joint type (expected revolute, continuous, prismatic or fixed)");
  }
  j.parent_link = uj.parent_link_name;
  j.child_link = uj.child_link_name;
  const auto& pp = uj.parent_to_joint_origin_transform;
  if (!finiteAll({pp.position.x, pp.position.y, pp.position.z, pp.rotation.x, pp.rotation.y, pp.rotation.z,
                  pp.rotation.w}))
    throw InputError(where + ": non-finite <origin>");
  if (!withinLength({pp.position.x, pp.position.y, pp.position.z}))
    throw InputError(where + ": <origin xyz> farther than " + num(kMaxUrdfLength) + " m (expected a robot's size)");
  j.origin = toIsometry(pp);
  if (j.type == JointType::Fixed) return j;
  const Eigen::Vector3d a(uj.axis.x, uj.axis.y, uj.axis.z);
  if (!finiteAll({a.x(), a.y(), a.z()}) || a.norm() < 1e-12)
    throw InputError(where + ": <axis> must be a finite non-zero vector");
  j.axis = a.normalized();
  if (uj.limits) {
    const auto& lim = *uj.limits;
    if (!finiteAll({lim.lower, lim.upper, lim.velocity, lim.effort})) throw InputError(where + ": non-finite <limit>");
    if (j.type != JointType::Continuous) {
      if (lim.lower > lim.upper)
        throw InputError(where + ": <limit> lower " + num(lim.lower) + " > upper " + num(lim.upper));
      j.lower = lim.lower;
      j.upper = lim.upper;
    }
    if (lim.velocity < 0 || lim.effort < 0)
      throw InputError(where + ": negative velocity or effort <limit> (expected >= 0)");
    j.velocity = lim.velocity;
    j.effort = lim.effort;
  }
  if (uj.mimic) {
    j.is_mimic = true;
    j.mimic_joint = uj.mimic->joint_name;
    j.multiplier = uj.mimic->multiplier;
    j.offset = uj.mimic->offset;
    if (!finiteAll({j.multiplier, j.offset})) throw InputError(where + ": non-finite <mimic> multiplier/offset");
  }
  return j;
}

void ModelBuilder::addJoints(Model& m, const std::vector<std::string>& order, const urdf::ModelInterface& urdf,
                             const std::string& source) {
  for (const std::string& name : order) {
    if (m.joint_index_.count(name)) continue;
    const auto it = urdf.joints_.find(name);
    if (it == urdf.joints_.end()) continue;
    const std::string where = source + ": joint '" + name + "'";
    JointInfo j = jointFromUrdf(*it->second, where);
    if (!m.link_index_.count(j.parent_link)) throw InputError(where + ": unknown parent link '" + j.parent_link + "'");
    if (!m.link_index_.count(j.child_link)) throw InputError(where + ": unknown child link '" + j.child_link + "'");
    m.joint_index_[name] = m.joints_.size();
    m.joints_.push_back(std::move(j));
  }
  if (m.joints_.size() != urdf.joints_.size())
    throw InputError(source + ": some <joint> elements are not top-level children of <robot>");
}

void ModelBuilder::assignCoordinates(Model& m, const std::string& source) {
  // Independent coordinates in URDF order, then every mimic joint takes its master's, following the
  // mimic chain iteratively (a chain longer than the joint count is a cycle).
  for (JointInfo& j : m.joints_) {
    if (j.type == JointType::Fixed || j.is_mimic) continue;
    j.coordinate = static_cast<int>(m.coordinate_names_.size());
    m.coordinate_index_[j.name] = j.coordinate;
    m.coordinate_names_.push_back(j.name);
  }
  for (std::size_t start = 0; start < m.joints_.size(); ++start) {
    std::vector<std::size_t> chain;  // unresolved mimic joints, each mimicking the next
    for (std::size_t ji = start; m.joints_[ji].coordinate < 0 && m.joints_[ji].type != JointType::Fixed;) {
      const JointInfo& j = m.joints_[ji];
      const std::string where = source + ": joint '" + j.name + "'";
      if (chain.size() > m.joints_.size()) throw InputError(where + ": cyclic <mimic> chain");
      const auto it = m.joint_index_.find(j.mimic_joint);
      if (it == m.joint_index_.end()) throw InputError(where + ": <mimic> of unknown joint '" + j.mimic_joint + "'");
      if (m.joints_[it->second].type == JointType::Fixed)
        throw InputError(where + ": <mimic> of fixed joint '" + j.mimic_joint + "' (expected a moving joint)");
      chain.push_back(ji);
      ji = it->second;
    }
    for (auto c = chain.rbegin(); c != chain.rend(); ++c) {
      JointInfo& j = m.joints_[*c];
      const JointInfo& master = m.joints_[m.joint_index_.at(j.mimic_joint)];
      j.coordinate = master.coordinate;
      j.coordinate_scale = j.multiplier * master.coordinate_scale;
      j.coordinate_bias = j.multiplier * master.coordinate_bias + j.offset;
    }
  }
}

void ModelBuilder::collectLimits(Model& m) {
  const int nq = m.nq();
  m.lower_.resize(nq);
  m.upper_.resize(nq);
  m.velocity_.resize(nq);
  m.effort_.resize(nq);
  for (const JointInfo& j : m.joints_) {
    if (j.type == JointType::Fixed || j.is_mimic) continue;
    m.lower_[j.coordinate] = j.lower;
    m.upper_[j.coordinate] = j.upper;
    m.velocity_[j.coordinate] = j.velocity;
    m.effort_[j.coordinate] = j.effort;
  }
}

std::vector<ModelBuilder::LinkInertia> ModelBuilder::readInertias(Model& m, const urdf::ModelInterface& urdf,
                                                                 const std::string& source) {
  std::vector<LinkInertia> inertias(m.links_.size());
  for (std::size_t li = 0; li < m.links_.size(); ++li) {
    const std::string& name = m.links_[li].name;
    const urdf::LinkConstSharedPtr ul = urdf.getLink(name);
    if (!ul || !ul->inertial) continue;
    const urdf::Inertial& in = *ul->inertial;
    const std::string where = source + ": link '" + name + "': <inertial>";
    if (!finiteAll({in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz, in.origin.position.x,
                    in.origin.position.y, in.origin.position.z}))
      throw InputError(where + ": non-finite value");
    if (in.mass < 0) throw InputError(where + ": negative mass " + num(in.mass) + " (expected >= 0)");
    if (in.mass > kMaxUrdfMass)
      throw InputError(where + ": mass " + num(in.mass) + " kg (expected at most " + num(kMaxUrdfMass) + " kg)");
    if (!withinLength({in.origin.position.x, in.origin.position.y, in.origin.position.z}))
      throw InputError(where + ": <origin xyz> farther than " + num(kMaxUrdfLength) + " m (expected a robot's size)");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    checkInertia(I, in.mass, where);
    const Eigen::Isometry3d T = toIsometry(in.origin);
    inertias[li].mass = in.mass;
    inertias[li].com = T.translation();
    inertias[li].inertia = T.linear() * I * T.linear().transpose();
    m.links_[li].mass = in.mass;
  }
  return inertias;
}

void ModelBuilder::buildBodies(Model& m, const urdf::ModelInterface& urdf, const std::string& source) {
  // Walk the link tree from the root (an explicit stack), merging links joined by fixed joints into
  // one rigid body and making an edge of every moving joint.
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) throw InputError(source + ": no root link");
  m.urdf_root_ = m.link_index_.at(root->name);
  std::vector<std::vector<std::size_t>> child_joints(m.links_.size());
  for (std::size_t ji = 0; ji < m.joints_.size(); ++ji)
    child_joints[m.link_index_.at(m.joints_[ji].parent_link)].push_back(ji);
  m.bodies_.clear();
  Body root_body;
  root_body.name = m.links_[m.urdf_root_].name;
  m.bodies_.push_back(root_body);
  m.links_[m.urdf_root_].body = 0;
  m.links_[m.urdf_root_].placement = Eigen::Isometry3d::Identity();
  std::vector<bool> visited(m.links_.size(), false);
  visited[m.urdf_root_] = true;
  // Depth-first, children in document order (the order a recursive walk had): (link, next child).
  std::vector<std::pair<std::size_t, std::size_t>> stack{{m.urdf_root_, 0}};
  while (!stack.empty()) {
    const std::size_t li = stack.back().first;
    if (stack.back().second == child_joints[li].size()) {
      stack.pop_back();
      continue;
    }
    const std::size_t ji = child_joints[li][stack.back().second++];
    const JointInfo& j = m.joints_[ji];
    const std::size_t ci = m.link_index_.at(j.child_link);
    if (visited[ci]) throw InputError(source + ": link '" + j.child_link + "' is reached twice (a kinematic loop)");
    visited[ci] = true;
    const LinkInfo& parent = m.links_[li];
    LinkInfo& child = m.links_[ci];
    if (j.type == JointType::Fixed) {
      child.body = parent.body;
      child.placement = parent.placement * j.origin;
    } else {
      Body b;
      b.name = child.name;
      child.body = m.bodies_.size();
      child.placement = Eigen::Isometry3d::Identity();
      m.bodies_.push_back(b);
      Edge e;
      e.parent_body = parent.body;
      e.child_body = child.body;
      e.joint = ji;
      e.prismatic = j.type == JointType::Prismatic;
      e.placement = parent.placement * j.origin;
      e.axis = j.axis;
      e.coordinate = j.coordinate;
      e.scale = j.coordinate_scale;
      e.bias = j.coordinate_bias;
      m.edges_.push_back(e);
    }
    stack.emplace_back(ci, 0);
  }
  for (std::size_t li = 0; li < m.links_.size(); ++li)
    if (!visited[li]) throw InputError(source + ": link '" + m.links_[li].name + "' is not connected to the root link");
}

void ModelBuilder::lumpInertias(Model& m, const std::vector<LinkInertia>& inertias) {
  // Parallel-axis theorem: each body's mass, centre of mass and inertia from its links'.
  std::vector<double> mass(m.bodies_.size(), 0.0);
  std::vector<Eigen::Vector3d> first(m.bodies_.size(), Eigen::Vector3d::Zero());
  for (std::size_t li = 0; li < m.links_.size(); ++li) {
    const LinkInertia& in = inertias[li];
    if (in.mass == 0) continue;
    const std::size_t b = m.links_[li].body;
    mass[b] += in.mass;
    first[b] += in.mass * (m.links_[li].placement * in.com);
  }
  for (std::size_t b = 0; b < m.bodies_.size(); ++b) {
    m.bodies_[b].mass = mass[b];
    m.bodies_[b].com = mass[b] > 0 ? Eigen::Vector3d(first[b] / mass[b]) : Eigen::Vector3d::Zero();
  }
  for (std::size_t li = 0; li < m.links_.size(); ++li) {
    const LinkInertia& in = inertias[li];
    Body& body = m.bodies_[m.links_[li].body];
    const Eigen::Matrix3d R = m.links_[li].placement.linear();
    const Eigen::Vector3d d = m.links_[li].placement * in.com - body.com;
    body.inertia += R * in.inertia * R.transpose() +
                    in.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  for (Body& b : m.bodies_) b.inertia = 0.5 * (b.inertia + b.inertia.transpose());
  m.total_mass_ = 0;
  for (const Body& b : m.bodies_) m.total_mass_ += b.mass;
}

Model Model::fromUrdfString(const std::string& xml, const std::string& source_name) {
  return ModelBuilder::build(xml, source_name);
}

Model Model::fromUrdfFile(const std::string& path) {
  return ModelBuilder::build(readInputFile(path, "URDF file", kMaxUrdfBytes), path);
}

int Model::jointIndex(const std::string& name) const {
  auto it = coordinate_index_.find(name);
  if (it != coordinate_index_.end()) return it->second;
  auto jt = joint_index_.find(name);
  if (jt != joint_index_.end()) {
    const JointInfo& j = joints_[jt->second];
    throw InputError(source_ + ": joint '" + name + "' has no coordinate (" +
                     (j.is_mimic ? "mimic of '" + j.mimic_joint + "'" : std::string("fixed joint")) + ")");
  }
  throw InputError(source_ + ": unknown joint '" + name + "'");
}

std::size_t Model::urdfJointIndex(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) throw InputError(source_ + ": unknown joint '" + name + "'");
  return it->second;
}

std::size_t Model::linkIndex(const std::string& name) const {
  auto it = link_index_.find(name);
  if (it == link_index_.end()) throw InputError(source_ + ": unknown link '" + name + "'");
  return it->second;
}

}  // namespace contacto

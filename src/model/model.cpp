// Model construction from URDF: urdfdom parses, tinyxml gives the document order of links and
// joints (urdfdom keeps them in name-sorted maps), then fixed joints are merged into bodies.
#include "contacto/model/model.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "contacto/core/error.hpp"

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

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

struct ModelBuilder {
  static Model build(const std::string& xml, const std::string& source);
};

Model ModelBuilder::build(const std::string& xml, const std::string& source) {
  checkInertialNumbers(xml, source);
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
  std::vector<std::string> link_order, joint_order;
  documentOrder(xml, source, link_order, joint_order);

  Model m;
  m.name_ = urdf->getName();
  m.source_ = source;

  // ---- links (frames) in document order ----
  for (const std::string& name : link_order) {
    if (m.linkIndex_.count(name)) continue;
    m.linkIndex_[name] = m.links_.size();
    LinkInfo info;
    info.name = name;
    m.links_.push_back(info);
  }
  for (const auto& [name, link] : urdf->links_)
    if (!m.linkIndex_.count(name)) throw InputError(source + ": link '" + name + "' not found in the document");

  // ---- joints in document order ----
  for (const std::string& name : joint_order) {
    if (m.jointIndex_.count(name)) continue;
    auto it = urdf->joints_.find(name);
    if (it == urdf->joints_.end()) continue;
    const urdf::Joint& uj = *it->second;
    const std::string where = source + ": joint '" + name + "'";
    JointInfo j;
    j.name = name;
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::Revolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::Continuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::Fixed; break;
      default:
        throw InputError(where + ": unsupported joint type (expected revolute, continuous, prismatic or fixed)");
    }
    j.parentLink = uj.parent_link_name;
    j.childLink = uj.child_link_name;
    if (!m.linkIndex_.count(j.parentLink)) throw InputError(where + ": unknown parent link '" + j.parentLink + "'");
    if (!m.linkIndex_.count(j.childLink)) throw InputError(where + ": unknown child link '" + j.childLink + "'");
    const auto& pp = uj.parent_to_joint_origin_transform;
    if (!finiteAll({pp.position.x, pp.position.y, pp.position.z, pp.rotation.x, pp.rotation.y, pp.rotation.z,
                    pp.rotation.w}))
      throw InputError(where + ": non-finite <origin>");
    j.origin = toIsometry(pp);
    if (j.type != JointType::Fixed) {
      Eigen::Vector3d a(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!finiteAll({a.x(), a.y(), a.z()}) || a.norm() < 1e-12)
        throw InputError(where + ": <axis> must be a finite non-zero vector");
      j.axis = a.normalized();
      if (uj.limits) {
        const auto& lim = *uj.limits;
        if (!finiteAll({lim.lower, lim.upper, lim.velocity, lim.effort}))
          throw InputError(where + ": non-finite <limit>");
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
        j.isMimic = true;
        j.mimicJoint = uj.mimic->joint_name;
        j.multiplier = uj.mimic->multiplier;
        j.offset = uj.mimic->offset;
        if (!finiteAll({j.multiplier, j.offset})) throw InputError(where + ": non-finite <mimic> multiplier/offset");
      }
    }
    m.jointIndex_[name] = m.joints_.size();
    m.joints_.push_back(j);
  }
  if (m.joints_.size() != urdf->joints_.size())
    throw InputError(source + ": some <joint> elements are not top-level children of <robot>");

  // ---- independent coordinates (URDF order), then mimic resolution ----
  for (JointInfo& j : m.joints_) {
    if (j.type == JointType::Fixed || j.isMimic) continue;
    j.coordinate = static_cast<int>(m.coordinateNames_.size());
    m.coordinateIndex_[j.name] = j.coordinate;
    m.coordinateNames_.push_back(j.name);
  }
  std::function<void(std::size_t, int)> resolve = [&](std::size_t ji, int depth) {
    JointInfo& j = m.joints_[ji];
    if (j.coordinate >= 0 || j.type == JointType::Fixed) return;
    const std::string where = source + ": joint '" + j.name + "'";
    if (depth > static_cast<int>(m.joints_.size())) throw InputError(where + ": cyclic <mimic> chain");
    auto it = m.jointIndex_.find(j.mimicJoint);
    if (it == m.jointIndex_.end()) throw InputError(where + ": <mimic> of unknown joint '" + j.mimicJoint + "'");
    JointInfo& master = m.joints_[it->second];
    if (master.type == JointType::Fixed)
      throw InputError(where + ": <mimic> of fixed joint '" + j.mimicJoint + "' (expected a moving joint)");
    resolve(it->second, depth + 1);
    j.coordinate = master.coordinate;
    j.coordinateScale = j.multiplier * master.coordinateScale;
    j.coordinateBias = j.multiplier * master.coordinateBias + j.offset;
  };
  for (std::size_t ji = 0; ji < m.joints_.size(); ++ji) resolve(ji, 0);

  const int nq = m.nq();
  m.lower_.resize(nq);
  m.upper_.resize(nq);
  m.velocity_.resize(nq);
  m.effort_.resize(nq);
  for (const JointInfo& j : m.joints_) {
    if (j.type == JointType::Fixed || j.isMimic) continue;
    m.lower_[j.coordinate] = j.lower;
    m.upper_[j.coordinate] = j.upper;
    m.velocity_[j.coordinate] = j.velocity;
    m.effort_[j.coordinate] = j.effort;
  }

  // ---- link inertias (link frame), validated ----
  struct LinkInertia {
    double mass = 0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, link axes
  };
  std::vector<LinkInertia> inertias(m.links_.size());
  for (std::size_t li = 0; li < m.links_.size(); ++li) {
    const std::string& name = m.links_[li].name;
    const urdf::LinkConstSharedPtr ul = urdf->getLink(name);
    if (!ul || !ul->inertial) continue;
    const urdf::Inertial& in = *ul->inertial;
    const std::string where = source + ": link '" + name + "'";
    if (!finiteAll({in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz, in.origin.position.x,
                    in.origin.position.y, in.origin.position.z}))
      throw InputError(where + ": non-finite <inertial> value");
    if (in.mass < 0) throw InputError(where + ": negative mass " + num(in.mass) + " (expected >= 0)");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I, Eigen::EigenvaluesOnly);
    const double min_eig = eig.eigenvalues().minCoeff();
    if (in.mass > 0 && !(min_eig > 0))
      throw InputError(where + ": inertia is not positive definite (smallest eigenvalue " + num(min_eig) +
                       "; expected > 0 for a link with mass " + num(in.mass) + ")");
    if (in.mass == 0 && min_eig < -1e-12)
      throw InputError(where + ": inertia is not positive semi-definite (smallest eigenvalue " + num(min_eig) + ")");
    const Eigen::Isometry3d T = toIsometry(in.origin);
    inertias[li].mass = in.mass;
    inertias[li].com = T.translation();
    inertias[li].inertia = T.linear() * I * T.linear().transpose();
    m.links_[li].mass = in.mass;
  }

  // ---- bodies: walk the link tree from the root, merging fixed joints ----
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw InputError(source + ": no root link");
  m.urdfRoot_ = m.linkIndex_.at(root->name);
  std::vector<std::vector<std::size_t>> child_joints(m.links_.size());
  std::vector<int> parent_joint(m.links_.size(), -1);
  for (std::size_t ji = 0; ji < m.joints_.size(); ++ji) {
    const std::size_t p = m.linkIndex_.at(m.joints_[ji].parentLink), c = m.linkIndex_.at(m.joints_[ji].childLink);
    child_joints[p].push_back(ji);
    parent_joint[c] = static_cast<int>(ji);
  }
  m.bodies_.clear();
  Body root_body;
  root_body.name = m.links_[m.urdfRoot_].name;
  m.bodies_.push_back(root_body);
  m.links_[m.urdfRoot_].body = 0;
  m.links_[m.urdfRoot_].placement = Eigen::Isometry3d::Identity();
  std::vector<bool> visited(m.links_.size(), false);
  std::function<void(std::size_t)> walk = [&](std::size_t li) {
    visited[li] = true;
    for (std::size_t ji : child_joints[li]) {
      const JointInfo& j = m.joints_[ji];
      const std::size_t ci = m.linkIndex_.at(j.childLink);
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
        e.parentBody = parent.body;
        e.childBody = child.body;
        e.joint = ji;
        e.prismatic = j.type == JointType::Prismatic;
        e.placement = parent.placement * j.origin;
        e.axis = j.axis;
        e.coordinate = j.coordinate;
        e.scale = j.coordinateScale;
        e.bias = j.coordinateBias;
        m.edges_.push_back(e);
      }
      walk(ci);
    }
  };
  walk(m.urdfRoot_);
  for (std::size_t li = 0; li < m.links_.size(); ++li)
    if (!visited[li]) throw InputError(source + ": link '" + m.links_[li].name + "' is not connected to the root link");

  // ---- lump inertias into bodies (parallel-axis theorem) ----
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
  m.totalMass_ = 0;
  for (const Body& b : m.bodies_) m.totalMass_ += b.mass;
  return m;
}

Model Model::fromUrdfString(const std::string& xml, const std::string& source_name) {
  return ModelBuilder::build(xml, source_name);
}

Model Model::fromUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open URDF file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("cannot read URDF file '" + path + "'");
  return ModelBuilder::build(ss.str(), path);
}

int Model::jointIndex(const std::string& name) const {
  auto it = coordinateIndex_.find(name);
  if (it != coordinateIndex_.end()) return it->second;
  auto jt = jointIndex_.find(name);
  if (jt != jointIndex_.end()) {
    const JointInfo& j = joints_[jt->second];
    throw InputError(source_ + ": joint '" + name + "' has no coordinate (" +
                     (j.isMimic ? "mimic of '" + j.mimicJoint + "'" : std::string("fixed joint")) + ")");
  }
  throw InputError(source_ + ": unknown joint '" + name + "'");
}

std::size_t Model::urdfJointIndex(const std::string& name) const {
  auto it = jointIndex_.find(name);
  if (it == jointIndex_.end()) throw InputError(source_ + ": unknown joint '" + name + "'");
  return it->second;
}

std::size_t Model::linkIndex(const std::string& name) const {
  auto it = linkIndex_.find(name);
  if (it == linkIndex_.end()) throw InputError(source_ + ": unknown link '" + name + "'");
  return it->second;
}

}  // namespace contacto

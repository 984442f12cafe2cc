#include "contacto/motion/motion_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/input_file.hpp"
#include "contacto/core/number_text.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/motion/whole_body_ik.hpp"

namespace contacto {

const std::vector<std::string>& motionCsvBaseColumns() {
  static const std::vector<std::string> names{"base.x", "base.y", "base.z", "base.qw", "base.qx", "base.qy", "base.qz"};
  return names;
}

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

[[noreturn]] void fail(const std::string& source, int line, int column, const std::string& what) {
  std::string where = source + ":" + std::to_string(line);
  if (column > 0) where += ":" + std::to_string(column);
  throw InputError(where + ": " + what);
}

std::string formatNumber(double v) { return formatDouble(v, "%.17g"); }


/// Numbers in messages: enough digits to read, not the 17 of the file format.
std::string shortNumber(double v) { return formatDouble(v, "%.9g"); }

}  // namespace

namespace {
// Bounds of a CSV motion (the scenario's own bounds: io/input_limits.hpp): beyond them the fit and
// the force problem would run out of memory or time instead of failing with a message.
constexpr double kMaxCsvTime = 1e6;           ///< [s] |t| of any sample
constexpr double kMaxCsvDuration = 600.0;     ///< [s] last - first sample time
constexpr double kMaxCsvBaseDistance = 1e3;   ///< [m] base.x, base.y, base.z
}  // namespace

MotionCsvData parseMotionCsv(const Model& model, const std::string& text, const std::string& source,
                             const MotionCsvReadOptions& options) {
  const int nq = model.nq();
  if (options.default_posture.size() != 0 && options.default_posture.size() != nq)
    throw InputError(source + ": default posture has " + std::to_string(options.default_posture.size()) +
                     " entries, the model has nq = " + std::to_string(nq));
  if (text.size() > kMaxCsvBytes)
    throw InputError(source + ": motion CSV larger than " + std::to_string(kMaxCsvBytes) + " bytes");
  requireTextEncoding(text, source);
  std::istringstream in(withoutUtf8Bom(text));
  std::string line;
  int line_no = 0;
  // Header: first non-empty line.
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) {
      header = splitCells(line);
      break;
    }
  }
  if (header.empty()) fail(source, 0, 0, "empty file: expected a header `t,<joint names...>`");
  const int header_line = line_no;
  if (header[0] != "t") fail(source, header_line, 1, "first column must be `t` (time), got '" + header[0] + "'");

  const auto& base_names = motionCsvBaseColumns();
  std::vector<int> joint_of_column(header.size(), -1);  // coordinate index, or -2 - k for base column k
  std::vector<int> column_of_joint(static_cast<std::size_t>(nq), -1);
  std::vector<int> base_column(7, -1);
  for (std::size_t c = 1; c < header.size(); ++c) {
    const std::string& name = header[c];
    const int col = static_cast<int>(c) + 1;
    bool is_base = false;
    for (int k = 0; k < 7; ++k)
      if (name == base_names[static_cast<std::size_t>(k)]) {
        if (base_column[static_cast<std::size_t>(k)] >= 0) fail(source, header_line, col, "duplicate column '" + name + "'");
        base_column[static_cast<std::size_t>(k)] = static_cast<int>(c);
        joint_of_column[c] = -2 - k;
        is_base = true;
      }
    if (is_base) continue;
    if (!model.hasJoint(name)) {
      std::string why = "unknown joint '" + name + "'";
      for (const auto& j : model.joints())
        if (j.name == name) why += " (it is a " + std::string(j.is_mimic ? "mimic" : "fixed") + " joint: not a coordinate)";
      fail(source, header_line, col, why + " for model '" + model.name() + "'");
    }
    const int j = model.jointIndex(name);
    if (column_of_joint[static_cast<std::size_t>(j)] >= 0) fail(source, header_line, col, "duplicate column '" + name + "'");
    column_of_joint[static_cast<std::size_t>(j)] = static_cast<int>(c);
    joint_of_column[c] = j;
  }
  MotionCsvData out;
  out.source = source;
  int base_count = 0;
  for (int k = 0; k < 7; ++k) base_count += base_column[static_cast<std::size_t>(k)] >= 0;
  if (base_count != 0 && base_count != 7) {
    std::string missing;
    for (int k = 0; k < 7; ++k)
      if (base_column[static_cast<std::size_t>(k)] < 0) missing += " " + base_names[static_cast<std::size_t>(k)];
    fail(source, header_line, 0, "incomplete base columns: missing" + missing + " (give all seven or none)");
  }
  out.has_base = base_count == 7;
  for (int j = 0; j < nq; ++j)
    if (column_of_joint[static_cast<std::size_t>(j)] < 0) {
      if (options.default_posture.size() == 0)
        fail(source, header_line, 0, "no column for joint '" + model.jointNames()[static_cast<std::size_t>(j)] +
                                         "' (every joint needs one unless a default posture is given)");
      out.missing_joints.push_back(model.jointNames()[static_cast<std::size_t>(j)]);
    }

  const Eigen::VectorXd& lo = model.lowerLimits();
  const Eigen::VectorXd& hi = model.upperLimits();
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> times;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto cells = splitCells(line);
    if (cells.size() != header.size())
      fail(source, line_no, 0, "expected " + std::to_string(header.size()) + " columns (as the header), got " +
                                   std::to_string(cells.size()));
    Eigen::VectorXd q = options.default_posture.size() ? options.default_posture : Eigen::VectorXd::Zero(nq);
    double base[7] = {0, 0, 0, 1, 0, 0, 0};
    double t = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int col = static_cast<int>(c) + 1;
      const std::string& cell = cells[c];
      char* end = nullptr;
      errno = 0;
      const double v = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        fail(source, line_no, col, "column '" + header[c] + "': not a number: '" + cell + "'");
      if (!std::isfinite(v)) fail(source, line_no, col, "column '" + header[c] + "': non-finite value '" + cell + "'");
      if (c == 0) {
        t = v;
        if (!(std::abs(t) <= kMaxCsvTime))
          fail(source, line_no, col, "time " + cell + " s: expected |t| <= 1e6 s");
        if (!times.empty() && t - times.front() > kMaxCsvDuration)
          fail(source, line_no, col, "time " + cell + " s: the motion would last more than " +
                                         shortNumber(kMaxCsvDuration) + " s (at most 600 s accepted)");
        if (!times.empty() && !(t > times.back()))
          fail(source, line_no, col, "time " + cell + " is not greater than the previous time " +
                                         shortNumber(times.back()) + " (times must increase strictly)");
        continue;
      }
      const int j = joint_of_column[c];
      if (j >= 0) {
        if (v < lo[j] - options.limit_tolerance || v > hi[j] + options.limit_tolerance)
          fail(source, line_no, col, "joint '" + header[c] + "' = " + cell + " is outside its limits [" +
                                         shortNumber(lo[j]) + ", " + shortNumber(hi[j]) + "]");
        q[j] = v;
      } else {
        if (-2 - j < 3 && !(std::abs(v) <= kMaxCsvBaseDistance))
          fail(source, line_no, col, "column '" + header[c] + "' = " + cell + ": expected a position within 1000 m of the origin");
        base[-2 - j] = v;
      }
    }
    if (out.has_base) {
      const Eigen::Quaterniond quat(base[3], base[4], base[5], base[6]);
      if (std::abs(quat.norm() - 1.0) > 1e-6)
        fail(source, line_no, base_column[3] + 1,
             "base quaternion (qw, qx, qy, qz) has norm " + shortNumber(quat.norm()) + ", expected 1");
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.linear() = quat.normalized().toRotationMatrix();
      T.translation() = Eigen::Vector3d(base[0], base[1], base[2]);
      out.base_poses.push_back(T);
    }
    times.push_back(t);
    rows.push_back(std::move(q));
    out.lines.push_back(line_no);
  }
  if (static_cast<int>(rows.size()) < std::max(2, options.min_samples))
    fail(source, line_no, 0, "too few samples: " + std::to_string(rows.size()) + " data rows, need at least " +
                                 std::to_string(std::max(2, options.min_samples)));
  out.time_offset = times.front();
  out.times.resize(times.size());
  out.q.resize(nq, static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < times.size(); ++i) {
    out.times[i] = times[i] - out.time_offset;
    out.q.col(static_cast<Eigen::Index>(i)) = rows[i];
  }
  return out;
}

MotionCsvData readMotionCsv(const Model& model, const std::string& path, const MotionCsvReadOptions& options) {
  return parseMotionCsv(model, readInputFile(path, "motion CSV", kMaxCsvBytes), path, options);
}

namespace {
/// "file:line: " of data row i (the line is unknown for data not parsed from text).
std::string rowWhere(const MotionCsvData& data, std::size_t i) {
  if (i < data.lines.size()) return data.source + ":" + std::to_string(data.lines[i]) + ": ";
  return data.source + ": data row " + std::to_string(i + 1) + ": ";
}
}  // namespace

FittedCsvMotion fitCsvMotion(const Model& model, const MotionCsvData& data, const MotionCsvLoadOptions& options) {
  if (options.root_link.empty() || !model.hasLink(options.root_link))
    throw InputError(data.source + ": root link '" + options.root_link + "' is not a link of model '" + model.name() + "'");
  Eigen::Isometry3d root_pose = options.root_pose;
  if (data.has_base) {
    // The base columns give the root link's pose at every row: it must not move.
    const FixedRoot base(model, model.urdfRootLink(), Eigen::Isometry3d::Identity());
    Data<double> d(model);
    const std::size_t link = model.linkIndex(options.root_link);
    for (std::size_t i = 0; i < data.times.size(); ++i) {
      forwardKinematics(model, base, d, data.q.col(static_cast<Eigen::Index>(i)));
      // With the URDF root at identity the link pose is T_base_link; the world pose is base * that.
      const Eigen::Isometry3d pose = data.base_poses[i] * toIsometry(framePose(model, d, link));
      if (i == 0) {
        root_pose = pose;
        if (options.has_root_pose) {
          const double dp = (pose.translation() - options.root_pose.translation()).norm();
          const double da = rotationLog(pose.linear() * options.root_pose.linear().transpose()).norm();
          if (dp > options.root_position_tolerance || da > options.root_orientation_tolerance)
            throw InputError(rowWhere(data, i) + "the base columns put root link '" + options.root_link +
                             "' " + shortNumber(dp) + " m / " + shortNumber(da) +
                             " rad away from the given root pose");
        }
        continue;
      }
      const double dp = (pose.translation() - root_pose.translation()).norm();
      const double da = rotationLog(pose.linear() * root_pose.linear().transpose()).norm();
      if (dp > options.root_position_tolerance || da > options.root_orientation_tolerance)
        throw InputError(rowWhere(data, i) + "(t = " + shortNumber(data.times[i] + data.time_offset) +
                         ", data row " + std::to_string(i + 1) + "): root link '" + options.root_link +
                         "' moved by " + shortNumber(dp) + " m / " + shortNumber(da) +
                         " rad from the first row; the root must stay fixed");
    }
  } else if (!options.has_root_pose) {
    throw InputError(data.source + ": no base columns and no root pose given: cannot place root link '" +
                     options.root_link + "' in the world");
  }
  const FixedRoot root(model, options.root_link, root_pose);
  MotionFit fit = [&] {
    try {
      return fitMotionSamples(model, root, data.times, data.q, options.spline, options.fit, data.source,
                              data.time_offset);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.rfind(data.source + ":", 0) == 0) throw;
      throw InputError(data.source + ": " + what);
    }
  }();
  JointMotion motion{model.jointNames(), fit.spline, options.root_link, root_pose};
  return FittedCsvMotion{std::move(motion), std::move(fit), data.time_offset};
}

JointMotion motionFromCsvData(const Model& model, const MotionCsvData& data, const MotionCsvLoadOptions& options) {
  return fitCsvMotion(model, data, options).motion;
}

FittedCsvMotion loadFittedMotionCsv(const Model& model, const std::string& path, const MotionCsvLoadOptions& options) {
  return fitCsvMotion(model, readMotionCsv(model, path, options.read), options);
}

JointMotion loadMotionCsv(const Model& model, const std::string& path, const MotionCsvLoadOptions& options) {
  return loadFittedMotionCsv(model, path, options).motion;
}

std::string formatMotionCsv(const Model& model, const JointMotion& motion, double step, bool with_base) {
  if (!(step > 0.0)) throw InputError("formatMotionCsv: step must be > 0");
  if (motion.trajectory.dimension() != model.nq())
    throw InputError("formatMotionCsv: motion has dimension " + std::to_string(motion.trajectory.dimension()) +
                     ", model nq = " + std::to_string(model.nq()));
  std::ostringstream os;
  os << "t";
  for (const auto& n : model.jointNames()) os << "," << n;
  if (with_base)
    for (const auto& n : motionCsvBaseColumns()) os << "," << n;
  os << "\n";
  const double T = motion.duration();
  const long n = static_cast<long>(std::floor(T / step + 1e-9));
  std::vector<double> times;
  for (long i = 0; i <= n; ++i) times.push_back(std::min(T, static_cast<double>(i) * step));
  if (T - times.back() > 1e-9 * std::max(1.0, T)) times.push_back(T);
  const FixedRoot root = motion.fixedRoot(model);
  Data<double> data(model);
  Eigen::VectorXd q(model.nq());
  for (double t : times) {
    motion.trajectory.evaluate(t, 0, q);
    os << formatNumber(t);
    for (int j = 0; j < model.nq(); ++j) os << "," << formatNumber(q[j]);
    if (with_base) {
      forwardKinematics(model, root, data, q);
      const Pose<double> P = urdfRootPose(model, data);
      Eigen::Quaterniond quat(P.rotation);
      quat.normalize();
      if (quat.w() < 0) quat.coeffs() *= -1.0;
      for (double v : {P.translation.x(), P.translation.y(), P.translation.z(), quat.w(), quat.x(), quat.y(), quat.z()})
        os << "," << formatNumber(v);
    }
    os << "\n";
  }
  return os.str();
}

void writeMotionCsv(const std::string& path, const Model& model, const JointMotion& motion, double step,
                    bool with_base) {
  const std::string text = formatMotionCsv(model, motion, step, with_base);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace contacto

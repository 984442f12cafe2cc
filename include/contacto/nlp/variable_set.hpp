#pragma once
// A named block of optimization variables with bounds and initial values.
#include <string>

#include <Eigen/Core>

namespace contacto::nlp {

/// A named block of variables: size, lower/upper bounds (+-infinity allowed), initial values.
/// Values are validated on construction / change (contacto::InputError naming the set and entry).
class VariableSet {
 public:
  /// `size` unbounded variables starting at zero.
  VariableSet(std::string name, Eigen::Index size);
  /// Bounded variables; all three vectors must have the same size, lower <= upper, initial finite.
  VariableSet(std::string name, Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd initial);

  const std::string& name() const { return name_; }
  Eigen::Index size() const { return lower_.size(); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& initial() const { return initial_; }

  void setBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  void setInitial(const Eigen::VectorXd& initial);

 private:
  std::string name_;
  Eigen::VectorXd lower_, upper_, initial_;
};

}  // namespace contacto::nlp

#pragma once
// Common base of constraint sets and cost terms: a name and the per-iterate cache hook.
#include <string>

#include <Eigen/Core>

namespace contacto::nlp {

/// Base of every NLP component. The Problem calls setVariables(x) once per new iterate (IPOPT's
/// new_x == true) with the FULL variable vector; the component computes and caches whatever its
/// evaluations need there. All evaluation methods are const and only read that cache, so the
/// component's observable state changes only through setVariables (no mutable members).
/// Buffers for the cache must be sized in the constructor: setVariables runs inside IPOPT callbacks
/// and must not allocate.
class Component {
 public:
  explicit Component(std::string name) : name_(std::move(name)) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }

  /// Cache the state for iterate x (size = Problem::numVariables()).
  virtual void setVariables(Eigen::Ref<const Eigen::VectorXd> x) = 0;

 private:
  std::string name_;
};

}  // namespace contacto::nlp

#pragma once
// Common base of constraint sets and cost terms: a name, the link to the variable layout and the
// per-iterate cache hook.
#include <string>

#include <Eigen/Core>

#include "contacto/nlp/variable_layout.hpp"

namespace contacto::nlp {

/// Base of every NLP component.
///  - linkWithVariables(vars) is called once by Problem::finalize(), before any structure query,
///    with the final variable layout: the component looks up the variable sets it depends on
///    (vars.block("name")) and keeps their offsets (ifopt's LinkWithVariables). A component never
///    assumes where a set starts: other sets may come before it.
///  - setVariables(x) is called once per new iterate (IPOPT's new_x == true) with the FULL
///    variable vector; the component reads its sets' segments at the offsets it kept and caches
///    whatever its evaluations need.
///  - The evaluation methods are const: their results depend only on that cache. They may use
///    scratch buffers declared `mutable` (sized in the constructor, holding nothing from one call
///    to the next); no other member changes outside setVariables.
/// Buffers must be sized in the constructor or in linkWithVariables: setVariables and the
/// evaluations run inside IPOPT callbacks and must not allocate.
class Component {
 public:
  explicit Component(std::string name) : name_(std::move(name)) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  const std::string& name() const { return name_; }

  /// Look up the variable sets this component depends on (called once, by Problem::finalize()).
  /// A missing set throws LogicError (VariableLayout::block). The default depends on no set.
  virtual void linkWithVariables(const VariableLayout& vars) { (void)vars; }

  /// Cache the state for iterate x (size = Problem::numVariables()).
  virtual void setVariables(Eigen::Ref<const Eigen::VectorXd> x) = 0;

 private:
  std::string name_;
};

}  // namespace contacto::nlp

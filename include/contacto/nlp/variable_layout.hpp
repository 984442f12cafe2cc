#pragma once
// Where each variable set lives in the global variable vector x.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace contacto::nlp {

/// Position of one variable set inside x: x.segment(offset, size).
struct VariableBlock {
  std::string name;
  Eigen::Index offset = 0;
  Eigen::Index size = 0;
};

/// The ordered variable sets of a Problem. Components use it to turn a (set, local index) pair
/// into a global column when they declare their sparsity.
class VariableLayout {
 public:
  /// Append a block after the existing ones; duplicate names throw contacto::LogicError.
  const VariableBlock& append(const std::string& name, Eigen::Index size);
  /// The block named `name`; unknown names throw contacto::LogicError listing the known ones.
  const VariableBlock& block(const std::string& name) const;
  Eigen::Index offset(const std::string& name) const { return block(name).offset; }
  /// Total number of variables.
  Eigen::Index size() const { return size_; }
  const std::vector<VariableBlock>& blocks() const { return blocks_; }

 private:
  std::vector<VariableBlock> blocks_;
  Eigen::Index size_ = 0;
};

}  // namespace contacto::nlp

#pragma once
// Sparsity declarations of NLP components. A component declares its nonzeros ONCE, in the order in
// which it later fills their values (ifopt / towr style); the Problem concatenates and merges them.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace contacto::nlp {

/// One structural nonzero (row, column) of a sparse matrix.
struct MatrixEntry {
  Eigen::Index row = 0;
  Eigen::Index col = 0;
  friend bool operator==(const MatrixEntry&, const MatrixEntry&) = default;
};

/// Ordered list of the structural nonzeros of one component's block of a sparse matrix.
/// Every add() is range-checked; a lower-triangular pattern (Hessians) also requires row >= col.
/// Bad entries throw contacto::LogicError (a bug in the component) naming the owning component.
class SparsityPattern {
 public:
  /// `owner` names the component in error messages; rows x cols is the admissible range.
  SparsityPattern(std::string owner, Eigen::Index rows, Eigen::Index cols, bool lower_triangular);

  /// Append the entry (row, col); its value is expected at this position when values are filled.
  /// Inline: components add 10^4-10^5 entries (measured: the out-of-line call was ~10 % of the
  /// force problem's setup); the error path is not.
  void add(Eigen::Index row, Eigen::Index col) {
    if (row < 0 || row >= rows_ || col < 0 || col >= cols_ || (lower_triangular_ && row < col)) reject(row, col);
    entries_.push_back({row, col});
  }
  void reserve(std::size_t n) { entries_.reserve(n); }
  std::size_t size() const { return entries_.size(); }
  const std::vector<MatrixEntry>& entries() const { return entries_; }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  bool lowerTriangular() const { return lower_triangular_; }

 private:
  [[noreturn]] void reject(Eigen::Index row, Eigen::Index col) const;  // throws the LogicError
  std::string owner_;
  Eigen::Index rows_;
  Eigen::Index cols_;
  bool lower_triangular_;
  std::vector<MatrixEntry> entries_;
};

/// Ordered list of the structural nonzeros of a sparse vector (a cost term's gradient).
class SparseVectorPattern {
 public:
  SparseVectorPattern(std::string owner, Eigen::Index size);

  /// Append index i (range-checked; duplicates are allowed and summed).
  void add(Eigen::Index i);
  /// Append all indices 0..size-1 in order (a dense gradient).
  void addAll();
  std::size_t count() const { return indices_.size(); }
  const std::vector<Eigen::Index>& indices() const { return indices_; }

 private:
  std::string owner_;
  Eigen::Index size_;
  std::vector<Eigen::Index> indices_;
};

}  // namespace contacto::nlp

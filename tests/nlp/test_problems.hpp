#pragma once
// Small NLP components used by the nlp tests and benchmarks: HS071 split into three components,
// a projection QP, and deliberately faulty components.
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "contacto/core/error.hpp"
#include "contacto/nlp/problem.hpp"

namespace contacto::nlp::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Index4 = std::array<Eigen::Index, 4>;

/// Reads the four HS071 variables from their global positions.
struct Hs071State {
  Index4 idx{0, 1, 2, 3};
  std::array<double, 4> v{};
  void load(Eigen::Ref<const Eigen::VectorXd> x) {
    for (int i = 0; i < 4; ++i) v[i] = x[idx[i]];
  }
  // Lower-triangular (global row >= global col) entry for local variables i, j.
  void add(SparsityPattern& p, int i, int j) const {
    p.add(std::max(idx[i], idx[j]), std::min(idx[i], idx[j]));
  }
};

/// f = x0 x3 (x0 + x1 + x2) + x2, with the full lower triangle of its Hessian (10 entries).
class Hs071Cost : public CostTerm {
 public:
  explicit Hs071Cost(Index4 idx = {0, 1, 2, 3}) : CostTerm("hs071_cost") { s_.idx = idx; }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { s_.load(x); }
  double value() const override {
    const auto& x = s_.v;
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void gradientStructure(const VariableLayout&, SparseVectorPattern& p) const override {
    for (auto i : s_.idx) p.add(i);
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto& x = s_.v;
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  void hessianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) s_.add(p, i, j);
  }
  void hessianValues(double w, Eigen::Ref<Eigen::VectorXd> h) const override {
    const auto& x = s_.v;
    // order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3)
    h << 2 * x[3], x[3], 0, x[3], 0, 0, 2 * x[0] + x[1] + x[2], x[0], x[0], 0;
    h *= w;
  }

 private:
  Hs071State s_;
};

/// x0 x1 x2 x3 >= bound.
class Hs071Product : public ConstraintSet {
 public:
  explicit Hs071Product(double bound = 25.0, Index4 idx = {0, 1, 2, 3})
      : ConstraintSet("hs071_product", Eigen::VectorXd::Constant(1, bound), Eigen::VectorXd::Constant(1, kInf)) {
    s_.idx = idx;
  }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { s_.load(x); }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto& x = s_.v;
    g[0] = x[0] * x[1] * x[2] * x[3];
  }
  void jacobianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (auto i : s_.idx) p.add(0, i);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> j) const override {
    const auto& x = s_.v;
    j << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2];
  }
  void hessianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (int i = 1; i < 4; ++i)
      for (int j = 0; j < i; ++j) s_.add(p, i, j);
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> h) const override {
    const auto& x = s_.v;
    // order: (1,0) (2,0) (2,1) (3,0) (3,1) (3,2)
    h << x[2] * x[3], x[1] * x[3], x[0] * x[3], x[1] * x[2], x[0] * x[2], x[0] * x[1];
    h *= lambda[0];
  }

 private:
  Hs071State s_;
};

/// x0^2 + x1^2 + x2^2 + x3^2 = 40. `jacobian_factor` != 2 makes the Jacobian deliberately wrong;
/// `skip_last_entry` drops d/dx3 from the declared structure (a missing structural nonzero).
class Hs071Sphere : public ConstraintSet {
 public:
  explicit Hs071Sphere(Index4 idx = {0, 1, 2, 3}, double jacobian_factor = 2.0, bool skip_last_entry = false)
      : ConstraintSet("hs071_sphere", Eigen::VectorXd::Constant(1, 40.0), Eigen::VectorXd::Constant(1, 40.0)),
        factor_(jacobian_factor),
        skip_(skip_last_entry) {
    s_.idx = idx;
  }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { s_.load(x); }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override {
    const auto& x = s_.v;
    g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  void jacobianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (int i = 0; i < (skip_ ? 3 : 4); ++i) p.add(0, s_.idx[i]);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> j) const override {
    for (int i = 0; i < j.size(); ++i) j[i] = factor_ * s_.v[i];
  }
  void hessianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (int i = 0; i < 4; ++i) s_.add(p, i, i);
  }
  void hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda, Eigen::Ref<Eigen::VectorXd> h) const override {
    h.setConstant(2 * lambda[0]);
  }

 private:
  Hs071State s_;
  double factor_;
  bool skip_;
};

/// HS071: variables "x" in [1, 5]^4 from (1, 5, 5, 1); `product_bound` = 25 in the original.
inline void buildHs071(Problem& p, double product_bound = 25.0) {
  p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(4, 1.0), Eigen::VectorXd::Constant(4, 5.0),
                               Eigen::Vector4d(1.0, 5.0, 5.0, 1.0)));
  p.addCostTerm(std::make_unique<Hs071Cost>());
  p.addConstraintSet(std::make_unique<Hs071Product>(product_bound));
  p.addConstraintSet(std::make_unique<Hs071Sphere>());
}

/// 0.5 |x_b - target|^2 over the variable block b (sparse gradient, diagonal Hessian).
class DistanceCost : public CostTerm {
 public:
  DistanceCost(VariableBlock block, Eigen::VectorXd target)
      : CostTerm("distance"), b_(std::move(block)), target_(std::move(target)), d_(target_.size()) {
    if (target_.size() != b_.size) throw InputError("DistanceCost: target size differs from the block size");
  }
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { d_ = x.segment(b_.offset, b_.size) - target_; }
  double value() const override { return 0.5 * d_.squaredNorm(); }
  void gradientStructure(const VariableLayout&, SparseVectorPattern& p) const override {
    for (Eigen::Index i = 0; i < b_.size; ++i) p.add(b_.offset + i);
  }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> g) const override { g = d_; }
  void hessianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (Eigen::Index i = 0; i < b_.size; ++i) p.add(b_.offset + i, b_.offset + i);
  }
  void hessianValues(double w, Eigen::Ref<Eigen::VectorXd> h) const override { h.setConstant(w); }

 private:
  VariableBlock b_;
  Eigen::VectorXd target_, d_;
};

/// lower <= A x <= upper with a dense A (columns = all variables); linear: no Hessian entries.
class LinearConstraint : public ConstraintSet {
 public:
  LinearConstraint(std::string name, Eigen::MatrixXd A, Eigen::VectorXd lower, Eigen::VectorXd upper)
      : ConstraintSet(std::move(name), std::move(lower), std::move(upper)), A_(std::move(A)), Ax_(A_.rows()) {}
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { Ax_.noalias() = A_ * x; }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = Ax_; }
  void jacobianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (Eigen::Index i = 0; i < A_.rows(); ++i)
      for (Eigen::Index j = 0; j < A_.cols(); ++j)
        if (A_(i, j) != 0.0) p.add(i, j);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override {
    Eigen::Index k = 0;
    for (Eigen::Index i = 0; i < A_.rows(); ++i)
      for (Eigen::Index j = 0; j < A_.cols(); ++j)
        if (A_(i, j) != 0.0) v[k++] = A_(i, j);
  }

 private:
  Eigen::MatrixXd A_;
  Eigen::VectorXd Ax_;
};

/// 0.5 x^T H x + c^T x with H tridiagonal (4 on the diagonal, -1 beside it): SPD.
class TridiagonalQuadratic : public CostTerm {
 public:
  explicit TridiagonalQuadratic(Eigen::VectorXd c) : CostTerm("quadratic"), c_(std::move(c)), hx_(c_.size()) {}
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    const Eigen::Index n = x.size();
    for (Eigen::Index i = 0; i < n; ++i)
      hx_[i] = 4 * x[i] - (i > 0 ? x[i - 1] : 0.0) - (i + 1 < n ? x[i + 1] : 0.0);
    value_ = 0.5 * x.dot(hx_) + c_.dot(x);
  }
  double value() const override { return value_; }
  void gradientValues(Eigen::Ref<Eigen::VectorXd> g) const override { g = hx_ + c_; }
  void hessianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (Eigen::Index i = 0; i < c_.size(); ++i) {
      if (i > 0) p.add(i, i - 1);  // order: (0,0), (1,0), (1,1), (2,1), (2,2), ...
      p.add(i, i);
    }
  }
  void hessianValues(double w, Eigen::Ref<Eigen::VectorXd> h) const override {
    for (Eigen::Index k = 0; k < h.size(); ++k) h[k] = (k % 2 == 0 ? 4.0 : -1.0) * w;
  }

 private:
  Eigen::VectorXd c_, hx_;
  double value_ = 0.0;
};

/// A x <= b with A sparse (triplets).
class SparseInequalities : public ConstraintSet {
 public:
  SparseInequalities(std::vector<MatrixEntry> entries, Eigen::VectorXd values, Eigen::VectorXd b)
      : ConstraintSet("inequalities", Eigen::VectorXd::Constant(b.size(), -kInf), b),
        entries_(std::move(entries)), values_(std::move(values)), ax_(b.size()) {}
  void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override {
    ax_.setZero();
    for (std::size_t k = 0; k < entries_.size(); ++k)
      ax_[entries_[k].row] += values_[static_cast<Eigen::Index>(k)] * x[entries_[k].col];
  }
  void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g = ax_; }
  void jacobianStructure(const VariableLayout&, SparsityPattern& p) const override {
    for (const auto& e : entries_) p.add(e.row, e.col);
  }
  void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override { v = values_; }

 private:
  std::vector<MatrixEntry> entries_;
  Eigen::VectorXd values_, ax_;
};

/// n variables in [-10, 10], m inequality rows with 8 random entries each; b such that the
// unconstrained minimizer violates about half of them.
inline void buildSparseQp(Problem& p, Eigen::Index n, Eigen::Index m) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<Eigen::Index> col(0, n - 1);
  Eigen::VectorXd c(n);
  for (auto& v : c) v = 3 * normal(rng);
  std::vector<MatrixEntry> entries;
  std::vector<double> values;
  for (Eigen::Index i = 0; i < m; ++i)
    for (int k = 0; k < 8; ++k) {
      entries.push_back({i, col(rng)});
      values.push_back(normal(rng));
    }
  Eigen::VectorXd b(m);
  for (auto& v : b) v = 0.5 * normal(rng);
  p.addVariableSet(VariableSet("x", Eigen::VectorXd::Constant(n, -10), Eigen::VectorXd::Constant(n, 10),
                               Eigen::VectorXd::Zero(n)));
  p.addCostTerm(std::make_unique<TridiagonalQuadratic>(c));
  p.addConstraintSet(std::make_unique<SparseInequalities>(
      std::move(entries), Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())), b));
}

}  // namespace contacto::nlp::testing

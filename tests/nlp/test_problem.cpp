// Problem assembly: offsets, merged structures, validation, the derivative checker, and the
// no-allocation guarantee of the evaluation path (through the IPOPT adapter's callbacks).
#include <set>

#include <gtest/gtest.h>

#include "testing/allocation_counter.hpp"
#include "contacto/core/error.hpp"
#include "contacto/nlp/derivative_check.hpp"
#include "contacto/nlp/ipopt_adapter.hpp"
#include "test_problems.hpp"

using namespace contacto::nlp;
using namespace contacto::nlp::testing;
using contacto::InputError;

namespace {

template <class Error, class F>
void expectError(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// Bad data (bounds, initial values): InputError. Misuse of the API (sizes that do not match,
// entries outside a block, calls in the wrong order): LogicError.
template <class F>
void expectInputError(F&& f, const std::string& fragment) {
  expectError<InputError>(std::forward<F>(f), fragment);
}
template <class F>
void expectLogicError(F&& f, const std::string& fragment) {
  expectError<contacto::LogicError>(std::forward<F>(f), fragment);
}

}  // namespace

TEST(ProblemStructure, Hs071CountsLowerTriangleAndMergedDuplicates) {
  Problem p;
  buildHs071(p);
  p.finalize();
  EXPECT_EQ(p.numVariables(), 4);
  EXPECT_EQ(p.numConstraints(), 2);
  EXPECT_EQ(p.jacobianNonZeros(), 8);
  // cost (10) + product (6) + sphere (4) raw entries all lie in the 4x4 lower triangle: 10 merged.
  EXPECT_EQ(p.hessianNonZeros(), 10);
  std::set<std::pair<Eigen::Index, Eigen::Index>> unique;
  for (const auto& e : p.hessianStructure()) {
    EXPECT_GE(e.row, e.col);
    unique.insert({e.row, e.col});
  }
  EXPECT_EQ(unique.size(), 10u);
  // Bounds concatenated in insertion order.
  EXPECT_EQ(p.constraintLower()[0], 25.0);
  EXPECT_EQ(p.constraintUpper()[0], kInf);
  EXPECT_EQ(p.constraintLower()[1], 40.0);
  EXPECT_EQ(p.constraintUpper()[1], 40.0);
  EXPECT_EQ(p.initialValues(), Eigen::Vector4d(1, 5, 5, 1));

  // Merged Hessian values equal the dense Hessian of the Lagrangian written out by hand.
  const Eigen::Vector4d x(1.3, 2.1, 0.7, 1.9);
  const Eigen::Vector2d lambda(0.4, -1.7);
  const double w = 0.8;
  p.setVariables(x);
  Eigen::VectorXd h(p.hessianNonZeros());
  p.hessianValues(w, lambda, h);
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  for (std::size_t k = 0; k < p.hessianStructure().size(); ++k)
    H(p.hessianStructure()[k].row, p.hessianStructure()[k].col) = h[static_cast<Eigen::Index>(k)];
  Eigen::Matrix4d ref = Eigen::Matrix4d::Zero();
  // w * d2f: f = x0 x3 (x0 + x1 + x2) + x2
  ref(0, 0) += w * 2 * x[3];
  ref(1, 0) += w * x[3];
  ref(2, 0) += w * x[3];
  ref(3, 0) += w * (2 * x[0] + x[1] + x[2]);
  ref(3, 1) += w * x[0];
  ref(3, 2) += w * x[0];
  // lambda0 * d2(x0 x1 x2 x3)
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < i; ++j) {
      double prod = 1.0;
      for (int k = 0; k < 4; ++k)
        if (k != i && k != j) prod *= x[k];
      ref(i, j) += lambda[0] * prod;
    }
  // lambda1 * d2|x|^2
  for (int i = 0; i < 4; ++i) ref(i, i) += 2 * lambda[1];
  EXPECT_LT((H - ref).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ProblemStructure, DuplicateEntriesInOneComponentAreSummed) {
  // A constraint declaring d/dx0 twice (values 1 and 2): g = 3 x0.
  class Twice : public ConstraintSet {
   public:
    Twice() : ConstraintSet("twice", Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0)) {}
    void setVariables(Eigen::Ref<const Eigen::VectorXd> x) override { x0_ = x[0]; }
    void evaluate(Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = 3 * x0_; }
    void jacobianStructure(const VariableLayout&, SparsityPattern& p) const override {
      p.add(0, 0);
      p.add(0, 0);
    }
    void jacobianValues(Eigen::Ref<Eigen::VectorXd> v) const override { v << 1.0, 2.0; }

   private:
    double x0_ = 0;
  };
  Problem p;
  p.addVariableSet(VariableSet("x", 2));
  p.addConstraintSet(std::make_unique<Twice>());
  p.finalize();
  ASSERT_EQ(p.jacobianNonZeros(), 1);
  p.setVariables(Eigen::Vector2d(0.5, 0.0));
  Eigen::VectorXd v(1);
  p.jacobianValues(v);
  EXPECT_EQ(v[0], 3.0);
  const auto check = checkDerivatives(p, Eigen::Vector2d(0.5, 0.0), Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_LT(check.jacobian.max_abs, 1e-8);
  EXPECT_EQ(p.hessianNonZeros(), 0);
}

TEST(ProblemValidation, BadDataThrowsInputErrorAndMisuseLogicError) {
  expectInputError([] { VariableSet("x", 0); }, "size 0");
  expectInputError([] { VariableSet("x", Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)); },
                   "bound 1 has lower");
  expectInputError([] { VariableSet("x", Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector3d(0, 0, 0)); },
                   "initial values have size 3");
  expectInputError([] { LinearConstraint("c", Eigen::MatrixXd::Ones(1, 2), Eigen::VectorXd::Constant(1, NAN),
                                         Eigen::VectorXd::Constant(1, 1)); },
                   "constraint set 'c': bound 0 is NaN");
  {
    Problem p;
    p.addVariableSet(VariableSet("x", 2));
    expectLogicError([&] { p.addVariableSet(VariableSet("x", 1)); }, "added twice");
    expectLogicError([&] { p.variables().block("y"); }, "unknown variable set 'y' (known: x)");
  }
  {
    Problem p;
    expectLogicError([&] { p.finalize(); }, "no variables");
  }
  {
    // Upper-triangle Hessian entry.
    class Upper : public CostTerm {
     public:
      Upper() : CostTerm("upper") {}
      void setVariables(Eigen::Ref<const Eigen::VectorXd>) override {}
      double value() const override { return 0; }
      void gradientValues(Eigen::Ref<Eigen::VectorXd> g) const override { g.setZero(); }
      void hessianStructure(const VariableLayout&, SparsityPattern& p) const override { p.add(0, 1); }
    };
    Problem p;
    p.addVariableSet(VariableSet("x", 2));
    p.addCostTerm(std::make_unique<Upper>());
    expectLogicError([&] { p.finalize(); }, "cost term 'upper' Hessian: Hessian entry (0, 1) is above the diagonal");
  }
  {
    // Jacobian column outside the variables.
    Problem p;
    p.addVariableSet(VariableSet("x", 2));
    p.addConstraintSet(std::make_unique<LinearConstraint>("wide", Eigen::MatrixXd::Ones(1, 3),
                                                          Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)));
    expectLogicError([&] { p.finalize(); }, "constraint set 'wide' Jacobian: sparsity entry (0, 2) outside");
  }
  {
    Problem p;
    buildHs071(p);
    p.finalize();
    expectLogicError([&] { p.addCostTerm(std::make_unique<Hs071Cost>()); }, "already finalized");
    expectLogicError([&] { p.setVariables(Eigen::Vector3d::Zero()); }, "size 3, expected 4");
    expectLogicError([&] { p.addConstraintSet(std::make_unique<Hs071Sphere>()); }, "already finalized");
    p.setInitialValues("x", Eigen::Vector4d(2, 2, 2, 2));
    EXPECT_EQ(p.initialValues(), Eigen::Vector4d(2, 2, 2, 2));
    expectLogicError([&] { checkDerivatives(p, Eigen::Vector4d::Ones(), Eigen::VectorXd::Zero(1)); },
                     "lambda has size 1");
  }
}

TEST(DerivativeCheck, Hs071DerivativesAgreeWithFiniteDifferences) {
  Problem p;
  buildHs071(p);
  const auto r = checkDerivatives(p, Eigen::Vector4d(1.3, 2.1, 0.7, 1.9), Eigen::Vector2d(0.4, -1.7), 0.8);
  EXPECT_TRUE(r.hessian_checked);
  EXPECT_LT(r.gradient.max_rel, 1e-7);
  EXPECT_LT(r.jacobian.max_rel, 1e-7);
  EXPECT_LT(r.hessian.max_rel, 1e-7);
  EXPECT_LT(r.maxRel(), 1e-7);
}

TEST(DerivativeCheck, CatchesAWrongJacobianAndAMissingStructuralEntry) {
  Problem wrong;
  wrong.addVariableSet(VariableSet("x", 4));
  wrong.addConstraintSet(std::make_unique<Hs071Product>());
  wrong.addConstraintSet(std::make_unique<Hs071Sphere>(Index4{0, 1, 2, 3}, 3.0));  // d/dx x^2 written as 3x
  const Eigen::Vector4d x(1.3, 2.1, 0.7, 1.9);
  const auto r = checkDerivatives(wrong, x, Eigen::Vector2d(0.4, -1.7));
  // Error = |3 - 2| * max |x_i| = 2.1 at (row 1, col 1).
  EXPECT_NEAR(r.jacobian.max_abs, 2.1, 1e-6);
  EXPECT_EQ(r.jacobian.worst_row, 1);
  EXPECT_EQ(r.jacobian.worst_col, 1);
  EXPECT_LT(r.gradient.max_abs, 1e-9);  // no cost terms: f = 0

  Problem missing;
  missing.addVariableSet(VariableSet("x", 4));
  missing.addConstraintSet(std::make_unique<Hs071Sphere>(Index4{0, 1, 2, 3}, 2.0, true));
  const auto m = checkDerivatives(missing, x, Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_NEAR(m.jacobian.max_abs, 2 * 1.9, 1e-6);  // d/dx3 = 2 x3 not declared
  EXPECT_EQ(m.jacobian.worst_col, 3);
}

TEST(IpoptAdapterContract, StructureCallsAndWarmStartSizes) {
  Problem p;
  buildHs071(p);
  SolverResults results, warm;
  warm.x = Eigen::Vector4d(1, 2, 3, 4);
  warm.lambda = Eigen::Vector3d(1, 2, 3);  // m = 2
  EXPECT_THROW(IpoptAdapter(p, results, &warm, nullptr), contacto::LogicError);
  warm.lambda = Eigen::Vector2d(0.5, -0.25);
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(p, results, &warm, nullptr);
  // Primal point from the warm start; no bound duals available -> IPOPT's request is refused.
  std::vector<double> x(4), zl(4), zu(4), lambda(2);
  ASSERT_TRUE(adapter->get_starting_point(4, true, x.data(), false, nullptr, nullptr, 2, true, lambda.data()));
  EXPECT_EQ(x, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(lambda, (std::vector<double>{0.5, -0.25}));
  EXPECT_FALSE(adapter->get_starting_point(4, true, x.data(), true, zl.data(), zu.data(), 2, false, nullptr));
  // Bounds: infinities become IPOPT's "no bound" (|b| >= 1e19).
  std::vector<double> xl(4), xu(4), gl(2), gu(2);
  ASSERT_TRUE(adapter->get_bounds_info(4, xl.data(), xu.data(), 2, gl.data(), gu.data()));
  EXPECT_EQ(gl[0], 25.0);
  EXPECT_GE(gu[0], 1e19);
  EXPECT_EQ(gl[1], 40.0);
  EXPECT_EQ(gu[1], 40.0);
  EXPECT_EQ(xl[2], 1.0);
  EXPECT_EQ(xu[2], 5.0);
  // Jacobian structure in C indexing, row-major sorted: row 0 = product, row 1 = sphere.
  std::vector<Ipopt::Index> r(8), c(8);
  ASSERT_TRUE(adapter->eval_jac_g(4, nullptr, false, 2, 8, r.data(), c.data(), nullptr));
  EXPECT_EQ(r, (std::vector<Ipopt::Index>{0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(c, (std::vector<Ipopt::Index>{0, 1, 2, 3, 0, 1, 2, 3}));
}

TEST(NoAllocation, AdapterCallbacksAllocateNothing) {
  Problem p;
  buildHs071(p);
  SolverResults results;
  ProgressCallback progress = [](const IterationInfo&) { return true; };
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(p, results, nullptr, &progress);
  Ipopt::Index n, m, nnz_j, nnz_h;
  Ipopt::TNLP::IndexStyleEnum style;
  ASSERT_TRUE(adapter->get_nlp_info(n, m, nnz_j, nnz_h, style));
  std::vector<Ipopt::Index> jr(nnz_j), jc(nnz_j), hr(nnz_h), hc(nnz_h);
  ASSERT_TRUE(adapter->eval_jac_g(n, nullptr, false, m, nnz_j, jr.data(), jc.data(), nullptr));
  ASSERT_TRUE(adapter->eval_h(n, nullptr, false, 1.0, m, nullptr, false, nnz_h, hr.data(), hc.data(), nullptr));
  std::vector<double> x{1.3, 2.1, 0.7, 1.9}, grad(4), g(2), jv(nnz_j), hv(nnz_h), lambda{0.4, -1.7};
  double f = 0;
  bool ok = true;
  contacto::testing::ScopedAllocationCount counter;
  for (int rep = 0; rep < 3; ++rep) {
    x[0] += 0.01;
    ok &= adapter->eval_f(n, x.data(), true, f);
    ok &= adapter->eval_grad_f(n, x.data(), false, grad.data());
    ok &= adapter->eval_g(n, x.data(), false, m, g.data());
    ok &= adapter->eval_jac_g(n, x.data(), false, m, nnz_j, nullptr, nullptr, jv.data());
    ok &= adapter->eval_h(n, x.data(), false, 0.5, m, lambda.data(), true, nnz_h, nullptr, nullptr, hv.data());
    ok &= adapter->intermediate_callback(Ipopt::RegularMode, rep, f, 0, 0, 0.1, 0, 0, 1, 1, 0, nullptr, nullptr);
  }
  const std::size_t allocations = counter.count();
  EXPECT_TRUE(ok);
  EXPECT_EQ(allocations, 0u);
  EXPECT_NEAR(f, x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2], 1e-14);  // callbacks saw the last x
  EXPECT_NEAR(g[0], x[0] * x[1] * x[2] * x[3], 1e-14);

  // The counter itself works: an Eigen allocation is seen.
  contacto::testing::ScopedAllocationCount probe;
  Eigen::VectorXd v(1000);
  v.setZero();
  EXPECT_GE(probe.count(), 1u);
}

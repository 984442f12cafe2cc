#pragma once
/// \file
/// The friction constraints as a family of semi-infinite constraints for the exchange driver
/// (sip/exchange.hpp, docs/forces.md "Exchange"), and the force problem's exchange subproblem.
///
/// Every (interval, point, function) slot of setup.slots() is one semi-infinite constraint: the
/// normal force or a pyramid face (a degree-K polynomial, whose exact minimum is eq. 15), or the
/// cone margin mu u_n - |u_t| (minimized over the critical points of the UNtruncated product
/// mu^2 u_n^2 - |u_t|^2, both ends and uniform samples: the order-K truncation the direct rows
/// use can be off by a fraction of a newton near an unloaded point). A cone cut carries the
/// direction theta of u_t there: its row is the cone's tangent plane in that direction.
#include <memory>
#include <optional>

#include "contacto/forces/force_nlp.hpp"
#include "contacto/forces/force_setup.hpp"
#include "contacto/sip/exchange.hpp"

namespace contacto {

class FrictionFamily final : public sip::SemiInfiniteFamily {
 public:
  /// Margins in newtons; a margin below -tolerance is a violation. `setup` must outlive this.
  FrictionFamily(const ForceProblemSetup& setup, double tolerance);

  std::string_view name() const override { return "friction"; }
  std::size_t slotCount() const override { return setup_.slots().size(); }
  double halfWidth(std::size_t slot) const override;
  double tolerance() const override { return tolerance_; }
  /// The interval's midpoint; for the cone, the tangent plane facing u_t there.
  void initialCuts(const Eigen::VectorXd& x, std::vector<sip::Cut>& cuts) const override;
  void scan(const Eigen::VectorXd& x, sip::ExchangeRule rule, const CandidateVisitor& visit) const override;

  /// The lowest Taylor-model margin over every slot at the force variables x [N].
  double lowestMargin(const Eigen::VectorXd& x) const;

 private:
  const ForceProblemSetup& setup_;
  double tolerance_;
};

/// The finite force problem of one exchange round: ForceNlp with one row per cut.
class ForceExchangeSubproblem final : public sip::ExchangeSubproblem {
 public:
  explicit ForceExchangeSubproblem(std::shared_ptr<const ForceProblemSetup> setup) : setup_(std::move(setup)) {}
  nlp::Problem& assemble(const sip::CutSet& cuts, const Eigen::VectorXd& x) override;
  /// The same rows and cost without a problem (the dual active-set rounds append them to one QP):
  /// the cost scaled as ForceCost, each row as FrictionConstraints builds it at a cut.
  bool providesLinearRows() const override { return true; }
  void quadraticCost(Eigen::SparseMatrix<double>& lower, Eigen::VectorXd& c, double& f0) const override;
  void linearRow(std::size_t family, std::size_t slot, const sip::Cut& cut, std::vector<Eigen::Index>& columns,
                 std::vector<double>& values, double& offset, double& lower) const override;

 private:
  std::shared_ptr<const ForceProblemSetup> setup_;
  std::optional<ForceNlp> nlp_;
};

}  // namespace contacto

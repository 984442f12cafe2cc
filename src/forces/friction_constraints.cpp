#include "contacto/forces/friction_constraints.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "contacto/core/error.hpp"

namespace contacto {
namespace {

std::size_t functionSlots(const ForceProblemSetup& s) {
  std::size_t n = 0;
  for (const auto& iv : s.intervals()) n += iv.points.size() * s.functions().size();
  return n;
}

std::vector<RowWeights> checkedWeights(const ForceProblemSetup& s, std::vector<RowWeights> weights) {
  if (!weights.empty() && weights.size() != s.intervals().size() && weights.size() != functionSlots(s))
    throw InputError("FrictionConstraints: " + std::to_string(weights.size()) + " weights, expected one per interval (" +
                     std::to_string(s.intervals().size()) + ") or one per interval, point and function (" +
                     std::to_string(functionSlots(s)) + ")");
  return weights;
}

// The weights of every (interval, point, function) slot, in row order.
std::vector<const RowWeights*> slotWeights(const ForceProblemSetup& s, const std::vector<RowWeights>& weights) {
  std::vector<const RowWeights*> out;
  const std::size_t nf = s.functions().size();
  const bool perSlot = weights.size() == functionSlots(s) && weights.size() != s.intervals().size();
  for (std::size_t i = 0; i < s.intervals().size(); ++i) {
    const auto& iv = s.intervals()[i];
    for (std::size_t p = 0; p < iv.points.size(); ++p)
      for (std::size_t f = 0; f < nf; ++f)
        out.push_back(weights.empty() ? &iv.weights : perSlot ? &weights[out.size()] : &weights[i]);
  }
  return out;
}

Eigen::Index countRows(const std::vector<const RowWeights*>& slots) {
  Eigen::Index r = 0;
  for (const RowWeights* w : slots) r += w->rows();
  return r;
}

// Coefficients c_a of g = sum_a c_a u_a^2 for the cone, and the linear combination of u for faces.
void linearCombination(PointFunction fn, double mu, double* comb) {
  const double mp = mu / std::sqrt(2.0);
  comb[0] = comb[1] = comb[2] = 0.0;
  switch (fn) {
    case PointFunction::Normal: comb[2] = 1.0; break;
    case PointFunction::FacePlusT1: comb[2] = mp; comb[0] = 1.0; break;
    case PointFunction::FaceMinusT1: comb[2] = mp; comb[0] = -1.0; break;
    case PointFunction::FacePlusT2: comb[2] = mp; comb[1] = 1.0; break;
    case PointFunction::FaceMinusT2: comb[2] = mp; comb[1] = -1.0; break;
    case PointFunction::Cone: break;
  }
}

}  // namespace

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights> weights,
                                         std::vector<std::vector<double>> cone_faces)
    : FrictionConstraints(setup, checkedWeights(setup, std::move(weights)), std::move(cone_faces), 0) {}

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights>&& weights,
                                         std::vector<std::vector<double>>&& cone_faces, int)
    // The slots point into the vector's buffer, which its move into weights_ keeps.
    : FrictionConstraints(setup, std::move(weights), std::move(cone_faces), slotWeights(setup, weights)) {}

FrictionConstraints::FrictionConstraints(const ForceProblemSetup& setup, std::vector<RowWeights>&& weights,
                                         std::vector<std::vector<double>>&& cone_faces,
                                         std::vector<const RowWeights*>&& slots)
    : nlp::ConstraintSet("friction", Eigen::VectorXd::Zero(countRows(slots)),
                         Eigen::VectorXd::Constant(countRows(slots), std::numeric_limits<double>::infinity())),
      setup_(setup),
      weights_(std::move(weights)),
      slots_(std::move(slots)) {
  if (!cone_faces.empty() && cone_faces.size() != slots_.size())
    throw InputError("FrictionConstraints: " + std::to_string(cone_faces.size()) + " face lists, expected one per slot (" +
                     std::to_string(slots_.size()) + ")");
  n_ = setup.order() + 1;
  for (const PointFunction fn : setup.functions())
    if (fn == PointFunction::Cone) hasCone_ = true;
  const auto& ivs = setup.intervals();
  Eigen::Index nnz = 0;
  std::size_t slot = 0;
  std::size_t maxCols = 0;
  for (int i = 0; i < static_cast<int>(ivs.size()); ++i) {
    const auto& iv = ivs[static_cast<std::size_t>(i)];
    for (int p = 0; p < static_cast<int>(iv.points.size()); ++p) {
      const auto& pm = iv.points[static_cast<std::size_t>(p)];
      maxCols = std::max(maxCols, pm.columns.size());
      for (int f = 0; f < static_cast<int>(setup.functions().size()); ++f)
        for (int s = 0, R = slots_[slot++]->rows(); s < R; ++s) {
          rows_.push_back({i, p, f, s});
          jacOffset_.push_back(nnz);
          nnz += static_cast<Eigen::Index>(pm.columns.size());
        }
    }
  }
  jacCount_ = nnz;
  const std::size_t nrows = rows_.size();
  face_.assign(nrows, std::numeric_limits<double>::quiet_NaN());
  faceSlot_.assign(slots_.size(), 0);
  bool quadraticCone = false;
  {
    std::size_t row = 0;
    const std::size_t nf = setup.functions().size();
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      const int R = slots_[k]->rows();
      const bool cone = setup.functions()[k % nf] == PointFunction::Cone;
      if (cone && !cone_faces.empty() && !cone_faces[k].empty()) {
        if (static_cast<int>(cone_faces[k].size()) != R)
          throw InputError("FrictionConstraints: slot " + std::to_string(k) + " has " + std::to_string(cone_faces[k].size()) +
                           " face angles for " + std::to_string(R) + " rows");
        faceSlot_[k] = 1;
        for (int r = 0; r < R; ++r) face_[row + static_cast<std::size_t>(r)] = cone_faces[k][static_cast<std::size_t>(r)];
      } else if (cone) {
        quadraticCone = true;
      }
      row += static_cast<std::size_t>(R);
    }
  }
  g_.setZero(static_cast<Eigen::Index>(nrows));
  jac_.setZero(nnz);
  w_.assign(nrows * static_cast<std::size_t>(n_), 0.0);
  gw_.assign(nrows * static_cast<std::size_t>(n_), 0.0);
  tau_.assign(nrows, 0.0);
  stationary_.assign(nrows, 0);
  envCoef_.assign(nrows, 0.0);
  env_.setZero(static_cast<Eigen::Index>(maxCols), static_cast<Eigen::Index>(nrows));
  envelope_ = setup.input().settings.envelope_hessian;
  needsHessian_ = quadraticCone || (envelope_ && !slots_.empty() && slots_.front()->adaptive());
  std::size_t nfun = 0;
  for (const auto& iv : ivs) nfun += iv.points.size() * setup.functions().size();
  coeffs_.assign(nfun * static_cast<std::size_t>(n_), 0.0);
  x_.setZero(setup.numVariables());
  u_.setZero(3, n_);
  Eigen::Index nl = 0;
  for (const auto& iv : ivs) nl = std::max(nl, iv.local_variables);
  Hloc_.setZero(nl, nl);
  Hp_.setZero(static_cast<Eigen::Index>(maxCols), static_cast<Eigen::Index>(maxCols));
  T_.setZero(n_, static_cast<Eigen::Index>(maxCols));
}

void FrictionConstraints::jacobianRow(const PointTaylorModel& pm, PointFunction fn, const double* wr, double inv,
                                      Eigen::Ref<Eigen::VectorXd> J) const {
  const int n = n_;
  J.setZero();
  if (fn == PointFunction::Cone) {
    // d/dx sum_m w_m sum_{i+j=m} c_a u_{a,i} u_{a,j} = 2 sum_a c_a sum_j (sum_i w_{i+j} u_{a,i}) L_a.row(j)
    const double ca[3] = {-1.0, -1.0, pm.mu * pm.mu};
    for (int a = 0; a < 3; ++a) {
      const Eigen::MatrixXd& L = pm.local_linear[static_cast<std::size_t>(a)];
      for (int j = 0; j < n; ++j) {
        double vj = 0.0;
        for (int i = 0; i + j < n; ++i) vj += wr[i + j] * u_(a, i);
        if (vj != 0.0) J.noalias() += (2.0 * ca[a] * vj * inv) * L.row(j).transpose();
      }
    }
  } else {
    double comb[3];
    linearCombination(fn, pm.mu, comb);
    linearJacobianRow(pm, comb, wr, inv, J);
  }
}

void FrictionConstraints::linearJacobianRow(const PointTaylorModel& pm, const double* comb, const double* wr,
                                            double inv, Eigen::Ref<Eigen::VectorXd> J) const {
  J.setZero();
  for (int a = 0; a < 3; ++a) {
    if (comb[a] == 0.0) continue;
    const Eigen::MatrixXd& L = pm.local_linear[static_cast<std::size_t>(a)];
    for (int m = 0; m < n_; ++m)
      if (wr[m] != 0.0) J.noalias() += (comb[a] * wr[m] * inv) * L.row(m).transpose();
  }
}

void FrictionConstraints::setVariables(Eigen::Ref<const Eigen::VectorXd> x) {
  x_ = x;
  const auto& ivs = setup_.intervals();
  const auto& fns = setup_.functions();
  const int n = n_;
  std::size_t row = 0, fun = 0;
  const bool recompute = !(frozen_ && initialized_);
  double wd[16];
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    const auto& iv = ivs[i];
    for (const auto& pm : iv.points) {
      setup_.constraintForceCoefficients(iv, pm, x_, u_);
      const Eigen::Index nc = static_cast<Eigen::Index>(pm.columns.size());
      for (const PointFunction fn : fns) {
        const RowWeights& weights = *slots_[fun];
        const int R = weights.rows();
        double* c = coeffs_.data() + fun * static_cast<std::size_t>(n);
        functionFromSurfaceForce(fn, pm.mu, u_, c);  // u_: this point's shifted coefficients
        ++fun;
        double* w = w_.data() + row * static_cast<std::size_t>(n);
        double* gw = gw_.data() + row * static_cast<std::size_t>(n);
        if (recompute) weights.compute(c, w, gw, tau_.data() + row, stationary_.data() + row);
        const double inv = 1.0 / setup_.functionScale(fn);
        if (faceSlot_[fun - 1]) {
          // Tangent planes of the cone: mu u_n - cos(theta) u_1 - sin(theta) u_2 >= 0 (linear).
          const double invf = 1.0 / setup_.functionScale(PointFunction::Normal);
          for (int r = 0; r < R; ++r) {
            const std::size_t rr = row + static_cast<std::size_t>(r);
            const double* wr = w + r * n;
            const double comb[3] = {-std::cos(face_[rr]), -std::sin(face_[rr]), pm.mu};
            double v = 0.0;
            for (int m = 0; m < n; ++m) v += wr[m] * (comb[0] * u_(0, m) + comb[1] * u_(1, m) + comb[2] * u_(2, m));
            g_(static_cast<Eigen::Index>(rr)) = v * invf;
            linearJacobianRow(pm, comb, wr, invf, jac_.segment(jacOffset_[rr], nc));
            envCoef_[rr] = 0.0;
          }
          row += static_cast<std::size_t>(R);
          continue;
        }
        for (int r = 0; r < R; ++r) {
          const std::size_t rr = row + static_cast<std::size_t>(r);
          const double* wr = w + r * n;
          double v = 0.0;
          for (int m = 0; m < n; ++m) v += wr[m] * c[m];
          g_(static_cast<Eigen::Index>(rr)) = v * inv;
          // Frozen tau: the fixed-point derivative (value weights); else the exact one (gradient weights).
          jacobianRow(pm, fn, frozen_ ? wr : gw + r * n, inv, jac_.segment(jacOffset_[rr], nc));
          envCoef_[rr] = 0.0;
          if (envelope_ && !frozen_ && stationary_[rr]) {
            // Envelope term of a row at a moving critical point: a = d g~'(tau)/dx, g~''(tau).
            const double t = tau_[rr];
            double g2 = 0.0, size2 = 0.0, tp = 1.0, hp = 1.0;
            for (int m = 0; m < n; ++m) wd[m] = 0.0;
            for (int m = 1; m < n; ++m) {
              wd[m] = m * tp;  // d tau^m / d tau
              tp *= t;
            }
            tp = 1.0;
            for (int m = 2; m < n; ++m) {
              g2 += m * (m - 1) * tp * c[m];
              size2 += std::abs(m * (m - 1) * c[m]) * hp;
              tp *= t;
              hp *= iv.h;
            }
            if (std::abs(g2) > 1e-10 * size2) {
              jacobianRow(pm, fn, wd, 1.0, env_.col(static_cast<Eigen::Index>(rr)).head(nc));
              envCoef_[rr] = -1.0 / g2;
            }
          }
        }
        row += static_cast<std::size_t>(R);
      }
    }
  }
  initialized_ = true;
}

void FrictionConstraints::evaluate(Eigen::Ref<Eigen::VectorXd> g) const { g = g_; }

void FrictionConstraints::jacobianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  pattern.reserve(static_cast<std::size_t>(jacCount_));
  const auto& ivs = setup_.intervals();
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const auto& iv = ivs[static_cast<std::size_t>(rows_[r].interval)];
    const auto& pm = iv.points[static_cast<std::size_t>(rows_[r].point)];
    for (const Eigen::Index c : pm.columns) pattern.add(static_cast<Eigen::Index>(r), iv.first_variable + c);
  }
}

void FrictionConstraints::jacobianValues(Eigen::Ref<Eigen::VectorXd> values) const { values = jac_; }

void FrictionConstraints::hessianStructure(const nlp::VariableLayout& /*vars*/, nlp::SparsityPattern& pattern) const {
  // Linear functions under fixed weights (sampled, hull) have no Hessian.
  if (!needsHessian_) return;
  for (const auto& iv : setup_.intervals())
    for (Eigen::Index v = 0; v < iv.local_variables; ++v)
      for (Eigen::Index u = v; u < iv.local_variables; ++u) pattern.add(iv.first_variable + u, iv.first_variable + v);
}

void FrictionConstraints::hessianValues(Eigen::Ref<const Eigen::VectorXd> lambda,
                                        Eigen::Ref<Eigen::VectorXd> values) const {
  if (!needsHessian_) return;
  const auto& ivs = setup_.intervals();
  const auto& fns = setup_.functions();
  const int n = n_;
  std::size_t row = 0;
  Eigen::Index out = 0;
  double wt[16];
  std::size_t fun = 0;
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    const auto& iv = ivs[i];
    const Eigen::Index nl = iv.local_variables;
    auto H = Hloc_.topLeftCorner(nl, nl);
    H.setZero();
    for (const auto& pm : iv.points) {
      const Eigen::Index nc = static_cast<Eigen::Index>(pm.columns.size());
      auto Hp = Hp_.topLeftCorner(nc, nc);
      bool touched = false;
      for (const PointFunction fn : fns) {
        const int R = slots_[fun++]->rows();
        const double inv = 1.0 / setup_.functionScale(fn);
        // Envelope terms (rank one per stationary row).
        for (int r = 0; r < R; ++r) {
          const std::size_t rr = row + static_cast<std::size_t>(r);
          const double l = lambda(static_cast<Eigen::Index>(rr));
          if (l == 0.0 || envCoef_[rr] == 0.0) continue;
          if (!touched) {
            Hp.setZero();
            touched = true;
          }
          Hp.template selfadjointView<Eigen::Lower>().rankUpdate(env_.col(static_cast<Eigen::Index>(rr)).head(nc),
                                                                 l * inv * envCoef_[rr]);
        }
        if (fn != PointFunction::Cone || faceSlot_[fun - 1]) {
          row += static_cast<std::size_t>(R);
          continue;
        }
        // The quadratic part is linear in the weights: combine the rows first, w = sum_r lambda_r w_r / scale.
        bool any = false;
        for (int m = 0; m < n; ++m) wt[m] = 0.0;
        for (int r = 0; r < R; ++r) {
          const double l = lambda(static_cast<Eigen::Index>(row + r));
          if (l == 0.0) continue;
          any = true;
          const double* wr = w_.data() + (row + r) * static_cast<std::size_t>(n);
          for (int m = 0; m < n; ++m) wt[m] += l * inv * wr[m];
        }
        row += static_cast<std::size_t>(R);
        if (!any) continue;
        if (!touched) {
          Hp.setZero();
          touched = true;
        }
        auto T = T_.topLeftCorner(n, nc);
        const double ca[3] = {-1.0, -1.0, pm.mu * pm.mu};
        for (int a = 0; a < 3; ++a) {
          const Eigen::MatrixXd& L = pm.local_linear[static_cast<std::size_t>(a)];
          // T = 2 c_a H(w) L, H(w)_ij = w_{i+j} (i + j <= K)
          for (int i = 0; i < n; ++i) {
            auto Ti = T.row(i);
            Ti.setZero();
            for (int j = 0; i + j < n; ++j)
              if (wt[i + j] != 0.0) Ti.noalias() += (2.0 * ca[a] * wt[i + j]) * L.row(j);
          }
          Hp.template triangularView<Eigen::Lower>() += L.transpose() * T;
        }
      }
      if (!touched) continue;
      if (nc == nl) {
        H.template triangularView<Eigen::Lower>() += Hp;
      } else {
        for (Eigen::Index v = 0; v < nc; ++v)
          for (Eigen::Index u = v; u < nc; ++u) {
            // columns are increasing, so u >= v stays in the lower triangle
            H(pm.columns[static_cast<std::size_t>(u)], pm.columns[static_cast<std::size_t>(v)]) += Hp(u, v);
          }
      }
    }
    for (Eigen::Index v = 0; v < nl; ++v)
      for (Eigen::Index u = v; u < nl; ++u) values(out++) = H(u, v);
  }
}

}  // namespace contacto

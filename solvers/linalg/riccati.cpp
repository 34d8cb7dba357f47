#include "solvers/linalg/riccati.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/linalg/lapack_internal.h"
#include "solvers/linalg/lyapunov.h"

namespace concord::linalg {

std::string ToString(CareStatus s) {
  switch (s) {
    case CareStatus::kOk: return "ok";
    case CareStatus::kNoStabilisingSolution: return "no_stabilising_solution";
    case CareStatus::kFailed: return "failed";
  }
  return "unknown";
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd SymmetricPart(const Eigen::Ref<const MatrixXd>& m) { return 0.5 * (m + m.transpose()); }

// Diagonal D (powers of two, so scaling is exact) for A → D⁻¹ A D, G → D⁻¹ G D⁻¹, Q → D Q D,
// i.e. the Hamiltonian similarity diag(D, D⁻¹), which keeps it Hamiltonian (a general balancing
// would not). Raising d_i by f multiplies column i of A and row/column i of Q by f, and row i of A
// and row/column i of G by 1/f; f is chosen to even the two sums, Parlett–Reinsch style.
VectorXd SymplecticBalance(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q) {
  const Eigen::Index n = a.rows();
  VectorXd d = VectorXd::Ones(n);
  MatrixXd as = a, gs = g, qs = q;
  constexpr int kMaxExponent = 60;  // keeps D and the scaled blocks far from over/underflow
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double grow = qs.row(i).cwiseAbs().sum();
      double shrink = gs.row(i).cwiseAbs().sum();
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        grow += std::abs(as(j, i));
        shrink += std::abs(as(i, j));
      }
      if (grow == 0.0 || shrink == 0.0) continue;  // nothing to balance against
      int k = static_cast<int>(std::lround(0.5 * std::log2(shrink / grow)));
      int e = 0;
      std::frexp(d(i), &e);
      k = std::clamp(k, -kMaxExponent - e, kMaxExponent - e);
      if (k == 0) continue;
      const double f = std::ldexp(1.0, k);
      if (f * grow + shrink / f >= 0.95 * (grow + shrink)) continue;  // not worth it
      d(i) *= f;
      as.col(i) *= f;
      as.row(i) /= f;
      gs.row(i) /= f;
      gs.col(i) /= f;
      qs.row(i) *= f;
      qs.col(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return d;
}

struct Residual {
  MatrixXd m;
  double abs = 0.0, rel = 0.0;
  double rel_balanced = 0.0;  // the same measure in balanced coordinates
  double Worst() const { return std::max(rel, rel_balanced); }
};

double RelativeCareResidual(const MatrixXd& res, const MatrixXd& a, const MatrixXd& g,
                            const MatrixXd& q, const MatrixXd& x) {
  const double denom = q.norm() + a.norm() * x.norm() + x.squaredNorm() * g.norm();
  const double abs = res.norm();
  return denom > 0.0 ? abs / denom : abs;
}

// The balanced measure sees what the plain one hides in a badly scaled problem: with
// ‖X‖²‖G‖ huge but the products X G X small entrywise, the plain relative residual is tiny even
// when X is accurate to few digits. Under X̃ = D X D the residual maps to D Res D.
Residual CareResidual(const MatrixXd& a, const MatrixXd& g, const MatrixXd& q, const MatrixXd& x,
                      const VectorXd& d) {
  Residual r;
  r.m = a.transpose() * x + x * a - x * g * x + q;
  r.abs = r.m.norm();
  r.rel = RelativeCareResidual(r.m, a, g, q, x);
  const VectorXd dinv = d.cwiseInverse();
  r.rel_balanced = RelativeCareResidual(d.asDiagonal() * r.m * d.asDiagonal(),
                                        dinv.asDiagonal() * a * d.asDiagonal(),
                                        dinv.asDiagonal() * g * dinv.asDiagonal(),
                                        d.asDiagonal() * q * d.asDiagonal(),
                                        d.asDiagonal() * x * d.asDiagonal());
  return r;
}

double MaxReal(const Eigen::VectorXcd& ev) {
  return ev.size() ? ev.real().maxCoeff() : -std::numeric_limits<double>::infinity();
}

}  // namespace

CareResult care(const Eigen::Ref<const MatrixXd>& a, const Eigen::Ref<const MatrixXd>& b,
                const Eigen::Ref<const MatrixXd>& q, const Eigen::Ref<const MatrixXd>& r,
                const CareOptions& options) {
  constexpr const char* kRoutine = "care";
  detail::RequireSquare(kRoutine, "A", a);
  const Eigen::Index n = a.rows();
  detail::RequireShape(kRoutine, "B", b, n, b.cols());
  const Eigen::Index m = b.cols();
  detail::RequireShape(kRoutine, "Q", q, n, n);
  detail::RequireShape(kRoutine, "R", r, m, m);
  detail::RequireFinite(kRoutine, "A", a);
  detail::RequireFinite(kRoutine, "B", b);
  detail::RequireFinite(kRoutine, "Q", q);
  detail::RequireFinite(kRoutine, "R", r);

  CareResult res;
  res.options = options;
  res.q_asymmetry = detail::RelativeAsymmetry(q);
  res.r_asymmetry = detail::RelativeAsymmetry(r);
  const MatrixXd qs = SymmetricPart(q);
  const Eigen::LLT<MatrixXd> r_llt(SymmetricPart(r));
  if (m > 0 && r_llt.info() != Eigen::Success)
    throw std::invalid_argument("care: R must be symmetric positive definite");
  // G = B R⁻¹ Bᵀ = Fᵀ F with F = L⁻¹ Bᵀ: symmetric positive semidefinite by construction.
  const MatrixXd f = m > 0 ? MatrixXd(r_llt.matrixL().solve(b.transpose())) : MatrixXd::Zero(0, n);
  const MatrixXd g = f.transpose() * f;
  const MatrixXd ad = a;

  if (n == 0) {
    res.status = CareStatus::kOk;
    res.x.resize(0, 0);
    res.gain.resize(m, 0);
    return res;
  }

  // Balance, then scale: X = σ D⁻¹ Y D⁻¹ where Y solves the balanced, scaled equation.
  const VectorXd d = options.balance ? SymplecticBalance(ad, g, qs) : VectorXd::Ones(n);
  const VectorXd dinv = d.cwiseInverse();
  res.balancing = d;
  const MatrixXd ab = dinv.asDiagonal() * ad * d.asDiagonal();
  MatrixXd gb = dinv.asDiagonal() * g * dinv.asDiagonal();
  MatrixXd qb = d.asDiagonal() * qs * d.asDiagonal();
  double sigma = 1.0;
  if (options.scale) {
    const double nq = qb.norm(), ng = gb.norm();
    if (nq > 0.0 && ng > 0.0) sigma = std::ldexp(1.0, static_cast<int>(std::lround(0.5 * std::log2(nq / ng))));
  }
  res.sigma = sigma;
  gb *= sigma;
  qb /= sigma;

  MatrixXd h(2 * n, 2 * n);
  h << ab, -gb, -qb, -ab.transpose();
  const double h_norm = h.norm();
  const detail::RealSchurResult schur = detail::RealSchur(h, detail::SchurOrder::kOpenLeftFirst, true);
  res.hamiltonian_eigenvalues = schur.eigenvalues;
  const int nn = static_cast<int>(2 * n);
  if (schur.info >= 1 && schur.info <= nn) {
    res.message = "dgees: the QR algorithm failed to converge (INFO = " + std::to_string(schur.info) + ")";
    return res;
  }
  res.imag_axis_gap = h_norm > 0.0 ? schur.eigenvalues.real().cwiseAbs().minCoeff() / h_norm : 0.0;
  if (schur.info > nn) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "dgees could not separate the stable eigenvalues of the Hamiltonian (INFO = " +
                  std::to_string(schur.info) + "): eigenvalues too close to the imaginary axis";
    return res;
  }
  if (res.imag_axis_gap <= options.imag_axis_tol) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the Hamiltonian has eigenvalues on the imaginary axis (min |Re λ| / ‖H‖ = " +
                  detail::Sci(res.imag_axis_gap) +
                  "): a mode on the axis is uncontrollable or unobservable";
    return res;
  }
  if (schur.selected != n) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the Hamiltonian has " + std::to_string(schur.selected) +
                  " stable eigenvalues, expected " + std::to_string(n);
    return res;
  }

  const MatrixXd u11 = schur.u.topLeftCorner(n, n);
  const MatrixXd u21 = schur.u.bottomLeftCorner(n, n);
  const VectorXd sv = Eigen::JacobiSVD<MatrixXd>(u11).singularValues();
  res.u11_sigma_min = sv(n - 1);
  if (res.u11_sigma_min <= options.u11_tol) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the stable invariant subspace is not a graph (σ_min(U11) = " +
                  detail::Sci(res.u11_sigma_min) + "): (A, B) is not stabilisable";
    return res;
  }
  // Y U11 = U21, solved as U11ᵀ Yᵀ = U21ᵀ (no explicit inverse).
  MatrixXd y = u11.transpose().partialPivLu().solve(u21.transpose()).transpose();
  res.asymmetry_before_symmetrising = detail::RelativeAsymmetry(y);
  y = SymmetricPart(y);
  MatrixXd x = sigma * (dinv.asDiagonal() * y * dinv.asDiagonal());
  if (!x.allFinite()) {
    res.message = "the solution is not finite";
    return res;
  }

  Residual resid = CareResidual(ad, g, qs, x, d);
  res.residual_rel_before_refinement = resid.rel;
  res.residual_rel_balanced_before_refinement = resid.rel_balanced;
  // Kleinman–Newton on the correction: (A − G X)ᵀ Δ + Δ (A − G X) + Res(X) = 0, X ← X + Δ.
  for (int k = 0; k < options.max_newton_steps && resid.Worst() > options.newton_threshold; ++k) {
    const MatrixXd ac = ad - g * x;
    if (MaxReal(detail::Eigenvalues(ac)) >= 0.0) break;  // Newton needs a stabilising iterate
    const LyapunovResult step = lyap_t(ac, SymmetricPart(resid.m));
    if (step.status != LyapunovStatus::kOk) break;
    MatrixXd xn = SymmetricPart(x + step.x);
    Residual rn = CareResidual(ad, g, qs, xn, d);
    if (!(rn.Worst() < resid.Worst())) break;
    x = std::move(xn);
    resid = std::move(rn);
    ++res.newton_steps;
  }
  res.x = x;
  res.residual_abs = resid.abs;
  res.residual_rel = resid.rel;
  res.residual_rel_balanced = resid.rel_balanced;
  res.gain = m > 0 ? MatrixXd(r_llt.solve(b.transpose() * x)) : MatrixXd::Zero(0, n);
  res.closed_loop_eigenvalues = detail::Eigenvalues(ad - g * x);
  res.closed_loop_max_real = MaxReal(res.closed_loop_eigenvalues);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> xe(x, Eigen::EigenvaluesOnly);
  res.x_min_eigenvalue = xe.eigenvalues()(0);
  res.x_max_eigenvalue = xe.eigenvalues()(n - 1);

  if (res.closed_loop_max_real >= -options.imag_axis_tol * h_norm) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the solution found does not stabilise: max Re λ(A − G X) = " +
                  detail::Sci(res.closed_loop_max_real);
    return res;
  }
  if (!(resid.Worst() <= options.accept_tol)) {
    res.message = "relative residual " + detail::Sci(resid.Worst()) + " above accept_tol " +
                  detail::Sci(options.accept_tol);
    return res;
  }
  res.status = CareStatus::kOk;
  return res;
}

}  // namespace concord::linalg

#include "solvers/linalg/riccati.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/common/errors.h"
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

// The equation as given, with Q and R by their symmetric parts and G = B R⁻¹ Bᵀ.
struct Equation {
  MatrixXd a, qs, g;
  Eigen::LLT<MatrixXd> r_llt;
  Eigen::Index n = 0, m = 0;
};

Equation Prepare(const Eigen::Ref<const MatrixXd>& a, const Eigen::Ref<const MatrixXd>& b,
                 const Eigen::Ref<const MatrixXd>& q, const Eigen::Ref<const MatrixXd>& r) {
  constexpr const char* kRoutine = "care";
  detail::RequireSquare(kRoutine, "A", a);
  Equation e;
  e.n = a.rows();
  detail::RequireShape(kRoutine, "B", b, e.n, b.cols());
  e.m = b.cols();
  detail::RequireShape(kRoutine, "Q", q, e.n, e.n);
  detail::RequireShape(kRoutine, "R", r, e.m, e.m);
  detail::RequireFinite(kRoutine, "A", a);
  detail::RequireFinite(kRoutine, "B", b);
  detail::RequireFinite(kRoutine, "Q", q);
  detail::RequireFinite(kRoutine, "R", r);
  e.qs = SymmetricPart(q);
  e.r_llt.compute(SymmetricPart(r));
  if (e.m > 0 && e.r_llt.info() != Eigen::Success)
    throw InputError(kRoutine, "R", "must be symmetric positive definite");
  // G = B R⁻¹ Bᵀ = Fᵀ F with F = L⁻¹ Bᵀ: symmetric positive semidefinite by construction.
  const MatrixXd f = e.m > 0 ? MatrixXd(e.r_llt.matrixL().solve(b.transpose())) : MatrixXd::Zero(0, e.n);
  e.g = f.transpose() * f;
  e.a = a;
  return e;
}

// The Hamiltonian of the balanced (D) and scaled (σ) equation, whose solution Y gives
// X = σ D⁻¹ Y D⁻¹.
struct Hamiltonian {
  VectorXd d, dinv;
  double sigma = 1.0;
  MatrixXd h;
  double h_norm = 0.0;
};

Hamiltonian BalancedHamiltonian(const Equation& e, const CareOptions& options) {
  Hamiltonian hm;
  hm.d = options.balance ? SymplecticBalance(e.a, e.g, e.qs) : VectorXd::Ones(e.n);
  hm.dinv = hm.d.cwiseInverse();
  const MatrixXd ab = hm.dinv.asDiagonal() * e.a * hm.d.asDiagonal();
  MatrixXd gb = hm.dinv.asDiagonal() * e.g * hm.dinv.asDiagonal();
  MatrixXd qb = hm.d.asDiagonal() * e.qs * hm.d.asDiagonal();
  if (options.scale) {
    const double nq = qb.norm(), ng = gb.norm();
    if (nq > 0.0 && ng > 0.0) hm.sigma = std::ldexp(1.0, static_cast<int>(std::lround(0.5 * std::log2(nq / ng))));
  }
  gb *= hm.sigma;
  qb /= hm.sigma;
  hm.h.resize(2 * e.n, 2 * e.n);
  hm.h << ab, -gb, -qb, -ab.transpose();
  hm.h_norm = hm.h.norm();
  return hm;
}

// Reads the ordered Schur form: false, with res.status and res.message, when the Hamiltonian has
// no stable invariant subspace of dimension n away from the imaginary axis.
bool SeparatesStableSubspace(const detail::RealSchurResult& schur, Eigen::Index n, double h_norm,
                             const CareOptions& options, CareResult& res) {
  const int nn = static_cast<int>(2 * n);
  if (schur.info >= 1 && schur.info <= nn) {
    res.message = "dgees: the QR algorithm failed to converge (INFO = " + std::to_string(schur.info) + ")";
    return false;
  }
  res.imag_axis_gap = h_norm > 0.0 ? schur.eigenvalues.real().cwiseAbs().minCoeff() / h_norm : 0.0;
  if (schur.info > nn) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "dgees could not separate the stable eigenvalues of the Hamiltonian (INFO = " +
                  std::to_string(schur.info) + "): eigenvalues too close to the imaginary axis";
    return false;
  }
  if (res.imag_axis_gap <= options.imag_axis_tol) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the Hamiltonian has eigenvalues on the imaginary axis (min |Re λ| / ‖H‖ = " +
                  detail::Sci(res.imag_axis_gap) +
                  "): a mode on the axis is uncontrollable or unobservable";
    return false;
  }
  if (schur.selected != n) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the Hamiltonian has " + std::to_string(schur.selected) +
                  " stable eigenvalues, expected " + std::to_string(n);
    return false;
  }
  return true;
}

// X from the stable invariant subspace [U11; U21] of the scaled Hamiltonian; false, with
// res.status and res.message, when there is none or it is not the graph of a matrix.
bool SubspaceSolution(const Hamiltonian& hm, Eigen::Index n, const CareOptions& options,
                      CareResult& res, MatrixXd& x) {
  const detail::RealSchurResult schur = detail::RealSchur(hm.h, detail::SchurOrder::kOpenLeftFirst, true);
  res.hamiltonian_eigenvalues = schur.eigenvalues;
  if (!SeparatesStableSubspace(schur, n, hm.h_norm, options, res)) return false;
  const MatrixXd u11 = schur.u.topLeftCorner(n, n);
  const MatrixXd u21 = schur.u.bottomLeftCorner(n, n);
  const VectorXd sv = Eigen::JacobiSVD<MatrixXd>(u11).singularValues();
  res.u11_sigma_min = sv(n - 1);
  if (res.u11_sigma_min <= options.u11_tol) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the stable invariant subspace is not a graph (σ_min(U11) = " +
                  detail::Sci(res.u11_sigma_min) + "): (A, B) is not stabilisable";
    return false;
  }
  // Y U11 = U21, solved as U11ᵀ Yᵀ = U21ᵀ (no explicit inverse).
  MatrixXd y = u11.transpose().partialPivLu().solve(u21.transpose()).transpose();
  res.asymmetry_before_symmetrising = detail::RelativeAsymmetry(y);
  y = SymmetricPart(y);
  x = hm.sigma * (hm.dinv.asDiagonal() * y * hm.dinv.asDiagonal());
  if (!x.allFinite()) {
    res.message = "the solution is not finite";
    return false;
  }
  return true;
}

// Kleinman–Newton on the correction: (A − G X)ᵀ Δ + Δ (A − G X) + Res(X) = 0, X ← X + Δ, while a
// step lowers the residual. Returns the residual of the X kept.
Residual Refine(const Equation& e, const VectorXd& d, const CareOptions& options, MatrixXd& x,
                CareResult& res) {
  Residual resid = CareResidual(e.a, e.g, e.qs, x, d);
  res.residual_rel_before_refinement = resid.rel;
  res.residual_rel_balanced_before_refinement = resid.rel_balanced;
  for (int k = 0; k < options.max_newton_steps && resid.Worst() > options.newton_threshold; ++k) {
    const MatrixXd ac = e.a - e.g * x;
    if (MaxReal(detail::Eigenvalues(ac)) >= 0.0) break;  // Newton needs a stabilising iterate
    const LyapunovResult step = lyap_t(ac, SymmetricPart(resid.m));
    if (step.status != LyapunovStatus::kOk) break;
    MatrixXd xn = SymmetricPart(x + step.x);
    Residual rn = CareResidual(e.a, e.g, e.qs, xn, d);
    if (!(rn.Worst() < resid.Worst())) break;
    x = std::move(xn);
    resid = std::move(rn);
    ++res.newton_steps;
  }
  return resid;
}

// The certificate in the original coordinates, and the verdict on it.
void Certify(const Equation& e, const Eigen::Ref<const MatrixXd>& b, const MatrixXd& x,
             const Residual& resid, double h_norm, const CareOptions& options, CareResult& res) {
  res.x = x;
  res.residual_abs = resid.abs;
  res.residual_rel = resid.rel;
  res.residual_rel_balanced = resid.rel_balanced;
  res.gain = e.m > 0 ? MatrixXd(e.r_llt.solve(b.transpose() * x)) : MatrixXd::Zero(0, e.n);
  res.closed_loop_eigenvalues = detail::Eigenvalues(e.a - e.g * x);
  res.closed_loop_max_real = MaxReal(res.closed_loop_eigenvalues);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> xe(x, Eigen::EigenvaluesOnly);
  res.x_min_eigenvalue = xe.eigenvalues()(0);
  res.x_max_eigenvalue = xe.eigenvalues()(e.n - 1);

  if (res.closed_loop_max_real >= -options.imag_axis_tol * h_norm) {
    res.status = CareStatus::kNoStabilisingSolution;
    res.message = "the solution found does not stabilise: max Re λ(A − G X) = " +
                  detail::Sci(res.closed_loop_max_real);
    return;
  }
  if (!(resid.Worst() <= options.accept_tol)) {
    res.message = "relative residual " + detail::Sci(resid.Worst()) + " above accept_tol " +
                  detail::Sci(options.accept_tol);
    return;
  }
  res.status = CareStatus::kOk;
}

}  // namespace

CareResult care(const Eigen::Ref<const MatrixXd>& a, const Eigen::Ref<const MatrixXd>& b,
                const Eigen::Ref<const MatrixXd>& q, const Eigen::Ref<const MatrixXd>& r,
                const CareOptions& options) {
  const Equation e = Prepare(a, b, q, r);
  CareResult res;
  res.options = options;
  res.q_asymmetry = detail::RelativeAsymmetry(q);
  res.r_asymmetry = detail::RelativeAsymmetry(r);
  if (e.n == 0) {
    res.status = CareStatus::kOk;
    res.x.resize(0, 0);
    res.gain.resize(e.m, 0);
    return res;
  }
  const Hamiltonian hm = BalancedHamiltonian(e, options);
  res.balancing = hm.d;
  res.sigma = hm.sigma;
  MatrixXd x;
  if (!SubspaceSolution(hm, e.n, options, res, x)) return res;
  const Residual resid = Refine(e, hm.d, options, x, res);
  Certify(e, b, x, resid, hm.h_norm, options, res);
  return res;
}

}  // namespace concord::linalg

#include "solvers/linalg/sparse_spectra.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/SymEigsSolver.h>

#include "solvers/common/errors.h"

namespace concord::linalg {

std::string ToString(SpectralMethod m) {
  switch (m) {
    case SpectralMethod::kDense: return "dense";
    case SpectralMethod::kDiagonal: return "diagonal";
    case SpectralMethod::kLanczos: return "lanczos";
    case SpectralMethod::kShiftInvert: return "shift-invert";
    case SpectralMethod::kPower: return "power";
  }
  return "?";
}

namespace {

// Spectra's operator interface over a product y = f(x) of size n.
struct Op {
  using Scalar = double;
  int n;
  std::function<void(const double*, double*)> f;
  mutable long count = 0;
  Eigen::Index rows() const { return n; }
  Eigen::Index cols() const { return n; }
  void perform_op(const double* x, double* y) const {
    ++count;
    f(x, y);
  }
};

constexpr double kKrylovTolerance = kRitzTolerance;
constexpr int kMaxRestarts = 300;
constexpr int kDenseBelow = 8;  // Spectra needs nev < ncv <= n; tiny problems go dense

// The wanted eigenpair of op (one), or false. Symmetric: Lanczos; otherwise Arnoldi (real part).
bool Krylov(Op& op, bool symmetric, Spectra::SortRule rule, const double* start, double& theta, Eigen::VectorXd& v,
            int subspace = 40, double tolerance = kKrylovTolerance) {
  const int ncv = std::min(op.n, subspace);
  if (symmetric) {
    Spectra::SymEigsSolver<Op> eigs(op, 1, ncv);
    start ? eigs.init(start) : eigs.init();
    eigs.compute(rule, kMaxRestarts, tolerance, rule);
    if (eigs.info() != Spectra::CompInfo::Successful) return false;
    theta = eigs.eigenvalues()(0);
    v = eigs.eigenvectors().col(0);
    return true;
  }
  Spectra::GenEigsSolver<Op> eigs(op, 1, ncv);
  start ? eigs.init(start) : eigs.init();
  eigs.compute(rule, kMaxRestarts, kKrylovTolerance, rule);
  if (eigs.info() != Spectra::CompInfo::Successful) return false;
  const std::complex<double> z = eigs.eigenvalues()(0);
  if (std::abs(z.imag()) > 1e-8 * std::max(1.0, std::abs(z))) return false;  // Perron's is real
  theta = z.real();
  v = eigs.eigenvectors().col(0).real();
  return true;
}

double AbsRowSumMax(const SparseMatrix& a) {
  Eigen::VectorXd rows = Eigen::VectorXd::Zero(a.rows()), cols = Eigen::VectorXd::Zero(a.cols());
  for (int k = 0; k < a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(a, k); it; ++it) {
      rows(it.row()) += std::abs(it.value());
      cols(it.col()) += std::abs(it.value());
    }
  return std::max(rows.maxCoeff(), cols.maxCoeff());
}

// Gershgorin: every eigenvalue has Re lambda >= min_i (a_ii - sum_{j != i} |a_ij|).
double GershgorinLow(const SparseMatrix& a) {
  Eigen::VectorXd low = a.diagonal();
  for (int k = 0; k < a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(a, k); it; ++it)
      if (it.row() != it.col()) low(it.row()) -= std::abs(it.value());
  return low.minCoeff();
}

// Residual, sign test and Collatz–Wielandt bracket of (value, v) for the Z-matrix a.
void Certify(const SparseMatrix& a, Eigen::VectorXd v, SpectralEstimate& e) {
  Eigen::Index at;
  v.cwiseAbs().maxCoeff(&at);
  if (v(at) < 0) v = -v;
  const Eigen::VectorXd av = a * v;
  e.residual = (av - e.value * v).norm() / v.norm();
  const bool one_sign = v.minCoeff() >= -1e-8 * v(at);
  if (v.minCoeff() > 0) {
    const Eigen::VectorXd q = av.cwiseQuotient(v);
    e.lower = q.minCoeff();
    e.upper = q.maxCoeff();
  }
  e.certified = one_sign && e.residual <= kSpectralTolerance * std::max(e.scale, 1e-300);
}

SpectralEstimate DenseZMin(const SparseMatrix& a, bool symmetric) {
  SpectralEstimate e;
  e.method = SpectralMethod::kDense;
  e.scale = AbsRowSumMax(a);
  const Eigen::MatrixXd d(a);
  Eigen::VectorXd v;
  if (symmetric) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d);
    e.value = es.eigenvalues()(0);
    v = es.eigenvectors().col(0);
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> es(d);
    Eigen::Index k;
    es.eigenvalues().real().minCoeff(&k);
    e.value = es.eigenvalues()(k).real();
    v = es.eigenvectors().col(k).real();
  }
  Certify(a, v, e);
  return e;
}

}  // namespace

SpectralEstimate ZMatrixMinEigenvalue(const SparseMatrix& a, bool symmetric) {
  const int n = static_cast<int>(a.rows());
  CONCORD_THROW_UNLESS(n == a.cols() && n >= 1, "ZMatrixMinEigenvalue: a square, non-empty matrix");
  if (n < kDenseBelow) return DenseZMin(a, symmetric);
  SpectralEstimate e;
  e.scale = AbsRowSumMax(a);
  double theta = 0.0;
  Eigen::VectorXd v;
  // Matrix-free first: it converges quickly where the spectrum near tau is well separated
  // (random graphs); a clustered one (long chains) falls through to shift-invert.
  Op direct{n, [&a](const double* x, double* y) {
              Eigen::Map<Eigen::VectorXd>(y, a.rows()).noalias() = a * Eigen::Map<const Eigen::VectorXd>(x, a.cols());
            }};
  if (Krylov(direct, symmetric, symmetric ? Spectra::SortRule::SmallestAlge : Spectra::SortRule::SmallestReal, nullptr,
             theta, v)) {
    e.method = SpectralMethod::kLanczos;
    e.value = theta;
    e.products = direct.count;
    Certify(a, v, e);
    if (e.certified) return e;
  }
  // Shift-invert below Gershgorin's bound: tau is then the eigenvalue nearest the shift (every
  // other has a larger real part), the largest in modulus of (A - sigma I)^-1.
  const double sigma = GershgorinLow(a) - 1e-6 * std::max(e.scale, 1e-300);
  SparseMatrix shifted = a;
  for (int i = 0; i < n; ++i) shifted.coeffRef(i, i) -= sigma;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt;
  Eigen::SparseLU<SparseMatrix> lu;
  if (symmetric) {
    ldlt.compute(shifted);
  } else {
    lu.analyzePattern(shifted);
    lu.factorize(shifted);
  }
  // Neither route answered: Gershgorin's sigma is still a true lower bound on tau, but not the
  // value; the caller sees certified = false (a check then fails, it does not crash).
  auto unanswered = [&] {
    e.method = SpectralMethod::kShiftInvert;
    e.value = e.lower = sigma;
    e.upper = INFINITY;
    e.products = direct.count;
    e.certified = false;
    return e;
  };
  if ((symmetric ? ldlt.info() : lu.info()) != Eigen::Success) return unanswered();
  Op inverse{n, [&](const double* x, double* y) {
               const Eigen::Map<const Eigen::VectorXd> in(x, n);
               Eigen::Map<Eigen::VectorXd>(y, n) = symmetric ? Eigen::VectorXd(ldlt.solve(in)) : Eigen::VectorXd(lu.solve(in));
             }};
  const bool ok = Krylov(inverse, symmetric, symmetric ? Spectra::SortRule::LargestAlge : Spectra::SortRule::LargestMagn,
                         v.size() == n ? v.data() : nullptr, theta, v);
  if (!(ok && theta > 0)) return unanswered();
  e.method = SpectralMethod::kShiftInvert;
  e.value = sigma + 1.0 / theta;
  e.products = direct.count + inverse.count;
  Certify(a, v, e);
  return e;
}

SpectralEstimate PowerNormEstimate(int rows, int cols, const Product& m, const Product& mt, const Eigen::VectorXd* start,
                                   int max_products) {
  SpectralEstimate e;
  e.method = SpectralMethod::kPower;
  if (rows == 0 || cols == 0) {
    e.certified = true;
    return e;
  }
  Eigen::VectorXd v(cols), mv(rows), g(cols);
  if (start && start->size() == cols && start->norm() > 0) v = *start;
  else
    for (int j = 0; j < cols; ++j) v(j) = 1.0 + 0.5 * std::sin(1.0 + j);  // no exact zero pattern
  v /= v.norm();
  double theta = 0.0;
  for (int k = 0; k < max_products; ++k) {
    m(v.data(), mv.data());
    mt(mv.data(), g.data());
    ++e.products;
    theta = v.dot(g);  // Rayleigh quotient of M^T M at a unit v: <= sigma_max^2
    e.residual = (g - theta * v).norm();
    const double gn = g.norm();
    if (!(gn > 0) || !std::isfinite(gn) || e.residual <= kSpectralTolerance * theta) break;
    v = g / gn;
  }
  e.value = std::sqrt(std::max(theta, 0.0));
  e.lower = e.value;
  e.scale = std::max(theta, 1e-300);
  e.certified = std::isfinite(theta) && e.residual <= kSpectralTolerance * e.scale;
  return e;
}

SpectralEstimate SpectralNormOf(int rows, int cols, const Product& m, const Product& mt, Eigen::VectorXd* start,
                                double tolerance) {
  SpectralEstimate e;
  e.method = SpectralMethod::kLanczos;
  if (rows == 0 || cols == 0) {
    e.certified = true;
    return e;
  }
  Eigen::VectorXd tmp(rows), v;
  Op gram{cols, [&](const double* x, double* y) {
            m(x, tmp.data());
            mt(tmp.data(), y);
          }};
  double theta = 0.0;
  const bool seeded = start && start->size() == cols && start->norm() > 0;
  Eigen::VectorXd seed;
  if (seeded) {
    // An exact eigenvector as the start makes the Krylov space invariant at once (a breakdown
    // Spectra restarts badly from): perturb it by a fixed pattern, a thousandth of its size.
    seed = *start / start->norm();
    for (int j = 0; j < cols; ++j) seed(j) += 1e-3 * std::sin(1.0 + j) / std::sqrt(static_cast<double>(cols));
  }
  if (cols < kDenseBelow) {
    Eigen::MatrixXd g(cols, cols);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(cols);
    for (int j = 0; j < cols; ++j) {
      unit.setZero();
      unit(j) = 1.0;
      gram.perform_op(unit.data(), g.col(j).data());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (g + g.transpose()));
    theta = es.eigenvalues()(cols - 1);
    v = es.eigenvectors().col(cols - 1);
    e.method = SpectralMethod::kDense;
  } else {
    // Seeded with a good vector a small subspace converges at once; else (or failing that) 20.
    const bool ok = (seeded && Krylov(gram, true, Spectra::SortRule::LargestAlge, seed.data(), theta, v, 6, tolerance)) ||
                    Krylov(gram, true, Spectra::SortRule::LargestAlge, nullptr, theta, v, 20, tolerance);
    if (!ok) {
      // Not an error of the caller's: fall back to power steps, whose Rayleigh quotient is an
      // estimate from below; `certified` then says whether its residual passes the test.
      SpectralEstimate p = PowerNormEstimate(rows, cols, m, mt, seeded ? &seed : nullptr);
      p.products += gram.count;
      return p;
    }
  }
  Eigen::VectorXd gv(cols);
  gram.perform_op(v.data(), gv.data());
  e.products = gram.count;
  e.value = std::sqrt(std::max(theta, 0.0));
  e.scale = std::max(theta, 1e-300);
  e.residual = (gv - theta * v).norm() / v.norm();
  m(v.data(), tmp.data());
  e.lower = tmp.norm() / v.norm();  // |M v| / |v| <= |M|
  e.certified = e.residual <= kSpectralTolerance * e.scale;
  if (start) *start = v;
  return e;
}

SpectralEstimate SpectralNormOf(const SparseMatrix& m, Eigen::VectorXd* start) {
  const int r = static_cast<int>(m.rows()), c = static_cast<int>(m.cols());
  return SpectralNormOf(
      r, c,
      [&](const double* x, double* y) { Eigen::Map<Eigen::VectorXd>(y, r).noalias() = m * Eigen::Map<const Eigen::VectorXd>(x, c); },
      [&](const double* x, double* y) {
        Eigen::Map<Eigen::VectorXd>(y, c).noalias() = m.transpose() * Eigen::Map<const Eigen::VectorXd>(x, r);
      },
      start);
}

}  // namespace concord::linalg

// Extreme eigenvalues and spectral norms of large sparse matrices without forming a dense one:
// Lanczos / Arnoldi (Spectra) on products, shift-invert on a sparse factorisation where the
// spectrum is clustered, and each answer certified after the fact (docs/theorem1.md, "At scale").
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace concord::linalg {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices

enum class SpectralMethod { kDense, kDiagonal, kLanczos, kShiftInvert, kPower };
std::string ToString(SpectralMethod m);  // dense | diagonal | lanczos | shift-invert | power

// An eigenvalue (or norm) with the numbers that certify it.
//   residual: |A v - value v| / |v| of the vector found (for a norm: of M^T M and value^2);
//   lower, upper: a bracket of the exact value where one is known (Collatz–Wielandt for a
//     Z-matrix with a positive vector; -inf / +inf otherwise);
//   certified: residual <= kSpectralTolerance * scale (scale: a bound on |A|), and for a Z-matrix
//     the vector has one sign, which makes the eigenvalue the Perron one (the smallest) and not
//     another converged one.
struct SpectralEstimate {
  double value = 0.0;
  double residual = 0.0;
  double lower = -INFINITY, upper = INFINITY;
  double scale = 0.0;
  SpectralMethod method = SpectralMethod::kDense;
  long products = 0;  // operator applications (products or solves)
  bool certified = false;
};

// The documented tolerance of `certified`, relative to the scale of the matrix.
inline constexpr double kSpectralTolerance = 1e-9;

// tau(A) = min Re lambda(A) of an irreducible square Z-matrix (off-diagonal entries <= 0). By
// Perron–Frobenius (A = sI - B, B >= 0) it is a real, simple eigenvalue with a positive vector,
// so it is found as the eigenvalue of A nearest a shift below it, and bracketed by
// min_i (Av)_i / v_i <= tau <= max_i (Av)_i / v_i. Symmetric A uses Lanczos, otherwise Arnoldi.
SpectralEstimate ZMatrixMinEigenvalue(const SparseMatrix& a, bool symmetric);

// The Krylov solvers' convergence test (Spectra's): Ritz estimate <= tolerance * |theta|.
inline constexpr double kRitzTolerance = 1e-12;

// The largest singular value of M (rows x cols), given y = M x and y = M^T x: Lanczos on M^T M.
// start (cols entries, or empty) seeds the iteration, e.g. with the vector of a previous call;
// on return it holds the right singular vector found. tolerance: the Ritz test's (a looser one
// for a caller that knows how much accuracy its decision needs; residual says what was reached).
using Product = std::function<void(const double* x, double* y)>;
SpectralEstimate SpectralNormOf(int rows, int cols, const Product& m, const Product& mt, Eigen::VectorXd* start = nullptr,
                                double tolerance = kRitzTolerance);
SpectralEstimate SpectralNormOf(const SparseMatrix& m, Eigen::VectorXd* start = nullptr);

// Power steps on M^T M from start (or a fixed pattern): value is an estimate of |M| from below
// (lower = value); certified when the residual passes the test above within max_products.
// SpectralNormOf falls back to it when Lanczos does not converge, rather than failing.
SpectralEstimate PowerNormEstimate(int rows, int cols, const Product& m, const Product& mt,
                                   const Eigen::VectorXd* start = nullptr, int max_products = 500);

}  // namespace concord::linalg

// Lanczos / shift-invert answers against dense eigensolvers on matrices small enough for both.
#define BOOST_TEST_MODULE sparse_spectra
#include <boost/test/unit_test.hpp>

#include <random>

#include <Eigen/Dense>

#include "solvers/linalg/certificates.h"
#include "solvers/linalg/sparse_spectra.h"

using namespace concord::linalg;

namespace {

// An irreducible Z-matrix: a directed ring (or, symmetric, a path) plus `extra` random edges per
// row, diagonal = in-weight + a random pinning on a few rows.
SparseMatrix RandomZ(int n, int extra, bool symmetric, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> w(0.2, 2.0);
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, (i + 1) % n) -= w(gen);
    for (int k = 0; k < extra; ++k) {
      const int j = pick(gen);
      if (j != i) a(i, j) -= w(gen);
    }
  }
  if (symmetric) a = 0.5 * (a + a.transpose()).eval();
  for (int i = 0; i < n; ++i) {
    a(i, i) = 0.0;
    a(i, i) = -a.row(i).sum() + (i % 7 == 0 ? w(gen) : 0.0);
  }
  return a.sparseView();
}

}  // namespace

BOOST_AUTO_TEST_CASE(z_matrix_smallest_eigenvalue_matches_dense) {
  for (int n : {9, 40, 150})
    for (int extra : {0, 3})
      for (bool symmetric : {true, false}) {
        const SparseMatrix a = RandomZ(n, extra, symmetric, 17u + n + extra);
        const Eigen::MatrixXd d(a);
        const double exact = symmetric ? Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d).eigenvalues()(0)
                                       : Eigen::EigenSolver<Eigen::MatrixXd>(d).eigenvalues().real().minCoeff();
        const SpectralEstimate e = ZMatrixMinEigenvalue(a, symmetric);
        BOOST_TEST_INFO("n " << n << " extra " << extra << " symmetric " << symmetric << " " << ToString(e.method));
        BOOST_TEST(std::abs(e.value - exact) <= 1e-10 * std::max(1.0, std::abs(exact)), e.value << " vs " << exact);
        BOOST_TEST(e.certified);
        BOOST_TEST(e.lower <= exact + 1e-9);
        BOOST_TEST(e.upper >= exact - 1e-9);
      }
}

BOOST_AUTO_TEST_CASE(a_long_path_goes_to_shift_invert) {
  // sym of a chain: tridiagonal with 1 - cos(k pi / (n + 1)) spectrum shifted; clustered near 0.
  const int n = 2000;
  SparseMatrix a(n, n);
  for (int i = 0; i < n; ++i) {
    a.insert(i, i) = 1.0;
    if (i) a.insert(i, i - 1) = -0.5;
    if (i + 1 < n) a.insert(i, i + 1) = -0.5;
  }
  const double exact = 1.0 - std::cos(M_PI / (n + 1));
  const SpectralEstimate e = ZMatrixMinEigenvalue(a, true);
  BOOST_TEST(ToString(e.method) == "shift-invert");
  BOOST_TEST(std::abs(e.value - exact) <= 1e-10 * exact, e.value << " vs " << exact);
  BOOST_TEST(e.certified);
}

BOOST_AUTO_TEST_CASE(spectral_norm_matches_the_dense_svd_and_warm_starts) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {5, 60, 150}) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) d(i, (i * 7 + k * 13) % n) += u(gen);
    const SparseMatrix m = d.sparseView();
    const double exact = SpectralNorm(d);
    Eigen::VectorXd warm;
    const SpectralEstimate e = SpectralNormOf(m, &warm);
    BOOST_TEST(std::abs(e.value - exact) <= 1e-10 * exact, e.value << " vs " << exact);
    BOOST_TEST(e.certified);
    BOOST_TEST(e.lower <= exact * (1 + 1e-12));
    // the same matrix again from its own vector: far fewer products
    const SpectralEstimate again = SpectralNormOf(m, &warm);
    BOOST_TEST(std::abs(again.value - exact) <= 1e-10 * exact);
    if (n > 8) BOOST_TEST(again.products < e.products);
  }
}

// The fallback when Lanczos does not converge: power steps give an estimate from below, certified
// only when its residual passes; never more than the true norm, never an exception.
BOOST_AUTO_TEST_CASE(power_norm_estimate_is_from_below_and_certified_only_when_converged) {
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  Eigen::MatrixXd a(60, 40);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < a.cols(); ++j) a(i, j) = nd(gen);
  a.col(3) *= 6.0;  // a clear gap between the two largest singular values
  const double exact = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues()(0);
  const Product m = [&](const double* x, double* y) {
    Eigen::Map<Eigen::VectorXd>(y, a.rows()) = a * Eigen::Map<const Eigen::VectorXd>(x, a.cols());
  };
  const Product mt = [&](const double* x, double* y) {
    Eigen::Map<Eigen::VectorXd>(y, a.cols()) = a.transpose() * Eigen::Map<const Eigen::VectorXd>(x, a.rows());
  };
  const SpectralEstimate full = PowerNormEstimate(60, 40, m, mt);
  BOOST_TEST(full.certified);
  BOOST_TEST(ToString(full.method) == "power");
  BOOST_TEST(full.value <= exact * (1 + 1e-14));
  BOOST_TEST(std::abs(full.value - exact) <= 1e-8 * exact);
  const SpectralEstimate one = PowerNormEstimate(60, 40, m, mt, nullptr, 1);
  BOOST_TEST(!one.certified);
  BOOST_TEST(one.products == 1);
  BOOST_TEST(one.value <= exact * (1 + 1e-14));
  BOOST_TEST(one.value > 0.1 * exact);
}

#include "lib/theorem1/eq14_step_norm.h"

#include "solvers/linalg/certificates.h"
#include "solvers/common/errors.h"

#include <cmath>

namespace concord {

double Step14Norm(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1, const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd cw = c_plus_w.asDiagonal(), cg = c_minus_gamma1.asDiagonal();
  return linalg::SpectralNorm(cw * H + cg * H * H);
}

namespace {

// M x = cw o (H x) + cg o (H (H x));  M^T z = H^T (cw o z + H^T (cg o z)).
struct Step14Products {
  using Vec = Eigen::VectorXd;
  const Eigen::VectorXd &cw, &cg;
  const SparseMatrix &H, &Ht;
  int N;
  Vec hx, t;
  void M(const double* x, double* y) {
    hx.noalias() = H * Eigen::Map<const Vec>(x, N);
    t.noalias() = H * hx;
    Eigen::Map<Vec>(y, N) = cw.cwiseProduct(hx) + cg.cwiseProduct(t);
  }
  void MT(const double* z, double* y) {
    const Eigen::Map<const Vec> zin(z, N);
    hx.noalias() = Ht * cg.cwiseProduct(zin);
    t = cw.cwiseProduct(zin) + hx;
    Eigen::Map<Vec>(y, N).noalias() = Ht * t;
  }
};

}  // namespace

linalg::SpectralEstimate Step14NormSparse(const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, const SparseMatrix& H,
                                          const SparseMatrix& Ht, Eigen::VectorXd* warm, double tolerance) {
  const int N = static_cast<int>(H.rows());
  Step14Products p{cw, cg, H, Ht, N, Eigen::VectorXd(N), Eigen::VectorXd(N)};
  return linalg::SpectralNormOf(
      N, N, [&](const double* x, double* y) { p.M(x, y); }, [&](const double* z, double* y) { p.MT(z, y); }, warm,
      tolerance);
}

NormDecision Step14NormDecided(const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, const SparseMatrix& H,
                               const SparseMatrix& Ht, const SparseMatrix& Hu, const SparseMatrix& H2u,
                               Eigen::VectorXd* warm, double loose_tolerance) {
  const int N = static_cast<int>(H.rows());
  Step14Products p{cw, cg, H, Ht, N, Eigen::VectorXd(N), Eigen::VectorXd(N)};
  // |M| <= |T|, T = |cw o H + cg o H^2| entry by entry: one pass over the shared pattern of Hu and
  // H2u for T x, one for T^T (T x).
  auto gram = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    Eigen::VectorXd tx = Eigen::VectorXd::Zero(N);
    for (int j = 0; j < N; ++j)
      for (SparseMatrix::InnerIterator a(Hu, j), b(H2u, j); a; ++a, ++b)
        tx(a.row()) += std::abs(cw(a.row()) * a.value() + cg(a.row()) * b.value()) * x(j);
    y.setZero(N);
    for (int j = 0; j < N; ++j)
      for (SparseMatrix::InnerIterator a(Hu, j), b(H2u, j); a; ++a, ++b)
        y(j) += std::abs(cw(a.row()) * a.value() + cg(a.row()) * b.value()) * tx(a.row());
  };
  auto upper = [&](const Eigen::VectorXd& v) { return NonnegativeNormBound(gram, v); };
  return DecideNorm(
      N, N, [&](const double* x, double* y) { p.M(x, y); }, [&](const double* z, double* y) { p.MT(z, y); }, upper,
      Step14Inside, warm, loose_tolerance);
}

}  // namespace concord

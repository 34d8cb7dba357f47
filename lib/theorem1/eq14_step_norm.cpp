#include "lib/theorem1/eq14_step_norm.h"

#include "solvers/linalg/certificates.h"

namespace concord {

double Step14Norm(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1, const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd cw = c_plus_w.asDiagonal(), cg = c_minus_gamma1.asDiagonal();
  return linalg::SpectralNorm(cw * H + cg * H * H);
}

linalg::SpectralEstimate Step14NormSparse(const Eigen::VectorXd& cw, const Eigen::VectorXd& cg, const SparseMatrix& H,
                                          const SparseMatrix& Ht, Eigen::VectorXd* warm) {
  using Vec = Eigen::VectorXd;
  using Map = Eigen::Map<Vec>;
  using ConstMap = Eigen::Map<const Vec>;
  const int N = static_cast<int>(H.rows());
  // M x = cw o (H x) + cg o (H (H x));  M^T z = H^T (cw o z + H^T (cg o z)).
  Vec hx(N), t(N);
  auto m = [&](const double* x, double* y) {
    hx.noalias() = H * ConstMap(x, N);
    t.noalias() = H * hx;
    Map(y, N) = cw.cwiseProduct(hx) + cg.cwiseProduct(t);
  };
  auto mt = [&](const double* z, double* y) {
    const ConstMap zin(z, N);
    hx.noalias() = Ht * cg.cwiseProduct(zin);
    t = cw.cwiseProduct(zin) + hx;
    Map(y, N).noalias() = Ht * t;
  };
  return linalg::SpectralNormOf(N, N, m, mt, warm);
}

}  // namespace concord

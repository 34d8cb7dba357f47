#include "synthesis/symmetric.h"

#include "synthesis/poly.h"

namespace concord::synthesis {

Eigen::MatrixXd Sym(const Eigen::MatrixXd& M) { return 0.5 * (M + M.transpose()); }

Eigen::MatrixXd ClippedCholesky(const Eigen::MatrixXd& M, double floor) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sym(M));
  const Eigen::VectorXd d = es.eigenvalues().cwiseMax(floor);
  const Eigen::MatrixXd C = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
  return Eigen::LLT<Eigen::MatrixXd>(Sym(C)).matrixL();
}

void SetLower(Eigen::VectorXd& x, int first, const Eigen::MatrixXd& L) {
  for (int i = 0; i < L.rows(); ++i)
    for (int j = 0; j <= i; ++j) x(first + VechIndex(i, j)) = L(i, j);
}

Eigen::MatrixXd FromVech(const Eigen::Ref<const Eigen::VectorXd>& x, int first, int n) {
  Eigen::MatrixXd P(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) P(i, j) = P(j, i) = x(first + VechIndex(i, j));
  return P;
}

}  // namespace concord::synthesis

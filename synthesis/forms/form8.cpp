#include "synthesis/forms/form8.h"

#include "solvers/linalg/certificates.h"
#include "synthesis/forms/proof.h"
#include "synthesis/symmetric.h"

namespace concord::synthesis {

Eigen::MatrixXd Form8Form::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& P) const {
  return A * P + P * A.transpose() - 2.0 * B * B.transpose();
}

PolyMatrix Form8Form::Matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const PolyMatrix& P) const {
  return Add(Add(MulConstLeft(A, P), MulConstRight(P, A.transpose())), FromConstant(2.0 * B * B.transpose()), -1.0);
}

Eigen::MatrixXd Form8Form::StartingP(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double q) const {
  const Eigen::MatrixXd X = ProofRiccati(A, B, std::max(q, 1e-3));
  if (X.size() == 0) return Eigen::MatrixXd::Identity(A.rows(), A.cols());
  return Sym(X.inverse());
}

std::optional<double> Form8Form::QminBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
  return Form8NullSpaceBound(A, B);
}

std::optional<double> Form8NullSpaceBound(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A.transpose(), Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  const double tol = std::max(1.0, s.size() ? s(0) : 0.0) * 1e-12 * A.rows();
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s(k) > tol;
  if (rank == A.rows()) return std::nullopt;
  const Eigen::MatrixXd V = svd.matrixV().rightCols(A.rows() - rank);  // Aᵀ V = 0
  const Eigen::MatrixXd BtV = B.transpose() * V;
  return 2.0 * linalg::MinEigSym(BtV.transpose() * BtV);
}

}  // namespace concord::synthesis

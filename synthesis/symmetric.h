// Small helpers on symmetric matrices shared by the forms, formulations and backends.
#pragma once

#include <Eigen/Dense>

namespace concord::synthesis {

// (M + Mᵀ) / 2.
Eigen::MatrixXd Sym(const Eigen::MatrixXd& M);

// Cholesky factor of the symmetric part of M with its eigenvalues clipped to >= floor: a start
// for a slack S with S Sᵀ ≈ M (exact where M is comfortably positive definite).
Eigen::MatrixXd ClippedCholesky(const Eigen::MatrixXd& M, double floor);

// Writes the lower triangle of L into x[first ..] in vech order (for a symmetric matrix: its vech).
void SetLower(Eigen::VectorXd& x, int first, const Eigen::MatrixXd& L);

// The symmetric n x n matrix whose vech is x[first ..].
Eigen::MatrixXd FromVech(const Eigen::Ref<const Eigen::VectorXd>& x, int first, int n);

}  // namespace concord::synthesis

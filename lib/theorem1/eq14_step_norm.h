// The step before (14): gamma_1 is to be chosen with
//   0 < |(cbar + wbar)(L + G) + (cbar - gamma1)(L + G)^2| < 1,
// cbar = diag(c_i), wbar = diag(w_i), w_i = xi_i^T P_i xi_i (spectral norm of the N x N matrix).
#pragma once

#include <Eigen/Dense>

#include "lib/model/graph_matrices.h"
#include "lib/theorem1/norm_bracket.h"
#include "solvers/linalg/sparse_spectra.h"

namespace concord {

// c_plus_w(i) = c_i + w_i, c_minus_gamma1(i) = c_i - gamma_i1; H = L + G.
double Step14Norm(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1, const Eigen::MatrixXd& H);

// The same norm at scale, from products with the sparse H and Ht = H^T only (Lanczos on M^T M).
// warm (N entries, or empty) seeds the iteration and returns the vector found: consecutive
// samples of a run then converge in a few products. tolerance: the Ritz test's.
linalg::SpectralEstimate Step14NormSparse(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1,
                                          const SparseMatrix& H, const SparseMatrix& Ht, Eigen::VectorXd* warm,
                                          double tolerance = linalg::kRitzTolerance);

// Where (14) asks the norm to be: inside (0, 1).
inline bool Step14Inside(double norm) { return norm > 0 && norm < 1; }

// The norm decided for Step14Inside (norm_bracket.h). The upper bound: |M| <= |T|, T the entrywise
// absolute value of (c + w) o H + (c - gamma1) o H^2; Hu and H2u are H and H H on one pattern
// (their union, in the same order: H + 0 H H and H H + 0 H).
NormDecision Step14NormDecided(const Eigen::VectorXd& c_plus_w, const Eigen::VectorXd& c_minus_gamma1,
                               const SparseMatrix& H, const SparseMatrix& Ht, const SparseMatrix& Hu,
                               const SparseMatrix& H2u, Eigen::VectorXd* warm, double loose_tolerance);

}  // namespace concord

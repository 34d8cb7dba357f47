// r (L + G) >= I, the network step of Theorem 1's proof, under the two readings of a matrix
// inequality for a non-symmetric L + G: the smallest real part of its eigenvalues, and the
// smallest eigenvalue of its symmetric part. Both at any N without a dense N x N matrix
// (docs/theorem1.md, "At scale").
#pragma once

#include "lib/model/graph_matrices.h"
#include "solvers/linalg/sparse_spectra.h"

namespace concord {

// Up to this many followers (or robots in one block) the readings take the dense path of the
// paper's five robots: exact agreement with the tests' dense references, and outputs that keep
// their bits. Above it, blocks go to Lanczos / shift-invert (linalg::ZMatrixMinEigenvalue).
inline constexpr int kDenseReadingsUpTo = 200;

struct RLgLambda {
  double lambda = 0.0;  // min Re lambda(L + G), or lambda_min((L + G + (L + G)^T) / 2)
  int blocks = 0;       // the blocks it was computed from (strongly / weakly connected components)
  int largest_block = 0;
  // The estimate of the block attaining lambda; `certified` is the conjunction over the blocks
  // solved iteratively (true when every block took a dense or diagonal path).
  linalg::SpectralEstimate at_min;
  bool certified = true;
  long products = 0;  // over every block
  int iterative_blocks = 0;  // blocks above dense_up_to (0: the dense numbers of small N)
};

// From the strongly connected components: L + G is block triangular in their order, so its
// spectrum is the union of the diagonal blocks'. Singleton blocks give their diagonal exactly,
// blocks up to dense_up_to robots a dense eigensolver (the numbers of Graph::HEigenvalues), and
// each larger one, a Z-matrix, its Perron eigenvalue tau (real, the smallest real part).
RLgLambda EigenvalueReading(const Graph& g, int dense_up_to = kDenseReadingsUpTo);

// Up to dense_up_to followers the dense symmetric eigensolver of today; above, per weakly
// connected component (the symmetric part is block diagonal over them), the smallest eigenvalue
// of a symmetric Z-matrix.
RLgLambda SymmetricPartReading(const Graph& g, int dense_up_to = kDenseReadingsUpTo);

// The principal submatrix of a square sparse matrix on the 0-based indices `rows` (increasing).
SparseMatrix PrincipalBlock(const SparseMatrix& m, const std::vector<int>& rows);

}  // namespace concord

// The matrices of a Graph, sparse: L, G, H = L + G in O(N + edges), and the strongly connected
// components that make H block triangular. What every network reading at scale is built from
// (lib/theorem1/r_lg.h); Graph's dense accessors remain for small N and tests.
#pragma once

#include <vector>

#include <Eigen/SparseCore>

#include "lib/model/graph.h"

namespace concord {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major

// N x N, entry for entry the dense Graph::Adjacency(), Laplacian(), Pinning(), H(). The
// Laplacian's and H's diagonals are stored even where they are 0 (a removed robot).
SparseMatrix SparseAdjacency(const Graph& g);  // row i-1 = what robot i hears
SparseMatrix SparseLaplacian(const Graph& g);  // D - A
SparseMatrix SparsePinning(const Graph& g);    // G = diag(g)
SparseMatrix SparseH(const Graph& g);          // L + G

// Strongly connected components of "i depends on j when a_ij > 0" (Tarjan's, iterative: no
// recursion however long the graph), in the order they complete: a component depends only on
// components before it, so ordered this way H is block lower triangular.
struct Components {
  int count = 0;
  std::vector<int> of;                    // of[i-1]: robot i's component
  std::vector<std::vector<int>> members;  // robots (1..N) of each component, increasing
};
Components StronglyConnected(const Graph& g);

}  // namespace concord

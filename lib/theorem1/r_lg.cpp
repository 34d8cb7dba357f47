#include "lib/theorem1/r_lg.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

#include "solvers/common/errors.h"
#include "solvers/linalg/certificates.h"

namespace concord {

using linalg::SpectralEstimate;
using linalg::SpectralMethod;

SparseMatrix PrincipalBlock(const SparseMatrix& m, const std::vector<int>& rows) {
  const int k = static_cast<int>(rows.size());
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < k; ++c)
    for (SparseMatrix::InnerIterator it(m, rows[c]); it; ++it) {
      const auto at = std::lower_bound(rows.begin(), rows.end(), static_cast<int>(it.row()));
      if (at != rows.end() && *at == it.row()) t.emplace_back(static_cast<int>(at - rows.begin()), c, it.value());
    }
  SparseMatrix b(k, k);
  b.setFromTriplets(t.begin(), t.end());
  return b;
}

namespace {

// One block's smallest (real part of an) eigenvalue: its diagonal, a dense eigensolver up to
// dense_up_to, else the Z-matrix's Perron eigenvalue.
SpectralEstimate BlockMin(const SparseMatrix& whole, const std::vector<int>& rows, bool symmetric, int dense_up_to) {
  SpectralEstimate e;
  e.certified = true;
  if (rows.size() == 1) {
    e.method = SpectralMethod::kDiagonal;
    e.value = e.lower = e.upper = whole.coeff(rows[0], rows[0]);
    return e;
  }
  const SparseMatrix block = PrincipalBlock(whole, rows);
  if (static_cast<int>(rows.size()) > dense_up_to) return linalg::ZMatrixMinEigenvalue(block, symmetric);
  const Eigen::MatrixXd d(block);
  if (symmetric) {
    e.value = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d, Eigen::EigenvaluesOnly).eigenvalues()(0);
  } else {
    Eigen::EigenSolver<Eigen::MatrixXd> es(d, /*computeEigenvectors=*/false);
    CONCORD_THROW_UNLESS(es.info() == Eigen::Success, "EigenvalueReading: the eigenvalue iteration did not converge");
    e.value = es.eigenvalues().real().minCoeff();
  }
  return e;
}

void Take(const SpectralEstimate& e, int size, int dense_up_to, RLgLambda& out) {
  out.largest_block = std::max(out.largest_block, size);
  out.iterative_blocks += size > 1 && size > dense_up_to;
  out.certified = out.certified && e.certified;
  out.products += e.products;
  if (e.value < out.lambda) {
    out.lambda = e.value;
    out.at_min = e;
  }
}

// Weakly connected components of the symmetric matrix's pattern (union-find), 0-based and each
// increasing, in the order of their smallest index.
std::vector<std::vector<int>> WeakComponents(const SparseMatrix& s) {
  const int n = static_cast<int>(s.rows());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int k = 0; k < s.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(s, k); it; ++it) {
      const int a = find(static_cast<int>(it.row())), b = find(static_cast<int>(it.col()));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> slot(n, -1);
  std::vector<std::vector<int>> out;
  for (int v = 0; v < n; ++v) {
    const int r = find(v);
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[slot[r]].push_back(v);
  }
  return out;
}

}  // namespace

RLgLambda EigenvalueReading(const Graph& g, int dense_up_to) {
  RLgLambda out;
  if (g.size() == 0) return out;
  const SparseMatrix H = SparseH(g);
  const Components c = StronglyConnected(g);
  out.lambda = INFINITY;
  out.blocks = c.count;
  std::vector<int> rows;
  for (const auto& robots : c.members) {
    rows.assign(robots.begin(), robots.end());
    for (int& v : rows) --v;
    Take(BlockMin(H, rows, false, dense_up_to), static_cast<int>(rows.size()), dense_up_to, out);
  }
  return out;
}

RLgLambda SymmetricPartReading(const Graph& g, int dense_up_to) {
  RLgLambda out;
  if (g.size() <= dense_up_to) {
    out.lambda = linalg::MinEigSym(g.H());
    out.blocks = 1;
    out.largest_block = g.size();
    return out;
  }
  const SparseMatrix H = SparseH(g);
  const SparseMatrix S = 0.5 * (H + SparseMatrix(H.transpose()));
  const auto components = WeakComponents(S);
  out.lambda = INFINITY;
  out.blocks = static_cast<int>(components.size());
  for (const auto& rows : components) Take(BlockMin(S, rows, true, dense_up_to), static_cast<int>(rows.size()), dense_up_to, out);
  return out;
}

}  // namespace concord

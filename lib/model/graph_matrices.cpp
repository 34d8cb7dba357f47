#include "lib/model/graph_matrices.h"

#include <algorithm>
#include <utility>

namespace concord {

namespace {

// `off` times a_ij off the diagonal, diag(i) on it (when diag is not empty): H's entries are
// d_i + g_i, summed as the dense H() sums them, and -a_ij.
SparseMatrix FromRows(const Graph& g, const Eigen::VectorXd& diag, double off) {
  const int n = g.size();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(g.EdgeCount()) + (diag.size() ? n : 0));
  for (int i = 1; i <= n; ++i) {
    if (diag.size()) t.emplace_back(i - 1, i - 1, diag(i - 1));
    if (off != 0.0)
      for (const auto& nb : g.InNeighbours(i)) t.emplace_back(i - 1, nb.j - 1, off * nb.w);
  }
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

Eigen::VectorXd PinningVector(const Graph& g) {
  Eigen::VectorXd v(g.size());
  for (int i = 1; i <= g.size(); ++i) v(i - 1) = g.g(i);
  return v;
}

}  // namespace

SparseMatrix SparseAdjacency(const Graph& g) { return FromRows(g, Eigen::VectorXd(), 1.0); }

SparseMatrix SparseLaplacian(const Graph& g) { return FromRows(g, g.InDegree(), -1.0); }

SparseMatrix SparsePinning(const Graph& g) { return FromRows(g, PinningVector(g), 0.0); }

SparseMatrix SparseH(const Graph& g) { return FromRows(g, g.InDegree() + PinningVector(g), -1.0); }

Components StronglyConnected(const Graph& g) {
  const int n = g.size();
  Components c;
  std::vector<int> index(n, -1), low(n, 0);
  c.of.assign(n, -1);
  std::vector<char> on_stack(n, 0);
  std::vector<int> stack;
  std::vector<std::pair<int, std::size_t>> call;  // (vertex, next in-neighbour to look at)
  int counter = 0;
  auto visit = [&](int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = 1;
    call.emplace_back(v, 0);
  };
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    visit(root);
    while (!call.empty()) {
      auto& [v, next] = call.back();
      const auto& in = g.InNeighbours(v + 1);
      if (next < in.size()) {
        const int w = in[next++].j - 1;
        if (index[w] < 0) {
          visit(w);  // invalidates v and next: the loop re-reads call.back()
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const int done = v;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
      if (low[done] != index[done]) continue;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        c.of[w] = c.count;
      } while (w != done);
      ++c.count;
    }
  }
  c.members.resize(c.count);
  for (int v = 0; v < n; ++v) c.members[c.of[v]].push_back(v + 1);
  return c;
}

}  // namespace concord

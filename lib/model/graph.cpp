#include "lib/model/graph.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <deque>
#include <string>
#include <utility>

#include "lib/model/graph_matrices.h"
#include "solvers/common/errors.h"
#include "solvers/common/names.h"

namespace concord {

namespace {

std::string Str(int v) { return std::to_string(v); }

// A caller's bad argument; the messages read "Graph: ...".
[[noreturn]] void Refuse(const std::string& what) { throw InputError("Graph", "", what); }

std::string Str(double v) {
  // std::to_string prints fixed with 6 decimals, which hides small or huge weights.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

Graph::Graph(int followers) : n_(followers) {
  if (followers < 0) Refuse("the number of followers must be >= 0, got " + Str(followers));
  in_.resize(n_);
  g_.assign(n_, 0.0);
  removed_.assign(n_, false);
}

void Graph::CheckIndex(int i, const char* what) const {
  if (i < 1 || i > n_) {
    Refuse(std::string(what) + " index " + Str(i) + " is out of range: followers are numbered 1.." + Str(n_) +
           " (the leader 0 is reached through the pinning g)");
  }
}

void Graph::SetEdge(int i, int j, double w) {
  CheckIndex(i, "receiving robot (i)");
  CheckIndex(j, "sending robot (j)");
  if (i == j) Refuse("self loop a(" + Str(i) + ", " + Str(i) + ") is not allowed (the Laplacian ignores it)");
  if (!std::isfinite(w) || w <= 0.0) {
    Refuse("edge weight a(" + Str(i) + ", " + Str(j) + ") must be finite and > 0, got " + Str(w) +
           " (use RemoveEdge to delete an edge)");
  }
  // A removed robot has no edge in or out: adding one would silently re-join it.
  if (removed_[i - 1] || removed_[j - 1])
    Refuse("edge a(" + Str(i) + ", " + Str(j) + ") touches removed robot " + Str(removed_[i - 1] ? i : j));
  auto& row = in_[i - 1];
  auto it = std::lower_bound(row.begin(), row.end(), j,
                             [](const Neighbour& n, int key) { return n.j < key; });
  if (it != row.end() && it->j == j) {
    it->w = w;
  } else {
    row.insert(it, Neighbour{j, w});
  }
}

void Graph::RemoveEdge(int i, int j) {
  CheckIndex(i, "receiving robot (i)");
  CheckIndex(j, "sending robot (j)");
  // Removing an absent edge is a no-op, so "cut every edge" loops need no membership test.
  auto& row = in_[i - 1];
  auto it = std::lower_bound(row.begin(), row.end(), j,
                             [](const Neighbour& n, int key) { return n.j < key; });
  if (it != row.end() && it->j == j) row.erase(it);
}

void Graph::SetPinning(int i, double g) {
  CheckIndex(i, "pinned robot");
  if (!std::isfinite(g) || g < 0.0) Refuse("pinning g(" + Str(i) + ") must be finite and >= 0, got " + Str(g));
  if (removed_[i - 1] && g > 0.0) Refuse("cannot pin removed robot " + Str(i) + " to the leader");
  g_[i - 1] = g;
}

void Graph::RemoveRobot(int i) {
  CheckIndex(i, "removed robot");
  in_[i - 1].clear();
  for (int k = 1; k <= n_; ++k) {
    if (k != i) RemoveEdge(k, i);
  }
  g_[i - 1] = 0.0;
  removed_[i - 1] = true;
}

bool Graph::removed(int i) const {
  CheckIndex(i, "robot");
  return removed_[i - 1];
}

double Graph::a(int i, int j) const {
  CheckIndex(i, "receiving robot (i)");
  CheckIndex(j, "sending robot (j)");
  const auto& row = in_[i - 1];
  auto it = std::lower_bound(row.begin(), row.end(), j,
                             [](const Neighbour& n, int key) { return n.j < key; });
  return (it != row.end() && it->j == j) ? it->w : 0.0;
}

double Graph::g(int i) const {
  CheckIndex(i, "pinned robot");
  return g_[i - 1];
}

int Graph::EdgeCount() const {
  int count = 0;
  for (const auto& row : in_) count += static_cast<int>(row.size());
  return count;
}

Eigen::MatrixXd Graph::Adjacency() const {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) {
    for (const auto& nb : in_[i]) A(i, nb.j - 1) = nb.w;
  }
  return A;
}

Eigen::VectorXd Graph::InDegree() const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    for (const auto& nb : in_[i]) d(i) += nb.w;
  }
  return d;
}

Eigen::MatrixXd Graph::Laplacian() const {
  Eigen::MatrixXd L = -Adjacency();
  L.diagonal() += InDegree();
  return L;
}

Eigen::MatrixXd Graph::Pinning() const {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n_, n_);
  for (int i = 0; i < n_; ++i) G(i, i) = g_[i];
  return G;
}

Eigen::MatrixXd Graph::H() const { return Laplacian() + Pinning(); }

namespace {

// Eigenvalues of H's diagonal block on the vertices m (increasing), appended to eig.
void BlockEigenvalues(const std::vector<std::vector<Graph::Neighbour>>& in, const Eigen::VectorXd& diag,
                      const std::vector<int>& comp, const std::vector<int>& m,
                      std::vector<std::complex<double>>& eig) {
  const int k = static_cast<int>(m.size());
  if (k == 1) {
    eig.emplace_back(diag(m[0]), 0.0);
    return;
  }
  // m is increasing, so a binary search maps a robot to its place in the block.
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(k, k);
  for (int r = 0; r < k; ++r) {
    block(r, r) = diag(m[r]);
    for (const auto& nb : in[m[r]]) {
      if (comp[nb.j - 1] != comp[m[r]]) continue;
      const int c = static_cast<int>(std::lower_bound(m.begin(), m.end(), nb.j - 1) - m.begin());
      block(r, c) -= nb.w;
    }
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(block, /*computeEigenvectors=*/false);
  CONCORD_THROW_UNLESS(es.info() == Eigen::Success, "Graph::HEigenvalues: the eigenvalue iteration did not converge");
  for (int r = 0; r < k; ++r) eig.push_back(es.eigenvalues()(r));
}

}  // namespace

Eigen::VectorXcd Graph::HEigenvalues() const {
  // H is block triangular once ordered by strongly connected components, so its spectrum is the
  // union of the diagonal blocks' spectra. Working per block gives the exact diagonal entries for
  // acyclic graphs (the chain's H is one defective Jordan block, whose eigenvalues a dense QR
  // would scatter by ~eps^(1/N)) and smaller problems otherwise.
  // Never forms the dense H: a large generated acyclic graph needs only its diagonal.
  const Eigen::VectorXd diag = InDegree() + Eigen::Map<const Eigen::VectorXd>(g_.data(), n_);
  const Components c = StronglyConnected(*this);
  const std::vector<int>& comp = c.of;
  std::vector<int> m;
  std::vector<std::complex<double>> eig;
  eig.reserve(n_);
  for (const auto& robots : c.members) {
    m.assign(robots.begin(), robots.end());
    for (int& v : m) --v;  // 0-based, as in_ is indexed
    BlockEigenvalues(in_, diag, comp, m, eig);
  }
  // A deterministic order (real part, then imaginary part) makes outputs comparable.
  std::sort(eig.begin(), eig.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  Eigen::VectorXcd out(n_);
  for (int r = 0; r < n_; ++r) out(r) = eig[r];
  return out;
}

std::vector<int> Graph::UnreachableFromLeader() const {
  // Breadth-first search from the leader along information flow: leader -> i when g_i > 0,
  // j -> i when a_ij > 0. Removed robots neither receive nor relay.
  std::vector<std::vector<int>> out(n_);
  for (int i = 0; i < n_; ++i) {
    if (removed_[i]) continue;
    for (const auto& nb : in_[i]) {
      if (!removed_[nb.j - 1]) out[nb.j - 1].push_back(i);
    }
  }
  std::vector<char> reached(n_, 0);
  std::deque<int> queue;
  for (int i = 0; i < n_; ++i) {
    if (!removed_[i] && g_[i] > 0.0) {
      reached[i] = 1;
      queue.push_back(i);
    }
  }
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (int w : out[v]) {
      if (!reached[w]) {
        reached[w] = 1;
        queue.push_back(w);
      }
    }
  }
  std::vector<int> missing;
  for (int i = 0; i < n_; ++i) {
    if (!removed_[i] && !reached[i]) missing.push_back(i + 1);
  }
  return missing;
}

bool Graph::HasSpanningTreeFromLeader() const { return UnreachableFromLeader().empty(); }

Graph ChainTopology(int followers) {
  Graph g(followers);
  if (followers >= 1) g.SetPinning(1, 1.0);
  for (int i = 2; i <= followers; ++i) g.SetEdge(i, i - 1, 1.0);
  return g;
}

Graph Fig3Topology() { return ChainTopology(5); }

Graph Fig14Topology() {
  Graph g = Fig3Topology();
  g.SetEdge(3, 1, 1.0);
  return g;
}

Graph RingTopology(int followers) {
  Graph g = ChainTopology(followers);
  if (followers >= 2) g.SetEdge(1, followers, 1.0);
  return g;
}

Graph RandomTopology(int followers, std::uint64_t seed) {
  auto uniform = [seed](std::uint64_t i, std::uint64_t j) {
    std::uint64_t x = seed ^ (i * 0x9E3779B97F4A7C15ull) ^ (j * 0xC2B2AE3D27D4EB4Full);
    for (int k = 0; k < 2; ++k) {  // splitmix64 finaliser, twice
      x += 0x9E3779B97F4A7C15ull;
      x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
      x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
      x ^= x >> 31;
    }
    return static_cast<double>(x >> 11) * 0x1.0p-53;
  };
  Graph g(followers);
  for (int i = 1; i <= followers; ++i) {
    const int parent = std::min(i - 1, static_cast<int>(uniform(i, 0) * i));  // 0..i-1
    if (parent == 0) g.SetPinning(i, 1.0);
    else g.SetEdge(i, parent, 1.0);
  }
  for (int i = 1; i <= followers; ++i)
    for (int j = 1; j <= followers; ++j)
      if (i != j && g.a(i, j) == 0.0 && uniform(i, j + 1000) < 0.25) g.SetEdge(i, j, 1.0);
  return g;
}

const std::vector<std::string>& TopologyNames() {
  static const std::vector<std::string> names = {"fig3", "fig14"};
  return names;
}

Graph NamedTopology(const std::string& name) {
  if (name == "fig3") return Fig3Topology();
  if (name == "fig14") return Fig14Topology();
  throw InputError("NamedTopology", "name", "unknown topology " + NotOneOf(name, TopologyNames()));
}

}  // namespace concord

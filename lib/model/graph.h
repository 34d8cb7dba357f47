// Directed communication graph of a leader (0) and followers 1..N.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace concord {

// a(i, j) > 0: follower i receives follower j's state. g(i) > 0: follower i receives the leader's.
// Followers keep their index when removed (withdrawn): a removed robot has no edge in or out.
class Graph {
 public:
  struct Neighbour {
    int j;     // 1..N
    double w;  // a_ij
  };

  explicit Graph(int followers = 0);

  int size() const { return n_; }
  // Every method taking a robot index throws InputError when it is outside 1..size().
  void SetEdge(int i, int j, double w = 1.0);  // InputError for i == j, w <= 0 or a removed robot
  void RemoveEdge(int i, int j);     // a no-op when there is no such edge
  void SetPinning(int i, double g);  // g >= 0 (g > 0 on a removed robot throws)
  // Removes every edge in and out of i and its pinning; later SetEdge touching i throws.
  void RemoveRobot(int i);
  bool removed(int i) const;

  double a(int i, int j) const;
  double g(int i) const;
  // Who robot i hears (j >= 1 only; the leader is g(i)), in increasing j. For the hot loop.
  const std::vector<Neighbour>& InNeighbours(int i) const { return in_.at(i - 1); }
  int EdgeCount() const;  // follower-follower edges

  Eigen::MatrixXd Adjacency() const;  // N x N, row i-1 = what robot i hears (dense; sparse: graph_matrices.h)
  Eigen::VectorXd InDegree() const;
  Eigen::MatrixXd Laplacian() const;  // D - A
  Eigen::MatrixXd Pinning() const;    // G = diag(g)
  Eigen::MatrixXd H() const;          // L + G
  // Sorted by real part, then imaginary part. Computed per strongly connected component, so
  // acyclic graphs give the diagonal of H exactly; a removed robot contributes an eigenvalue 0.
  Eigen::VectorXcd HEigenvalues() const;

  // Every follower not removed is reachable from the leader along directed edges (leader -> i
  // when g_i > 0, j -> i when a_ij > 0); removed robots do not relay. True when none is left.
  bool HasSpanningTreeFromLeader() const;
  std::vector<int> UnreachableFromLeader() const;  // followers not removed and not reachable

 private:
  void CheckIndex(int i, const char* what) const;
  int n_;
  std::vector<std::vector<Neighbour>> in_;  // in_[i-1]: sorted by j
  std::vector<double> g_;
  std::vector<bool> removed_;
};

// The paper's Fig. 3 (assumed chain: leader -> 1 -> 2 -> ... -> N) and Fig. 14 (Fig. 3 plus 1 -> 3).
Graph ChainTopology(int followers);
Graph Fig3Topology();
Graph Fig14Topology();
// A directed ring: leader -> 1 -> 2 -> ... -> N -> 1.
Graph RingTopology(int followers);
// Seeded: each robot i hears one robot of 0..i-1 (0: the leader), so there is a spanning tree
// rooted at the leader, plus each other ordered pair with probability 1/4; a function of the seed only.
Graph RandomTopology(int followers, std::uint64_t seed);
// "fig3" | "fig14"; throws InputError naming the known names.
Graph NamedTopology(const std::string& name);
const std::vector<std::string>& TopologyNames();

}  // namespace concord

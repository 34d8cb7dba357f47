// The readings of r (L + G) >= I at scale (blocks, Lanczos) against the dense path, on random
// digraphs small enough for both; the sparse matrices against the dense ones.
#define BOOST_TEST_MODULE r_lg
#include <boost/test/unit_test.hpp>

#include <random>

#include "lib/model/graph_matrices.h"
#include "lib/theorem1/r_lg.h"
#include "solvers/linalg/certificates.h"

using namespace concord;

namespace {

// A spanning tree from the leader plus k random in-neighbours per robot (one giant strongly
// connected block), or with acyclic = true only predecessors (every block a single robot);
// `removed` robots withdrawn afterwards.
Graph RandomGraph(int n, int k, unsigned seed, bool acyclic = false, int removed = 0) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> w(0.3, 2.0);
  Graph g(n);
  for (int i = 1; i <= n; ++i) {
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(gen);
    if (parent == 0) g.SetPinning(i, w(gen));
    else g.SetEdge(i, parent, w(gen));
    for (int e = 0; e < k; ++e) {
      const int j = acyclic ? (i > 1 ? std::uniform_int_distribution<int>(1, i - 1)(gen) : 0)
                            : std::uniform_int_distribution<int>(1, n)(gen);
      if (j >= 1 && j != i) g.SetEdge(i, j, w(gen));
    }
  }
  for (int r = 0; r < removed; ++r) g.RemoveRobot(1 + (r * 37) % n);
  return g;
}

void Agree(double a, double b, const std::string& what) {
  BOOST_TEST(std::abs(a - b) <= 1e-10 * std::max(1.0, std::abs(b)), what << ": " << a << " vs " << b);
}

}  // namespace

BOOST_AUTO_TEST_CASE(sparse_matrices_equal_the_dense_ones) {
  const Graph g = RandomGraph(60, 3, 1, false, 2);
  BOOST_TEST((Eigen::MatrixXd(SparseH(g)) - g.H()).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((Eigen::MatrixXd(SparseLaplacian(g)) - g.Laplacian()).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((Eigen::MatrixXd(SparsePinning(g)) - g.Pinning()).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST((Eigen::MatrixXd(SparseAdjacency(g)) - g.Adjacency()).cwiseAbs().maxCoeff() == 0.0);
}

BOOST_AUTO_TEST_CASE(components_make_h_block_lower_triangular) {
  for (unsigned seed : {2u, 3u}) {
    const Graph g = RandomGraph(120, 1, seed);
    const Components c = StronglyConnected(g);
    int robots = 0;
    for (const auto& m : c.members) robots += static_cast<int>(m.size());
    BOOST_TEST(robots == g.size());
    for (int i = 1; i <= g.size(); ++i)
      for (const auto& nb : g.InNeighbours(i)) BOOST_TEST(c.of[nb.j - 1] <= c.of[i - 1]);
  }
  BOOST_TEST(StronglyConnected(RandomGraph(100, 2, 4, true)).count == 100);
}

BOOST_AUTO_TEST_CASE(readings_at_scale_agree_with_the_dense_path) {
  int cases = 0, iterative = 0;
  for (int n : {12, 50, 150})
    for (int k : {1, 3})
      for (unsigned seed : {7u, 8u})
        for (int removed : {0, 3}) {
          const Graph g = RandomGraph(n, k, seed + n, false, removed);
          BOOST_TEST_INFO("n " << n << " k " << k << " seed " << seed << " removed " << removed);
          const Eigen::VectorXcd ev = g.HEigenvalues();
          const RLgLambda dense_e = EigenvalueReading(g), sparse_e = EigenvalueReading(g, 0);
          BOOST_TEST(dense_e.lambda == ev.real().minCoeff());  // the dense path is today's numbers
          BOOST_TEST(dense_e.iterative_blocks == 0);
          iterative += sparse_e.iterative_blocks >= 1;
          BOOST_TEST(sparse_e.certified);
          Agree(sparse_e.lambda, dense_e.lambda, "eigenvalue reading");
          const RLgLambda dense_s = SymmetricPartReading(g), sparse_s = SymmetricPartReading(g, 0);
          BOOST_TEST(dense_s.lambda == linalg::MinEigSym(g.H()));
          BOOST_TEST(sparse_s.certified);
          Agree(sparse_s.lambda, dense_s.lambda, "symmetric part reading");
          ++cases;
        }
  BOOST_TEST(cases == 24);
  BOOST_TEST(iterative >= 16);  // most graphs have a strongly connected block of several robots
}

BOOST_AUTO_TEST_CASE(acyclic_graphs_read_their_diagonal_at_any_size) {
  const Graph g = RandomGraph(3000, 3, 9, true);
  const RLgLambda e = EigenvalueReading(g);
  BOOST_TEST(e.blocks == 3000);
  BOOST_TEST(e.iterative_blocks == 0);
  BOOST_TEST(e.lambda == SparseH(g).diagonal().minCoeff());
  // above the threshold the symmetric part goes to Lanczos / shift-invert, certified
  const RLgLambda s = SymmetricPartReading(g);
  BOOST_TEST(s.iterative_blocks >= 1);
  BOOST_TEST(s.certified);
  BOOST_TEST(s.lambda <= e.lambda);  // lambda_min(sym H) <= min Re lambda(H)
}

#define BOOST_TEST_MODULE lib_graph
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lib/model/graph.h"
#include "solvers/common/errors.h"

using concord::Graph;

namespace {

// Exact comparison: every entry of the hand-computed graphs is a small dyadic number.
void CheckMatrix(const Eigen::MatrixXd& got, const std::vector<std::vector<double>>& want) {
  BOOST_TEST_REQUIRE(got.rows() == static_cast<Eigen::Index>(want.size()));
  for (std::size_t r = 0; r < want.size(); ++r) {
    BOOST_TEST_REQUIRE(got.cols() == static_cast<Eigen::Index>(want[r].size()));
    for (std::size_t c = 0; c < want[r].size(); ++c) {
      BOOST_TEST(got(r, c) == want[r][c], "entry (" << r + 1 << ", " << c + 1 << ")");
    }
  }
}

void CheckEigenvalues(const Eigen::VectorXcd& got, const std::vector<std::complex<double>>& want,
                      double tol) {
  BOOST_TEST_REQUIRE(got.size() == static_cast<Eigen::Index>(want.size()));
  for (std::size_t k = 0; k < want.size(); ++k) {
    BOOST_TEST(std::abs(got(k) - want[k]) <= tol, "eigenvalue " << k << ": " << got(k) << " vs " << want[k]);
  }
}

bool Throws(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
  } catch (const concord::InputError& e) {
    return std::string(e.what()).find(fragment) != std::string::npos;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(chain_matrices) {
  const Graph g = concord::ChainTopology(5);
  BOOST_TEST(g.size() == 5);
  BOOST_TEST(g.EdgeCount() == 4);
  BOOST_TEST(g.g(1) == 1.0);
  for (int i = 2; i <= 5; ++i) BOOST_TEST(g.g(i) == 0.0);
  CheckMatrix(g.Adjacency(), {{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, {0, 1, 0, 0, 0}, {0, 0, 1, 0, 0}, {0, 0, 0, 1, 0}});
  CheckMatrix(g.Laplacian(),
              {{0, 0, 0, 0, 0}, {-1, 1, 0, 0, 0}, {0, -1, 1, 0, 0}, {0, 0, -1, 1, 0}, {0, 0, 0, -1, 1}});
  CheckMatrix(g.Pinning(), {{1, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}});
  // Lower bidiagonal with a unit diagonal.
  CheckMatrix(g.H(), {{1, 0, 0, 0, 0}, {-1, 1, 0, 0, 0}, {0, -1, 1, 0, 0}, {0, 0, -1, 1, 0}, {0, 0, 0, -1, 1}});
  const Eigen::VectorXd d = g.InDegree();
  BOOST_TEST(d(0) == 0.0);
  for (int i = 1; i < 5; ++i) BOOST_TEST(d(i) == 1.0);
}

BOOST_AUTO_TEST_CASE(chain_eigenvalues_are_exactly_one) {
  // H is a single defective Jordan block: a dense QR would scatter its eigenvalues by ~1e-3.
  const Eigen::VectorXcd ev = concord::ChainTopology(5).HEigenvalues();
  BOOST_TEST_REQUIRE(ev.size() == 5);
  for (int k = 0; k < 5; ++k) {
    BOOST_TEST(ev(k).real() == 1.0);
    BOOST_TEST(ev(k).imag() == 0.0);
  }
  BOOST_TEST(concord::ChainTopology(5).HasSpanningTreeFromLeader());
  BOOST_TEST(concord::ChainTopology(5).UnreachableFromLeader().empty());
}

BOOST_AUTO_TEST_CASE(fig3_and_fig14) {
  const Graph f3 = concord::Fig3Topology();
  const Graph chain = concord::ChainTopology(5);
  BOOST_TEST((f3.H() - chain.H()).norm() == 0.0);

  const Graph f14 = concord::Fig14Topology();
  BOOST_TEST(f14.EdgeCount() == 5);
  BOOST_TEST(f14.a(3, 1) == 1.0);
  BOOST_TEST(f14.a(1, 3) == 0.0);
  CheckMatrix(f14.Laplacian(),
              {{0, 0, 0, 0, 0}, {-1, 1, 0, 0, 0}, {-1, -1, 2, 0, 0}, {0, 0, -1, 1, 0}, {0, 0, 0, -1, 1}});
  CheckEigenvalues(f14.HEigenvalues(), {1, 1, 1, 1, 2}, 0.0);
  BOOST_TEST(f14.HasSpanningTreeFromLeader());

  BOOST_TEST((concord::NamedTopology("fig3").H() - f3.H()).norm() == 0.0);
  BOOST_TEST((concord::NamedTopology("fig14").H() - f14.H()).norm() == 0.0);
  BOOST_TEST(concord::TopologyNames() == (std::vector<std::string>{"fig3", "fig14"}));
  BOOST_TEST(Throws([] { concord::NamedTopology("fig4"); }, "fig3, fig14"));
  BOOST_TEST(Throws([] { concord::NamedTopology("fig4"); }, "'fig4'"));
  BOOST_TEST(Throws([] { concord::NamedTopology("fig4"); }, "did you mean"));
}

BOOST_AUTO_TEST_CASE(unpinned_cycle_has_no_spanning_tree) {
  Graph g(3);
  g.SetEdge(2, 1);
  g.SetEdge(3, 2);
  g.SetEdge(1, 3);
  BOOST_TEST(!g.HasSpanningTreeFromLeader());
  BOOST_TEST(g.UnreachableFromLeader() == (std::vector<int>{1, 2, 3}));
  // L = I - P for the cyclic shift P: eigenvalues 1 - exp(2 pi i k / 3).
  const double s = std::sqrt(3.0) / 2.0;
  CheckEigenvalues(g.HEigenvalues(), {{0.0, 0.0}, {1.5, -s}, {1.5, s}}, 1e-12);

  // Pinning any one robot of the cycle roots a spanning tree at the leader.
  g.SetPinning(2, 1.0);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  CheckMatrix(g.H(), {{1, 0, -1}, {-1, 2, 0}, {0, -1, 1}});
  const Eigen::VectorXcd ev = g.HEigenvalues();
  // By hand: trace 4, det(H) = 1*(2*1 - 0) - 0 + (-1)*((-1)*(-1) - 0) = 1.
  BOOST_TEST(std::abs(ev.sum() - std::complex<double>(4.0, 0.0)) < 1e-12);
  BOOST_TEST(std::abs(ev.prod() - std::complex<double>(1.0, 0.0)) < 1e-12);
  for (int k = 0; k < 3; ++k) BOOST_TEST(ev(k).real() > 0.0);  // M-matrix: spanning tree => Re > 0
}

BOOST_AUTO_TEST_CASE(star_centred_on_robot_1) {
  Graph g(5);
  g.SetPinning(1, 1.0);
  for (int i = 2; i <= 5; ++i) g.SetEdge(i, 1);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  CheckMatrix(g.Laplacian(),
              {{0, 0, 0, 0, 0}, {-1, 1, 0, 0, 0}, {-1, 0, 1, 0, 0}, {-1, 0, 0, 1, 0}, {-1, 0, 0, 0, 1}});
  CheckEigenvalues(g.HEigenvalues(), {1, 1, 1, 1, 1}, 0.0);
  g.RemoveRobot(1);
  BOOST_TEST(g.UnreachableFromLeader() == (std::vector<int>{2, 3, 4, 5}));
  BOOST_TEST(g.EdgeCount() == 0);
}

BOOST_AUTO_TEST_CASE(star_from_the_leader) {
  Graph g(4);
  for (int i = 1; i <= 4; ++i) g.SetPinning(i, 0.5 * i);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  BOOST_TEST(g.EdgeCount() == 0);
  CheckMatrix(g.Laplacian(), {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}});
  CheckMatrix(g.H(), {{0.5, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1.5, 0}, {0, 0, 0, 2}});
  CheckEigenvalues(g.HEigenvalues(), {0.5, 1, 1.5, 2}, 0.0);
}

BOOST_AUTO_TEST_CASE(weighted_edges) {
  Graph g(3);
  g.SetPinning(1, 2.0);
  g.SetEdge(2, 1, 0.5);
  g.SetEdge(2, 3, 1.5);
  g.SetEdge(3, 2, 3.0);
  const Eigen::VectorXd d = g.InDegree();
  BOOST_TEST(d(0) == 0.0);
  BOOST_TEST(d(1) == 2.0);
  BOOST_TEST(d(2) == 3.0);
  CheckMatrix(g.Laplacian(), {{0, 0, 0}, {-0.5, 2, -1.5}, {0, -3, 3}});
  CheckMatrix(g.H(), {{2, 0, 0}, {-0.5, 2, -1.5}, {0, -3, 3}});
  // Blocks {1} -> 2 and {2,3}: trace 5, determinant 1.5 -> (5 -+ sqrt(19)) / 2.
  const double r = std::sqrt(19.0);
  CheckEigenvalues(g.HEigenvalues(), {(5.0 - r) / 2.0, 2.0, (5.0 + r) / 2.0}, 1e-12);
  // Laplacian rows sum to zero whatever the weights.
  BOOST_TEST(g.Laplacian().rowwise().sum().cwiseAbs().maxCoeff() == 0.0);
  // Setting an edge again replaces its weight.
  g.SetEdge(2, 1, 4.0);
  BOOST_TEST(g.a(2, 1) == 4.0);
  BOOST_TEST(g.EdgeCount() == 3);
  BOOST_TEST(g.InDegree()(1) == 5.5);
}

BOOST_AUTO_TEST_CASE(unreachable_nodes) {
  Graph g(5);
  g.SetPinning(1, 1.0);
  g.SetEdge(2, 1);
  g.SetEdge(4, 3);  // 3 hears nobody, so 4 (and 5 through it) cannot be reached
  g.SetEdge(5, 4);
  g.SetEdge(3, 5);  // a cycle 3 -> 4 -> 5 -> 3 that does not hear the leader
  BOOST_TEST(!g.HasSpanningTreeFromLeader());
  BOOST_TEST(g.UnreachableFromLeader() == (std::vector<int>{3, 4, 5}));
  g.SetEdge(4, 2);  // one edge into the cycle reaches all of it
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  // Direction matters: an edge from the cycle to robot 2 would not help.
  Graph h(3);
  h.SetPinning(1, 1.0);
  h.SetEdge(1, 2);
  h.SetEdge(1, 3);
  BOOST_TEST(h.UnreachableFromLeader() == (std::vector<int>{2, 3}));
}

BOOST_AUTO_TEST_CASE(in_neighbours_sorted) {
  Graph g(5);
  g.SetEdge(1, 5, 0.5);
  g.SetEdge(1, 2, 2.0);
  g.SetEdge(1, 4, 1.0);
  g.SetEdge(1, 3, 3.0);
  g.SetEdge(1, 4, 7.0);  // replaces, no duplicate
  const auto& nb = g.InNeighbours(1);
  BOOST_TEST_REQUIRE(nb.size() == 4u);
  const int js[] = {2, 3, 4, 5};
  const double ws[] = {2.0, 3.0, 7.0, 0.5};
  for (int k = 0; k < 4; ++k) {
    BOOST_TEST(nb[k].j == js[k]);
    BOOST_TEST(nb[k].w == ws[k]);
  }
  BOOST_TEST(g.InNeighbours(2).empty());
  BOOST_TEST(g.EdgeCount() == 4);
  g.RemoveEdge(1, 3);
  BOOST_TEST(g.InNeighbours(1).size() == 3u);
  BOOST_TEST(g.InNeighbours(1)[1].j == 4);
}

BOOST_AUTO_TEST_CASE(edit_edges) {
  Graph g = concord::ChainTopology(3);
  g.RemoveEdge(3, 2);
  BOOST_TEST(g.a(3, 2) == 0.0);
  BOOST_TEST(g.EdgeCount() == 1);
  BOOST_TEST(g.UnreachableFromLeader() == (std::vector<int>{3}));
  g.RemoveEdge(3, 2);  // absent: no-op
  BOOST_TEST(g.EdgeCount() == 1);
  g.SetEdge(3, 1, 2.0);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  CheckMatrix(g.H(), {{1, 0, 0}, {-1, 1, 0}, {-2, 0, 2}});
  g.SetPinning(1, 0.0);  // g = 0 unpins
  BOOST_TEST(g.UnreachableFromLeader() == (std::vector<int>{1, 2, 3}));
}

BOOST_AUTO_TEST_CASE(remove_robot_in_chain_and_fig14) {
  Graph chain = concord::ChainTopology(5);
  chain.RemoveRobot(2);
  BOOST_TEST(chain.removed(2));
  BOOST_TEST(!chain.removed(3));
  BOOST_TEST(chain.size() == 5);  // indices are kept
  BOOST_TEST(chain.a(2, 1) == 0.0);
  BOOST_TEST(chain.a(3, 2) == 0.0);
  BOOST_TEST(chain.EdgeCount() == 2);
  BOOST_TEST(!chain.HasSpanningTreeFromLeader());
  BOOST_TEST(chain.UnreachableFromLeader() == (std::vector<int>{3, 4, 5}));
  const Eigen::MatrixXd H = chain.H();
  BOOST_TEST(H.row(1).cwiseAbs().sum() == 0.0);
  BOOST_TEST(H.col(1).cwiseAbs().sum() == 0.0);
  // Row 3 lost its only neighbour: its in-degree is gone too.
  BOOST_TEST(H(2, 2) == 0.0);
  CheckEigenvalues(chain.HEigenvalues(), {0, 0, 1, 1, 1}, 0.0);

  Graph f14 = concord::Fig14Topology();
  f14.RemoveRobot(2);
  BOOST_TEST(f14.HasSpanningTreeFromLeader());  // 3 still hears 1, and relays to 4 and 5
  BOOST_TEST(f14.Laplacian()(2, 2) == 1.0);
  BOOST_TEST(f14.Laplacian()(2, 0) == -1.0);
  BOOST_TEST(f14.InNeighbours(3).size() == 1u);

  Graph f14b = concord::Fig14Topology();
  f14b.RemoveRobot(1);  // loses the only pinned robot
  BOOST_TEST(f14b.g(1) == 0.0);
  BOOST_TEST(f14b.UnreachableFromLeader() == (std::vector<int>{2, 3, 4, 5}));
  f14b.RemoveRobot(1);  // again: no-op
  BOOST_TEST(f14b.removed(1));

  // Everything removed: nothing left to reach.
  Graph one = concord::ChainTopology(1);
  one.RemoveRobot(1);
  BOOST_TEST(one.HasSpanningTreeFromLeader());
  BOOST_TEST(one.UnreachableFromLeader().empty());
}

BOOST_AUTO_TEST_CASE(bad_input_throws) {
  Graph g(3);
  BOOST_TEST(Throws([&] { g.SetEdge(0, 1); }, "1..3"));
  BOOST_TEST(Throws([&] { g.SetEdge(1, 4); }, "1..3"));
  BOOST_TEST(Throws([&] { g.SetEdge(2, 2); }, "self loop"));
  BOOST_TEST(Throws([&] { g.SetEdge(1, 2, 0.0); }, "> 0"));
  BOOST_TEST(Throws([&] { g.SetEdge(1, 2, -1.0); }, "> 0"));
  BOOST_TEST(Throws([&] { g.SetEdge(1, 2, std::nan("")); }, "finite"));
  BOOST_TEST(Throws([&] { g.SetEdge(1, 2, INFINITY); }, "finite"));
  BOOST_TEST(Throws([&] { g.SetPinning(1, -0.5); }, ">= 0"));
  BOOST_TEST(Throws([&] { g.SetPinning(1, std::nan("")); }, "finite"));
  BOOST_TEST(Throws([&] { g.SetPinning(4, 1.0); }, "1..3"));
  BOOST_TEST(Throws([&] { g.RemoveEdge(0, 1); }, "1..3"));
  BOOST_TEST(Throws([&] { g.RemoveRobot(4); }, "1..3"));
  BOOST_TEST(Throws([&] { (void)g.a(1, 0); }, "1..3"));
  BOOST_TEST(Throws([&] { (void)g.g(0); }, "1..3"));
  BOOST_TEST(Throws([] { Graph bad(-1); }, ">= 0"));
  BOOST_TEST(Throws([&] { (void)g.removed(4); }, "1..3"));
  try {
    g.SetEdge(1, 5);
    BOOST_FAIL("robot 5 of 3 was accepted");
  } catch (const concord::InputError& e) {
    BOOST_TEST(std::string(e.what()) == "Graph: sending robot (j) index 5 is out of range: followers are numbered "
                                        "1..3 (the leader 0 is reached through the pinning g)");
    BOOST_TEST(concord::ExitCode(e) == 2);
  }
  BOOST_TEST(g.EdgeCount() == 0);  // nothing was added by the failed calls
  g.RemoveRobot(2);
  BOOST_TEST(Throws([&] { g.SetEdge(1, 2); }, "removed robot 2"));
  BOOST_TEST(Throws([&] { g.SetEdge(2, 1); }, "removed robot 2"));
  BOOST_TEST(Throws([&] { g.SetPinning(2, 1.0); }, "removed robot 2"));
  BOOST_CHECK_NO_THROW(g.SetPinning(2, 0.0));
}

BOOST_AUTO_TEST_CASE(empty_graph) {
  const Graph g;
  BOOST_TEST(g.size() == 0);
  BOOST_TEST(g.HEigenvalues().size() == 0);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
  BOOST_TEST(concord::ChainTopology(0).EdgeCount() == 0);
}

BOOST_AUTO_TEST_CASE(large_chain_eigenvalues) {
  // Deep graphs must not exhaust the stack in the component search.
  const Graph g = concord::ChainTopology(100000);
  const Eigen::VectorXcd ev = g.HEigenvalues();
  BOOST_TEST(ev.size() == 100000);
  BOOST_TEST((ev.array() - 1.0).abs().maxCoeff() == 0.0);
  BOOST_TEST(g.HasSpanningTreeFromLeader());
}

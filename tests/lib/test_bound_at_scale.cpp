// (20) and step (14) along a run: the sparse path (per robot blocks, Lanczos on products) against
// the dense nN x nN matrices of the paper's scenario.
#define BOOST_TEST_MODULE bound_at_scale
#include <boost/test/unit_test.hpp>

#include <random>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq14_step_norm.h"
#include "lib/theorem1/eq20_bound.h"
#include "solvers/linalg/sparse_spectra.h"

using namespace concord;

namespace {

void Agree(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  BOOST_REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    BOOST_TEST(std::abs(a[k] - b[k]) <= 1e-10 * std::max(1.0, std::abs(b[k])), what << "[" << k << "] " << a[k] << " vs " << b[k]);
}

}  // namespace

BOOST_AUTO_TEST_CASE(sparse_and_dense_bound_agree_on_the_paper_scenario) {
  for (const char* set : {"law.name=proposed", "law.name=lv"}) {
    const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                    {"horizon=8", "faults.noise_sigma=0", set});
    const SimulationResult r = Simulate(s);
    BOOST_REQUIRE(r.ok());
    // The strict tolerance: every value by Lanczos (the default decides, see below).
    const BoundSeries dense = BoundAlong(s, r, 1.0), sparse = BoundAlong(s, r, 1.0, 0, linalg::kRitzTolerance);
    BOOST_REQUIRE(dense.t.size() > 10);
    Agree(sparse.R, dense.R, "R");
    Agree(sparse.F, dense.F, "F");
    Agree(sparse.Pi0, dense.Pi0, "Pi0");
    Agree(sparse.step14, dense.step14, "step14");
    Agree(sparse.margin, dense.margin, "margin");
  }
}

BOOST_AUTO_TEST_CASE(step14_sparse_matches_dense_on_random_graphs) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int n : {6, 40, 150}) {
    Graph g(n);
    g.SetPinning(1, 1.0);
    for (int i = 2; i <= n; ++i) {
      g.SetEdge(i, i - 1, 1.0);
      g.SetEdge(i, 1 + (i * 31) % n == i ? 1 : 1 + (i * 31) % n, 0.5);
    }
    Eigen::VectorXd cw(n), cg(n);
    for (int i = 0; i < n; ++i) cw(i) = u(gen), cg(i) = u(gen);
    const SparseMatrix H = SparseH(g), Ht = H.transpose();
    Eigen::VectorXd warm;
    const double exact = Step14Norm(cw, cg, g.H());
    const auto e = Step14NormSparse(cw, cg, H, Ht, &warm);
    BOOST_TEST(std::abs(e.value - exact) <= 1e-10 * exact, e.value << " vs " << exact);
    BOOST_TEST(e.certified);
  }
}

namespace {

const Scenario& Paper() {
  static const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                         {"horizon=8", "faults.noise_sigma=0", "law.name=proposed"});
  return s;
}

}  // namespace

// The default path above the threshold: each norm decided by a bracket. Every sample's decision
// (the sign of margin(t), step (14) inside (0, 1)) is the dense path's, certified, and the values
// are estimates from below.
BOOST_AUTO_TEST_CASE(loose_estimates_decide_as_the_dense_path) {
  const SimulationResult r = Simulate(Paper());
  BOOST_REQUIRE(r.ok());
  const BoundSeries dense = BoundAlong(Paper(), r, 1.0), loose = BoundAlong(Paper(), r, 1.0, 0);
  BOOST_TEST(!dense.iterative);
  BOOST_TEST(loose.iterative);
  BOOST_REQUIRE(loose.t.size() == dense.t.size());
  for (std::size_t k = 0; k < dense.t.size(); ++k) {
    BOOST_TEST((loose.margin[k] > 0) == (dense.margin[k] > 0), "margin[" << k << "]");
    BOOST_TEST(Step14Inside(loose.step14[k]) == Step14Inside(dense.step14[k]), "step14[" << k << "]");
    BOOST_TEST(loose.R[k] <= dense.R[k] * (1 + 1e-10), "from below, R[" << k << "]");
    BOOST_TEST(loose.step14[k] <= dense.step14[k] * (1 + 1e-10), "from below, step14[" << k << "]");
  }
  BOOST_TEST(loose.r_certified + loose.step14_certified > 0u);
  BOOST_TEST(loose.r_certified <= loose.t.size());
}

#define BOOST_TEST_MODULE kernel_lanes
// The laws' sweep evaluates two active neighbours in robot order at once, one per SSE2 lane
// (lib/laws/kernel.h, lib/laws/lanes.h). Each lane must give its robot the bits of the one-robot
// path: every output of the two kernels is compared byte for byte, on random platoons.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/network/network.h"
#include "tests/common/generated_platoon.h"

using namespace concord;
using concord::testing::GeneratedGraph;
using concord::testing::GeneratePlatoon;

namespace {

// Every reading of every law with a kernel (the printed sums have no two-lane formula: the sweep
// must then evaluate one robot at a time, and still agree).
std::vector<std::string> EveryLaw() {
  std::vector<std::string> laws;
  for (const std::string sum : {"eta", "printed"})
    for (const std::string w : {"xi", "eta"})
      for (const std::string leak : {"quadratic", "linear"})
        laws.push_back(fmt::format("{{name: proposed, sum_form: {}, w_source: {}, leakage: {}, r: 3.5, phi: 0.7}}",
                                   sum, w, leak));
  laws.push_back("{name: lv, phi: 0.4}");
  laws.push_back("{name: hu, hu_feedforward: 0.8}");
  laws.push_back("{name: none}");
  return laws;
}

// A platoon of N robots whose in-degrees range from 0 to N - 1 (random weights and pinning),
// with gains that are not symmetric, agents unlike in more entries than the mass and, when
// withdrawn, some robots stopped or coasting.
Platoon RandomPlatoon(int N, std::uint64_t seed, bool withdrawn) {
  Platoon p = GeneratePlatoon(N, GeneratedGraph::kNearest, seed);  // its graph is replaced below
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Graph g(N);
  for (int i = 1; i <= N; ++i) {
    const double pick = unit(rng);
    const int degree = std::min(N - 1, pick < 0.25 ? 0 : pick < 0.5 ? 1 : pick < 0.75 ? 3 : N - 1);
    std::vector<int> others;
    for (int j = 1; j <= N; ++j)
      if (j != i) others.push_back(j);
    std::shuffle(others.begin(), others.end(), rng);
    for (int e = 0; e < degree; ++e) g.SetEdge(i, others[e], 0.1 + 3.0 * unit(rng));
    if (unit(rng) < 0.6) g.SetPinning(i, 0.1 + 2.0 * unit(rng));
  }
  p.graph = g;
  for (auto& [i, gains] : p.gains.robots) {
    for (Eigen::MatrixXd* M : {&gains.P, &gains.Gamma, &gains.K})
      for (Eigen::Index k = 0; k < M->size(); ++k) M->data()[k] += 0.2 * (unit(rng) - 0.5);
  }
  for (Agent& a : p.followers) {
    if (unit(rng) < 0.3) a.A(0, 0) = -unit(rng);
    if (unit(rng) < 0.3) a.B(2, 1) = unit(rng);
  }
  if (withdrawn) {
    p.participation.assign(N, Participation::kActive);
    for (int i = 0; i < N; ++i) {
      const double pick = unit(rng);
      if (pick < 0.15) p.participation[i] = Participation::kStopped;
      else if (pick < 0.3) p.participation[i] = Participation::kCoasting;
    }
  }
  return p;
}

// Random states over many magnitudes and signs; special = true adds zeros of both signs, infinities,
// NaNs and values whose products overflow.
std::vector<double> RandomState(int size, std::mt19937_64& rng, bool special) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> y(size);
  for (double& v : y) v = unit(rng) * std::exp(8.0 * unit(rng));
  if (special) {
    const double values[] = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
                             1e200, -1e300, 5e-324};
    std::uniform_int_distribution<int> at(0, size - 1), which(0, 7);
    for (int k = 0; k < 3; ++k) y[at(rng)] = values[which(rng)];
  }
  return y;
}

struct Outputs {
  std::vector<double> xi, u, xdot, zdot, copy;
  bool finite = false;
};

Outputs Run(LawKernel& kernel, const NetworkStructure& net, const std::vector<double>& y) {
  Outputs o;
  const double sentinel = -std::numeric_limits<double>::signaling_NaN();
  o.xi.assign(net.followers * net.n, sentinel);
  o.u.assign(net.followers * net.m, sentinel);
  o.xdot.assign(net.followers * net.n, sentinel);
  o.zdot.assign(net.followers * net.na, sentinel);
  o.copy.assign(y.size(), sentinel);
  NetworkPass p;
  p.y = y.data();
  p.xi = o.xi.data();
  p.u = o.u.data();
  p.xdot = o.xdot.data();
  p.zdot = o.zdot.data();
  p.copy = o.copy.data();
  o.finite = kernel.Sweep(p);
  return o;
}

bool SameBytes(const std::vector<double>& a, const std::vector<double>& b) {
  // An empty vector's data() may be null, which memcmp must not be given even for zero bytes.
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}
// The same, except that any two NaNs count as equal.
bool SameBytesOrNaN(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0 && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
  return true;
}

}  // namespace

BOOST_AUTO_TEST_CASE(two_robots_per_lane_give_the_one_robot_bits) {
  int paired_runs = 0, nonfinite_runs = 0;
  for (const int N : {1, 2, 3, 7, 13, 30, 31})
    for (const bool withdrawn : {false, true})
      for (const std::string& yaml : EveryLaw()) {
        const std::uint64_t seed = 17 * N + withdrawn;
        const Platoon p = RandomPlatoon(N, seed, withdrawn);
        auto law = MakeLaw(LawOptions::Parse(yaml, N), p.leader.n(), p.leader.m());
        PlatoonSystem sys(p, *law);
        NetworkStructure one = sys.KernelStructure(), two = one;
        one.pair_robots = false;
        two.pair_robots = true;
        const auto scalar = law->MakeKernel(one), paired = law->MakeKernel(two);
        BOOST_REQUIRE(scalar && paired);
        BOOST_TEST(scalar->PairedRobots() == 0);
        const bool printed = yaml.find("printed") != std::string::npos;
        if (printed) BOOST_TEST(paired->PairedRobots() == 0, yaml);
        if (paired->PairedRobots() > 0) ++paired_runs;
        std::mt19937_64 rng(seed + 99);
        for (int trial = 0; trial < 40; ++trial) {
          const bool special = trial % 4 == 3;
          const std::vector<double> y = RandomState(sys.StateSize(), rng, special);
          const Outputs a = Run(*scalar, one, y), b = Run(*paired, two, y);
          const std::string where = fmt::format("{} N = {} withdrawn = {} trial {}", yaml, N, withdrawn, trial);
          // Which NaN comes out of an operation on two NaNs depends on the order of its operands, which
          // the compiler may swap for + and * (today's path included): NaNs compare by position only.
          const auto same = special ? SameBytesOrNaN : SameBytes;
          BOOST_TEST(a.finite == b.finite, where);
          BOOST_TEST(SameBytes(a.xi, b.xi), where << ": xi");
          BOOST_TEST(same(a.u, b.u), where << ": u");
          BOOST_TEST(same(a.xdot, b.xdot), where << ": x'");
          BOOST_TEST(same(a.zdot, b.zdot), where << ": z'");
          BOOST_TEST(SameBytes(a.copy, b.copy), where << ": copy of y");
          if (!a.finite) ++nonfinite_runs;
        }
      }
  // The comparison covered the lanes and the finiteness flag, not only the one-robot path.
  BOOST_TEST(paired_runs > 50);
  BOOST_TEST(nonfinite_runs > 100);
}

// Pairs are consecutive active robots: with every robot active and N even, every robot is in one.
BOOST_AUTO_TEST_CASE(consecutive_active_robots_share_a_record) {
  const Platoon p = RandomPlatoon(12, 5, false);
  auto law = MakeLaw(LawOptions::Parse("{name: proposed}", 12), p.leader.n(), p.leader.m());
  PlatoonSystem sys(p, *law);
  BOOST_TEST(law->MakeKernel(sys.KernelStructure())->PairedRobots() == 12);
  const Platoon q = RandomPlatoon(12, 5, true);  // some withdrawn
  PlatoonSystem with_withdrawn(q, *law);
  const int paired = law->MakeKernel(with_withdrawn.KernelStructure())->PairedRobots();
  BOOST_TEST(paired < 12);
  BOOST_TEST(paired % 2 == 0);
}

// dopri5 asks for the right-hand side and the metric quadratures at once
// (OdeSystem::RhsWithQuadratures): the sweep then writes the metrics itself. They, the right-hand
// side and the result must be those of Rhs followed by QuadratureRhs, to the bit.
BOOST_AUTO_TEST_CASE(the_sweeps_metrics_are_quadrature_rhs_bits) {
  int compared = 0, nonfinite = 0;
  for (const int N : {1, 7, 30, 31})
    for (const bool withdrawn : {false, true})
      for (const std::string& yaml : EveryLaw()) {
        const std::uint64_t seed = 31 * N + withdrawn;
        const Platoon p = RandomPlatoon(N, seed, withdrawn);
        auto law = MakeLaw(LawOptions::Parse(yaml, N), p.leader.n(), p.leader.m());
        PlatoonSystem sys(p, *law);
        sys.BeginSegment(0.0, 1.0);
        const int size = sys.StateSize(), nq = sys.QuadratureSize();
        std::mt19937_64 rng(seed + 7);
        for (int trial = 0; trial < 20; ++trial) {
          const bool special = trial % 4 == 3;
          const std::vector<double> y = RandomState(size, rng, special);
          const double t = 0.01 * trial;
          std::vector<double> f1(size), q1(nq), f2(size), q2(nq), q3(nq);
          const bool rhs = sys.Rhs(t, y.data(), f1.data());
          const bool quad = sys.QuadratureRhs(t, y.data(), q1.data());
          const bool both = sys.RhsWithQuadratures(t, y.data(), f2.data(), q2.data());
          const std::string where = fmt::format("{} N = {} withdrawn = {} trial {}", yaml, N, withdrawn, trial);
          BOOST_TEST(both == (rhs && quad), where);
          if (!both) {
            ++nonfinite;
            continue;
          }
          ++compared;
          BOOST_TEST(SameBytes(f1, f2), where << ": f");
          BOOST_TEST(SameBytes(q1, q2), where << ": q");
          // The cache the sweep leaves answers QuadratureRhs as Rhs' does.
          BOOST_TEST(sys.QuadratureRhs(t, y.data(), q3.data()));
          BOOST_TEST(SameBytes(q1, q3), where << ": q after");
        }
      }
  BOOST_TEST(compared > 700);
  BOOST_TEST(nonfinite > 50);
}

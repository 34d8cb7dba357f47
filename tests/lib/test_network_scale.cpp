#define BOOST_TEST_MODULE network_scale
// GCC 12 false positive: free() on memory from the replaced operator new below.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/network/network.h"
#include "solvers/ode/integrator.h"
#include "tests/common/generated_platoon.h"

#include "tests/common/count_allocations.h"  // the fast paths allocate nothing

using namespace concord;
using concord::testing::GeneratedGraph;
using concord::testing::GeneratePlatoon;

namespace {

// One law with its readings, written as a law section and known to the reference below.
struct LawCase {
  std::string name = "proposed";
  std::string sum_form = "eta", w_source = "xi", leakage = "quadratic";
  double r = 3.0, phi = 0.7, c0 = 1.5, beta0 = 1.2, feedforward = 0.8;
  std::string Yaml() const {
    return fmt::format("{{name: {}, sum_form: {}, w_source: {}, leakage: {}, r: {}, phi: {}, c0: {}, beta0: {}, "
                       "hu_feedforward: {}}}",
                       name, sum_form, w_source, leakage, r, phi, c0, beta0, feedforward);
  }
  std::string Label() const { return name == "proposed" ? name + "/" + sum_form + "/" + w_source + "/" + leakage : name; }
};

std::vector<LawCase> EveryLaw() {
  std::vector<LawCase> cases;
  for (const std::string sum : {"eta", "printed"})
    for (const std::string w : {"xi", "eta"})
      for (const std::string leak : {"quadratic", "linear"}) {
        LawCase c;
        c.sum_form = sum;
        c.w_source = w;
        c.leakage = leak;
        cases.push_back(c);
      }
  for (const std::string name : {"lv", "hu", "none"}) {
    LawCase c;
    c.name = name;
    cases.push_back(c);
  }
  return cases;
}

// Away from the formation, with generic adaptive states.
std::vector<double> GenericState(const PlatoonSystem& sys) {
  std::vector<double> y = sys.InitialState();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 0.3 * std::sin(1.3 * static_cast<double>(k) + 0.2);
  return y;
}

// The closed loop written straight from the paper's equations with dense matrices: Xi = X - x_0 1^T
// - D, Eta = Xi (L + G)^T, then each robot's law and x_i' = A_i x_i + B_i u_i (no faults).
Eigen::VectorXd DenseReference(const Platoon& p, const LawCase& law, const std::vector<double>& y) {
  const int N = static_cast<int>(p.followers.size()), n = p.leader.n();
  const int na = law.name == "proposed" ? 2 : law.name == "none" ? 0 : 1;
  const Eigen::Map<const Eigen::VectorXd> x0(y.data(), n);
  const Eigen::Map<const Eigen::MatrixXd> X(y.data() + n, n, N);
  Eigen::MatrixXd D(n, N);
  for (int i = 0; i < N; ++i) D.col(i) = p.followers[i].offset;
  const Eigen::MatrixXd Xi = X - x0 * Eigen::RowVectorXd::Ones(N) - D;
  const Eigen::MatrixXd H = p.graph.Laplacian() + p.graph.Pinning();
  const Eigen::MatrixXd Eta = Xi * H.transpose();
  const Eigen::MatrixXd Adj = p.graph.Adjacency();

  Eigen::VectorXd f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(y.size()));
  f.head(n) = p.leader.A * x0 + p.leader.B * p.leader_u;
  for (int i = 1; i <= N; ++i) {
    const Agent& a = p.followers[i - 1];
    const AgentGains& G = p.gains.robots.at(i);
    const Eigen::VectorXd x = X.col(i - 1), xi = Xi.col(i - 1), eta = Eta.col(i - 1);
    const double* z = y.data() + n * (N + 1) + na * (i - 1);
    double* zdot = f.data() + n * (N + 1) + na * (i - 1);
    const Participation mode = p.mode(i);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(a.m());
    if (mode == Participation::kActive) {
      if (law.name == "proposed") {
        const double c = z[0], beta = z[1], g = p.graph.g(i);
        const Eigen::VectorXd v = law.w_source == "eta" ? eta : xi;
        const double w = v.dot(G.P * v);
        u = beta * a.B.transpose() * x + (c + w) * G.K * eta;
        const double leak = law.leakage == "linear" ? -law.phi * (c - 1) : -law.phi * (c - 1) * (c - 1);
        double quad = 0.0;
        Eigen::VectorXd s = eta;
        if (law.sum_form == "printed") {
          for (int j = 1; j <= N; ++j) {
            if (j == i || Adj(i - 1, j - 1) == 0.0) continue;
            const Eigen::VectorXd e = (xi - Xi.col(j - 1)) + g * xi;
            quad += Adj(i - 1, j - 1) * e.dot(G.Gamma * e);
          }
          s = eta + (N - 2) * g * xi;
        } else {
          quad = eta.dot(G.Gamma * eta);
        }
        zdot[0] = leak + quad;
        zdot[1] = law.r * x.dot(a.B * G.K * s);
      } else if (law.name == "lv") {
        u = z[0] * G.K * eta;
        zdot[0] = -law.phi * (z[0] - 1) + eta.dot(G.Gamma * eta);
      } else if (law.name == "hu") {
        const Eigen::MatrixXd Bp = a.B.completeOrthogonalDecomposition().pseudoInverse();
        u = law.feedforward * Bp * ((p.leader.A - a.A) * x + p.leader.B * p.leader_u) + z[0] * G.K * eta;
        zdot[0] = eta.dot(G.Gamma * eta);
      } else {
        u = G.K * eta;
      }
    }
    if (mode != Participation::kStopped) f.segment(n * i, n) = a.A * x + a.B * u;
  }
  return f;
}

// Forwards everything but the kernel: the network then evaluates the law robot by robot.
class WithoutKernel final : public ControlLaw {
 public:
  explicit WithoutKernel(ControlLaw& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  std::vector<AdaptiveState> AdaptiveStates() const override { return inner_.AdaptiveStates(); }
  void Prepare(const std::vector<Agent>& f, const Agent& l) override { inner_.Prepare(f, l); }
  void InitialAdaptive(int i, double* z) const override { inner_.InitialAdaptive(i, z); }
  void Evaluate(const RobotContext& ctx, const double* z, double* u, double* zdot) override {
    inner_.Evaluate(ctx, z, u, zdot);
  }
  std::vector<std::pair<std::string, std::string>> Readings() const override { return inner_.Readings(); }

 private:
  ControlLaw& inner_;
};

double WorstError(const std::vector<double>& f, const Eigen::VectorXd& ref) {
  double worst = 0.0;
  for (int k = 0; k < ref.size(); ++k) worst = std::max(worst, std::abs(f[k] - ref(k)) / (1.0 + std::abs(ref(k))));
  return worst;
}

// Every built-in law, on both generated graphs, 4-state agents (fixed-size kernels) and 2-state
// ones (the dynamic-size path), some robots withdrawn.
// edit, when given, changes the platoon before the laws are made.
void CheckAgainstReference(bool line, bool withdrawn, const std::function<void(Platoon&)>& edit = {}) {
  for (const auto kind : {GeneratedGraph::kNearest, GeneratedGraph::kRandom}) {
    Platoon p = GeneratePlatoon(12, kind, 7, 3, line);
    if (edit) edit(p);
    if (withdrawn) {
      p.participation.assign(12, Participation::kActive);
      p.participation[2] = Participation::kStopped;
      p.participation[6] = Participation::kCoasting;
    }
    for (const LawCase& c : EveryLaw()) {
      auto law = MakeLaw(LawOptions::Parse(c.Yaml(), 12), p.leader.n(), p.leader.m());
      PlatoonSystem sys(p, *law);
      const std::vector<double> y = GenericState(sys);
      std::vector<double> f(sys.StateSize()), slow(sys.StateSize());
      sys.BeginSegment(0.0, 1.0);
      BOOST_REQUIRE(sys.Rhs(0.5, y.data(), f.data()));
      const Eigen::VectorXd ref = DenseReference(p, c, y);
      BOOST_TEST(WorstError(f, ref) < 1e-12, c.Label() << (line ? " n = 2" : " n = 4") << " graph "
                                                      << static_cast<int>(kind) << " error " << WorstError(f, ref));
      WithoutKernel plain(*law);
      PlatoonSystem per_robot(p, plain);
      per_robot.BeginSegment(0.0, 1.0);
      BOOST_REQUIRE(per_robot.Rhs(0.5, y.data(), slow.data()));
      BOOST_TEST(WorstError(slow, ref) < 1e-12, c.Label() << " per robot");
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(fast_rhs_agrees_with_the_dense_reference_for_every_law) {
  CheckAgainstReference(false, false);
}

BOOST_AUTO_TEST_CASE(dynamic_size_agents_agree_with_the_dense_reference) { CheckAgainstReference(true, false); }

BOOST_AUTO_TEST_CASE(withdrawn_robots_agree_with_the_dense_reference) {
  CheckAgainstReference(false, true);
  CheckAgainstReference(true, true);
}

// The kernels' records keep only the pairs of entries of A and B that differ between robots (the
// rest once per network): agents whose matrices differ in more entries than the masses, and gains
// that are not symmetric, must give the same right-hand side as the dense reference.
BOOST_AUTO_TEST_CASE(records_rebuild_unsymmetric_gains_and_unlike_agents) {
  const auto unlike = [](Platoon& p) {
    const int n = p.leader.n();
    p.gains.robots.at(2).P(0, n - 1) += 0.05;
    p.gains.robots.at(5).Gamma(n - 1, 0) -= 0.03;
    p.followers[3].A(0, 0) = -0.1;
    p.followers[6].B(0, 0) = 0.2;
  };
  CheckAgainstReference(false, false, unlike);
  CheckAgainstReference(true, false, unlike);
  CheckAgainstReference(false, true, unlike);
}

BOOST_AUTO_TEST_CASE(rhs_and_jacobian_allocate_nothing_at_either_size) {
  for (const bool line : {false, true}) {
    const Platoon p = GeneratePlatoon(40, GeneratedGraph::kRandom, 3, 3, line);
    for (const LawCase& c : EveryLaw()) {
      auto law = MakeLaw(LawOptions::Parse(c.Yaml(), 40), p.leader.n(), p.leader.m());
      PlatoonSystem sys(p, *law);
      std::vector<double> y = GenericState(sys), f(sys.StateSize()), q(sys.QuadratureSize());
      std::vector<int> colptr, rowind;
      sys.JacobianPattern(colptr, rowind);
      std::vector<double> values(rowind.size());
      sys.BeginSegment(0.0, 1.0);
      long rhs = 0, jac = 0;
      for (int k = 0; k < 5; ++k) {
        y[1] += 1e-6;  // a new state: the law is evaluated every time
        long before = g_allocations.load();
        sys.Rhs(0.5, y.data(), f.data());
        sys.QuadratureRhs(0.5, y.data(), q.data());
        rhs += g_allocations.load() - before;
        before = g_allocations.load();
        sys.Jacobian(0.5, y.data(), values.data());
        jac += g_allocations.load() - before;
      }
      BOOST_TEST(rhs == 0, c.Label() << (line ? " n = 2" : " n = 4") << ": right-hand side");
      BOOST_TEST(jac == 0, c.Label() << (line ? " n = 2" : " n = 4") << ": Jacobian");
    }
  }
}

// The sparse direct (KLU), matrix-free (SPGMR, with and without the block Jacobi preconditioner)
// and dense linear solvers of BDF give one ISE.
BOOST_AUTO_TEST_CASE(klu_spgmr_and_dense_bdf_agree_on_ise_at_50_robots) {
  const Platoon p = GeneratePlatoon(50, GeneratedGraph::kRandom, 11);
  auto law = MakeLaw(LawOptions{}, 4, 2);
  const std::vector<std::string> solvers = {"dense", "klu", "spgmr", "spgmr+block-jacobi"};
  std::vector<std::vector<double>> ise;
  std::vector<ode::IntegratorStats> stats;
  for (const std::string& ls : solvers) {
    PlatoonSystem sys(p, *law);
    ode::IntegratorOptions o;
    o.name = "cvode-bdf";
    o.linear_solver = ls.substr(0, ls.find('+'));
    if (ls.find('+') != std::string::npos) o.preconditioner = ode::Preconditioner::kBlockJacobi;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    o.output_dt = 1.0;
    const auto r =
        ode::MakeIntegrator(o)->Integrate(sys, 0.0, 5.0, sys.InitialState(), [](double, const double*, const double*) {});
    BOOST_REQUIRE_MESSAGE(r.ok(), ls << ": " << r.message);
    std::vector<double> v;
    for (int i = 0; i < 50; ++i) v.push_back(r.q_end[kMetricCount * i + kIseV]);
    ise.push_back(v);
    stats.push_back(r.stats);
  }
  double largest = 0.0;
  for (double v : ise[0]) largest = std::max(largest, v);
  BOOST_REQUIRE(largest > 1e-3);  // the leader accelerates away: every robot lags
  for (std::size_t s = 1; s < solvers.size(); ++s)
    for (int i = 0; i < 50; ++i)
      BOOST_TEST(std::abs(ise[s][i] - ise[0][i]) <= 1e-6 * std::max(ise[0][i], 1e-3 * largest),
                 solvers[s] << " robot " << i + 1 << ": " << ise[s][i] << " vs dense " << ise[0][i]);
  // The preconditioner was set up and used.
  const ode::IntegratorStats& pre = stats[3];
  BOOST_TEST(pre.preconditioner_evals > 0);
  BOOST_TEST(pre.jac_evals > 0);
  BOOST_TEST(pre.preconditioner_solves >= pre.linear_iterations);
  BOOST_TEST(stats[2].preconditioner_evals == 0);
}

// Once the adaptive coupling gains have grown (the stiff part of the run), the block Jacobi
// preconditioner takes clearly fewer Krylov iterations than none (about 0.6 of them here); a
// wrong one takes more (with the sign of gamma flipped, 1.7 times as many as none).
BOOST_AUTO_TEST_CASE(block_jacobi_cuts_the_krylov_iterations) {
  const Platoon p = GeneratePlatoon(50, GeneratedGraph::kRandom, 11);
  auto law = MakeLaw(LawOptions{}, 4, 2);
  std::vector<ode::IntegratorStats> stats;
  for (const auto pc : {ode::Preconditioner::kNone, ode::Preconditioner::kBlockJacobi}) {
    PlatoonSystem sys(p, *law);
    ode::IntegratorOptions o;
    o.name = "cvode-bdf";
    o.linear_solver = "spgmr";
    o.preconditioner = pc;
    o.rtol = 1e-9;
    o.atol = 1e-11;
    o.output_dt = 10.0;
    const auto r =
        ode::MakeIntegrator(o)->Integrate(sys, 0.0, 100.0, sys.InitialState(), [](double, const double*, const double*) {});
    BOOST_REQUIRE_MESSAGE(r.ok(), ode::ToString(pc) << ": " << r.message);
    stats.push_back(r.stats);
  }
  const ode::IntegratorStats &plain = stats[0], &pre = stats[1];
  BOOST_TEST(plain.linear_iterations > 0);
  BOOST_TEST(plain.preconditioner_solves == 0);
  BOOST_TEST(pre.linear_iterations < 0.75 * plain.linear_iterations,
             "linear iterations: " << pre.linear_iterations << " preconditioned, " << plain.linear_iterations << " without");
  BOOST_TEST(pre.rhs_evals < plain.rhs_evals);
}

// The blocks are the robots: x_i and z_i together, the leader alone, and nothing else.
BOOST_AUTO_TEST_CASE(state_blocks_are_the_robots) {
  const Platoon p = GeneratePlatoon(7, GeneratedGraph::kRandom, 3);
  auto law = MakeLaw(LawOptions{}, 4, 2);
  PlatoonSystem sys(p, *law);
  const std::vector<int> block = sys.StateBlocks();
  BOOST_REQUIRE(static_cast<int>(block.size()) == sys.StateSize());
  const StateLayout l = sys.layout();
  BOOST_REQUIRE(l.adaptive_per_robot() > 0);
  for (int j = 0; j < l.n(); ++j) BOOST_TEST(block[l.Leader(j)] == 0);
  for (int i = 1; i <= 7; ++i) {
    for (int j = 0; j < l.n(); ++j) BOOST_TEST(block[l.Robot(i, j)] == i);
    for (int a = 0; a < l.adaptive_per_robot(); ++a) BOOST_TEST(block[l.Adaptive(i, a)] == i);
  }
}

#define BOOST_TEST_MODULE jacobian
// GCC 12 false positives: free() on memory from the replaced operator new below, and -Wrestrict
// in std::string inside Boost.Test's data-driven test case names.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#pragma GCC diagnostic ignored "-Wrestrict"
#include <boost/test/unit_test.hpp>
#include <boost/test/data/test_case.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <ostream>

#include "lib/network/network.h"
#include "lib/scenario/scenario.h"
#include "solvers/ode/integrator.h"

#include "tests/common/count_allocations.h"  // to check the Jacobian allocates nothing

using namespace concord;
namespace bdata = boost::unit_test::data;

namespace {

const std::string kScenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

// One law with one combination of readings, on one topology.
struct Case {
  std::vector<std::string> sets;
};
std::ostream& operator<<(std::ostream& os, const Case& c) {
  for (const auto& s : c.sets) os << s << ' ';
  return os;
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (const std::string topology : {"fig3", "fig14"}) {
    const std::string top = "topology=" + topology;
    for (const std::string law : {"none", "lv", "hu"}) cases.push_back({{"law.name=" + law, top}});
    for (const std::string sum : {"eta", "printed"})
      for (const std::string w : {"xi", "eta"})
        for (const std::string leak : {"quadratic", "linear"})
          cases.push_back({{"law.name=proposed", "law.sum_form=" + sum, "law.w_source=" + w,
                            "law.leakage=" + leak, top}});
  }
  return cases;
}

// The closed loop of one case (the platoon outlives the system that refers to it).
struct Loop {
  explicit Loop(const Case& c)
      : scenario(LoadScenario(kScenario, c.sets)),
        platoon(BuildPlatoon(scenario)),
        law(MakeLaw(scenario.law, 4, 2)),
        sys(platoon, *law) {}
  Scenario scenario;
  Platoon platoon;
  std::unique_ptr<ControlLaw> law;
  PlatoonSystem sys;
};

// Away from the formation and from c = 1, with every velocity nonzero, so that no partial
// vanishes by accident (xi, eta, c - 1, B^T x all generic).
std::vector<double> PerturbedState(const PlatoonSystem& sys) {
  std::vector<double> y = sys.InitialState();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 0.5 * std::sin(1.7 * k + 0.3);
  return y;
}

constexpr double kT = 45.0;  // faults of robots 1, 2 and 4 active (they do not depend on y)

struct Csc {
  std::vector<int> colptr, rowind;
};

Csc Pattern(const PlatoonSystem& sys) {
  Csc p;
  sys.JacobianPattern(p.colptr, p.rowind);
  return p;
}

Eigen::MatrixXd Dense(const Csc& p, const std::vector<double>& values, int n) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < n; ++c)
    for (int k = p.colptr[c]; k < p.colptr[c + 1]; ++k) J(p.rowind[k], c) = values[k];
  return J;
}

Eigen::MatrixXd AnalyticJacobian(PlatoonSystem& sys, const std::vector<double>& y) {
  const Csc p = Pattern(sys);
  std::vector<double> values(p.rowind.size());
  BOOST_REQUIRE(sys.Jacobian(kT, y.data(), values.data()));
  return Dense(p, values, sys.StateSize());
}

// Central differences with the 4-point stencil (f(-2h) - 8 f(-h) + 8 f(h) - f(2h)) / 12h. Along
// any one coordinate every law's right-hand side is a polynomial of degree <= 3 (the highest
// term is w K eta, quadratic times linear), for which this stencil has no truncation error; so h
// can be large (1e-3 relative) and the error is rounding only, about eps |f| / h ~ 1e-13 |f|.
Eigen::MatrixXd FiniteDifferenceJacobian(PlatoonSystem& sys, const std::vector<double>& y0) {
  const int n = sys.StateSize();
  Eigen::MatrixXd J(n, n);
  std::vector<double> y = y0;
  std::vector<Eigen::VectorXd> f(4, Eigen::VectorXd(n));
  const double steps[4] = {-2.0, -1.0, 1.0, 2.0};
  for (int k = 0; k < n; ++k) {
    const double h = 1e-3 * std::max(1.0, std::abs(y0[k]));
    for (int s = 0; s < 4; ++s) {
      y[k] = y0[k] + steps[s] * h;
      BOOST_REQUIRE(sys.Rhs(kT, y.data(), f[s].data()));
    }
    y[k] = y0[k];
    J.col(k) = (f[0] - 8.0 * f[1] + 8.0 * f[2] - f[3]) / (12.0 * h);
  }
  return J;
}

// Entry (r, k) agrees when |J - FD| <= kRel |FD| + kFloor max_r |FD(:, k)|: relative 1e-6 per
// entry, above a floor over the FD's rounding noise (the worst entry here uses 7% of the tolerance;
// globally max |J - FD| / max |J| ~ 4e-13).
// Why a broken block is caught: a sign error in a block X of df/dy changes its entries by 2|X|,
// which exceeds kRel |X| + kFloor (column max) unless |X| is below ~5e-10 of its column; a
// dropped or doubled block likewise moves entries by |X|. The blocks here are nowhere that small
// at the generic state (the flipped-block test below checks this for every law partial).
constexpr double kRel = 1e-6, kFloor = 1e-9;

// Worst |J - FD| / tolerance over all entries: <= 1 means agreement.
double WorstRatio(const Eigen::MatrixXd& J, const Eigen::MatrixXd& fd) {
  double worst = 0.0;
  for (int k = 0; k < fd.cols(); ++k) {
    const double scale = std::max(fd.col(k).cwiseAbs().maxCoeff(), 1e-300);
    for (int r = 0; r < fd.rows(); ++r) {
      const double tol = kRel * std::abs(fd(r, k)) + kFloor * scale;
      worst = std::max(worst, std::abs(J(r, k) - fd(r, k)) / tol);
    }
  }
  return worst;
}

bool InPattern(const Csc& p, int r, int c) {
  for (int k = p.colptr[c]; k < p.colptr[c + 1]; ++k)
    if (p.rowind[k] == r) return true;
  return false;
}

// Robot owning state index k (0: the leader) and whether k is an adaptive state.
std::pair<int, bool> Owner(const PlatoonSystem& sys, int k) {
  const int n = sys.n(), N = sys.followers();
  if (k < n * (N + 1)) return {k / n, false};
  return {1 + (k - n * (N + 1)) / sys.adaptive_per_robot(), true};
}

// Wraps a law and negates one block of its Jacobian: a broken derivative to be caught.
class FlippedBlock final : public ControlLaw {
 public:
  FlippedBlock(ControlLaw& inner, int block) : inner_(inner), block_(block) {}
  static constexpr int kBlocks = 9;
  static const char* BlockName(int b) {
    static const char* names[kBlocks] = {"du_dx",     "du_dxi",     "du_deta",  "du_dz",
                                         "dzdot_dx",  "dzdot_dxi",  "dzdot_deta", "dzdot_dz",
                                         "dzdot_drel"};
    return names[b];
  }
  std::string name() const override { return inner_.name(); }
  std::vector<AdaptiveState> AdaptiveStates() const override { return inner_.AdaptiveStates(); }
  void Prepare(const std::vector<Agent>& f, const Agent& l) override { inner_.Prepare(f, l); }
  void InitialAdaptive(int i, double* z) const override { inner_.InitialAdaptive(i, z); }
  void Evaluate(const RobotContext& ctx, const double* z, double* u, double* zdot) override {
    inner_.Evaluate(ctx, z, u, zdot);
  }
  std::vector<std::pair<std::string, std::string>> Readings() const override { return {}; }
  bool HasJacobian() const override { return true; }
  void JacobianStructure(const RobotContext& ctx, LawJacobian& mask) const override {
    inner_.JacobianStructure(ctx, mask);
  }
  void Jacobian(const RobotContext& ctx, const double* z, LawJacobian& J) override {
    inner_.Jacobian(ctx, z, J);
    Eigen::MatrixXd* blocks[kBlocks - 1] = {&J.du_dx,    &J.du_dxi,    &J.du_deta,   &J.du_dz,
                                            &J.dzdot_dx, &J.dzdot_dxi, &J.dzdot_deta, &J.dzdot_dz};
    if (block_ < kBlocks - 1) {
      Flip(*blocks[block_]);
    } else {
      for (auto& M : J.dzdot_drel) Flip(M);
    }
  }
  double largest_flipped() const { return largest_; }

 private:
  void Flip(Eigen::MatrixXd& M) {
    if (M.size() > 0) largest_ = std::max(largest_, M.cwiseAbs().maxCoeff());
    M = -M;
  }
  ControlLaw& inner_;
  int block_;
  double largest_ = 0.0;
};

}  // namespace

BOOST_DATA_TEST_CASE(analytic_jacobian_matches_finite_differences, bdata::make(AllCases()), c) {
  Loop loop(c);
  PlatoonSystem& sys = loop.sys;
  BOOST_REQUIRE(sys.HasJacobian());
  sys.BeginSegment(kT, kT + 0.001);
  const std::vector<double> y = PerturbedState(sys);
  const Eigen::MatrixXd J = AnalyticJacobian(sys, y);
  const Eigen::MatrixXd fd = FiniteDifferenceJacobian(sys, y);
  const double worst = WorstRatio(J, fd);
  BOOST_TEST(worst <= 1.0, c << ": worst |J - FD| / tolerance = " << worst);
  BOOST_TEST_MESSAGE(c << ": " << Pattern(sys).rowind.size() << " nonzeros of " << y.size() << "^2, worst ratio "
                       << worst << ", max |J - FD| / max |J| = "
                       << (J - fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff());

  // Every entry the finite differences see lies in the pattern: outside it the FD is rounding
  // only (e.g. x_0 cancels in eta_i of a robot that does not hear the leader, but not bit for bit).
  const Csc p = Pattern(sys);
  int outside = 0;
  for (int k = 0; k < fd.cols(); ++k) {
    const double scale = fd.col(k).cwiseAbs().maxCoeff();
    for (int r = 0; r < fd.rows(); ++r)
      if (!InPattern(p, r, k) && std::abs(fd(r, k)) > kFloor * scale) ++outside;
  }
  BOOST_TEST(outside == 0, c << ": " << outside << " FD nonzeros outside the pattern");

  // And the pattern is tight: at this generic state every pattern entry is nonzero, so it holds
  // no entry that is structurally zero.
  int zeros = 0;
  for (int col = 0; col < J.cols(); ++col)
    for (int k = p.colptr[col]; k < p.colptr[col + 1]; ++k)
      if (J(p.rowind[k], col) == 0.0) ++zeros;
  BOOST_TEST(zeros == 0, c << ": " << zeros << " pattern entries are zero at a generic state");
}

BOOST_DATA_TEST_CASE(pattern_is_valid_csc_with_the_graphs_blocks, bdata::make(AllCases()), c) {
  Loop loop(c);
  const PlatoonSystem& sys = loop.sys;
  const Graph& graph = loop.platoon.graph;
  const int n = sys.StateSize();
  const Csc p = Pattern(sys);
  BOOST_REQUIRE(p.colptr.size() == static_cast<std::size_t>(n) + 1);
  BOOST_TEST(p.colptr[0] == 0);
  BOOST_TEST(static_cast<std::size_t>(p.colptr[n]) == p.rowind.size());
  for (int col = 0; col < n; ++col) {
    BOOST_TEST(p.colptr[col] <= p.colptr[col + 1]);
    for (int k = p.colptr[col]; k < p.colptr[col + 1]; ++k) {
      const int r = p.rowind[k];
      BOOST_TEST((r >= 0 && r < n));
      if (k > p.colptr[col]) BOOST_TEST(r > p.rowind[k - 1], "column " << col << " not sorted/unique");
      // Block structure from the graph: the leader's rows depend on the leader only; robot i's
      // rows on the leader, itself and the robots it hears.
      const auto [ri, radaptive] = Owner(sys, r);
      const auto [ci, cadaptive] = Owner(sys, col);
      bool allowed;
      if (ri == 0) {
        allowed = ci == 0;
      } else if (cadaptive) {
        allowed = ci == ri;
      } else {
        allowed = ci == 0 || ci == ri || graph.a(ri, ci) > 0.0;
      }
      BOOST_TEST(allowed, c << ": entry (" << r << ", " << col << ") outside the graph's blocks");
    }
  }
}

BOOST_DATA_TEST_CASE(jacobian_allocates_nothing, bdata::make(AllCases()), c) {
  Loop loop(c);
  PlatoonSystem& sys = loop.sys;
  const Csc p = Pattern(sys);
  std::vector<double> values(p.rowind.size());
  std::vector<double> y = PerturbedState(sys), ydot(sys.StateSize());
  sys.BeginSegment(kT, kT + 0.001);
  const long before = g_allocations.load();
  bool ok = true;
  for (int k = 0; k < 100; ++k) {
    y[k % y.size()] += 1e-6;  // defeat the evaluation cache
    ok = sys.Jacobian(kT, y.data(), values.data()) && ok;
    ok = sys.Rhs(kT, y.data(), ydot.data()) && ok;
  }
  BOOST_TEST(g_allocations.load() - before == 0, c);
  BOOST_TEST(ok);
}

BOOST_DATA_TEST_CASE(jacobian_keeps_the_evaluation_cache_right, bdata::make(AllCases()), c) {
  Loop loop(c);
  Loop fresh(c);
  PlatoonSystem& sys = loop.sys;
  sys.BeginSegment(kT, kT + 0.001);
  fresh.sys.BeginSegment(kT, kT + 0.001);
  const int n = sys.StateSize();
  const std::vector<double> y1 = PerturbedState(sys);
  std::vector<double> y2 = y1;
  for (auto& v : y2) v *= 1.1;
  std::vector<double> f1(n), f2(n), q1(sys.QuadratureSize()), q2(sys.QuadratureSize());
  std::vector<double> values(Pattern(sys).rowind.size()), values2(values.size());
  BOOST_REQUIRE(sys.Rhs(kT, y1.data(), f1.data()));
  BOOST_REQUIRE(sys.Jacobian(kT, y2.data(), values.data()));  // moves the cache to y2
  BOOST_REQUIRE(sys.Rhs(kT, y1.data(), f2.data()));
  BOOST_REQUIRE(sys.QuadratureRhs(kT, y1.data(), q1.data()));
  BOOST_REQUIRE(fresh.sys.QuadratureRhs(kT, y1.data(), q2.data()));
  BOOST_TEST(f1 == f2, boost::test_tools::per_element());
  BOOST_TEST(q1 == q2, boost::test_tools::per_element());
  // ... and the Jacobian at y2 does not depend on what was evaluated before.
  BOOST_REQUIRE(fresh.sys.Jacobian(kT, y2.data(), values2.data()));
  BOOST_TEST(values == values2, boost::test_tools::per_element());
}

// A sign error in any one of a law's partials (all robots at once) fails the comparison. Proposed
// law in the printed and w = eta readings (every block in use), and the other three laws.
BOOST_DATA_TEST_CASE(a_flipped_block_is_caught,
                     bdata::make(std::vector<Case>{
                         {{"law.name=proposed", "law.sum_form=printed", "topology=fig14"}},
                         {{"law.name=proposed", "law.w_source=eta", "law.leakage=linear"}},
                         {{"law.name=lv"}},
                         {{"law.name=hu"}},
                         {{"law.name=none"}}}),
                     c) {
  for (int b = 0; b < FlippedBlock::kBlocks; ++b) {
    Loop loop(c);
    FlippedBlock broken(*loop.law, b);
    PlatoonSystem sys(loop.platoon, broken);
    sys.BeginSegment(kT, kT + 0.001);
    const std::vector<double> y = PerturbedState(sys);
    const Eigen::MatrixXd J = AnalyticJacobian(sys, y);
    if (broken.largest_flipped() == 0.0) continue;  // a partial this law does not have
    const double worst = WorstRatio(J, FiniteDifferenceJacobian(sys, y));
    BOOST_TEST(worst > 1.0, c << ": flipping " << FlippedBlock::BlockName(b)
                               << " went unnoticed (worst ratio " << worst << ")");
    BOOST_TEST_MESSAGE(c << ": flipping " << FlippedBlock::BlockName(b) << " gives worst ratio " << worst);
  }
}

// The same system without its Jacobian: CVODES then uses difference quotients (dense).
class WithoutJacobian final : public ode::OdeSystem {
 public:
  explicit WithoutJacobian(ode::OdeSystem& s) : s_(s) {}
  int StateSize() const override { return s_.StateSize(); }
  int QuadratureSize() const override { return s_.QuadratureSize(); }
  std::vector<double> Breakpoints(double t0, double t1) const override { return s_.Breakpoints(t0, t1); }
  void BeginSegment(double ta, double tb) override { s_.BeginSegment(ta, tb); }
  void AtBreakpoint(double t, double* y) override { s_.AtBreakpoint(t, y); }
  bool Rhs(double t, const double* y, double* ydot) override { return s_.Rhs(t, y, ydot); }
  bool QuadratureRhs(double t, const double* y, double* q) override { return s_.QuadratureRhs(t, y, q); }
  void OnStep(double t, const double* y) override { s_.OnStep(t, y); }

 private:
  ode::OdeSystem& s_;
};

struct Run {
  ode::IntegrationResult result;
  std::vector<double> last;
};

Run Integrate(ode::OdeSystem& sys, const std::string& name, const std::string& ls,
              const std::vector<double>& y0) {
  ode::IntegratorOptions o;
  o.name = name;
  o.linear_solver = ls;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.output_dt = 1.0;
  Run r;
  r.result = ode::MakeIntegrator(o)->Integrate(
      sys, 28.0, 32.0, y0, [&](double, const double* y, const double*) { r.last.assign(y, y + y0.size()); });
  return r;
}

// End to end through the CVODES backend: BDF with KLU on the analytic Jacobian, BDF with the dense
// solver on difference quotients, and dopri5 (no Jacobian) agree, and KLU spends no right-hand
// sides on Jacobian columns. Not a check of the values: over this stretch Newton converges even
// with a wrong Jacobian (a flipped du_deta changes the step count by 1%); the FD tests are that.
BOOST_AUTO_TEST_CASE(klu_integrates_the_closed_loop) {
  Loop loop({{"law.name=proposed", "topology=fig14", "faults.noise_sigma=0"}});
  const std::vector<double> y0 = PerturbedState(loop.sys);  // the fault window opens at t = 30
  const Run klu = Integrate(loop.sys, "cvode-bdf", "klu", y0);
  WithoutJacobian dq_sys(loop.sys);
  const Run dq = Integrate(dq_sys, "cvode-bdf", "dense", y0);
  const Run dopri = Integrate(loop.sys, "dopri5", "dense", y0);
  for (const Run* r : {&klu, &dq, &dopri}) {
    BOOST_TEST_REQUIRE(r->result.ok(), r->result.options.name << ": " << r->result.message);
    BOOST_REQUIRE(r->last.size() == y0.size());
  }
  BOOST_TEST(klu.result.stats.jac_evals > 0);
  BOOST_TEST(klu.result.stats.rhs_evals < dq.result.stats.rhs_evals);
  BOOST_TEST(klu.result.stats.steps < 1.3 * dq.result.stats.steps);
  for (std::size_t k = 0; k < y0.size(); ++k) {
    const double tol = 1e-6 * std::max(1.0, std::abs(dopri.last[k]));
    BOOST_TEST(std::abs(klu.last[k] - dopri.last[k]) <= tol, "state " << k);
    BOOST_TEST(std::abs(klu.last[k] - dq.last[k]) <= tol, "state " << k);
  }
}

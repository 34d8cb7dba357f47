#define BOOST_TEST_MODULE conditions
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "solvers/common/errors.h"
#include "studies/verify/checks/r_lg.h"
#include "studies/verify/conditions.h"
#include "synthesis/synthesis.h"
#include "../common/paper_agent.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

std::string MatrixText(const Eigen::MatrixXd& M) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (int i = 0; i < M.rows(); ++i) {
    s << (i ? ", [" : "[");
    for (int j = 0; j < M.cols(); ++j) s << (j ? ", " : "") << M(i, j);
    s << "]";
  }
  return s.str() + "]";
}

// Two robots of mass 1 with P_1 = P, P_2 = the proof form's Riccati solution, optional K_1.
Scenario Make(const Eigen::MatrixXd& P1, const std::string& topology, const Eigen::MatrixXd& K1 = {}) {
  const fs::path dir = fs::temp_directory_path() / "concord_test_conditions";
  fs::create_directories(dir);
  const Agent a = DoubleIntegratorAgent(2, 1.0);
  synthesis::SynthOptions o;
  o.backend = "care";
  o.objective = synthesis::Objective::kMinTrace;
  const Eigen::MatrixXd P2 = synthesis::SynthesizeAgent(2, a.A, a.B, o).P;
  std::ofstream(dir / "gains.yaml") << "robots:\n  1: {P: " << MatrixText(P1)
                                    << (K1.size() ? ", K: " + MatrixText(K1) : std::string()) << "}\n  2: {P: "
                                    << MatrixText(P2) << "}\n";
  std::ofstream(dir / "s.yaml") << "robots: {1: {mass: 1}, 2: {mass: 1}}\ngains: gains.yaml\ntopology: " << topology << "\n";
  return LoadScenario((dir / "s.yaml").string());
}

const ConditionCheck& Find(const std::vector<ConditionCheck>& c, CheckId id, const std::string& scope,
                           const std::string& reading = "") {
  for (const auto& x : c)
    if (x.id == id && x.scope() == scope && (reading.empty() || x.reading == reading)) return x;
  BOOST_FAIL(std::string("no check ") + ToString(id) + " " + scope);
  return c.front();
}

Eigen::MatrixXd Riccati(double q) {
  const Agent a = DoubleIntegratorAgent(1, 1.0);
  synthesis::SynthOptions o;
  o.backend = "care";
  o.objective = synthesis::Objective::kFeasible;
  o.qmin = q;
  return synthesis::SynthesizeAgent(1, a.A, a.B, o).P;
}

const std::string kChain = "chain";

}  // namespace

BOOST_AUTO_TEST_CASE(a_riccati_P_passes_the_proof_form_and_its_margins_are_right) {
  const Eigen::MatrixXd P = Riccati(3.0);
  const auto c = StaticConditions(Make(P, kChain));
  BOOST_TEST(Find(c, CheckId::kPSymmetric, "robot 1").holds);
  BOOST_TEST(Find(c, CheckId::kPPositiveDefinite, "robot 1").holds);
  const auto& proof = Find(c, CheckId::kLmiProofForm, "robot 1");
  BOOST_TEST(proof.holds);
  // P solves the equation with Q = (3 + eps) I: the largest admitted lambda_min(Q) is 3 + eps
  BOOST_TEST(std::abs(proof.margin - (3.0 + 1e-6)) < 1e-8);
  BOOST_TEST(Find(c, CheckId::kQminGt2, "robot 1", "proof").holds);
  BOOST_TEST(!Find(c, CheckId::kQminGt2, "robot 1", "form8").holds);  // form (8): at most 2/(1+m^2) = 1
  BOOST_TEST(Find(c, CheckId::kQminGt2, "robot 1", "form8").detail.find("null space") != std::string::npos);
  BOOST_TEST(Find(c, CheckId::kKConsistent, "robot 1").holds);
  BOOST_TEST(Find(c, CheckId::kControllable, "robot 1").holds);
  BOOST_TEST(Find(c, CheckId::kConvergenceRate, "robot 1").margin > 0);
}

BOOST_AUTO_TEST_CASE(asymmetric_and_indefinite_P_fail) {
  Eigen::MatrixXd P = Riccati(1.0);
  P(0, 2) += 0.1;
  auto c = StaticConditions(Make(P, kChain));
  BOOST_TEST(!Find(c, CheckId::kPSymmetric, "robot 1").holds);
  BOOST_TEST(Find(c, CheckId::kPSymmetric, "robot 1").margin < 0);
  BOOST_TEST(Find(c, CheckId::kPSymmetric, "robot 2").holds);
  Eigen::MatrixXd Q = Riccati(1.0);
  Q(1, 1) = -Q(1, 1);
  c = StaticConditions(Make(Q, kChain));
  BOOST_TEST(!Find(c, CheckId::kPPositiveDefinite, "robot 1").holds);
  BOOST_TEST(Find(c, CheckId::kPPositiveDefinite, "robot 1").margin < 0);
}

BOOST_AUTO_TEST_CASE(a_P_violating_each_form) {
  // The identity violates both forms for the damped double integrator:
  // form8: A + A^T - 2 B B^T has +1 entries off the diagonal (eigenvalues of both signs);
  // proof: A^T + A - 2 B B^T likewise.
  const auto c = StaticConditions(Make(Eigen::MatrixXd::Identity(4, 4), kChain));
  BOOST_TEST(!Find(c, CheckId::kLmiForm8, "robot 1").holds);
  BOOST_TEST(!Find(c, CheckId::kLmiProofForm, "robot 1").holds);
  // and a form-8 answer passes form 8
  const Agent a = DoubleIntegratorAgent(1, 1.0);
  synthesis::SynthOptions o;
  o.form = synthesis::Form::kForm8;
  o.qmin = 0.5;
  const auto r = synthesis::SynthesizeAgent(1, a.A, a.B, o);
  BOOST_REQUIRE(r.certificate.passed);
  const auto d = StaticConditions(Make(r.P, kChain));
  BOOST_TEST(Find(d, CheckId::kLmiForm8, "robot 1").holds);
  BOOST_TEST(Find(d, CheckId::kLmiForm8, "robot 1").margin > 0.5);
}

BOOST_AUTO_TEST_CASE(each_remaining_check_can_fail) {
  // convergence_rate: the identity admits no Q > 0 under either form, so eta < 0
  auto c = StaticConditions(Make(Eigen::MatrixXd::Identity(4, 4), kChain));
  BOOST_TEST(!Find(c, CheckId::kConvergenceRate, "robot 1").holds);
  // r_LG_ge_I: the 2-robot chain's symmetric part has lambda_min = 1 - cos(pi/3) = 1/2, so r >= 2: r = 5 holds;
  // with r = 1.5 it fails
  const fs::path dir = fs::temp_directory_path() / "concord_test_conditions";
  const Scenario low_r = LoadScenario((dir / "s.yaml").string(), {"law.r=1.5"});
  c = StaticConditions(low_r);
  BOOST_TEST(!Find(c, CheckId::kRLgGeI, "network", "symmetric_part").holds);
  BOOST_TEST(Find(c, CheckId::kRLgGeI, "network", "eigenvalues").holds);
  // controllable: a robot with no y input (its B has a zero column)
  const Scenario unc = LoadScenario((dir / "s.yaml").string(),
                                    {"robots.1.mass=null", "robots.1.A=[[0,0,1,0],[0,0,0,1],[0,0,-1,0],[0,0,0,-1]]",
                                     "robots.1.B=[[0,0],[0,0],[1,0],[0,0]]"});
  BOOST_TEST(!Find(StaticConditions(unc), CheckId::kControllable, "robot 1").holds);
  // Gamma_consistent: a Gamma in the file that is not P B B^T P
  const Eigen::MatrixXd P = Riccati(1.0);
  std::ofstream(dir / "gamma.yaml") << "robots:\n  1: {P: " << MatrixText(P) << ", Gamma: "
                                    << MatrixText(2.0 * Eigen::MatrixXd::Identity(4, 4)) << "}\n  2: {P: " << MatrixText(P) << "}\n";
  const Scenario g = LoadScenario((dir / "s.yaml").string(), {}, (dir / "gamma.yaml").string());
  BOOST_TEST(!Find(StaticConditions(g), CheckId::kGammaConsistent, "robot 1").holds);
}

BOOST_AUTO_TEST_CASE(inconsistent_K_fails) {
  const Eigen::MatrixXd P = Riccati(1.0);
  const Agent a = DoubleIntegratorAgent(1, 1.0);
  Eigen::MatrixXd K = -a.B.transpose() * P;
  BOOST_TEST(Find(StaticConditions(Make(P, kChain, K)), CheckId::kKConsistent, "robot 1").holds);
  K(0, 0) *= 1.01;
  const auto checks = StaticConditions(Make(P, kChain, K));  // Find returns a reference into it
  const auto& k = Find(checks, CheckId::kKConsistent, "robot 1");
  BOOST_TEST(!k.holds);
  BOOST_TEST(k.margin < 0);
}

BOOST_AUTO_TEST_CASE(graph_checks) {
  const Eigen::MatrixXd P = Riccati(1.0);
  // the chain: spanning tree, L + G not symmetric
  auto c = StaticConditions(Make(P, kChain));
  BOOST_TEST(Find(c, CheckId::kSpanningTree, "network").holds);
  BOOST_TEST(!Find(c, CheckId::kLemma1LgSymmetricPd, "network").holds);
  BOOST_TEST(Find(c, CheckId::kRLgGeI, "network", "eigenvalues").holds);  // r = 5, eigenvalues 1
  // a symmetric L + G: both pinned, hearing each other
  c = StaticConditions(Make(P, "{pinning: {1: 1, 2: 1}, edges: [[1, 2], [2, 1]]}"));
  BOOST_TEST(Find(c, CheckId::kLemma1LgSymmetricPd, "network").holds);
  BOOST_TEST(Find(c, CheckId::kLemma1LgSymmetricPd, "network").margin > 0);
  // no spanning tree (allowed, so the check reports it)
  c = StaticConditions(Make(P, "{pinning: {1: 1}, edges: [], allow_no_spanning_tree: true}"));
  BOOST_TEST(!Find(c, CheckId::kSpanningTree, "network").holds);
  BOOST_TEST(Find(c, CheckId::kSpanningTree, "network").detail.find("2") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(vdot_check_reports_where_v_grows) {
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml", {"horizon=60"});
  const SimulationResult sr = Simulate(s);
  const auto c = DynamicConditions(s, sr, LyapunovAlong(s, sr), BoundAlong(s, sr, ProofQbarMin(s)));
  BOOST_REQUIRE(c.size() >= 1u);
  BOOST_TEST((c[0].id == CheckId::kVdotNonpositive));
  // the faults push V up while they act: V-dot > 0 somewhere, and the margin says by how much
  BOOST_TEST(!c[0].holds);
  BOOST_TEST(c[0].detail.find("% of the output times") != std::string::npos);
  // holds and margin against the series itself, read here: holds iff no sample has V-dot > 0,
  // margin = -max V-dot (not each other: a check that derived one from the other passes anything)
  auto expect_from_series = [](const ConditionCheck& check, const LyapunovSeries& L) {
    BOOST_REQUIRE(!L.Vdot.empty());
    double vmax = -INFINITY;
    std::size_t positive = 0;
    for (double v : L.Vdot) {
      vmax = std::max(vmax, v);
      positive += v > 0;
    }
    BOOST_TEST(check.holds == (positive == 0), positive << " samples with V-dot > 0");
    BOOST_TEST(check.margin == -vmax);
    const std::string pct = fmt::format("V-dot > 0 at {:.4g} % of the output times", 100.0 * positive / L.Vdot.size());
    BOOST_TEST(check.detail.find(pct) != std::string::npos, check.detail << " lacks " << pct);
  };
  expect_from_series(c[0], LyapunovAlong(s, sr));
  BOOST_TEST(c[0].margin < 0);
  // without faults and with the Riccati gains V still need not decrease: whatever it is, the
  // check must agree with the series it summarises
  const Scenario q = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=20", "faults.enabled=false"});
  const SimulationResult qr = Simulate(q);
  const LyapunovSeries Lq = LyapunovAlong(q, qr);
  const auto d = DynamicConditions(q, qr, Lq, BoundAlong(q, qr, ProofQbarMin(q)));
  BOOST_TEST((d[0].id == CheckId::kVdotNonpositive));
  expect_from_series(d[0], Lq);
}

BOOST_AUTO_TEST_CASE(bound_terms_at_t_35_recomputed_from_the_state) {
  // (20) at t = 35 s, where xi != 0, c and beta have moved and robots 1 and 2 are faulted, every term
  // recomputed here from the trajectory's state with Eigen: the model written out from the masses
  // (A_i, B_i of the double integrator with drag -1/m), H = L + G of the chain written out, the
  // faults from their printed values (robot 1: vx +2, vy -2; robot 2: 0.1 t - 3, -0.1 t + 3).
  const double g1 = 1.5, g2 = 0.5, qbar = 0.5, tk = 35.0;
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=36", "lyapunov.gamma1=1.5", "lyapunov.gamma2=0.5"});
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  const BoundSeries b = BoundAlong(s, r, qbar);
  std::size_t k = 0;
  while (k < b.t.size() && b.t[k] < tk - 1e-9) ++k;
  BOOST_REQUIRE(k < b.t.size());
  BOOST_REQUIRE(std::abs(b.t[k] - tk) < 1e-9);
  BOOST_REQUIRE(std::abs(r.trajectory.t[k] - tk) < 1e-9);
  const int n = 4, N = 5;
  const double mass[] = {0.1, 0.2, 10, 2, 0.5, 0.5};
  const auto A = concord_test::PaperA;
  const auto B = concord_test::PaperB;
  // the state: leader, then robots 1..N (n each), then (c_i, beta_i) per robot
  BOOST_REQUIRE(r.adaptive_names == (std::vector<std::string>{"c", "beta"}));
  auto Y = [&](int j) { return r.trajectory.Y(k, j); };
  Eigen::VectorXd x0(n), xi(n * N), x(n * N), f = Eigen::VectorXd::Zero(n * N), c(N), beta(N);
  for (int j = 0; j < n; ++j) x0(j) = Y(j);
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < n; ++j) {
      x(n * i + j) = Y(n * (i + 1) + j);
      xi(n * i + j) = x(n * i + j) - x0(j) - (j == 0 ? -20.0 * (i + 1) : 0.0);
    }
    c(i) = Y(n * (N + 1) + 2 * i);
    beta(i) = Y(n * (N + 1) + 2 * i + 1);
  }
  f(2) = 2, f(3) = -2, f(n + 2) = 0.1 * tk - 3, f(n + 3) = -0.1 * tk + 3;
  BOOST_REQUIRE(xi.norm() > 1e-3);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(N, N);
  for (int i = 1; i < N; ++i) H(i, i - 1) = -1.0;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n * N, n * N);
  Eigen::MatrixXd Pbar = Eigen::MatrixXd::Zero(n * N, n * N), BBt = Pbar, Ad = Pbar, betaI = Pbar, g2I = Pbar,
                  B0 = Eigen::MatrixXd::Zero(n * N, 2 * N), rH = Pbar;
  for (int i = 0; i < N; ++i) {
    Pbar.block(n * i, n * i, n, n) = s.gains.robots.at(i + 1).P;
    BBt.block(n * i, n * i, n, n) = B(mass[i + 1]) * B(mass[i + 1]).transpose();
    Ad.block(n * i, n * i, n, n) = A(mass[i + 1]) - A(mass[0]);
    B0.block(n * i, 2 * i, n, 2) = B(mass[0]);
    betaI.block(n * i, n * i, n, n) = beta(i) * Eigen::Matrix4d::Identity();
    g2I.block(n * i, n * i, n, n) = (1.0 - g2 / beta(i)) * Eigen::Matrix4d::Identity();
    for (int j = 0; j < N; ++j) rH.block(n * i, n * j, n, n) = 5.0 * H(i, j) * Eigen::Matrix4d::Identity();
  }
  auto norm2 = [](const Eigen::MatrixXd& M) { return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0); };
  const double xn = xi.norm();
  const double R = 2.0 * xn * norm2(betaI * Pbar * BBt * (rH * g2I - I)) * x.norm();
  const double F = 2.0 * xn * (Pbar * f).norm();
  const double u0 = 1.0;  // leader.u = [1, 0]
  const double Pi0 = std::pow(norm2(Pbar * Ad), 2) * N * x0.squaredNorm() + std::pow(norm2(Pbar * B0), 2) * N * u0 * u0;
  const double cg = (c.array() - g1).matrix().norm(), c1 = (c.array() - 1.0).matrix().squaredNorm();
  const double phi = 2.0 * 1.0 * cg * c1;
  const double margin = qbar * xn * xn - 2.0 * xn * xn + phi + R - F - Pi0;
  Eigen::VectorXd cw(N);
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd e = xi.segment(n * i, n);
    cw(i) = c(i) + e.dot(s.gains.robots.at(i + 1).P * e);
  }
  const double step14 = norm2(cw.asDiagonal() * H + (c.array() - g1).matrix().asDiagonal() * H * H);
  auto close = [](double got, double want, const char* what) {
    BOOST_TEST(std::abs(got - want) <= 1e-9 * std::max(1.0, std::abs(want)), what << ": " << got << " vs " << want);
  };
  close(b.xi_norm2[k], xn * xn, "|xi|^2");
  close(b.q_term[k], qbar * xn * xn, "q term");
  close(b.phi_term[k], phi, "phi term");
  close(b.R[k], R, "R");
  close(b.F[k], F, "F");
  close(b.Pi0[k], Pi0, "Pi0");
  close(b.margin[k], margin, "margin");
  close(b.step14[k], step14, "step (14)");
  // each term is large enough here for a wrong factor to show
  BOOST_TEST(F > 1e-3);
  BOOST_TEST(R > 1e-3);
  BOOST_TEST(std::abs(phi) > 1e-6);
}

BOOST_AUTO_TEST_CASE(bound_terms_at_the_start_by_hand) {
  // At t = 0 the followers sit in formation at rest and the leader at rest at the origin: xi = 0,
  // x_0 = 0, so every term with |xi| vanishes, Pi0 = |Pbar (I ⊗ B_0)|^2 N |u_0|^2, and step (14)'s
  // norm is |c0 (L + G) + (c0 - gamma1)(L + G)^2| with w = 0.
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                  {"horizon=1", "lyapunov.gamma1=1.5"});
  const SimulationResult r = Simulate(s);
  const BoundSeries b = BoundAlong(s, r, 0.5);
  BOOST_TEST(b.xi_norm2[0] == 0.0);
  BOOST_TEST(b.R[0] == 0.0);
  BOOST_TEST(b.F[0] == 0.0);
  const Eigen::MatrixXd H = s.graph.H();
  const Eigen::MatrixXd M = 2.0 * H + 0.5 * H * H;
  BOOST_TEST(std::abs(b.step14[0] - Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0)) < 1e-12);
  Eigen::MatrixXd PB = Eigen::MatrixXd::Zero(20, 10);
  for (int i = 0; i < 5; ++i) PB.block(4 * i, 2 * i, 4, 2) = s.gains.robots.at(i + 1).P * s.leader.B;
  const double pb = Eigen::JacobiSVD<Eigen::MatrixXd>(PB).singularValues()(0);
  BOOST_TEST(std::abs(b.Pi0[0] - pb * pb * 5.0 * 1.0) < 1e-9 * b.Pi0[0]);
  // phi term: 2 phi_min |c - gamma1|_F |c - I|_F^2 = 2 * 1 * sqrt(5 * 0.25) * 5 * 1
  BOOST_TEST(std::abs(b.phi_term[0] - 2.0 * std::sqrt(1.25) * 5.0) < 1e-12);
  BOOST_TEST(std::abs(b.margin[0] - (b.phi_term[0] - b.Pi0[0])) < 1e-9 * std::abs(b.margin[0]));
}

BOOST_AUTO_TEST_CASE(the_paper_gains) {
  // What concord finds of the printed gains (the report must say it, not assume it).
  const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml");
  const auto c = StaticConditions(s);
  for (int i = 1; i <= 5; ++i) {
    const std::string r = "robot " + std::to_string(i);
    BOOST_TEST(!Find(c, CheckId::kPSymmetric, r).holds, r);  // the printed P are not symmetric
    BOOST_TEST(Find(c, CheckId::kPPositiveDefinite, r).holds, r);
    BOOST_TEST(!Find(c, CheckId::kLmiForm8, r).holds, r);
    BOOST_TEST(!Find(c, CheckId::kQminGt2, r, "proof").holds, r);
    BOOST_TEST(Find(c, CheckId::kKConsistent, r).holds, r);
  }
  BOOST_TEST(!Find(c, CheckId::kLemma1LgSymmetricPd, "network").holds);
}

namespace {

// (id, scope, reading) of every row, in order.
std::vector<std::string> Rows(const std::vector<ConditionCheck>& c) {
  std::vector<std::string> out;
  for (const auto& x : c) out.push_back(std::string(ToString(x.id)) + "|" + x.scope() + "|" + x.reading);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_registry_lists_every_check_once_in_report_order) {
  const std::vector<std::string> expected = {
      "P_symmetric", "P_positive_definite", "lmi_form8", "lmi_proof_form", "qmin_gt_2", "K_consistent",
      "Gamma_consistent", "controllable", "convergence_rate", "spanning_tree", "lemma1_LG_symmetric_pd", "r_LG_ge_I",
      "Vdot_nonpositive", "dynamic_margin", "step14_norm", "c_gt_gamma1", "gains_bounded", "ultimate_bound_xi"};
  const auto entries = VerifyChecks().Entries();
  BOOST_TEST(VerifyChecks().Names() == expected, boost::test_tools::per_element());
  BOOST_REQUIRE(entries.size() == static_cast<std::size_t>(kCheckIdCount));
  for (int k = 0; k < kCheckIdCount; ++k) {
    const CheckEntry& e = entries[k];
    BOOST_TEST((e.id == static_cast<CheckId>(k)), e.name);  // every id once, in enum order
    BOOST_TEST(e.name == ToString(e.id));
    BOOST_TEST(!e.summary.empty(), e.name);
    BOOST_TEST(static_cast<bool>(e.run), e.name);
    BOOST_TEST(&VerifyChecks().Get(e.name) != nullptr);
    // static first (robots, then the network), then dynamic
    BOOST_TEST((e.phase == CheckPhase::kStatic) == (k < 12), e.name);
    const bool network = e.id == CheckId::kSpanningTree || e.id == CheckId::kLemma1LgSymmetricPd ||
                         e.id == CheckId::kRLgGeI || e.id == CheckId::kVdotNonpositive ||
                         e.id == CheckId::kDynamicMargin || e.id == CheckId::kStep14Norm ||
                         e.id == CheckId::kUltimateBoundXi;
    BOOST_TEST((e.scope == CheckScope::kNetwork) == network, e.name);
  }
  BOOST_CHECK_THROW(VerifyChecks().Get("lmi_form9", "verify", "check"), InputError);
}

BOOST_AUTO_TEST_CASE(static_rows_keep_the_report_order) {
  // robot by robot, the checks of (8) form by form, then the network
  const auto c = StaticConditions(Make(Riccati(1.0), kChain));
  std::vector<std::string> expected;
  for (const std::string r : {"robot 1", "robot 2"})
    for (const std::string& row :
         {"P_symmetric|" + r + "|", "P_positive_definite|" + r + "|symmetric part (P is used as given)",
          "lmi_form8|" + r + "|symmetric part of the condition matrix, Q = 0", "qmin_gt_2|" + r + "|form8",
          "lmi_proof_form|" + r + "|symmetric part of the condition matrix, Q = 0", "qmin_gt_2|" + r + "|proof",
          "K_consistent|" + r + "|", "Gamma_consistent|" + r + "|", "controllable|" + r + "|Assumption 2",
          "convergence_rate|" + r + "|Remark 2, per robot"})
      expected.push_back(row);
  for (const std::string row : {"spanning_tree|network|Assumption 1", "lemma1_LG_symmetric_pd|network|Lemma 1 as printed",
                                "r_LG_ge_I|network|eigenvalues", "r_LG_ge_I|network|symmetric_part"})
    expected.push_back(row);
  BOOST_TEST(Rows(c) == expected, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(dynamic_rows_keep_the_report_order) {
  // the per-state checks adaptive state by adaptive state, robot by robot; c_gt_gamma1 for c only
  for (const std::string law : {"proposed", "lv", "none"}) {
    const Scenario s = LoadScenario(std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml",
                                    {"horizon=2", "law.name=" + law});
    const SimulationResult r = Simulate(s);
    const auto c = DynamicConditions(s, r, LyapunovAlong(s, r), BoundAlong(s, r, ProofQbarMin(s)));
    std::vector<std::string> expected = {"Vdot_nonpositive|network|V of (9), V-dot exact from the right-hand side"};
    expected.push_back(std::string("dynamic_margin|network|") + "(20) with Kronecker blocks, spectral norms; Q_i: the "
                       "largest the P_i admit (proof form); R and Pi0 use absolute states (they depend on the origin)");
    expected.push_back("step14_norm|network|spectral norm of the N x N matrix");
    for (const auto& state : r.adaptive_names)
      for (int i = 1; i <= 5; ++i) {
        if (state == "c") expected.push_back("c_gt_gamma1|robot " + std::to_string(i) + "|Remark 2");
        expected.push_back("gains_bounded|robot " + std::to_string(i) + "|" + state);
      }
    expected.push_back("ultimate_bound_xi|network|margin: the bound itself, max |xi| after the last fault (a size, not "
                       "a pass/fail)");
    BOOST_TEST(Rows(c) == expected, law << boost::test_tools::per_element());
  }
}

BOOST_AUTO_TEST_CASE(r_lg_row_by_hand) {
  // the 2-robot chain: eigenvalues of L + G are 1 and 1, its symmetric part has lambda_min 1/2
  const Scenario s = Make(Riccati(1.0), kChain);
  const ConditionCheck eig = RLgCheck(s.graph, 1.5, "eigenvalues"), sym = RLgCheck(s.graph, 1.5, "symmetric_part");
  BOOST_TEST((eig.id == CheckId::kRLgGeI));
  BOOST_TEST(eig.scope() == "network");
  BOOST_TEST(std::abs(eig.margin - 0.5) < 1e-12);
  BOOST_TEST(eig.holds);
  BOOST_TEST(std::abs(sym.margin - (1.5 * 0.5 - 1.0)) < 1e-12);
  BOOST_TEST(!sym.holds);
  BOOST_TEST(sym.Label() == "r_LG_ge_I (network, symmetric_part)");
}

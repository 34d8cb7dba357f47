#define BOOST_TEST_MODULE laws
#include <boost/test/unit_test.hpp>

#include "lib/model/agent.h"
#include "lib/laws/registry.h"
#include "lib/scenario/schema.h"
#include "solvers/common/errors.h"

using namespace concord;

namespace {

// Two followers: 1 hears the leader (g_1 = 2), 2 hears 1 (a_21 = 1) and the leader (g_2 = 0.5).
struct Fixture {
  Agent leader = DoubleIntegratorAgent(0, 0.1);
  std::vector<Agent> robots{DoubleIntegratorAgent(1, 0.2), DoubleIntegratorAgent(2, 10.0)};
  Graph graph{2};
  std::vector<AgentGains> gains{2};
  Eigen::VectorXd x0 = (Eigen::VectorXd(4) << 1.0, 0.5, 0.8, -0.1).finished();
  Eigen::VectorXd u0 = (Eigen::VectorXd(2) << 1.0, 0.0).finished();
  Eigen::VectorXd x2 = (Eigen::VectorXd(4) << -18.0, 0.7, 0.4, 0.2).finished();
  Eigen::VectorXd xi_all{8};
  Eigen::VectorXd eta2{4};
  Fixture() {
    graph.SetPinning(1, 2.0);
    graph.SetEdge(2, 1, 1.0);
    graph.SetPinning(2, 0.5);
    for (int i = 0; i < 2; ++i) {
      Eigen::MatrixXd P(4, 4);
      P << 1.0 + i, 0, 0.3, 0, 0, 0.9, 0, 0.2, 0.3, 0, 1.5, 0, 0, 0.1, 0, 0.7;  // not symmetric
      gains[i].P = P;
      gains[i].K = -robots[i].B.transpose() * P;
      gains[i].Gamma = P * robots[i].B * robots[i].B.transpose() * P;
    }
    xi_all << 0.1, -0.2, 0.05, 0.3, 0.4, 0.1, -0.2, 0.25;
    const Eigen::VectorXd xi1 = xi_all.head(4), xi2 = xi_all.tail(4);
    eta2 = 1.0 * (xi2 - xi1) + 0.5 * xi2;
  }
  RobotContext Context2() const {
    RobotContext c;
    c.i = 2;
    c.followers = 2;
    c.agent = &robots[1];
    c.gains = &gains[1];
    c.graph = &graph;
    c.leader = &leader;
    c.x = x2.data();
    c.xi_all = xi_all.data();
    c.eta = eta2.data();
    c.x0 = x0.data();
    c.u0 = u0.data();
    return c;
  }
};

}  // namespace

BOOST_FIXTURE_TEST_CASE(proposed_law_default_readings, Fixture) {
  const LawOptions o = LawOptions::Parse("{r: 5, phi: 0.7}");
  auto law = MakeLaw(o, 4, 2);
  law->Prepare(robots, leader);
  double z[2];
  law->InitialAdaptive(2, z);
  BOOST_TEST(z[0] == 2.0);  // c_i(0) = 2
  BOOST_TEST(z[1] == 1.0);  // beta_i(0) = 1
  z[0] = 2.5;
  z[1] = 1.3;
  double u[2], zd[2];
  law->Evaluate(Context2(), z, u, zd);
  const auto& g = gains[1];
  const Eigen::MatrixXd& B = robots[1].B;
  const Eigen::VectorXd xi2 = xi_all.tail(4);
  const double w = xi2.dot(g.P * xi2);
  const Eigen::VectorXd u_ref = 1.3 * B.transpose() * x2 + (2.5 + w) * g.K * eta2;
  BOOST_TEST(std::abs(u[0] - u_ref(0)) < 1e-14);
  BOOST_TEST(std::abs(u[1] - u_ref(1)) < 1e-14);
  const double cdot = -0.7 * 1.5 * 1.5 + eta2.dot(g.Gamma * eta2);
  const double bdot = 5.0 * x2.dot(B * g.K * eta2);
  BOOST_TEST(std::abs(zd[0] - cdot) < 1e-13);
  BOOST_TEST(std::abs(zd[1] - bdot) < 1e-13);
}

BOOST_FIXTURE_TEST_CASE(proposed_law_printed_readings, Fixture) {
  const LawOptions o = LawOptions::Parse("{sum_form: printed, w_source: eta, leakage: linear, phi: 0.7, r: 3}");
  auto law = MakeLaw(o, 4, 2);
  law->Prepare(robots, leader);
  double z[2] = {2.5, 1.3}, u[2], zd[2];
  law->Evaluate(Context2(), z, u, zd);
  const auto& g = gains[1];
  const Eigen::MatrixXd& B = robots[1].B;
  const Eigen::VectorXd xi1 = xi_all.head(4), xi2 = xi_all.tail(4);
  const double w = eta2.dot(g.P * eta2);
  const Eigen::VectorXd u_ref = 1.3 * B.transpose() * x2 + (2.5 + w) * g.K * eta2;
  BOOST_TEST(std::abs(u[0] - u_ref(0)) < 1e-14);
  // (4) as printed, N = 2: the sums over j = 1..N, j != i, have one term (j = 1).
  const Eigen::VectorXd e = (xi2 - xi1) + 0.5 * xi2;
  const double cdot = -0.7 * 1.5 + 1.0 * e.dot(g.Gamma * e);
  const Eigen::VectorXd s = 1.0 * (xi2 - xi1) + 0.5 * xi2;
  const double bdot = 3.0 * x2.dot(B * g.K * s);
  BOOST_TEST(std::abs(zd[0] - cdot) < 1e-13);
  BOOST_TEST(std::abs(zd[1] - bdot) < 1e-13);
  // With N = 3 the printed beta sum carries g_i xi_i N - 1 = 2 times (once per j != i).
  RobotContext c3 = Context2();
  c3.followers = 3;
  law->Evaluate(c3, z, u, zd);
  const Eigen::VectorXd s3 = s + 0.5 * xi2;
  BOOST_TEST(std::abs(zd[1] - 3.0 * x2.dot(B * g.K * s3)) < 1e-13);
}

BOOST_FIXTURE_TEST_CASE(lv_law, Fixture) {
  const LawOptions o = LawOptions::Parse("{name: lv, phi: 0.4}");
  auto law = MakeLaw(o, 4, 2);
  BOOST_TEST(law->AdaptiveNames().size() == 1u);
  double z[1];
  law->InitialAdaptive(2, z);
  BOOST_TEST(z[0] == 1.0);
  z[0] = 1.7;
  double u[2], zd[1];
  law->Evaluate(Context2(), z, u, zd);
  const auto& g = gains[1];
  const Eigen::VectorXd u_ref = 1.7 * g.K * eta2;
  BOOST_TEST(std::abs(u[0] - u_ref(0)) < 1e-14);
  BOOST_TEST(std::abs(u[1] - u_ref(1)) < 1e-14);
  BOOST_TEST(std::abs(zd[0] - (-0.4 * 0.7 + eta2.dot(g.Gamma * eta2))) < 1e-13);
}

BOOST_FIXTURE_TEST_CASE(hu_law_makes_the_follower_move_like_the_leader, Fixture) {
  LawOptions o;
  o.name = "hu";
  auto law = MakeLaw(o, 4, 2);
  law->Prepare(robots, leader);
  double z[1] = {1.2}, u[2], zd[1];
  RobotContext c = Context2();
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(4);
  c.eta = zero.data();  // no consensus error: only the feed-forward acts
  law->Evaluate(c, z, u, zd);
  const Agent& a = robots[1];
  const Eigen::VectorXd xdot = a.A * x2 + a.B * Eigen::Map<Eigen::VectorXd>(u, 2);
  // With the feed-forward B^+((A_0 - A_i) x_i + B_0 u_0), the velocity obeys the leader's dynamics.
  const Eigen::VectorXd lead = leader.A * x2 + leader.B * u0;
  BOOST_TEST(std::abs(xdot(2) - lead(2)) < 1e-12);
  BOOST_TEST(std::abs(xdot(3) - lead(3)) < 1e-12);
  BOOST_TEST(zd[0] == 0.0);
}

BOOST_FIXTURE_TEST_CASE(no_adaptation, Fixture) {
  LawOptions o;
  o.name = "none";
  auto law = MakeLaw(o, 4, 2);
  BOOST_TEST(law->AdaptiveNames().empty());
  double u[2];
  law->Evaluate(Context2(), nullptr, u, nullptr);
  const Eigen::VectorXd u_ref = gains[1].K * eta2;
  BOOST_TEST(std::abs(u[0] - u_ref(0)) < 1e-15);
  BOOST_TEST(std::abs(u[1] - u_ref(1)) < 1e-15);
}

BOOST_AUTO_TEST_CASE(unknown_law_lists_the_known_ones) {
  LawOptions o;
  o.name = "propsed";
  BOOST_CHECK_EXCEPTION(MakeLaw(o, 4, 2), InputError, [](const InputError& e) {
    const std::string m = e.what();
    return m.find("proposed, lv, hu, none") != std::string::npos && m.find("did you mean 'proposed'") != std::string::npos;
  });
  // The section's own reading refuses it too, and an unknown key lists every law's options.
  BOOST_CHECK_THROW(LawOptions::Parse("{name: propsed}"), InputError);
  BOOST_CHECK_EXCEPTION(LawOptions::Parse("{name: lv, qqqqqqq: 1}"), InputError, [](const InputError& e) {
    const std::string m = e.what();
    return m.find("law.qqqqqqq") != std::string::npos && m.find("hu_feedforward") != std::string::npos &&
           m.find("sum_form") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(each_law_has_its_own_defaults_and_shared_keys_are_written_once) {
  // c0: proposed 2 (Section IV), lv and hu 1 (not given by the paper).
  BOOST_TEST(LawOptions::Parse("{name: proposed}").Robots("c0").all == 2.0);
  BOOST_TEST(LawOptions::Parse("{name: lv}").Robots("c0").all == 1.0);
  BOOST_TEST(LawOptions::Parse("{name: hu, c0: 3}").Robots("c0").all == 3.0);
  // A key of another law is accepted (one scenario runs under every law) and kept.
  BOOST_TEST(LawOptions::Parse("{name: lv, r: 7}").Robots("r").all == 7.0);
  LawOptions o = LawOptions::Parse("{name: lv, phi: {all: 0.5, 2: 0.25}}", 2);
  YamlWriteArchive w;
  o.Serialize(w);
  std::vector<std::string> keys;
  for (const auto& kv : w.node()) keys.push_back(kv.first.Scalar());
  const std::vector<std::string> expected = {"name", "r", "phi", "c0", "beta0", "sum_form", "w_source",
                                             "leakage", "hu_feedforward", "gains_from"};
  BOOST_TEST(keys == expected, boost::test_tools::per_element());
  BOOST_TEST(w.node()["c0"].as<double>() == 1.0);  // lv's value, where proposed first declares c0
  BOOST_TEST(w.node()["phi"]["2"].as<double>() == 0.25);
}

BOOST_AUTO_TEST_CASE(laws_are_reached_by_name_and_never_fall_through) {
  for (const auto& name : LawNames()) {
    LawOptions o;
    o.name = name;
    BOOST_TEST(MakeLaw(o, 4, 2)->name() == name);
    BOOST_TEST(!Laws().Get(name).summary.empty());
  }
  BOOST_TEST(Laws().Find("nonesuch") == nullptr);
}

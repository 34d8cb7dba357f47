#define BOOST_TEST_MODULE gains
#include <boost/test/unit_test.hpp>

#include "lib/model/agent.h"
#include "solvers/common/errors.h"
#include "lib/model/gains.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/published_gains.yaml";
const std::map<int, double> kMass = {{1, 0.2}, {2, 10}, {3, 2}, {4, 0.5}, {5, 0.5}};

// Half a unit in the 4th decimal where the paper printed a non-zero value; printed zeros are exact.
Eigen::MatrixXd Rounding(const Eigen::MatrixXd& printed) {
  return (printed.array() != 0.0).cast<double>() * 0.5e-4;
}

}  // namespace

BOOST_AUTO_TEST_CASE(printed_K_equals_minus_BtP_within_rounding) {
  const GainSet g = LoadGains(kPaper);
  for (int i = 1; i <= 4; ++i) {
    const Eigen::MatrixXd B = DoubleIntegratorB(kMass.at(i));
    const Eigen::MatrixXd& P = g.robots.at(i).P;
    const Eigen::MatrixXd& K = g.robots.at(i).K_file;
    BOOST_REQUIRE_EQUAL(K.rows(), 2);
    const Eigen::MatrixXd computed = GainK(P, B, "paper");
    // |K - K(P)| <= |B^T| dP + dK: the rounding of P carried through the product, plus K's own.
    const Eigen::MatrixXd bound = B.cwiseAbs().transpose() * Rounding(P) + Rounding(K);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c)
        BOOST_TEST(std::abs(K(r, c) - computed(r, c)) <= bound(r, c) + 1e-12,
                   "robot " << i << " K(" << r << "," << c << ") printed " << K(r, c) << " computed "
                            << computed(r, c) << " bound " << bound(r, c));
    // and about 1e-3 relative, as DESIGN.md says
    BOOST_TEST((K - computed).norm() / K.norm() < 2e-3);
  }
  // K_5 = K_4, P_5 = P_4 (the file's alias)
  BOOST_TEST((g.robots.at(5).P - g.robots.at(4).P).norm() == 0.0);
}

BOOST_AUTO_TEST_CASE(printed_Gamma1_equals_PBBtP_within_rounding) {
  const GainSet g = LoadGains(kPaper);
  const Eigen::MatrixXd B = DoubleIntegratorB(kMass.at(1));
  const Eigen::MatrixXd& P = g.robots.at(1).P;
  const Eigen::MatrixXd& G = g.robots.at(1).Gamma_file;
  const Eigen::MatrixXd M = (B * B.transpose()).cwiseAbs();
  const Eigen::MatrixXd dP = Rounding(P);
  const Eigen::MatrixXd aP = P.cwiseAbs();
  const Eigen::MatrixXd bound = dP * M * aP + aP * M * dP + dP * M * dP + Rounding(G);
  const Eigen::MatrixXd computed = GainGamma(P, B, "paper");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      BOOST_TEST(std::abs(G(r, c) - computed(r, c)) <= bound(r, c) + 1e-12,
                 "Gamma_1(" << r << "," << c << ") printed " << G(r, c) << " computed " << computed(r, c));
  // Gamma_1 as printed is not symmetric, because P_1 is not.
  BOOST_TEST(std::abs(G(1, 3) - G(3, 1)) > 0.05);
}

BOOST_AUTO_TEST_CASE(a_wrong_K_entry_is_outside_the_bound) {
  // The check above must be able to fail: a 1% change of one printed entry is caught.
  const GainSet g = LoadGains(kPaper);
  const Eigen::MatrixXd B = DoubleIntegratorB(kMass.at(3));
  Eigen::MatrixXd K = g.robots.at(3).K_file;
  K(0, 2) *= 1.01;
  const Eigen::MatrixXd diff = (K - GainK(g.robots.at(3).P, B, "paper")).cwiseAbs();
  const Eigen::MatrixXd bound = B.cwiseAbs().transpose() * Rounding(g.robots.at(3).P) + Rounding(K);
  BOOST_TEST(diff(0, 2) > bound(0, 2));
}

BOOST_AUTO_TEST_CASE(complete_gains_computes_from_P_as_given) {
  GainSet g = LoadGains(kPaper);
  std::map<int, Agent> agents;
  for (const auto& [i, m] : kMass) agents[i] = DoubleIntegratorAgent(i, m);
  CompleteGains(g, agents, "P");
  for (const auto& [i, a] : agents) {
    const auto& r = g.robots.at(i);
    BOOST_TEST((r.K + a.B.transpose() * r.P).norm() == 0.0);  // P not symmetrised
    BOOST_TEST((r.Gamma - r.P * a.B * a.B.transpose() * r.P).norm() == 0.0);
  }
  // The published file has no Gamma_2..5: reading gains from the file is refused, naming the robot.
  GainSet h = LoadGains(kPaper);
  BOOST_CHECK_EXCEPTION(CompleteGains(h, agents, "file"), InputError, [](const InputError& e) {
    return std::string(e.what()).find("robots.2") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(inverse_convention) {
  const Eigen::MatrixXd P = (Eigen::MatrixXd(2, 2) << 2, 0.5, 0.5, 1).finished();
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  const Eigen::MatrixXd K = GainK(P, B, "inverse");
  BOOST_TEST((K + B.transpose() * P.inverse()).norm() < 1e-15);
  const Eigen::MatrixXd G = GainGamma(P, B, "inverse");
  BOOST_TEST((G - P.inverse() * B * B.transpose() * P.inverse()).norm() < 1e-15);
}

BOOST_AUTO_TEST_CASE(size_mismatch_names_robot_and_matrix) {
  GainSet g;
  g.source = "g.yaml";
  AgentGains a;
  a.P = Eigen::MatrixXd::Identity(3, 3);
  g.robots[1] = a;
  std::map<int, Agent> agents{{1, DoubleIntegratorAgent(1, 1.0)}};
  BOOST_CHECK_EXCEPTION(CompleteGains(g, agents, "P"), InputError, [](const InputError& e) {
    const std::string w = e.what();
    return w.find("g.yaml") != std::string::npos && w.find("robots.1.P") != std::string::npos &&
           w.find("4x4") != std::string::npos;
  });
  // gains for a robot the scenario does not have
  GainSet h;
  h.source = "h.yaml";
  h.robots[1].P = Eigen::MatrixXd::Identity(4, 4);
  h.robots[7].P = Eigen::MatrixXd::Identity(4, 4);
  BOOST_CHECK_EXCEPTION(CompleteGains(h, agents, "P"), InputError, [](const InputError& e) {
    return std::string(e.what()).find("robots.7") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(controllability) {
  const Agent a = DoubleIntegratorAgent(1, 0.5);
  BOOST_TEST(ControllabilityRank(a.A, a.B) == 4);
  Eigen::MatrixXd B = a.B;
  B.col(1).setZero();  // no y input: the y axis is uncontrollable
  BOOST_TEST(ControllabilityRank(a.A, B) == 2);
}

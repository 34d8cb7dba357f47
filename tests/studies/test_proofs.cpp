// Every proven claim of the paper's verify report and of synth.json re-derived here: the matrix
// formed from the YAML text (the decimals as printed, the masses, r) in exact rationals, its
// definiteness decided by determinant minors (tests/common/exact_minors.h), not by LDLᵀ.
#define BOOST_TEST_MODULE proofs
#include <boost/test/unit_test.hpp>

#include <set>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "../common/concord_cli.h"
#include "../common/exact_minors.h"

using namespace concord_test;
using concord::verified::ParseDecimal;

namespace {

const std::string kData = std::string(CONCORD_SOURCE_DIR) + "/data/paper/";

RationalMatrix FromYaml(const YAML::Node& rows) {
  RationalMatrix m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) m(i, j) = ParseDecimal(rows[i][j].Scalar());
  return m;
}

RationalMatrix FromJson(const nlohmann::json& rows) {
  RationalMatrix m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) m(i, j) = ParseDecimal(rows[i][j].dump());  // the text written
  return m;
}

// Equation (3) from the mass as printed in scenario.yaml.
void Agent(const std::string& mass, RationalMatrix& A, RationalMatrix& B) {
  const Rational inv = 1 / ParseDecimal(mass);
  A = RationalMatrix(4, 4);
  B = RationalMatrix(4, 2);
  A(0, 2) = A(1, 3) = 1;
  A(2, 2) = A(3, 3) = -inv;
  B(2, 0) = B(3, 1) = inv;
}

RationalMatrix Sym(const RationalMatrix& m) {
  RationalMatrix s(m.rows(), m.cols());
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) s(i, j) = (m(i, j) + m(j, i)) / 2;
  return s;
}

RationalMatrix Condition(bool printed, const RationalMatrix& A, const RationalMatrix& B, const RationalMatrix& P,
                         const Rational& q) {
  const RationalMatrix BBt = B * B.Transpose();
  RationalMatrix M = printed ? A * P + P * A.Transpose() - Rational(2) * BBt
                             : A.Transpose() * P + P * A - Rational(2) * (P * BBt * P);
  M = Sym(M);
  for (int i = 0; i < M.rows(); ++i) M(i, i) += q;
  return M;
}

bool NegativeDefinite(const RationalMatrix& m) { return MinorsPd(Rational(-1) * m); }

}  // namespace

BOOST_AUTO_TEST_CASE(paper_verify_report_proofs_rederived) {
  const fs::path out = Scratch("proofs", "verify");
  const Run r = Concord("proofs", "verify " + kPaper + " --out " + out.string());
  BOOST_REQUIRE_EQUAL(r.code, 0);
  const auto report = nlohmann::json::parse(Slurp(out / "report.json"));
  const YAML::Node scenario = YAML::LoadFile(kData + "scenario.yaml");
  const YAML::Node gains = YAML::LoadFile(kData + "published_gains.yaml");
  std::set<std::string> proven_ids;
  int rederived = 0;
  for (const auto& row : report["conditions"]) {
    if (!row.contains("proof")) continue;
    const std::string id = row["id"], reading = row["reading"];
    BOOST_TEST_CONTEXT(id << " " << row["scope"] << " " << reading) {
      // The paper's printed gains: every static definiteness condition is decided, by a proof.
      BOOST_TEST(row["proven"].get<bool>());
      BOOST_TEST(row["proof"]["method"] == "exact-ldlt");
      const std::string verdict = row["proof"]["verdict"];
      bool holds = false;
      if (id == "r_LG_ge_I") {
        BOOST_REQUIRE(reading == "symmetric_part");
        // Fig. 3 read as the chain leader -> 1 -> ... -> 5, weights 1, g_1 = 1.
        const Rational rr = ParseDecimal(scenario["law"]["r"].Scalar());
        RationalMatrix H(5, 5);
        for (int i = 0; i < 5; ++i) H(i, i) = 1;
        for (int i = 1; i < 5; ++i) H(i, i - 1) = -1;
        RationalMatrix S = rr * Sym(H);
        for (int i = 0; i < 5; ++i) S(i, i) -= 1;
        holds = MinorsPsd(S);
      } else {
        const int robot = std::stoi(row["scope"].get<std::string>().substr(6));
        RationalMatrix A, B;
        Agent(scenario["robots"][robot]["mass"].Scalar(), A, B);
        const RationalMatrix P = FromYaml(gains["robots"][robot]["P"]);
        if (id == "P_positive_definite") holds = MinorsPd(Sym(P));
        else if (id == "lmi_form8") holds = NegativeDefinite(Condition(true, A, B, P, 0));
        else if (id == "lmi_proof_form") holds = NegativeDefinite(Condition(false, A, B, P, 0));
        else if (id == "qmin_gt_2") holds = NegativeDefinite(Condition(reading == "form8", A, B, P, 2));
        else BOOST_FAIL("a proof on an unexpected check " + id);
      }
      BOOST_TEST(verdict == (holds ? "holds" : "fails"));
      BOOST_TEST(row["holds"].get<bool>() == holds);  // the floating-point answer agrees here
      proven_ids.insert(id);
      ++rederived;
    }
  }
  BOOST_TEST(rederived == 5 * 5 + 1);  // per robot: P, two forms, q > 2 under each; the network
  BOOST_TEST((proven_ids == std::set<std::string>{"P_positive_definite", "lmi_form8", "lmi_proof_form", "qmin_gt_2",
                                                 "r_LG_ge_I"}));
  const std::string html = Slurp(out / "report.html");
  BOOST_TEST(html.find("data-proven=\"true\">proven (exact-ldlt)") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(synth_certificate_proofs_rederived) {
  const fs::path out = Scratch("proofs", "synth");
  const Run r = Concord("proofs", "synth " + kPaper + " --out " + out.string());
  BOOST_REQUIRE_EQUAL(r.code, 0);
  const auto synth = nlohmann::json::parse(Slurp(out / "synth.json"));
  const YAML::Node scenario = YAML::LoadFile(kData + "scenario.yaml");
  const bool printed = synth["options"]["form"] == "form8";
  for (const auto& robot : synth["robots"]) {
    const int id = robot["robot"];
    BOOST_TEST_CONTEXT("robot " << id) {
      const auto& proof = robot["certificate"]["proof"];
      BOOST_TEST(proof["P_positive_definite"]["proven"].get<bool>());
      BOOST_TEST(proof["condition_below_minus_Q"]["proven"].get<bool>());
      RationalMatrix A, B;
      Agent(scenario["robots"][id]["mass"].Scalar(), A, B);
      const RationalMatrix P = FromJson(robot["P"]), Q = FromJson(robot["Q"]);
      const bool p_pd = MinorsPd(Sym(P));
      RationalMatrix C = Condition(printed, A, B, P, 0) + Sym(Q);
      BOOST_TEST(proof["P_positive_definite"]["verdict"] == (p_pd ? "holds" : "fails"));
      BOOST_TEST(proof["condition_below_minus_Q"]["verdict"] == (NegativeDefinite(C) ? "holds" : "fails"));
      BOOST_TEST(robot["certificate"]["passed"].get<bool>() == (p_pd && NegativeDefinite(C)));
    }
  }
  const auto& net = synth["network"];
  BOOST_TEST(net[1]["reading"] == "symmetric_part");
  BOOST_TEST(net[1]["scenario_r_proof"]["proven"].get<bool>());
  BOOST_TEST(net[1]["scenario_r_proof"]["verdict"] == "fails");  // r = 5 gives 5 * 0.134 < 1
}

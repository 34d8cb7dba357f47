#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "lib/scenario/scenario.h"
#include "../common/concord_cli.h"
#include "../common/self_contained.h"

namespace fs = std::filesystem;

namespace {

using concord_test::kConcord;
using concord_test::kPaper;
using concord_test::ExpectSelfContained;
using concord_test::Run;
using concord_test::Slurp;

fs::path Scratch(const std::string& name) { return concord_test::Scratch("cli", name); }
Run Concord(const std::string& args) { return concord_test::Concord("cli", args); }

// Nothing of DIR, and no temporary folder beside it.
void ExpectNothingWritten(const fs::path& dir) {
  BOOST_TEST(!fs::exists(dir), dir << " was written");
  if (!fs::exists(dir.parent_path())) return;
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    BOOST_TEST(e.path().filename().string().find(dir.filename().string() + ".tmp") == std::string::npos,
               "left behind: " << e.path());
}

}  // namespace

BOOST_AUTO_TEST_CASE(version_names_every_solver) {
  const Run r = Concord("--version");
  BOOST_TEST(r.code == 0);
  for (const char* s : {"concord 0.", "SUNDIALS 6.", "Ipopt 3.", "NLopt 2.", "Eigen 3."})
    BOOST_TEST(r.out.find(s) != std::string::npos, "missing " << s << " in " << r.out);
}

BOOST_AUTO_TEST_CASE(simulate_writes_every_output) {
  const fs::path out = Scratch("sim");
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=35 --law proposed");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["schema"] == "concord.simulate/1");
  BOOST_TEST(m["status"] == "ok");
  BOOST_TEST(m["law"] == "proposed");
  BOOST_TEST(m["robots"].size() == 5u);
  BOOST_TEST(m["robots"][1]["id"] == 2);
  BOOST_TEST(m["robots"][1]["ise"].get<double>() > 0.0);
  BOOST_TEST(m["integrator"]["statistics"]["steps"].get<long>() > 0);
  BOOST_TEST(m["integrator"]["options"]["name"] == "dopri5");
  BOOST_TEST(m["seed"] == 1);
  BOOST_TEST(m["readings"]["law.sum_form"] == "eta");
  BOOST_TEST(m["versions"]["sundials"].get<std::string>().rfind("6.", 0) == 0);
  BOOST_TEST(m["scenario"]["horizon"] == 35.0);

  const std::string csv = Slurp(out / "trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* c : {"t,", "r1_px", "r3_vy", "r5_ux", "r2_c", "r4_beta"})
    BOOST_TEST(header.find(c) != std::string::npos, "missing column " << c);
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 1 + 3501);  // header + t = 0, 0.01, ..., 35

  // the resolved scenario loads back as a scenario and gives the same resolved text
  const concord::Scenario back = concord::LoadScenario((out / "scenario.resolved.yaml").string());
  BOOST_TEST(back.horizon == 35.0);
  for (const char* p : {"px", "vx", "ux", "gain_c", "gain_beta"}) {
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".svg")), p);
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".gp")), p);
    BOOST_TEST(fs::exists(out / "plots" / (std::string(p) + ".dat")), p);
    BOOST_TEST(Slurp(out / "plots" / (std::string(p) + ".svg")).find("<svg") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(existing_folder_needs_force) {
  const fs::path out = Scratch("exists");
  Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  std::ofstream(out / "mine.txt") << "mine";
  r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots");
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("--force") != std::string::npos, r.err);
  BOOST_TEST(fs::exists(out / "mine.txt"));
  r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots --force");
  BOOST_TEST(r.code == 0, r.err);
  BOOST_TEST(!fs::exists(out / "mine.txt"));  // a concord output is replaced whole
  BOOST_TEST(fs::exists(out / "metrics.json"));
}

BOOST_AUTO_TEST_CASE(force_never_replaces_a_folder_that_is_not_a_concord_output) {
  const fs::path out = Scratch("not_ours");
  fs::create_directories(out);
  std::ofstream(out / "thesis.tex") << "years of work";
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots --force");
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(r.err.find("not a concord output") != std::string::npos, r.err);
  BOOST_TEST(fs::exists(out / "thesis.tex"));
  // nor the working folder or one that holds it
  const Run up = Concord("simulate " + kPaper + " --out .. --set horizon=1 --no-plots --force");
  BOOST_TEST(up.code == 2, up.err);
}

BOOST_AUTO_TEST_CASE(missing_parent_folders_are_created_only_on_success) {
  const fs::path base = Scratch("deep");
  const fs::path out = base / "a" / "b";
  // rejected after the output folder was prepared: nothing of a/ may remain
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots --set integrator.max_steps=0");
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(!fs::exists(base / "a"));
  const Run ok = Concord("simulate " + kPaper + " --out " + out.string() + " --set horizon=1 --no-plots");
  BOOST_TEST(ok.code == 0, ok.err);
  BOOST_TEST(fs::exists(out / "metrics.json"));
}

BOOST_AUTO_TEST_CASE(bad_input_exits_2_and_writes_nothing) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"simulate /nonexistent.yaml", "no such file"},
      {"simulate " + kPaper + " --set law.rr=3", "did you mean 'law.r'"},
      {"simulate " + kPaper + " --set robots.2.mass=-3", "robots.2.mass"},
      {"simulate " + kPaper + " --law propsed", "did you mean 'proposed'"},
      {"simulate " + kPaper + " --integrator rk5", "integrator.name"},
      {"simulate " + kPaper + " --rtol 0", "integrator.rtol"},
      {"simulate " + kPaper + " --set horizon=-1", "horizon"},
      {"simulate " + kPaper + " --gains /nonexistent/g.yaml", "/nonexistent/g.yaml"},
      {"simulate " + kPaper + " --set 'topology={pinning: {}, edges: [[2, 1]]}'", "spanning tree"},
      {"simulate " + kPaper + " --set 'faults.noise_sigma=.nan'", "faults.noise_sigma"},
      {"simulate " + kPaper + " --rtol nan", "integrator.rtol"},
      {"simulate " + kPaper + " --step abc", "integrator.step"},
      {"simulate " + kPaper + " --set faults.sample_period=1e-8", "faults.sample_period"},
      {"simulate " + kPaper + " --set output.dt=500", "output.dt"},
      {"simulate " + kPaper + " --set law.phi=-1", "law.phi"},
      {"simulate " + kPaper + " --set 'faults.signals=[{robot: 1, window: [0, 1], constnt: 1}]'", "did you mean"},
  };
  for (const auto& c : cases) {
    const fs::path out = Scratch("bad");
    const Run r = Concord(c.args + " --out " + out.string());
    BOOST_TEST(r.code == 2, c.args << " -> " << r.code << ": " << r.err);
    BOOST_TEST(r.err.find(c.expect) != std::string::npos, c.args << ": " << r.err);
    ExpectNothingWritten(out);
  }
  // usage errors are exit 2 too
  BOOST_TEST(Concord("simulate").code == 2);
  BOOST_TEST(Concord("frobnicate").code == 2);
}

BOOST_AUTO_TEST_CASE(unwritable_output_folder) {
  const fs::path file = Scratch("a_file");
  std::ofstream(file) << "x";
  const Run r = Concord("simulate " + kPaper + " --out " + (file / "out").string() + " --no-plots");
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(r.err.find("--out") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(integration_failure_is_a_marked_partial_result) {
  const fs::path out = Scratch("fail");
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() +
                        " --set integrator.max_steps=50 --no-plots");
  BOOST_TEST(r.code == 1, r.err);
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["status"] == "failed");
  BOOST_TEST(m["integrator"]["status"] == "too_much_work");
  BOOST_TEST(m["integrator"]["t_reached"].get<double>() < 100.0);
}

BOOST_AUTO_TEST_CASE(synth_then_simulate_with_the_synthesised_gains) {
  const fs::path out = Scratch("synth");
  Run r = Concord("synth " + kPaper + " --out " + out.string() + " --objective min-trace --qmin 3 --backend all");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(Slurp(out / "synth.json"));
  BOOST_TEST(j["schema"] == "concord.synth/1");
  BOOST_REQUIRE(j["robots"].size() == 5u);
  for (const auto& rb : j["robots"]) {
    BOOST_TEST(rb["status"] == "optimal");
    BOOST_TEST(rb["certificate"]["passed"] == true);
    BOOST_TEST(rb["certificate"]["qmin_admitted"].get<double>() > 3.0);
    for (const auto& b : rb["backends"]) BOOST_TEST(b["relative_difference"].get<double>() < 1e-6, b.dump());
  }
  // Certified, recomputed here from the P, K and Gamma synth.json wrote (not from its certificate):
  // the model written out from the masses, M(P) = A^T P + P A - 2 P B B^T P + 3 I negative definite
  // (--qmin 3), P symmetric positive definite, K = -B^T P, Gamma = P B B^T P (--gain-convention paper).
  const double mass[] = {0.2, 10, 2, 0.5, 0.5};
  auto matrix = [](const nlohmann::json& m) {
    Eigen::MatrixXd M(m.size(), m[0].size());
    for (int a = 0; a < M.rows(); ++a)
      for (int b = 0; b < M.cols(); ++b) M(a, b) = m[a][b].get<double>();
    return M;
  };
  for (int i = 0; i < 5; ++i) {
    const auto& rb = j["robots"][i];
    BOOST_REQUIRE(rb["robot"] == i + 1);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2);
    A(0, 2) = A(1, 3) = 1.0;
    A(2, 2) = A(3, 3) = -1.0 / mass[i];
    B(2, 0) = B(3, 1) = 1.0 / mass[i];
    const Eigen::MatrixXd P = matrix(rb["P"]), K = matrix(rb["K"]), G = matrix(rb["Gamma"]);
    BOOST_TEST((P - P.transpose()).norm() <= 1e-12 * P.norm(), "robot " << i + 1);
    const Eigen::MatrixXd Ps = 0.5 * (P + P.transpose());
    BOOST_TEST(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ps).eigenvalues().minCoeff() > 0.0, "robot " << i + 1);
    const Eigen::MatrixXd M = A.transpose() * Ps + Ps * A - 2.0 * Ps * B * B.transpose() * Ps;
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose())).eigenvalues().maxCoeff();
    BOOST_TEST(lmax + 3.0 < 0.0, "robot " << i + 1 << ": lambda_max(M(P)) + 3 = " << lmax + 3.0);
    BOOST_TEST((K + B.transpose() * P).norm() <= 1e-12 * std::max(1.0, K.norm()), "robot " << i + 1);
    BOOST_TEST((G - P * B * B.transpose() * P).norm() <= 1e-12 * std::max(1.0, G.norm()), "robot " << i + 1);
  }
  BOOST_TEST(j["network"][0]["reading"] == "eigenvalues");
  BOOST_TEST(std::abs(j["network"][0]["r_min"].get<double>() - 1.0) < 1e-12);
  BOOST_TEST(r.out.find("robot 3: optimal") != std::string::npos, r.out);
  // the gains file loads in simulate
  const fs::path sim = Scratch("synth_sim");
  r = Concord("simulate " + kPaper + " --gains " + (out / "gains.yaml").string() + " --out " + sim.string() +
              " --set horizon=35 --no-plots");
  BOOST_TEST(r.code == 0, r.err);
  const auto m = nlohmann::json::parse(Slurp(sim / "metrics.json"));
  BOOST_TEST(m["status"] == "ok");
}

BOOST_AUTO_TEST_CASE(synth_infeasible_is_a_result_with_its_supremum) {
  const fs::path out = Scratch("synth_inf");
  const Run r = Concord("synth " + kPaper + " --out " + out.string() + " --form form8 --qmin 2.5 --robots 1,4");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(Slurp(out / "synth.json"));
  BOOST_REQUIRE(j["robots"].size() == 2u);
  BOOST_TEST(j["robots"][0]["status"] == "infeasible");
  BOOST_TEST(std::abs(j["robots"][0]["supremum_qmin"].get<double>() - 2.0 / (1 + 0.04)) < 1e-6);
  BOOST_TEST(std::abs(j["robots"][1]["supremum_qmin"].get<double>() - 2.0 / (1 + 0.25)) < 1e-6);
  // Q = q I decouples the axes exactly: synth.json says the 2x2 block was solved.
  BOOST_TEST(j["robots"][0]["axis_copies"] == 2);
  BOOST_TEST(j["robots"][0]["solved_as"] == "2 copies of a 2x2 block");
}

BOOST_AUTO_TEST_CASE(synth_bad_input_exits_2) {
  // docs/errors.md: synth-bad-input
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--qmin 0", "--qmin"},
      {"--qmin -1", "--qmin"},
      {"--epsilon 0", "--epsilon"},
      {"--backend care --form form8", "care"},
      {"--backend gurobi", "--backend gurobi"},
      {"--objective max-speed", "--objective"},
      {"--robots 9", "--robots 9"},
      {"--backend nlopt --algorithm mma", "mma"},
      // What the NLopt algorithms do not meet the agreement bar on is refused, not attempted.
      {"--backend nlopt --algorithm cobyla --form proof --objective min-cond", "cobyla"},
      {"--backend nlopt --objective max-rate --form form8", "nlopt"},
      {"--set 'robots.2.A=[[0,0,1,0],[0,0,0,1],[0,0,1,0],[0,0,0,1]]' --set 'robots.2.B=[[0,0],[0,0],[0,0],[0,1]]' --set robots.2.mass=null",
       "robots.2"},
  };
  for (const auto& [args, expect] : cases) {
    const fs::path out = Scratch("synth_bad");
    const Run r = Concord("synth " + kPaper + " --out " + out.string() + " " + args);
    BOOST_TEST(r.code == 2, args << " -> " << r.code << ": " << r.err);
    BOOST_TEST(r.err.find(expect) != std::string::npos, args << ": " << r.err);
    ExpectNothingWritten(out);
  }
}

BOOST_AUTO_TEST_CASE(verify_writes_the_report_and_strict_fails_on_a_failed_condition) {
  const fs::path out = Scratch("verify");
  Run r = Concord("verify " + kPaper + " --out " + out.string() + " --set horizon=40");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto j = nlohmann::json::parse(Slurp(out / "report.json"));
  BOOST_TEST(j["schema"] == "concord.verify/1");
  BOOST_TEST(j["conditions"].size() > 50u);
  BOOST_TEST(fs::exists(out / "report.html"));
  ExpectSelfContained(Slurp(out / "report.html"), out);
  BOOST_TEST(r.out.find("report.html") != std::string::npos);
  const std::string series = Slurp(out / "series.csv");
  BOOST_TEST(series.rfind("t,V,Vdot,xi_norm2,qmin_xi2_term,phi_term,R,F,Pi0,margin,step14_norm\n", 0) == 0);
  BOOST_TEST(std::count(series.begin(), series.end(), '\n') == 1 + 4001);
  // Every check the README names, by id, is in report.json; the dynamic ones agree with the series
  // they summarise, recomputed here from series.csv.
  std::map<std::string, std::vector<nlohmann::json>> by_id;
  for (const auto& c : j["conditions"]) by_id[c["id"].get<std::string>()].push_back(c);
  for (const char* id : {"P_symmetric", "P_positive_definite", "lmi_form8", "lmi_proof_form", "qmin_gt_2", "K_consistent",
                         "Gamma_consistent", "controllable", "convergence_rate", "spanning_tree", "lemma1_LG_symmetric_pd",
                         "r_LG_ge_I", "Vdot_nonpositive", "dynamic_margin", "step14_norm", "c_gt_gamma1", "gains_bounded",
                         "ultimate_bound_xi"})
    BOOST_TEST(by_id.count(id) == 1u, "no check " << id << " in report.json");
  double vdot_max = -INFINITY, margin_min = INFINITY, s14_min = INFINITY, s14_max = -INFINITY;
  std::size_t rows = 0;
  for (const auto& row : concord_test::ReadCsv(out / "series.csv")) {
    vdot_max = std::max(vdot_max, std::stod(row.at("Vdot")));
    margin_min = std::min(margin_min, std::stod(row.at("margin")));
    s14_min = std::min(s14_min, std::stod(row.at("step14_norm")));
    s14_max = std::max(s14_max, std::stod(row.at("step14_norm")));
    ++rows;
  }
  BOOST_REQUIRE(rows == 4001u);
  auto one = [&](const char* id) { return by_id.at(id).at(0); };
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  BOOST_TEST(one("Vdot_nonpositive")["holds"] == (vdot_max <= 0));
  BOOST_TEST(same(one("Vdot_nonpositive")["margin"].get<double>(), -vdot_max));
  BOOST_TEST(one("dynamic_margin")["holds"] == (margin_min > 0));
  BOOST_TEST(same(one("dynamic_margin")["margin"].get<double>(), margin_min));
  BOOST_TEST(one("step14_norm")["holds"] == (s14_min > 0 && s14_max < 1));
  BOOST_TEST(same(one("step14_norm")["margin"].get<double>(), std::min(s14_min, 1.0 - s14_max)));
  // the printed gains fail several conditions: --strict says so with exit 1, and still writes
  const fs::path strict = Scratch("verify_strict");
  r = Concord("verify " + kPaper + " --out " + strict.string() + " --set horizon=40 --strict");
  BOOST_TEST(r.code == 1, r.err);
  BOOST_TEST(fs::exists(strict / "report.json"));
}

BOOST_AUTO_TEST_CASE(verify_bad_gains_exit_2_naming_robot_and_matrix) {
  // docs/errors.md: gains-wrong-size
  const fs::path dir = Scratch("verify_gains");
  fs::create_directories(dir);
  std::ofstream(dir / "small.yaml") << "robots:\n  1: {P: [[1,0,0],[0,1,0],[0,0,1]]}\n";
  std::ofstream(dir / "nan.yaml") << "robots:\n  1: {P: [[1,0,0,0],[0,.nan,0,0],[0,0,1,0],[0,0,0,1]]}\n";
  std::ofstream(dir / "other.yaml")
      << "robots:\n  7: {P: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"small.yaml", "robots.1.P"}, {"nan.yaml", "robots.1.P[2][2]"}, {"other.yaml", "robots.1"}};
  for (const auto& [file, expect] : cases) {
    const fs::path out = Scratch("verify_bad");
    const Run r = Concord("verify " + kPaper + " --gains " + (dir / file).string() + " --out " + out.string());
    BOOST_TEST(r.code == 2, file << ": " << r.err);
    BOOST_TEST(r.err.find(expect) != std::string::npos, file << ": " << r.err);
    ExpectNothingWritten(out);
  }
}

BOOST_AUTO_TEST_CASE(simulate_reports_isolation_beside_the_numbers) {
  const fs::path out = Scratch("isolation");
  const Run r = Concord("simulate " + kPaper + " --out " + out.string() +
                        " --no-plots --set horizon=40 --set isolation.enabled=true --set faults.robot_scale.2=10");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("isolation: robot 2 withdrew at t = 31.1") != std::string::npos, r.out);
  BOOST_TEST(r.out.find("the leader no longer reaches robots 3, 4, 5") != std::string::npos, r.out);
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["isolation"]["isolations"][0]["robot"] == 2);
  BOOST_TEST(m["robots"][1]["isolated"] == true);
}

BOOST_AUTO_TEST_CASE(an_output_path_with_a_quote_works) {
  const fs::path out = Scratch("it's here");
  const Run r = Concord("simulate " + kPaper + " --out \"" + out.string() + "\" --set horizon=2");
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(fs::exists(out / "plots" / "vx.svg"));
}

#define BOOST_TEST_MODULE reproduce
#include <boost/test/unit_test.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "../common/concord_cli.h"
#include "../common/linear_robot1.h"
#include "../common/self_contained.h"

using namespace concord_test;

namespace {

const fs::path kAnswers = fs::path(CONCORD_SOURCE_DIR) / "tests/answers";

Run Reproduce(const std::string& args) { return Concord("reproduce", "reproduce " + args); }

// The regression answers of a shortened study: one line per (table, case, robot) with ISE and
// IAE, and one per claim with its decision. CONCORD_UPDATE_ANSWERS=1 rewrites them (review the
// diff before committing: a change of the model's numbers must be explained in the commit).
struct Answers {
  std::string values = "table,case,robot,ise,iae\n";
  std::string claims = "id,supported\n";
};

Answers Collect(const fs::path& out, const std::vector<std::string>& tables) {
  Answers a;
  for (const auto& t : tables)
    for (const auto& row : ReadCsv(out / (t + ".csv"))) {
      const std::string c = row.count("law") ? row.at("law") + "/" + row.at("severity") : row.at("case");
      a.values += t + "," + c + "," + row.at("robot") + "," + row.at("ise_concord") + "," + row.at("iae_concord") + "\n";
    }
  const auto claims = nlohmann::json::parse(Slurp(out / "claims.json"));
  for (const auto& c : claims["claims"])
    a.claims += c["id"].get<std::string>() + "," +
                (c["supported"].is_null() ? "undecided" : c["supported"].get<bool>() ? "yes" : "no") + "\n";
  return a;
}

// Numbers agree to 1e-6 relative (the runs use rtol 1e-8; bit-equality is not promised across
// compilers); every other field exactly.
void CompareValues(const std::string& got, const fs::path& answer_file) {
  const auto want = ReadCsv(answer_file);
  const fs::path tmp = fs::temp_directory_path() / "concord_test_reproduce" / "got.csv";
  std::ofstream(tmp) << got;
  const auto have = ReadCsv(tmp);
  BOOST_TEST_REQUIRE(have.size() == want.size(), "rows: " << have.size() << " vs answer " << want.size());
  for (std::size_t k = 0; k < want.size(); ++k)
    for (const auto& [field, w] : want[k]) {
      const std::string& h = have[k].at(field);
      if (field == "ise" || field == "iae") {
        if (w.empty() || h.empty()) {
          BOOST_TEST(w == h, "row " << k << " " << field);
          continue;
        }
        const double a = std::stod(h), b = std::stod(w);
        BOOST_TEST(std::abs(a - b) <= 1e-6 * std::abs(b) + 1e-12,
                   "row " << k << " (" << want[k].at("table") << " " << want[k].at("case") << " robot "
                          << want[k].at("robot") << ") " << field << ": " << h << " vs answer " << w);
      } else {
        BOOST_TEST(h == w, "row " << k << " " << field);
      }
    }
}

void CheckAgainstAnswers(const Answers& a, const std::string& stem) {
  if (std::getenv("CONCORD_UPDATE_ANSWERS")) {
    std::ofstream(kAnswers / (stem + ".csv")) << a.values;
    std::ofstream(kAnswers / (stem + "_claims.csv")) << a.claims;
    // rewritten, not compared: the test fails so that an update run can never be green
    BOOST_ERROR("answer files rewritten (nothing compared): " << stem << "; review the diff, then rerun without "
                "CONCORD_UPDATE_ANSWERS");
    return;
  }
  CompareValues(a.values, kAnswers / (stem + ".csv"));
  BOOST_TEST(a.claims == Slurp(kAnswers / (stem + "_claims.csv")));
}

}  // namespace

BOOST_AUTO_TEST_CASE(table2_on_a_shortened_horizon_matches_its_answer_file) {
  const fs::path out = Scratch("reproduce", "table2");
  const Run r = Reproduce("table2 --no-plots --set horizon=60 --out " + out.string());
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("note: the paper's values are over 0..100 s") != std::string::npos);
  for (const char* f : {"table2.csv", "table2.json", "table2.txt", "claims.json", "claims.csv", "assumptions.json",
                        "reproduce.json", "index.html", "runs/proposed-low/metrics.json", "runs/lv-high/trajectory.csv"})
    BOOST_TEST(fs::exists(out / f), f);
  CheckAgainstAnswers(Collect(out, {"table2"}), "reproduce_table2_h60");

  // The paper's column is the paper's table, and the difference is computed from it.
  const auto t = nlohmann::json::parse(Slurp(out / "table2.json"));
  bool seen = false;
  for (const auto& row : t["rows"])
    if (row["law"] == "proposed" && row["severity"] == "low" && row["robot"] == 2) {
      seen = true;
      BOOST_TEST(row["ise"]["paper"].get<double>() == 3.932);
      const double c = row["ise"]["concord"].get<double>();
      BOOST_TEST(row["ise"]["relative_difference"].get<double>() == (c - 3.932) / 3.932, boost::test_tools::tolerance(1e-12));
    } else if (row["law"] == "lv" && row["severity"] == "high") {
      BOOST_TEST(row["ise"]["paper"].is_null());  // Lv's law has no high-severity column
    }
  BOOST_TEST(seen);

  // Every claim names its source and criterion; claims needing isolation runs stay undecided.
  const auto claims = nlohmann::json::parse(Slurp(out / "claims.json"))["claims"];
  BOOST_TEST(claims.size() >= 10u);
  for (const auto& c : claims) {
    BOOST_TEST(!c["source"].get<std::string>().empty());
    BOOST_TEST(!c["criterion"].get<std::string>().empty());
    BOOST_TEST(!c["evidence"].get<std::string>().empty());
  }
  // Assumptions carry the value the runs used.
  const auto as = nlohmann::json::parse(Slurp(out / "assumptions.json"))["assumptions"];
  bool phi = false;
  for (const auto& a : as)
    if (a["key"] == "law.phi") phi = a["value"] == 1;
  BOOST_TEST(phi);
  // Claims that need the isolation runs are not decided by table2 alone.
  int undecided = 0;
  for (const auto& c : claims) undecided += c["supported"].is_null();
  BOOST_TEST(undecided >= 3);
  BOOST_TEST(Slurp(out / "index.html").find("<table class=\"paper-table\" id=\"table2\">") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(all_on_a_shortened_horizon_matches_its_answer_file) {
  const fs::path out = Scratch("reproduce", "all");
  const Run r = Reproduce("all --set horizon=60 --out " + out.string());
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("index: " + out.string() + "/index.html") != std::string::npos, r.out);
  CheckAgainstAnswers(Collect(out, {"table2", "table3"}), "reproduce_all_h60");

  // Table 3: the isolated robot is n/a as in the paper, with its withdrawal time in the status.
  bool na = false;
  for (const auto& row : ReadCsv(out / "table3.csv"))
    if (row.at("case") == "isolation_fig3" && row.at("robot") == "2")
      na = row.at("ise_concord").empty() && row.at("status").find("withdrew at t = ") != std::string::npos;
  BOOST_TEST(na);

  // Figures: every analogue the runs allow, each with data and script (topology drawings aside).
  const auto doc = nlohmann::json::parse(Slurp(out / "reproduce.json"));
  std::set<std::string> papers;
  for (const auto& f : doc["figures"]) {
    const std::string name = f["name"];
    // "Fig. 9(a)" -> "Fig. 9"
    const std::string paper = f["paper"];
    std::size_t e = 5;
    while (e < paper.size() && std::isdigit(static_cast<unsigned char>(paper[e]))) ++e;
    papers.insert(paper.substr(0, e));
    BOOST_TEST(fs::file_size(out / "figures" / (name + ".svg")) > 1000u, name);
    if (name.find("topology") == std::string::npos && name.find("graph") == std::string::npos) {
      BOOST_TEST(fs::exists(out / "figures" / (name + ".dat")), name);
      BOOST_TEST(fs::exists(out / "figures" / (name + ".gp")), name);
    }
  }
  for (int k = 3; k <= 15; ++k) BOOST_TEST(papers.count(fmt::format("Fig. {}", k)) == 1u, "Fig. " << k);

  // Every claim decided; the verification report is linked and written.
  // Every claim's runs are present: an undecided claim is one the numbers cannot decide, never a
  // missing run.
  for (const auto& c : doc["claims"])
    BOOST_TEST(c["evidence"].get<std::string>().find("not part of this reproduction") == std::string::npos, c["id"]);
  BOOST_TEST(fs::exists(out / "verify/report.html"));
  BOOST_TEST(doc["verification"]["checks"].get<int>() > 0);
  const std::string html = Slurp(out / "index.html");
  BOOST_TEST(html.find("href=\"verify/report.html\"") != std::string::npos);
  // self-contained (README): nothing fetched, every link to a file inside DIR (tests/common/self_contained.h)
  ExpectSelfContained(html, out);
  ExpectSelfContained(Slurp(out / "verify/report.html"), out / "verify");
  BOOST_TEST(html.find("<figure class=\"plot\" id=\"fig13b_vx\"><svg") != std::string::npos);

  // The assumptions list the isolation threshold the runs used.
  bool threshold = false;
  for (const auto& a : doc["assumptions"])
    if (a["key"] == "isolation.threshold") threshold = a.contains("value_per_run") || a.contains("value");
  BOOST_TEST(threshold);
}

// One answer row anchored outside concord: table2's "none/low" robot 1 over 0..60 s, a linear
// closed loop (tests/common/linear_robot1.h): ISE by Van Loan, IAE by the trapezoid rule on the
// exact states every 1e-4 s (its error is far below the answer's 1e-6). The fault of robot 1 at
// low severity: (0, 0, 2, -2) on [30, 50), no noise.
BOOST_AUTO_TEST_CASE(an_answer_row_is_anchored_by_a_closed_form) {
  const Robot1Integrals x = LinearRobot1(
      {{0, 30, Eigen::Vector4d::Zero()}, {30, 50, Eigen::Vector4d(0, 0, 2, -2)}, {50, 60, Eigen::Vector4d::Zero()}});
  bool seen = false;
  for (const char* file : {"reproduce_table2_h60.csv", "reproduce_all_h60.csv"})
    for (const auto& row : ReadCsv(kAnswers / file))
      if (row.at("table") == "table2" && row.at("case") == "none/low" && row.at("robot") == "1") {
        seen = true;
        BOOST_TEST(std::abs(std::stod(row.at("ise")) - x.ise_v) <= 1e-6 * x.ise_v,
                   file << ": ISE " << row.at("ise") << " vs " << x.ise_v);
        BOOST_TEST(std::abs(std::stod(row.at("iae")) - x.iae_v) <= 1e-6 * x.iae_v,
                   file << ": IAE " << row.at("iae") << " vs " << x.iae_v);
      }
  BOOST_TEST(seen);
}

// `reproduce table3` alone runs only Table 3's cases (README): its rows are those of the `all` answer
// file, and neither table2's files nor the verification (all only) are written.
BOOST_AUTO_TEST_CASE(table3_alone_matches_the_table3_rows_of_all) {
  const fs::path out = Scratch("reproduce", "table3");
  const Run r = Reproduce("table3 --no-plots --set horizon=60 --out " + out.string());
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  std::string want = "table,case,robot,ise,iae\n";
  for (const auto& row : ReadCsv(kAnswers / "reproduce_all_h60.csv"))
    if (row.at("table") == "table3")
      want += "table3," + row.at("case") + "," + row.at("robot") + "," + row.at("ise") + "," + row.at("iae") + "\n";
  const fs::path answer = fs::temp_directory_path() / "concord_test_reproduce" / "table3_of_all.csv";
  fs::create_directories(answer.parent_path());
  std::ofstream(answer) << want;
  CompareValues(Collect(out, {"table3"}).values, answer);
  for (const char* f : {"table3.csv", "table3.json", "table3.txt", "claims.json", "reproduce.json", "index.html"})
    BOOST_TEST(fs::exists(out / f), f);
  for (const char* f : {"table2.csv", "verify"}) BOOST_TEST(!fs::exists(out / f), f);
  // only Table 3's runs: its "before isolation" row is the proposed law at low severity
  std::set<std::string> runs;
  for (const auto& e : fs::directory_iterator(out / "runs")) runs.insert(e.path().filename().string());
  BOOST_TEST((runs == std::set<std::string>{"proposed-low", "isolation-fig3", "isolation-fig14",
                                            "isolation-fig3-stopped-broadcast"}));
  ExpectSelfContained(Slurp(out / "index.html"), out);
}

// `reproduce figures` alone: every figure with its data and script, no verification.
BOOST_AUTO_TEST_CASE(figures_alone_writes_every_figure) {
  const fs::path out = Scratch("reproduce", "figures");
  const Run r = Reproduce("figures --set horizon=60 --out " + out.string());
  BOOST_TEST_REQUIRE(r.code == 0, r.err);
  const auto doc = nlohmann::json::parse(Slurp(out / "reproduce.json"));
  BOOST_TEST_REQUIRE(doc["figures"].size() >= 13u);
  for (const auto& f : doc["figures"]) {
    const std::string name = f["name"];
    BOOST_TEST(fs::file_size(out / "figures" / (name + ".svg")) > 1000u, name);
    if (name.find("topology") == std::string::npos && name.find("graph") == std::string::npos)
      BOOST_TEST((fs::exists(out / "figures" / (name + ".dat")) && fs::exists(out / "figures" / (name + ".gp"))), name);
  }
  BOOST_TEST(!fs::exists(out / "verify"));
  ExpectSelfContained(Slurp(out / "index.html"), out);
}

// Under ctest the answers are compared, never rewritten: CONCORD_UPDATE_ANSWERS set there would
// make every comparison pass without comparing (CheckAgainstAnswers fails the test after rewriting).
BOOST_AUTO_TEST_CASE(update_mode_never_passes) {
  BOOST_TEST(std::getenv("CONCORD_UPDATE_ANSWERS") == nullptr,
             "CONCORD_UPDATE_ANSWERS is set: the answer files were rewritten, so this run compared nothing "
             "(review the diff, then run the suite without it)");
}

BOOST_AUTO_TEST_CASE(bad_input_exits_2_and_writes_nothing) {
  const fs::path out = Scratch("reproduce", "bad");
  BOOST_TEST(Reproduce("table9 --out " + out.string()).code == 2);
  const Run r = Reproduce("table2 --no-plots --set law.r=-1 --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("law.r") != std::string::npos, r.err);
  const Run m = Reproduce("table2 --no-plots --scenario /nonexistent/scenario.yaml --out " + out.string());
  BOOST_TEST(m.code == 2);
  BOOST_TEST(m.err.find("/nonexistent/scenario.yaml") != std::string::npos, m.err);
  BOOST_TEST(!fs::exists(out));
}

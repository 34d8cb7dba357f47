#define BOOST_TEST_MODULE reproduce
#include <boost/test/unit_test.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "../common/concord_cli.h"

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
    BOOST_TEST_MESSAGE("answer files rewritten: " << stem);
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

// Nothing in a page is fetched from elsewhere: no external src, href, url() or import (SVG's
// xmlns attribute names a namespace, it fetches nothing).
void ExpectSelfContained(const std::string& html) {
  for (const char* bad : {"src=\"http", "href=\"http", "url(http", "@import", "<script src", "<link "})
    BOOST_TEST(html.find(bad) == std::string::npos, "found " << bad);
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
  ExpectSelfContained(html);
  BOOST_TEST(html.find("<figure class=\"plot\" id=\"fig13b_vx\"><svg") != std::string::npos);

  // The assumptions list the isolation threshold the runs used.
  bool threshold = false;
  for (const auto& a : doc["assumptions"])
    if (a["key"] == "isolation.threshold") threshold = a.contains("value_per_run") || a.contains("value");
  BOOST_TEST(threshold);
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

// Sweeps of many robots: the per-robot metrics in robots/point_<index>.csv beside results.csv
// (per_robot: files, the layout per_robot: auto takes above 100 followers), tried at N = 5 so that
// the suite stays fast; and a sweep over a gains family's perturbation.
#define BOOST_TEST_MODULE sweep_scale
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../common/child_process.h"
#include "../common/concord_cli.h"
#include "../common/mpirun.h"

namespace fs = std::filesystem;

namespace {

using concord_test::kConcord;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::Slurp;

const fs::path& Scratch() {
  static const fs::path d = concord_test::FreshSuiteDir("sweep_scale");
  return d;
}

Run Shell(const std::string& cmd) { return concord_test::Shell("sweep_scale", cmd); }

Run Concord(const std::string& args) { return Shell(kConcord + " " + args); }

fs::path Spec(const std::string& name, const std::string& text, const std::string& base = kPaper) {
  const fs::path p = Scratch() / (name + ".yaml");
  std::ofstream(p) << "base: " << base << "\n" << text;
  return p;
}

std::vector<std::string> Split(const std::string& line, char sep = ',') {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, sep);) cells.push_back(c);
  if (!line.empty() && line.back() == sep) cells.push_back("");
  return cells;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

// results.csv as rows of column -> cell.
std::vector<std::map<std::string, std::string>> Rows(const fs::path& csv) {
  const auto lines = Lines(Slurp(csv));
  const auto header = Split(lines.at(0));
  std::vector<std::map<std::string, std::string>> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto cells = Split(lines[k]);
    BOOST_REQUIRE_EQUAL(cells.size(), header.size());
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

const std::string kTwoPoints = R"(laws: [proposed]
set: {horizon: 6, faults.noise_sigma: 0}
axes:
  - {key: law.r, values: [1, 5]}
)";

const std::string kPerRobot[] = {"ise", "iae", "ise_position", "iae_position", "energy", "peak_u",
                                 "convergence_first", "convergence_last"};

}  // namespace

BOOST_AUTO_TEST_CASE(robot_files_hold_what_the_columns_held) {
  const fs::path wide = Scratch() / "wide", files = Scratch() / "files";
  const Run a = Concord("sweep " + Spec("wide", kTwoPoints).string() + " --out " + wide.string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(a.code == 0, a.err);
  const Run b = Concord("sweep " + Spec("files", kTwoPoints + "per_robot: files\n").string() + " --out " +
                        files.string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(b.code == 0, b.err);
  const auto w = Rows(wide / "results.csv"), f = Rows(files / "results.csv");
  BOOST_REQUIRE_EQUAL(w.size(), 2u);
  BOOST_REQUIRE_EQUAL(f.size(), 2u);
  BOOST_TEST(f[0].count("ise_1") == 0u);
  BOOST_TEST(w[0].count("ise_max") == 0u);  // the aggregates only with robot files: columns unchanged
  for (std::size_t p = 0; p < 2; ++p) {
    // Every column both layouts have agrees.
    for (const auto& [col, cell] : f[p])
      if (w[p].count(col)) BOOST_TEST(w[p].at(col) == cell, col);
    BOOST_TEST(f[p].at("robots_csv") == "robots/point_" + std::to_string(p) + ".csv");
    const auto lines = Lines(Slurp(files / f[p].at("robots_csv")));
    BOOST_REQUIRE_EQUAL(lines.size(), 6u);  // header and 5 robots
    const auto header = Split(lines[0]);
    BOOST_TEST(header.at(0) == "id");
    double ise_max = -1;
    std::string worst;
    for (int i = 1; i <= 5; ++i) {
      const auto cells = Split(lines[i]);
      BOOST_REQUIRE_EQUAL(cells.size(), header.size());
      BOOST_TEST(cells[0] == std::to_string(i));
      for (std::size_t c = 1; c < header.size(); ++c)
        BOOST_TEST(cells[c] == w[p].at(header[c] + "_" + std::to_string(i)), header[c] << " of robot " << i);
      if (std::stod(cells[1]) > ise_max) ise_max = std::stod(cells[1]), worst = cells[0];
    }
    BOOST_TEST(std::stod(f[p].at("ise_max")) == ise_max);
    BOOST_TEST(f[p].at("ise_max_robot") == worst);
  }
  // results.jsonl: the aggregates and the file's name in place of metrics.robots.
  const auto rec = nlohmann::json::parse(Lines(Slurp(files / "results.jsonl")).at(0));
  BOOST_TEST(!rec["metrics"].contains("robots"));
  BOOST_TEST(rec["metrics"]["robots_csv"] == "robots/point_0.csv");
  BOOST_TEST(rec["metrics"]["ise_max"].is_number());
  const auto doc = nlohmann::json::parse(Slurp(files / "sweep.json"));
  BOOST_TEST(doc["per_robot"] == "files");
  BOOST_TEST(doc["files"].contains("robots/"));
  BOOST_TEST(doc["column_definitions"].contains("ise_max"));
  BOOST_TEST(!nlohmann::json::parse(Slurp(wide / "sweep.json")).contains("per_robot"));
}

BOOST_AUTO_TEST_CASE(robot_files_survive_a_kill_and_resume) {
  const std::string text = R"(laws: [proposed]
set: {horizon: 10, faults.noise_sigma: 0}
per_robot: files
axes:
  - {key: law.r, range: {from: 1, to: 10, n: 4}}
  - {key: law.phi, values: [0.5, 1, 2, 4]}
)";
  const fs::path spec = Spec("longer", text);
  const fs::path whole = Scratch() / "longer-whole", cut = Scratch() / "longer-cut";
  const Run full = Concord("sweep " + spec.string() + " --out " + whole.string() + " --jobs 2");
  BOOST_REQUIRE_MESSAGE(full.code == 0, full.err);
  const fs::path journal = Scratch() / ".longer-cut.sweep-partial" / "journal.jsonl";
  // Kill it once a few points are journalled (header plus at least 3 lines), before the end.
  BOOST_REQUIRE_MESSAGE(
      concord_test::KilledOnceJournalled({"sweep", spec.string(), "--out", cut.string(), "--jobs", "2"}, journal, 4),
      "the sweep ended before it could be killed");
  // Each journalled point has its table in the journal folder; the journal lines do not carry it.
  for (const auto& l : Lines(Slurp(journal))) BOOST_TEST(l.find("robots_csv\":\"id,") == std::string::npos);
  const Run resumed = Concord("sweep " + spec.string() + " --out " + cut.string() + " --resume --jobs 2");
  BOOST_REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
  BOOST_TEST(Slurp(cut / "results.csv") == Slurp(whole / "results.csv"));
  BOOST_TEST(Slurp(cut / "results.jsonl") == Slurp(whole / "results.jsonl"));
  for (int p = 0; p < 16; ++p) {
    const std::string name = "robots/point_" + std::to_string(p) + ".csv";
    BOOST_TEST(fs::exists(cut / name), name);
    BOOST_TEST(Slurp(cut / name) == Slurp(whole / name), name);
  }
  BOOST_TEST(!fs::exists(journal.parent_path()));
}

// Without mpirun the case is skipped (Boost.Test reports it so), never passed.
BOOST_AUTO_TEST_CASE(mpirun_with_robot_files_gives_the_local_results,
                     *boost::unit_test::precondition([](boost::unit_test::test_unit_id) { return concord_test::HasMpirun(); })) {
  const fs::path spec = Spec("mpi", kTwoPoints + "per_robot: files\n");
  const fs::path local = Scratch() / "mpi-local", dist = Scratch() / "mpi-2ranks";
  const Run r1 = Concord("sweep " + spec.string() + " --out " + local.string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(r1.code == 0, r1.err);
  const Run r2 = Shell(concord_test::MpirunTwoRanks("sweep " + spec.string() + " --out " + dist.string() +
                                                    " --no-plots --jobs 1"));
  BOOST_REQUIRE_MESSAGE(r2.code == 0, r2.out + r2.err);
  BOOST_TEST(Slurp(local / "results.csv") == Slurp(dist / "results.csv"));
  for (const char* f : {"robots/point_0.csv", "robots/point_1.csv"}) BOOST_TEST(Slurp(local / f) == Slurp(dist / f), f);
}

BOOST_AUTO_TEST_CASE(a_bad_layout_is_refused) {
  const fs::path out = Scratch() / "bad-layout";
  const Run r = Concord("sweep " + Spec("bad", kTwoPoints + "per_robot: wide\n").string() + " --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("per_robot") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("files") != std::string::npos, r.err);
  BOOST_TEST(!fs::exists(out));
}

// A sweep over the perturbation of a gains family: the static checks report K_i != -B_i^T P_i.
BOOST_AUTO_TEST_CASE(perturbed_family_gains_fail_the_consistency_check) {
  const std::string family = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/three_robots_gains.yaml";
  const fs::path base = Scratch() / "family_base.yaml";
  std::ofstream(base) << "horizon: 4\nleader: {mass: 0.1, u: [1, 0]}\n"
                         "agents: {generator: double_integrator, n: 6, seed: 1, mass: {distribution: uniform, min: 0.8, max: 3}}\n"
                         "topology: {generator: knearest, k: 2}\n"
                         "gains: {family: {file: " << family << ", draw: by-mass, masses: [1, 3, 0.8], perturb: {relative: 0}}}\n"
                         "law: {name: proposed}\nfaults: {enabled: false}\noutput: {dt: 0.1}\n";
  const fs::path out = Scratch() / "family-sweep";
  const Run r = Concord("sweep " + Spec("family", "axes:\n  - {key: gains.family.perturb.relative, values: [0, 0.2]}\n",
                                        base.string()).string() +
                        " --out " + out.string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto rows = Rows(out / "results.csv");
  BOOST_REQUIRE_EQUAL(rows.size(), 2u);
  BOOST_TEST(rows[0].at("status") == "ok");
  BOOST_TEST(rows[1].at("status") == "ok");
  BOOST_TEST(std::stoi(rows[1].at("static_failing")) >= std::stoi(rows[0].at("static_failing")) + 6,
             "one K_consistent failure per robot expected: " << rows[0].at("static_failing") << " -> "
                                                             << rows[1].at("static_failing"));
  BOOST_TEST(Slurp(out / "results.jsonl").find("K_consistent") != std::string::npos);
}

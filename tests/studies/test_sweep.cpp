#define BOOST_TEST_MODULE sweep
#include <boost/test/unit_test.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <thread>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "lib/model/graph.h"
#include "studies/sweep/spec.h"
#include "../common/child_process.h"
#include "../common/concord_cli.h"
#include "../common/self_contained.h"

namespace fs = std::filesystem;

namespace {

using concord_test::kConcord;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::ReadCsv;
using concord_test::Slurp;

const fs::path& Scratch() {
  static const fs::path d = concord_test::FreshSuiteDir("sweep");
  return d;
}

Run Shell(const std::string& cmd) { return concord_test::Shell("sweep", cmd); }

Run Concord(const std::string& args) { return Shell(kConcord + " " + args); }

// A spec file in the scratch folder; base is the paper scenario unless the text names another.
fs::path Spec(const std::string& name, const std::string& text) {
  const fs::path p = Scratch() / (name + ".yaml");
  std::ofstream(p) << "base: " << kPaper << "\n" << text;
  return p;
}

// A tiny sweep: 2 x 3 = 6 points of 6 s, noise off.
const std::string kSmall = R"(laws: [proposed]
set: {horizon: 6, faults.noise_sigma: 0}
axes:
  - {key: law.r, values: [1, 5]}
  - {key: lyapunov.gamma2, range: {from: 0.5, to: 2, n: 3, scale: log}}
heatmaps:
  - {x: law.r, y: lyapunov.gamma2, value: margin_min, boundary: margin_min, level: 0}
)";

// Long enough to be killed mid-run: 16 points of 10 s.
const std::string kLonger = R"(laws: [proposed]
set: {horizon: 10, faults.noise_sigma: 0}
axes:
  - {key: law.r, range: {from: 1, to: 10, n: 4}}
  - {key: law.phi, values: [0.5, 1, 2, 4]}
)";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

void ExpectNothingWritten(const fs::path& dir) {
  BOOST_TEST(!fs::exists(dir), dir << " was written");
  for (const auto& e : fs::directory_iterator(dir.parent_path())) {
    const std::string f = e.path().filename().string();
    BOOST_TEST(f.find("." + dir.filename().string() + ".") == std::string::npos, "left behind: " << e.path());
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(counter_based_samples_depend_on_seed_and_index_only) {
  const double a = concord::CounterUniform(7, 0, 3), b = concord::CounterUniform(7, 0, 3);
  BOOST_TEST(a == b);
  BOOST_TEST(a >= 0.0);
  BOOST_TEST(a < 1.0);
  BOOST_TEST(concord::CounterUniform(7, 0, 4) != a);
  BOOST_TEST(concord::CounterUniform(8, 0, 3) != a);
  // Latin hypercube: one sample per stratum on each axis.
  const fs::path spec = Spec("lhs", R"(seed: 3
samples: {method: lhs, n: 10}
axes:
  - {key: law.r, bounds: [0, 10]}
  - {key: law.phi, bounds: [0.1, 10], scale: log}
)");
  const auto s = concord::LoadSweepSpec(spec.string());
  const auto points = concord::ExpandPoints(s);
  BOOST_REQUIRE(points.size() == 10u);
  std::vector<int> strata(10, 0);
  for (const auto& p : points) strata[static_cast<int>(std::stod(p.values[0]))] += 1;
  for (int k = 0; k < 10; ++k) BOOST_TEST(strata[k] == 1, "stratum " << k);
  BOOST_TEST(concord::ExpandPoints(s)[4].values[1] == points[4].values[1]);
}

BOOST_AUTO_TEST_CASE(ring_and_random_topologies_have_a_spanning_tree) {
  BOOST_TEST(concord::RingTopology(5).HasSpanningTreeFromLeader());
  BOOST_TEST(concord::RingTopology(5).a(1, 5) == 1.0);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const concord::Graph g = concord::RandomTopology(7, seed);
    BOOST_TEST(g.HasSpanningTreeFromLeader(), "seed " << seed);
    BOOST_TEST((g.Adjacency() - concord::RandomTopology(7, seed).Adjacency()).norm() == 0.0);  // the seed decides
  }
  BOOST_TEST((concord::RandomTopology(7, 1).Adjacency() - concord::RandomTopology(7, 2).Adjacency()).norm() > 0.0);
}

BOOST_AUTO_TEST_CASE(jobs_1_and_jobs_2_give_identical_results) {
  const fs::path spec = Spec("small", kSmall);
  const fs::path a = Scratch() / "small-j1", b = Scratch() / "small-j2";
  const Run r1 = Concord("sweep " + spec.string() + " --out " + a.string() + " --jobs 1");
  BOOST_REQUIRE_MESSAGE(r1.code == 0, r1.err);
  const Run r2 = Concord("sweep " + spec.string() + " --out " + b.string() + " --jobs 2");
  BOOST_REQUIRE_MESSAGE(r2.code == 0, r2.err);
  const std::string csv = Slurp(a / "results.csv");
  BOOST_TEST(csv == Slurp(b / "results.csv"));
  BOOST_TEST(Slurp(a / "results.jsonl") == Slurp(b / "results.jsonl"));
  const auto lines = Lines(csv);
  BOOST_REQUIRE(lines.size() == 7u);  // header and 6 points
  BOOST_TEST(lines[0].rfind("index,law,law.r,lyapunov.gamma2,status,diverged_time,reason,", 0) == 0u);
  BOOST_TEST(lines[1].rfind("0,proposed,1,0.5,ok,,,", 0) == 0u, lines[1]);
  BOOST_TEST(lines[6].rfind("5,proposed,5,2,ok,,,", 0) == 0u, lines[6]);
  for (const char* col : {"margin_min", "vdot_nonpositive_fraction", "static_holds", "ise_1", "peak_u_5"})
    BOOST_TEST(lines[0].find(col) != std::string::npos, "missing column " << col);
  const auto doc = nlohmann::json::parse(Slurp(a / "sweep.json"));
  BOOST_TEST(doc["schema"] == "concord.sweep/1");
  BOOST_TEST(doc["points"] == 6);
  BOOST_TEST(doc["base_scenario"]["horizon"].get<double>() == 6.0);
  BOOST_TEST(doc["versions"]["concord"].is_string());
  BOOST_TEST(Lines(Slurp(a / "timings.csv")).size() == 7u);
  const auto first = nlohmann::json::parse(Lines(Slurp(a / "results.jsonl"))[0]);
  BOOST_TEST(first["status"] == "ok");
  BOOST_TEST(first["params"]["law.r"].get<double>() == 1.0);
  BOOST_TEST(first["metrics"]["robots"].size() == 5u);
  BOOST_TEST(first["lyapunov"]["vdot_nonpositive_fraction"].is_number());
  // The heat map with its data, script and boundary; the page fetches nothing.
  BOOST_TEST(fs::exists(a / "heatmaps" / "heatmap1_margin_min_law_r_lyapunov_gamma2.svg"));
  BOOST_TEST(fs::exists(a / "heatmaps" / "heatmap1_margin_min_law_r_lyapunov_gamma2.gp"));
  BOOST_TEST(fs::exists(a / "heatmaps" / "heatmap1_margin_min_law_r_lyapunov_gamma2.dat"));
  // One cell per point, centred on it (geometrically on the log axis), the cells tiling the plane.
  {
    std::vector<std::vector<double>> cells;
    for (const auto& line : Lines(Slurp(a / "heatmaps" / "heatmap1_margin_min_law_r_lyapunov_gamma2.cells.dat"))) {
      if (line.empty() || line[0] == '#') continue;
      std::stringstream ss(line);
      std::vector<double> v(7);
      for (auto& x : v) ss >> x;
      cells.push_back(v);
    }
    BOOST_TEST_REQUIRE(cells.size() == 6u);
    for (const auto& c : cells) {
      BOOST_TEST(c[2] < c[0]);
      BOOST_TEST(c[0] < c[3]);
      BOOST_TEST(std::sqrt(c[4] * c[5]) == c[1], boost::test_tools::tolerance(1e-12));  // log axis: centred
    }
    BOOST_TEST(cells[0][3] == cells[3][2], boost::test_tools::tolerance(1e-12));  // x neighbours share an edge
    BOOST_TEST(cells[0][5] == cells[1][4], boost::test_tools::tolerance(1e-12));  // y neighbours too
  }
  const std::string html = Slurp(a / "summary.html");
  BOOST_TEST(html.find("<svg") != std::string::npos);
  concord_test::ExpectSelfContained(html, a);  // README: inline SVG, no request to any other file or host
  // An existing DIR is refused without --force.
  const Run again = Concord("sweep " + spec.string() + " --out " + a.string());
  BOOST_TEST(again.code == 2);
}

BOOST_AUTO_TEST_CASE(resume_after_a_kill_gives_the_same_results) {
  // docs/errors.md: sweep-resume-other-spec
  const fs::path spec = Spec("longer", kLonger);
  const fs::path whole = Scratch() / "longer-whole", cut = Scratch() / "longer-cut";
  const Run full = Concord("sweep " + spec.string() + " --out " + whole.string() + " --jobs 2");
  BOOST_REQUIRE_MESSAGE(full.code == 0, full.err);

  const fs::path journal = Scratch() / ".longer-cut.sweep-partial" / "journal.jsonl";
  // Kill it once a few points are journalled (header plus at least 3 lines), before the end.
  BOOST_REQUIRE_MESSAGE(
      concord_test::KilledOnceJournalled({"sweep", spec.string(), "--out", cut.string(), "--jobs", "2"}, journal, 4),
      "the sweep ended before it could be killed");
  BOOST_TEST(!fs::exists(cut));
  const auto before = Lines(Slurp(journal)).size() - 1;
  BOOST_TEST_MESSAGE("killed with " << before << " of 16 points journalled");
  BOOST_TEST(before < 16u);
  // The journalled points and their wall times: a resume that re-ran them would time them anew.
  std::map<int, std::string> journalled;
  {
    const auto lines = Lines(Slurp(journal));
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const auto j = nlohmann::json::parse(lines[k], nullptr, false);
      if (!j.is_discarded()) journalled[j.at("index").get<int>()] = fmt::format("{:.6f}", j.at("wall_s").get<double>());
    }
  }
  BOOST_REQUIRE(!journalled.empty());
  // A torn last line, as a kill in the middle of a write would leave.
  std::ofstream(journal, std::ios::app) << R"({"index":15,"status":"ok","cells":["15","pro)";
  // Without --resume the interrupted sweep is not silently discarded.
  const Run refused = Concord("sweep " + spec.string() + " --out " + cut.string());
  BOOST_TEST(refused.code == 2);
  BOOST_TEST(refused.err.find("--resume") != std::string::npos, refused.err);
  // A journal of another sweep is refused (README: exit 2), and left as it was.
  std::string other_text = kLonger;
  other_text.replace(other_text.find("horizon: 10"), 11, "horizon: 11");
  const std::string journal_before = Slurp(journal);
  const Run other = Concord("sweep " + Spec("longer-other", other_text).string() + " --out " + cut.string() + " --resume");
  BOOST_TEST(other.code == 2, other.err);
  BOOST_TEST(other.err.find("is not of this spec") != std::string::npos, other.err);
  BOOST_TEST(Slurp(journal) == journal_before);
  const Run resumed = Concord("sweep " + spec.string() + " --out " + cut.string() + " --resume --jobs 2");
  BOOST_REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
  // only the missing points ran: the journalled ones keep their journalled wall times, and the
  // sweep says how many it ran
  int kept = 0;
  for (const auto& row : ReadCsv(cut / "timings.csv")) {
    const auto it = journalled.find(std::stoi(row.at("index")));
    if (it == journalled.end()) continue;
    BOOST_TEST(row.at("wall_s") == it->second, "point " << it->first << " ran again");
    ++kept;
  }
  BOOST_TEST(kept == static_cast<int>(journalled.size()));
  const std::string said = fmt::format("16 points ({} to run, {} done before)", 16 - journalled.size(), journalled.size());
  BOOST_TEST(resumed.err.find(said) != std::string::npos, resumed.err << " lacks " << said);
  BOOST_TEST(Slurp(cut / "results.csv") == Slurp(whole / "results.csv"));
  BOOST_TEST(Slurp(cut / "results.jsonl") == Slurp(whole / "results.jsonl"));
  BOOST_TEST(!fs::exists(journal.parent_path()), "the journal folder is removed once the outputs are in place");
}

// The MPI run is tests/studies/test_sweep_mpi.cpp (a skip there is reported as a skip).

BOOST_AUTO_TEST_CASE(a_diverging_point_is_recorded_and_the_sweep_goes_on) {
  // Euler at 0.4 s is unstable for the leader's mass 0.1 (|1 - 0.4 / 0.1| = 3): it blows up. A law.phi
  // that is not a number is that point's failure.
  const fs::path spec = Spec("diverge", R"(laws: [proposed]
set: {horizon: 10, faults.noise_sigma: 0, integrator.name: euler}
axes:
  - {key: integrator.step, values: [0.002, 0.4]}
  - {key: law.phi, values: [1, oops]}
)");
  const fs::path out = Scratch() / "diverge";
  const Run r = Concord("sweep " + spec.string() + " --out " + out.string());
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const auto lines = Lines(Slurp(out / "results.jsonl"));
  BOOST_REQUIRE(lines.size() == 4u);
  const auto p0 = nlohmann::json::parse(lines[0]), p1 = nlohmann::json::parse(lines[1]),
             p2 = nlohmann::json::parse(lines[2]), p3 = nlohmann::json::parse(lines[3]);
  BOOST_TEST(p0["status"] == "ok");
  BOOST_TEST(p1["status"] == "failed");
  BOOST_TEST(p1["reason"].get<std::string>().find("law.phi") != std::string::npos, p1["reason"]);
  BOOST_TEST(p2["status"] == "diverged");
  BOOST_TEST(p2["diverged_time"].get<double>() > 0.0);
  BOOST_TEST(p2["diverged_time"].get<double>() < 10.0);
  BOOST_TEST(!p2["reason"].get<std::string>().empty());
  BOOST_TEST(p3["status"] == "failed");
  const auto csv = Lines(Slurp(out / "results.csv"));
  BOOST_TEST(csv[3].find(",diverged,") != std::string::npos, csv[3]);
}

BOOST_AUTO_TEST_CASE(diverged_points_get_no_colour_in_a_heat_map) {
  // Their metrics cover only part of the run: a cross, not a (misleadingly good) cell.
  const fs::path spec = Spec("diverge_map", R"(laws: [proposed]
set: {horizon: 10, faults.noise_sigma: 0, integrator.name: euler}
axes:
  - {key: integrator.step, values: [0.002, 0.4]}
  - {key: law.r, values: [1, 5]}
heatmaps:
  - {x: integrator.step, y: law.r, value: ise_sum}
)");
  const fs::path out = Scratch() / "diverge_map";
  const Run r = Concord("sweep " + spec.string() + " --out " + out.string());
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  auto rows = [](const std::string& text) {
    std::size_t n = 0;
    for (const auto& l : Lines(text)) n += !l.empty() && l[0] != '#';
    return n;
  };
  const fs::path maps = out / "heatmaps";
  BOOST_TEST(rows(Slurp(maps / "heatmap1_ise_sum_integrator_step_law_r.cells.dat")) == 2u);
  BOOST_TEST(rows(Slurp(maps / "heatmap1_ise_sum_integrator_step_law_r.not_ok.dat")) == 2u);
  BOOST_TEST(Slurp(maps / "heatmap1_ise_sum_integrator_step_law_r.gp").find("diverged or failed") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(bad_specs_exit_2_and_write_nothing) {
  // docs/errors.md: sweep-bad-specs
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      {"unknown_key", "axis:\n  - {key: law.r, values: [1]}\n", "did you mean 'axes'"},
      {"unknown_axis_key", "axes:\n  - {key: law.rr, values: [1, 2]}\n", "axes[1].key"},
      {"bad_range", "axes:\n  - {key: law.r, range: {from: -1, to: 5, n: 3, scale: log}}\n", "log range"},
      {"no_points", "axes:\n  - {key: law.r, range: {from: 1, to: 5, n: 0}}\n", "axes[1].range.n"},
      {"two_kinds", "axes:\n  - {key: law.r, values: [1], bounds: [0, 1]}\n", "exactly one of"},
      {"bad_heatmap", "axes:\n  - {key: law.r, values: [1, 2]}\n  - {key: law.phi, values: [1, 2]}\n"
                      "heatmaps:\n  - {x: law.r, y: law.phi, value: margn_min}\n", "did you mean 'margin_min'"},
  };
  for (const auto& c : cases) {
    const fs::path spec = Spec(c.name, c.text);
    const fs::path out = Scratch() / ("bad-" + c.name);
    const Run r = Concord("sweep " + spec.string() + " --out " + out.string());
    BOOST_TEST(r.code == 2, c.name << ": exit " << r.code << " " << r.err);
    BOOST_TEST(r.err.find(c.expect) != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find(spec.string()) != std::string::npos, c.name << " does not name the spec: " << r.err);
    ExpectNothingWritten(out);
  }
  // A missing base scenario.
  const fs::path spec = Scratch() / "nobase.yaml";
  std::ofstream(spec) << "base: no_such_scenario.yaml\naxes:\n  - {key: law.r, values: [1]}\n";
  const fs::path out = Scratch() / "bad-nobase";
  const Run r = Concord("sweep " + spec.string() + " --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("no_such_scenario.yaml") != std::string::npos, r.err);
  BOOST_TEST(r.err.find("base") != std::string::npos, r.err);
  ExpectNothingWritten(out);
  // A missing spec, and --jobs 0.
  BOOST_TEST(Concord("sweep " + (Scratch() / "none.yaml").string() + " --out " + out.string()).code == 2);
  ExpectNothingWritten(out);
  BOOST_TEST(Concord("sweep " + Spec("ok", kSmall).string() + " --out " + out.string() + " --jobs 0").code == 2);
  ExpectNothingWritten(out);
}

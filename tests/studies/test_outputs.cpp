#define BOOST_TEST_MODULE outputs
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "lib/network/simulation.h"
#include "lib/network/state_layout.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "studies/common/simulate_outputs.h"
#include "studies/common/trajectory_hdf5.h"
#include "studies/common/trajectory_writer.h"
#include "../common/concord_cli.h"

namespace fs = std::filesystem;
using namespace concord;

namespace {

using concord_test::kPaper;
using concord_test::Slurp;

fs::path Scratch(const std::string& name) {
  const fs::path d = concord_test::Scratch("outputs", name);
  fs::create_directories(d);
  return d;
}

// The paper's scenario, shortened so that the fault windows (30-50, 40-80) are still inside.
Scenario Paper(std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), "horizon=60");
  return LoadScenario(kPaper, sets);
}

SimulationResult Streamed(const fs::path& dir, const Scenario& s) {
  StreamedOutputs files(dir, s, false);
  const SimulationResult r = Simulate(s, files.Options());
  files.Finish(r);
  return r;
}

std::vector<std::vector<double>> CsvRows(const fs::path& file, std::vector<std::string>* header = nullptr) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  if (header) {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header->push_back(c);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    const char* p = line.c_str();
    for (char* end = nullptr;; p = end + 1) {
      row.push_back(std::strtod(p, &end));
      if (*end != ',') break;
    }
    rows.push_back(row);
  }
  return rows;
}

void ExpectSameMetrics(const SimulationResult& a, const SimulationResult& b) {
  BOOST_REQUIRE_EQUAL(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const RobotMetrics &x = a.robots[i], &y = b.robots[i];
    BOOST_TEST(x.ise == y.ise);
    BOOST_TEST(x.peak_u == y.peak_u);
    BOOST_TEST(x.fault.steady_state == y.fault.steady_state);
    BOOST_TEST(x.fault.peak_error == y.fault.peak_error);
    BOOST_TEST(x.fault.peak_signal == y.fault.peak_signal);
    BOOST_REQUIRE_EQUAL(x.convergence.size(), y.convergence.size());
    for (std::size_t p = 0; p < x.convergence.size(); ++p)
      BOOST_TEST(x.convergence[p].time.value_or(-1.0) == y.convergence[p].time.value_or(-1.0));
  }
}

// A platoon of N followers of mass 1, a chain behind robot 1, robot 1's gains of
// three_robots_gains.yaml for every robot, written into dir.
fs::path LargeScenario(const fs::path& dir, int N, double horizon) {
  std::ifstream in(std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/three_robots_gains.yaml");
  std::string line, entry;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "  1:") {
      inside = true;
      continue;
    }
    if (inside && line.rfind("    ", 0) != 0 && line.rfind("  #", 0) != 0) break;
    if (inside && line.rfind("  #", 0) != 0) entry += line + "\n";
  }
  std::string gains = "schema: concord.gains/1\nconvention: paper\nrobots:\n";
  std::string yaml = fmt::format("horizon: {}\nleader: {{mass: 0.5, u: [1, 0]}}\nrobots:\n", horizon);
  std::string edges;
  for (int i = 1; i <= N; ++i) {
    gains += fmt::format("  {}:\n", i) + entry;
    yaml += fmt::format("  {}: {{mass: 1.0}}\n", i);
    if (i > 1) edges += fmt::format("{}[{}, {}]", edges.empty() ? "" : ", ", i, i - 1);
  }
  yaml += "topology:\n  pinning: {1: 1}\n  edges: [" + edges + "]\n";
  yaml += "gains: large_gains.yaml\nlaw: {name: proposed}\nfaults: {enabled: false}\noutput: {dt: 0.1}\n";
  std::ofstream(dir / "large_gains.yaml") << gains;
  std::ofstream(dir / "large.yaml") << yaml;
  return dir / "large.yaml";
}

}  // namespace

BOOST_AUTO_TEST_CASE(streamed_and_in_memory_writers_give_the_same_files) {
  const Scenario s = Paper();
  const fs::path a = Scratch("memory"), b = Scratch("streamed");
  const SimulationResult r = Simulate(s);
  BOOST_REQUIRE(r.ok());
  WriteSimulationOutputs(a, s, r, false);
  const SimulationResult q = Streamed(b, s);
  BOOST_TEST(q.trajectory.t.empty());  // nothing kept in memory
  const std::string csv = Slurp(a / "trajectory.csv");
  BOOST_TEST(csv.size() > 100000u);
  BOOST_TEST((csv == Slurp(b / "trajectory.csv")));
  BOOST_TEST((Slurp(a / "scenario.resolved.yaml") == Slurp(b / "scenario.resolved.yaml")));
  auto ma = nlohmann::json::parse(Slurp(a / "metrics.json")), mb = nlohmann::json::parse(Slurp(b / "metrics.json"));
  BOOST_TEST((ma["robots"] == mb["robots"]));
  BOOST_TEST((ma["isolation"] == mb["isolation"]));
  ExpectSameMetrics(r, q);
  // The rows are the in-memory samples, in shortest round-trip form.
  const auto rows = CsvRows(a / "trajectory.csv");
  BOOST_REQUIRE_EQUAL(rows.size(), r.trajectory.size());
  BOOST_TEST(rows.back()[0] == r.trajectory.t.back());
  BOOST_TEST(rows[17][1 + 4 + 2] == r.trajectory.Y(17, StateLayoutOf(r).Robot(1, 2)));
}

BOOST_AUTO_TEST_CASE(online_convergence_equals_the_sampled_reading) {
  // Isolation on (events during the run) and off: the metrics computed while the run goes equal
  // ConvergenceTimes on the kept trajectory.
  for (const auto& sets : {std::vector<std::string>{}, std::vector<std::string>{"isolation.enabled=true", "faults.robot_scale={2: 10}"}}) {
    const Scenario s = Paper(sets);
    const SimulationResult r = Simulate(s);
    BOOST_REQUIRE(r.ok());
    const Trajectory& tr = r.trajectory;
    const StateLayout layout = StateLayoutOf(r);
    for (const RobotMetrics& m : r.robots) {
      const double t_last = m.isolated_at.value_or(s.horizon);
      std::vector<double> t, e;
      for (std::size_t k = 0; k < tr.size(); ++k) {
        if (tr.t[k] > t_last) continue;
        t.push_back(tr.t[k]);
        e.push_back(tr.Y(k, layout.Robot(m.id, s.leader.vx_index)) - tr.Y(k, layout.Leader(s.leader.vx_index)));
      }
      std::vector<double> starts, ends;
      for (const auto& c : m.convergence) {
        starts.push_back(c.start);
        ends.push_back(c.end);
      }
      const auto expected = ConvergenceTimes(t, e, s.metrics.band, starts, ends);
      for (std::size_t p = 0; p < expected.size(); ++p)
        BOOST_TEST(m.convergence[p].time.value_or(-1.0) == expected[p].time.value_or(-1.0),
                   "robot " << m.id << " phase " << p);
    }
  }
}

BOOST_AUTO_TEST_CASE(robots_and_decimate_pick_rows_and_columns) {
  const Scenario s = Paper({"output.robots=[2, 4-5]", "output.decimate=10"});
  BOOST_TEST((s.output.robots == std::vector<int>{2, 4, 5}));
  const fs::path dir = Scratch("picked");
  const SimulationResult r = Streamed(dir, s);
  std::vector<std::string> header;
  const auto rows = CsvRows(dir / "trajectory.csv", &header);
  BOOST_TEST(header.size() == 1u + 4u + 3u * (4u + 2u + 2u));
  BOOST_TEST(header[5] == "r2_px");
  BOOST_TEST(header[13] == "r4_px");
  BOOST_TEST(rows.size() == 601u);  // 0, 0.1, ..., 60 of the 0.01 grid
  BOOST_TEST(std::abs(rows[3][0] - 0.3) < 1e-12);
  // The metrics still cover every robot.
  BOOST_TEST(r.robots.size() == 5u);
  const std::string resolved = Slurp(dir / "scenario.resolved.yaml");
  BOOST_TEST(resolved.find("robots: 2, 4-5") != std::string::npos, resolved);
  BOOST_TEST(resolved.find("decimate: 10") != std::string::npos);
  // The resolved file reads back to the same choice.
  const Scenario again = LoadScenario((dir / "scenario.resolved.yaml").string());
  BOOST_TEST((again.output.robots == s.output.robots));
  BOOST_TEST(again.output.decimate == 10);
}

BOOST_AUTO_TEST_CASE(defaults_leave_the_resolved_yaml_as_it_was) {
  const std::string y = ToYamlString(Paper());
  BOOST_TEST(y.find("decimate") == std::string::npos);
  BOOST_TEST(y.find("format") == std::string::npos);
  BOOST_TEST(ToJson(Paper()).dump().find("decimate") == std::string::npos);
  BOOST_TEST(ToYamlString(Paper({"output.format=hdf5"})).find("format: hdf5") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(bad_output_keys_are_named) {
  auto message = [](const std::string& set) {
    try {
      Paper({set});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string zero = message("output.robots=[0, 2]");
  BOOST_TEST(zero.find("output.robots") != std::string::npos, zero);
  BOOST_TEST(zero.find("1..5") != std::string::npos, zero);
  BOOST_TEST(message("output.robots=3-1").find("ascending") != std::string::npos);
  BOOST_TEST(message("output.robots=[1, x]").find("found \"x\"") != std::string::npos);
  // Ids too large for an int are refused, not read as garbage.
  BOOST_TEST(message("output.robots=[99999999999]").find("found \"99999999999\"") != std::string::npos);
  BOOST_TEST(message("output.robots=1-99999999999").find("output.robots") != std::string::npos);
  BOOST_TEST(message("output.decimate=0").find("output.decimate") != std::string::npos);
  const std::string fmt = message("output.format=xml");
  BOOST_TEST(fmt.find("hdf5") != std::string::npos, fmt);
  BOOST_TEST(message("output.robot=all").find("robots") != std::string::npos);  // the suggestion
}

BOOST_AUTO_TEST_CASE(hdf5_reads_back_equal_to_the_csv) {
  const Scenario csv = Paper({"output.robots=[1, 3-5]", "output.decimate=5"});
  const Scenario h5 = Paper({"output.robots=[1, 3-5]", "output.decimate=5", "output.format=hdf5"});
  const fs::path a = Scratch("csv"), b = Scratch("h5");
  Streamed(a, csv);
  Streamed(b, h5);
  BOOST_REQUIRE(fs::exists(b / "trajectory.h5"));
  BOOST_TEST(!fs::exists(b / "trajectory.csv"));
  std::vector<std::string> header;
  const auto rows = CsvRows(a / "trajectory.csv", &header);
  const Hdf5Trajectory t = ReadHdf5Trajectory(b / "trajectory.h5");
  BOOST_TEST(t.schema == "concord.trajectory/1");
  BOOST_TEST((t.robots == std::vector<int>{1, 3, 4, 5}));
  BOOST_TEST(nlohmann::json::parse(t.scenario_json)["horizon"] == 60);
  const std::size_t nx = t.x_columns.size(), nu = t.u_columns.size();
  BOOST_REQUIRE_EQUAL(1 + nx + nu, header.size());
  BOOST_REQUIRE_EQUAL(t.t.size(), rows.size());
  BOOST_REQUIRE_EQUAL(t.x.size(), rows.size() * nx);
  // Every CSV value, found by its column name in /x or /u, equals the HDF5 value exactly.
  std::map<std::string, std::pair<int, std::size_t>> where;
  for (std::size_t j = 0; j < nx; ++j) where[t.x_columns[j]] = {0, j};
  for (std::size_t j = 0; j < nu; ++j) where[t.u_columns[j]] = {1, j};
  std::size_t checked = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    BOOST_REQUIRE(rows[k][0] == t.t[k]);
    for (std::size_t c = 1; c < header.size(); ++c) {
      const auto [set, j] = where.at(header[c]);
      const double v = set == 0 ? t.x[k * nx + j] : t.u[k * nu + j];
      if (v != rows[k][c]) BOOST_FAIL(header[c] << " at row " << k << ": " << v << " != " << rows[k][c]);
      ++checked;
    }
  }
  BOOST_TEST(checked == rows.size() * (header.size() - 1));
}

// A law without adaptive states writes an empty adaptive_names attribute (H5Awrite refuses the
// null buffer of an empty list).
BOOST_AUTO_TEST_CASE(hdf5_without_adaptive_states) {
  const Scenario s = Paper({"law.name=none", "output.format=hdf5", "output.decimate=100"});
  const fs::path dir = Scratch("h5_none");
  Streamed(dir, s);
  const Hdf5Trajectory t = ReadHdf5Trajectory(dir / "trajectory.h5");
  BOOST_TEST(t.t.size() > 1u);
  BOOST_TEST(t.x.size() == t.t.size() * t.x_columns.size());
}

BOOST_AUTO_TEST_CASE(hdf5_reads_in_h5py) {
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0) {
    BOOST_TEST_MESSAGE("skipped: /usr/bin/python3 has no h5py");
    return;
  }
  const fs::path b = Scratch("h5py");
  const Scenario s = Paper({"output.format=hdf5", "output.decimate=100"});
  Streamed(b, s);
  const fs::path script = b / "read.py";
  std::ofstream(script) << "import h5py, json, sys\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "x, u, t = f['x'][...], f['u'][...], f['t'][...]\n"
                           "cols = list(f['x'].attrs['columns'])\n"
                           "assert x.shape == (len(t), len(cols)), x.shape\n"
                           "assert u.shape == (len(t), 10), u.shape\n"
                           "assert json.loads(f['scenario'][()])['horizon'] == 60\n"
                           "print(len(t), cols[4], repr(float(x[3, cols.index('r1_vx')])))\n";
  const std::string out = (b / "out.txt").string();
  BOOST_REQUIRE(std::system(("/usr/bin/python3 " + script.string() + " " + (b / "trajectory.h5").string() + " > " + out).c_str()) == 0);
  const std::string got = Slurp(out);
  BOOST_TEST(got.rfind("61 r1_px ", 0) == 0, got);  // 0, 1, ..., 60 s
  // Python's repr is the shortest round-trip form too: the value read there is the value here.
  const Hdf5Trajectory t = ReadHdf5Trajectory(b / "trajectory.h5");
  BOOST_TEST(std::stod(got.substr(got.rfind(' ') + 1)) == t.x[3 * t.x_columns.size() + 6]);
}

BOOST_AUTO_TEST_CASE(large_runs_put_robot_tables_beside_metrics_json) {
  const fs::path dir = Scratch("large");
  const Scenario s = LoadScenario(LargeScenario(dir, 120, 2.0).string());
  const fs::path out = Scratch("large_out");
  const SimulationResult r = Streamed(out, s);
  BOOST_REQUIRE(r.ok());
  const auto m = nlohmann::json::parse(Slurp(out / "metrics.json"));
  BOOST_TEST(m["robots"]["file"] == "metrics_robots.csv");
  BOOST_TEST(m["robots"]["count"] == 120);
  BOOST_TEST(m["robots"]["ise"]["max"].get<double>() >= m["robots"]["ise"]["mean"].get<double>());
  std::vector<std::string> header;
  const auto rows = CsvRows(out / "metrics_robots.csv", &header);
  BOOST_REQUIRE_EQUAL(rows.size(), 120u);
  BOOST_TEST(header[1] == "ise");
  BOOST_TEST(rows[41][0] == 42.0);
  BOOST_TEST(rows[41][1] == r.robots[41].ise);
  // What stays is the embedded scenario and the per-robot thresholds: a few hundred bytes a robot,
  // against about 800 for each row of the table inline.
  BOOST_TEST(Slurp(out / "metrics.json").size() < 350u * 120u);
  BOOST_TEST(Slurp(out / "metrics.json").find("\"phase_start\"") == std::string::npos);
}

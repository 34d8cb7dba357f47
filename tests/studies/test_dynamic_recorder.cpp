// The streamed dynamic checks (studies/verify/dynamic_recorder.h) against the in-memory path:
// the same series bit for bit, the same rows, memory that does not grow with the horizon, and the
// sweep's per-check-id count of failing static checks.
#define BOOST_TEST_MODULE dynamic_recorder
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/concord_cli.h"
#include "tests/common/count_allocations.h"

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "studies/common/load_scenario.h"
#include "studies/sweep/failing.h"
#include "studies/verify/checks/eq20_bound.h"
#include "studies/verify/conditions.h"
#include "studies/verify/dynamic_recorder.h"

namespace concord {
namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
const std::string kPlatoon = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml";

void SameSeries(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  BOOST_TEST_CONTEXT(what) {
    BOOST_REQUIRE_EQUAL(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!(a[k] == b[k] || (std::isnan(a[k]) && std::isnan(b[k])))) BOOST_FAIL(what << "[" << k << "]: " << a[k] << " vs " << b[k]);
  }
}

// One run, kept in memory and streamed through the recorder at once: every series and every
// dynamic row must be the same, bit for bit.
void StreamedEqualsInMemory(const Scenario& s, long stride = 1) {
  DynamicRecorder rec(s, ProofQbarMin(s), stride, /*curves=*/true);
  SimulationOptions o;
  o.sinks = {&rec};
  SimulationResult r = Simulate(s, o);
  const DynamicRecord d = rec.Finish(r);
  if (stride > 1) {  // the in-memory reference on the same grid: every k-th sample and the last
    Trajectory kept;
    const Trajectory& tr = r.trajectory;
    kept.state_size = tr.state_size, kept.inputs = tr.inputs, kept.quadratures = tr.quadratures;
    for (std::size_t k = 0; k < tr.size(); ++k)
      if (k % stride == 0 || k + 1 == tr.size()) {
        kept.t.push_back(tr.t[k]);
        kept.y.insert(kept.y.end(), tr.y.begin() + k * tr.state_size, tr.y.begin() + (k + 1) * tr.state_size);
        kept.u.insert(kept.u.end(), tr.u.begin() + k * tr.inputs, tr.u.begin() + (k + 1) * tr.inputs);
        kept.q.insert(kept.q.end(), tr.q.begin() + k * tr.quadratures, tr.q.begin() + (k + 1) * tr.quadratures);
      }
    r.trajectory = std::move(kept);
  }
  const LyapunovSeries L = LyapunovAlong(s, r);
  const BoundSeries B = BoundAlong(s, r, ProofQbarMin(s));
  BOOST_TEST(d.processed == r.trajectory.size());
  SameSeries(d.lyapunov.t, L.t, "t");
  SameSeries(d.lyapunov.V, L.V, "V");
  SameSeries(d.lyapunov.Vdot, L.Vdot, "Vdot");
  SameSeries(d.bound.margin, B.margin, "margin");
  SameSeries(d.bound.R, B.R, "R");
  SameSeries(d.bound.step14, B.step14, "step14");
  SameSeries(d.bound.xi_norm2, B.xi_norm2, "xi_norm2");
  BOOST_TEST(d.bound.products == B.products);
  BOOST_TEST(d.bound.r_certified == B.r_certified);
  const auto mem = DynamicConditions(s, r, L, B);
  const auto str = DynamicConditions(s, r, d.lyapunov, d.bound, &d.ranges);
  BOOST_REQUIRE_EQUAL(mem.size(), str.size());
  for (std::size_t k = 0; k < mem.size(); ++k) {
    BOOST_TEST_CONTEXT(mem[k].Label()) {
      BOOST_TEST(mem[k].holds == str[k].holds);
      BOOST_TEST((mem[k].margin == str[k].margin || (std::isnan(mem[k].margin) && std::isnan(str[k].margin))));
      BOOST_TEST(mem[k].detail == str[k].detail);
    }
  }
}

BOOST_AUTO_TEST_CASE(paper_scenario_streamed_equals_in_memory) {
  StreamedEqualsInMemory(LoadScenario(kPaper, {"horizon=20"}));
}

BOOST_AUTO_TEST_CASE(isolation_cuts_the_streamed_series_as_in_memory) {
  // A withdrawal: V, V-dot and (20) stop at it (FixedNetworkUntil), the ranges do not.
  const Scenario s = LoadScenario(kPaper, {"horizon=20", "law.name=lv", "isolation.enabled=true", "faults.robot_scale.2=10"});
  StreamedEqualsInMemory(s);
}

BOOST_AUTO_TEST_CASE(analysis_grid_stride_with_the_last_sample) {
  // Every 7th sample of 201 and the last (which falls between): the sweep's analysis grid.
  StreamedEqualsInMemory(LoadScenario(kPaper, {"horizon=20"}), 7);
}

BOOST_AUTO_TEST_CASE(iterative_path_and_planned_late_window) {
  // 60 followers: the norms of (20) by brackets with warm starts (above kDenseBoundUpTo); 210: the
  // late window from the planned horizon (above kLateWindowKeptUpTo), the same when the run ends.
  StreamedEqualsInMemory(LoadCommandScenario(kPlatoon, {"agents.n=60", "horizon=3"}));
  StreamedEqualsInMemory(LoadCommandScenario(kPlatoon, {"agents.n=210", "horizon=2"}));
}

// The state values the recorder holds do not grow with the horizon: a run of 4x the horizon holds
// the same (none with stride 1 above kLateWindowKeptUpTo, one pending sample with a stride).
BOOST_AUTO_TEST_CASE(memory_independent_of_the_horizon) {
  struct Run {
    std::size_t stored_peak, samples, state;
    long allocations;
  };
  auto run = [](const char* horizon, long stride) {
    const Scenario s = LoadCommandScenario(kPlatoon, {"agents.n=210", horizon});
    DynamicRecorder rec(s, ProofQbarMin(s), stride);
    SimulationOptions o;
    o.keep_trajectory = false;
    o.sinks = {&rec};
    const long a0 = g_allocations.load();
    const SimulationResult r = Simulate(s, o);
    const DynamicRecord d = rec.Finish(r);
    return Run{d.stored_peak, d.processed, static_cast<std::size_t>(r.trajectory.state_size), g_allocations.load() - a0};
  };
  for (long stride : {1L, 5L}) {
    const Run a = run("horizon=2", stride), b = run("horizon=8", stride);
    BOOST_TEST_CONTEXT("stride " << stride) {
      BOOST_TEST(b.samples > 3 * a.samples);
      BOOST_TEST(a.stored_peak == b.stored_peak);  // 0, or the one pending sample between the stride's
      BOOST_TEST(b.stored_peak <= b.state);
      // Heap allocations per extra sample (the run's and the analysis' temporaries, freed): a few,
      // not one per robot (210), so no per-robot copy is made per sample.
      BOOST_TEST((b.allocations - a.allocations) / static_cast<long>(b.samples - a.samples) < 50);
    }
  }
  // Up to kLateWindowKeptUpTo followers the trailing window holds the run's last 10 %.
  const Scenario s = LoadScenario(kPaper, {"horizon=20"});
  DynamicRecorder rec(s, ProofQbarMin(s));
  SimulationOptions o;
  o.keep_trajectory = false;
  o.sinks = {&rec};
  const SimulationResult r = Simulate(s, o);
  const DynamicRecord d = rec.Finish(r);
  const std::size_t row = static_cast<std::size_t>(r.followers) * r.adaptive_names.size();
  BOOST_TEST(d.stored_peak <= row * (d.processed / 5 + 2));
}

BOOST_AUTO_TEST_CASE(failing_static_checks_counted_per_id) {
  // At 1,000 followers (the sweep's robot files): one entry per failing id, counts that add up to
  // the rows that fail, the first labels in report order.
  const Scenario s = LoadCommandScenario(kPlatoon, {"agents.n=1000", "law.r=0.5"});
  const auto checks = StaticConditions(s);
  std::vector<std::string> failing;
  for (const auto& c : checks)
    if (!c.holds) failing.push_back(c.Label());
  BOOST_REQUIRE(!failing.empty());
  const auto counts = CountFailing(checks);
  std::size_t total = 0;
  for (const auto& f : counts) {
    std::size_t direct = 0;
    for (const auto& c : checks) direct += !c.holds && f.id == ToString(c.id);
    BOOST_TEST(f.count == direct);
    BOOST_TEST(f.first.size() == std::min(direct, kFailingWitnesses));
    total += f.count;
  }
  BOOST_TEST(total == failing.size());
  BOOST_TEST(counts.front().first.front() == failing.front());
  const nlohmann::json j = FailingCountsJson(counts);
  BOOST_TEST(j["count"].get<std::size_t>() == failing.size());
  BOOST_TEST(j["by_check"].size() == counts.size());
  BOOST_TEST(j.dump().size() < 4000u);  // small, whatever N: the labels would be far longer
  BOOST_TEST(nlohmann::json(failing).dump().size() > 10 * j.dump().size());
}

// End to end: a sweep with robot files (120 followers) writes the counted form into results.jsonl,
// whose total is results.csv's static_failing; at the data/ sizes the list stays (compare_outputs).
BOOST_AUTO_TEST_CASE(sweep_jsonl_counts_failing_checks_with_robot_files) {
  const auto dir = concord_test::FreshSuiteDir("dynamic_recorder");
  std::ofstream(dir / "s.yaml") << "base: " << kPlatoon << "\nset: {agents.n: 120, horizon: 1, law.r: 0.5}\n"
                                << "axes:\n  - {key: law.phi, values: [1]}\n";
  const auto r = concord_test::Concord("dynamic_recorder", "sweep " + (dir / "s.yaml").string() + " --out " +
                                                               (dir / "out").string() + " --jobs 1 --no-plots");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  std::istringstream lines(concord_test::Slurp(dir / "out" / "results.jsonl"));
  std::string line;
  std::getline(lines, line);
  const nlohmann::json j = nlohmann::json::parse(line);
  const nlohmann::json& f = j["static"]["failing"];
  BOOST_REQUIRE(f.is_object());
  std::size_t sum = 0;
  for (const auto& c : f["by_check"]) {
    sum += c["count"].get<std::size_t>();
    BOOST_TEST(c["first"].size() == std::min<std::size_t>(c["count"].get<std::size_t>(), kFailingWitnesses));
  }
  BOOST_TEST(sum == f["count"].get<std::size_t>());
  BOOST_TEST(sum > 0u);
  std::istringstream csv(concord_test::Slurp(dir / "out" / "results.csv"));
  std::string header, row, cell;
  std::getline(csv, header);
  std::getline(csv, row);
  std::istringstream h(header), c(row);
  std::string value;
  while (std::getline(h, cell, ',') && std::getline(c, value, ','))
    if (cell == "static_failing") BOOST_TEST(value == std::to_string(sum));
  BOOST_TEST(header.find("static_failing") != std::string::npos);
}

}  // namespace
}  // namespace concord

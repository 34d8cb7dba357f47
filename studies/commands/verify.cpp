// concord verify: which conditions of Theorem 1 hold for given gains and scenario, by how much.
// Static and dynamic conditions, as report.json and a self-contained report.html.
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"
#include "studies/commands/commands.h"
#include "lib/theorem1/r_lg.h"
#include "studies/common/common.h"
#include "studies/common/progress.h"
#include "studies/common/proof_json.h"
#include "studies/common/load_scenario.h"
#include "studies/verify/conditions.h"
#include "studies/verify/dynamic_recorder.h"
#include "studies/common/output_dir.h"
#include "studies/common/resources.h"
#include "studies/common/warnings.h"
#include "studies/report/plots.h"
#include "studies/verify/report_html.h"
#include "studies/verify/verification.h"

namespace concord {

namespace {

// Above this many followers verify says on stderr what it is doing and how long each part took
// (the data/ files and the tests stay below it: their stderr is empty).
constexpr std::size_t kPhasesAbove = kDenseReadingsUpTo;

// The CPU time a sink spends in its samples (the analysis, apart from the integration).
class TimedSink final : public SampleSink {
 public:
  explicit TimedSink(SampleSink& inner) : inner_(inner) {}
  void Begin(const SimulationResult& r) override { inner_.Begin(r); }
  void Sample(double t, const double* y, const double* u, const double* q) override {
    const std::clock_t c0 = std::clock();
    inner_.Sample(t, y, u, q);
    cpu_ += std::clock() - c0;
  }
  double cpu_seconds() const { return static_cast<double>(cpu_) / CLOCKS_PER_SEC; }

 private:
  SampleSink& inner_;
  std::clock_t cpu_ = 0;
};

class Phases {
 public:
  explicit Phases(std::size_t followers) : on_(followers > kPhasesAbove), last_(Clock::now()) {}
  void Start(const std::string& what) {
    if (on_) std::cerr << "verify: " << what << " ..." << std::endl;
    last_ = Clock::now();
    cpu_ = std::clock();
  }
  // Wall and CPU time: on a shared machine the CPU time is the figure to compare.
  void Done(const std::string& what) {
    const double s = std::chrono::duration<double>(Clock::now() - last_).count();
    const double cpu = static_cast<double>(std::clock() - cpu_) / CLOCKS_PER_SEC;
    if (on_) std::cerr << fmt::format("verify: {}: {:.2f} s ({:.2f} s CPU)", what, s, cpu) << std::endl;
  }
  bool on() const { return on_; }

 private:
  using Clock = std::chrono::steady_clock;
  bool on_;
  Clock::time_point last_;
  std::clock_t cpu_ = 0;
};

// One check's row of report.json (a check not decided has neither holds nor margin: null), its
// line of the table, and its place in the summary.
nlohmann::json ConditionRow(const ConditionCheck& c, VerificationSummary& summary, std::ostream* table) {
  if (c.fails()) summary.failing.push_back(c.Label());
  if (!c.decided) summary.not_decided.push_back(c.Label());
  if (table && c.decided)
    *table << fmt::format("  {:<24} {:<9} {:<6} {:>13.6g}  {}\n", ToString(c.id), c.scope(), c.holds ? "yes" : "NO", c.margin,
                          c.reading);
  if (table && !c.decided)
    *table << fmt::format("  {:<24} {:<9} {:<6} {:>13}  {}\n", ToString(c.id), c.scope(), "n/d", "-", c.reading);
  nlohmann::json row = {{"id", ToString(c.id)}, {"scope", c.scope()},
                        {"holds", c.decided ? nlohmann::json(c.holds) : nlohmann::json(nullptr)},
                        {"margin", c.decided ? nlohmann::json(c.margin) : nlohmann::json(nullptr)},
                        {"detail", c.detail}, {"reading", c.reading}};
  if (c.proof) {
    row["proven"] = c.proof->proven;
    row["proof"] = ProofJson(*c.proof);
  }
  return row;
}

}  // namespace

VerificationSummary WriteVerification(const std::filesystem::path& dir, const Scenario& s,
                                      const nlohmann::json& options, std::ostream* table) {
  Phases phases(s.robots.size());
  phases.Start(fmt::format("static checks of {} robots", s.robots.size()));
  std::vector<ConditionCheck> checks = StaticConditions(s);
  phases.Done("static checks");
  // The dynamic checks are evaluated sample by sample as the run integrates (the trajectory is
  // not kept): their cost is inside the simulation's phase, and reported apart from it.
  phases.Start("simulating, with V (9), (20) and step (14) on each output sample");
  SimulationOptions sim_options;
  sim_options.keep_trajectory = false;
  DynamicRecorder recorder(s, ProofQbarMin(s), 1, /*curves=*/true);
  TimedSink timed(recorder);
  sim_options.sinks.push_back(&timed);
  RunProgress progress("verify: simulate", s.horizon);
  if (phases.on()) sim_options.sinks.push_back(&progress);
  const SimulationResult sim = Simulate(s, sim_options);
  progress.Finish();
  // A run that failed before its horizon (diverged, too much work) covers only part of the run the
  // dynamic checks speak of, and its last states may not be finite: every one is not decided.
  const std::string failure = RunFailureReason(s, sim);
  const DynamicRecord record = failure.empty() ? recorder.Finish(sim) : recorder.Discard();
  const LyapunovSeries& lyap = record.lyapunov;
  const BoundSeries& bound = record.bound;
  phases.Done(fmt::format("simulation ({} right-hand sides, {} steps) with the checks' analysis on {} samples "
                          "({:.2f} s CPU of it; (20) and (14): {} products; certified by a bracket: {} for (20), {} "
                          "for (14); strict Lanczos: {} and {})",
                          sim.integration.stats.rhs_evals, sim.integration.stats.steps, record.processed,
                          timed.cpu_seconds(), bound.products, bound.r_certified, bound.step14_certified,
                          bound.r_refined, bound.step14_refined));
  phases.Start("dynamic checks");
  const auto dynamic = failure.empty() ? DynamicConditions(s, sim, lyap, bound, &record.ranges)
                                       : UndecidedDynamicConditions(s, sim, failure);
  checks.insert(checks.end(), dynamic.begin(), dynamic.end());
  phases.Done("dynamic checks");
  phases.Start("report.json, report.html, series.csv");
  nlohmann::json conditions = nlohmann::json::array();
  VerificationSummary summary;
  summary.checks = checks.size();
  summary.simulation_ok = sim.ok();
  summary.failure = failure;
  if (table && !std::isinf(FixedNetworkUntil(sim)))
    *table << fmt::format("  dynamic checks over [0, {:.6g}) s: the network changes then (withdrawal or graph edit)\n",
                          FixedNetworkUntil(sim));
  if (table)
    *table << fmt::format("  {:<24} {:<9} {:<6} {:>13}  {}\n", "check", "scope", "holds", "margin", "reading");
  for (const auto& c : checks) conditions.push_back(ConditionRow(c, summary, table));
  summary.holding = checks.size() - summary.failing.size() - summary.not_decided.size();
  nlohmann::json doc = {
      {"schema", "concord.verify/1"},
      {"summary",
       {{"checks", checks.size()}, {"holding", summary.holding}, {"failing", summary.failing},
        {"verdict", summary.failing.empty() ? "every static condition holds"
                                            : "some conditions of Theorem 1 do not hold"}}},
      {"conditions", conditions},
      {"dynamic_checks_until",
       std::isinf(FixedNetworkUntil(sim))
           ? nlohmann::json(nullptr)
           : nlohmann::json({{"t", FixedNetworkUntil(sim)},
                             {"why", "the first withdrawal or applied graph edit: after it the network of (9) and "
                                     "(20) is a different one, so V, V-dot and (20) are evaluated before it only"}})},
      {"html", "report.html"},
      {"series", "series.csv: t, V, V-dot and the terms of (20) on the output grid"},
      {"simulation", {{"status", sim.ok() ? "ok" : "failed"}, {"integrator", IntegrationJson(sim.integration)}}},
      {"gains", s.gains_file},
      {"options", options},
      {"scenario", ToJson(s)},
      {"overrides", s.overrides},
      {"versions", VersionsJson()}};
  // Only a report with checks not decided lists them (the others' report.json stays as it was).
  if (!summary.not_decided.empty()) {
    doc["summary"]["not_decided"] = summary.not_decided;
    doc["summary"]["verdict"] = summary.failing.empty() ? "no condition fails, but some are not decided"
                                                        : "some conditions of Theorem 1 do not hold";
    doc["summary"]["why_not_decided"] = failure;
  }
  WriteText(dir / "report.json", doc.dump(2) + "\n");
  WriteVerifyHtml(dir, s, sim, checks, record);
  // Every series behind the dynamic checks, on the full output grid.
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "t,V,Vdot,xi_norm2,qmin_xi2_term,phi_term,R,F,Pi0,margin,step14_norm\n");
  for (std::size_t k = 0; k < lyap.t.size(); ++k)
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{},{},{},{},{},{}\n", lyap.t[k], lyap.V[k], lyap.Vdot[k],
                   bound.xi_norm2[k], bound.q_term[k], bound.phi_term[k], bound.R[k], bound.F[k], bound.Pi0[k],
                   bound.margin[k], bound.step14[k]);
  WriteText(dir / "series.csv", fmt::to_string(csv));
  phases.Done("report");
  return summary;
}

int RunVerify(const VerifyOptions& o) {
  const MemoryLimit limit = UseMaxMemory(o.max_memory);
  Scenario s = LoadScenario(o.scenario, o.sets, LoadOptions{o.gains, false});
  CheckMemory("verify", EstimateVerifyCommand(s), limit);
  CheckDisk("verify", EstimateVerifyOutput(s), ParseMaxDisk(o.max_disk, o.out), s);
  SynthesiseScenarioGains(s);
  if (!GnuplotAvailable())
    throw InputError("verify", "", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox): the report needs it");
  OutputDir out(o.out, o.force, "verify");
  PrintWarnings(s.warnings);
  std::cout << fmt::format("verify: {} with gains {}\n", o.scenario, s.gains_file);
  const nlohmann::json options = {
      {"strict", o.strict}, {"gains", o.gains.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.gains)}};
  const VerificationSummary v = WriteVerification(out.path(), s, options, &std::cout);
  out.Commit();
  std::cout << fmt::format("{} of {} checks hold{}\nreport: {}\n", v.holding, v.checks,
                           v.not_decided.empty() ? "" : fmt::format(", {} not decided", v.not_decided.size()),
                           (out.final_path() / "report.html").string());
  // The report is written, but the run it verifies did not do its work: a run failure (exit 1).
  if (!v.simulation_ok) {
    std::cerr << "concord: verify: " << v.failure << "; the dynamic checks are not decided\n";
    return 1;
  }
  return (o.strict && !v.failing.empty()) ? 1 : 0;
}

}  // namespace concord

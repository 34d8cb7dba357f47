// concord reproduce table2|table3|figures|all: the paper's study beside the paper, in one folder
// with an HTML index (tables, claims, figures, assumptions, and for `all` the verification).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"
#include "studies/common/output_dir.h"
#include "studies/common/resources.h"
#include "studies/common/warnings.h"
#include "studies/common/simulate_outputs.h"
#include "studies/paper/claims.h"
#include "studies/paper/study.h"
#include "studies/report/plots.h"
#include "studies/report/reproduce_index.h"
#include "studies/verify/verification.h"

namespace concord {

namespace {

namespace fs = std::filesystem;

void RequireGnuplot(const ReproduceOptions& o, const Study& st) {
  if ((o.plots || st.figures || st.verify) && !GnuplotAvailable())
    throw InputError("reproduce " + o.what, "",
                     "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)" +
                         std::string(st.figures || st.verify ? "" : "; pass --no-plots"));
}

// Simulates every run and writes its folder runs/ID; the number of runs that failed.
int RunAndWriteRuns(Study& st, const OutputDir& out, bool plots) {
  RunStudy(st, [](std::size_t k, std::size_t n, const StudyRun& r) {
    std::cerr << fmt::format("reproduce: [{}/{}] {} ...\n", k + 1, n, r.title);
  });
  int failed = 0;
  for (const auto& r : st.runs) {
    const fs::path dir = out.path() / "runs" / r.id.str();
    CreateFolders(dir);
    WriteSimulationOutputs(dir, r.scenario, r.result, plots);
    failed += !r.result.ok();
  }
  return failed;
}

std::vector<StudyTable> WriteTables(const Study& st, const OutputDir& out) {
  std::vector<StudyTable> tables;
  if (st.table2) tables.push_back(Table2(st));
  if (st.table3) tables.push_back(Table3(st));
  for (const auto& t : tables) {
    WriteText(out / (t.name + ".json"), t.json.dump(2) + "\n");
    WriteText(out / (t.name + ".csv"), t.csv);
    WriteText(out / (t.name + ".txt"), t.text);
  }
  return tables;
}

std::vector<Claim> WriteClaims(const Study& st, const OutputDir& out) {
  std::vector<Claim> claims = CheckClaims(st);
  WriteText(out / "claims.json",
            nlohmann::json({{"schema", "concord.reproduce.claims/1"}, {"claims", ClaimsJson(claims)}}).dump(2) + "\n");
  WriteText(out / "claims.csv", ClaimsCsv(claims));
  return claims;
}

nlohmann::json WriteAssumptions(const Study& st, const OutputDir& out) {
  nlohmann::json assumptions = StudyAssumptions(st);
  WriteText(out / "assumptions.json",
            nlohmann::json({{"schema", "concord.reproduce.assumptions/1"}, {"assumptions", assumptions}}).dump(2) + "\n");
  return assumptions;
}

std::vector<StudyFigure> WriteFigures(const Study& st, const OutputDir& out) {
  if (!st.figures) return {};
  CreateFolders(out.path() / "figures");
  return WriteStudyFigures(out.path() / "figures", st);
}

// The base scenario that reproduce all verifies, loaded with the study's runs (before any output).
std::optional<Scenario> LoadVerifiedBase(const Study& st, const ReproduceOptions& o) {
  if (!st.verify) return std::nullopt;
  LoadOptions options;
  options.shared_sets = o.sets.size();  // judged over the study's runs (PlanStudy)
  return LoadScenario(st.base, o.sets, options);
}

// Theorem 1's conditions on the base scenario (reproduce all): verify/ beside the study.
std::optional<VerificationSummary> WriteVerify(std::optional<Scenario>& base, const OutputDir& out) {
  if (!base) return std::nullopt;
  std::cerr << "reproduce: verifying Theorem 1's conditions on the base scenario ...\n";
  CreateFolders(out.path() / "verify");
  SynthesiseScenarioGains(*base);
  return WriteVerification(out.path() / "verify", *base, {{"by", "reproduce all"}}, nullptr);
}

// Each warning of the study's runs (and of the verified base) once: docs/errors.md, "Warnings".
void PrintStudyWarnings(const Study& st, const std::optional<Scenario>& verified) {
  std::vector<NamedRun> runs;
  for (const auto& r : st.runs) runs.emplace_back(r.id.str(), r.scenario);
  if (verified) runs.emplace_back("verify", *verified);
  PrintWarnings(WarningsOfRuns(runs, "run"));
}

nlohmann::json ReproduceJson(const ReproduceOptions& o, const ReproduceIndex& x) {
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : x.study->runs)
    runs.push_back({{"id", r.id.str()}, {"title", r.title}, {"overrides", r.scenario.overrides}, {"why", r.why},
                    {"status", r.result.ok() ? "ok" : "failed"}, {"t_reached", r.result.integration.t_reached},
                    {"dir", "runs/" + r.id.str()}});
  nlohmann::json figures = nlohmann::json::array();
  for (const auto& f : x.figures) figures.push_back({{"name", f.name}, {"paper", f.paper}, {"caption", f.caption}});
  nlohmann::json tables = nlohmann::json::array();
  for (const auto& t : x.tables) tables.push_back(t.name);
  nlohmann::json doc = {{"schema", "concord.reproduce/2"},
                        {"what", o.what},
                        {"scenario", x.study->base},
                        {"overrides", o.sets},
                        {"runs", runs},
                        {"tables", tables},
                        {"figures", figures},
                        {"claims", ClaimsJson(x.claims)},
                        {"assumptions", x.assumptions},
                        {"index", "index.html"},
                        {"versions", VersionsJson()}};
  if (x.verify)
    doc["verification"] = {{"report", "verify/report.html"}, {"checks", x.verify->checks},
                           {"holding", x.verify->holding}, {"failing", x.verify->failing}};
  return doc;
}

void PrintSummary(const ReproduceIndex& x, const fs::path& final_dir) {
  for (const auto& t : x.tables)
    std::cout << (t.name == "table2" ? "Table 2" : "Table 3") << ": concord beside the paper\n" << t.text << "\n";
  std::cout << "Claims of Section IV:\n";
  for (const auto& c : x.claims) std::cout << fmt::format("  {:<48} {}\n", c.id, SummaryText(c.decision));
  if (x.verify) std::cout << fmt::format("Theorem 1's conditions: {} of {} checks hold\n", x.verify->holding, x.verify->checks);
  const auto& runs = x.study->runs;
  const double horizon = runs.empty() ? 100.0 : runs.front().scenario.horizon;
  if (horizon != 100.0)
    std::cout << fmt::format("note: the paper's values are over 0..100 s; these runs end at {} s\n", horizon);
  std::cout << "index: " << (final_dir / "index.html").string() << "\n";
}

// Every run's trajectory stays in memory until the tables, claims and figures are written; verify
// (reproduce all) runs the base scenario once more beside them.
MemoryEstimate EstimateReproduce(const Study& st) {
  MemoryEstimate e;
  e.Add("process", kProcessBaseBytes);
  for (const auto& r : st.runs) e.Add(EstimateSimulation(r.scenario, TrajectoryHeld::kInMemory), "run " + r.id.str() + ": ");
  if (st.verify && !st.runs.empty()) {
    MemoryEstimate v = EstimateVerifyCommand(st.runs.front().scenario);
    v.items.erase(v.items.begin());  // the process, counted once
    e.Add(v, "verify: ");
  }
  return e;
}

// Per run beyond its folder: its rows of the tables, claims, assumptions and reproduce.json.
constexpr double kReproducePerRunBytes = 32.0 * 1024;
// The tables', claims' and assumptions' fixed parts and index.html's text.
constexpr double kReproduceFixedBytes = 256.0 * 1024;
// The paper's figures (studies/paper/figures.cpp writes 30 for reproduce all, each at most N + 1
// curves), with room.
constexpr double kStudyFiguresAtMost = 32;

// What reproduce writes: every run's folder as simulate writes it, the figures (inlined again in
// index.html), verify/ (reproduce all) and the tables, claims and pages.
MemoryEstimate EstimateReproduceOutput(const Study& st, const std::optional<Scenario>& verified, bool plots) {
  MemoryEstimate e;
  for (const auto& r : st.runs) {
    const MemoryEstimate run = EstimateSimulateOutput(r.scenario, plots);
    e.Add("runs/" + r.id.str() + " (" + run.items.front().what + ")", run.bytes());
  }
  if (st.figures && !st.runs.empty()) {
    const Scenario& s = st.runs.front().scenario;
    const double N = static_cast<double>(s.robots.size());
    const double points = CurvePoints(GridSamples(s.horizon, s.integrator.output_dt));
    e.Add("figures, inlined in index.html", PlotFilesBytes(kStudyFiguresAtMost, points, kStudyFiguresAtMost * (N + 1),
                                                          /*inlined=*/true));
  }
  if (verified) e.Add(EstimateVerifyOutput(*verified), "verify/");
  e.Add("tables, claims, assumptions, reproduce.json, index.html",
        kReproduceFixedBytes + static_cast<double>(st.runs.size()) * kReproducePerRunBytes);
  return e;
}

}  // namespace

int RunReproduce(const ReproduceOptions& o) {
  const std::string base =
      o.scenario.empty() ? (fs::path(SourceDir()) / "data/paper/scenario.yaml").string() : o.scenario;
  // Every run's scenario is validated before anything is written.
  const MemoryLimit limit = UseMaxMemory(o.max_memory);
  Study st = PlanStudy(ParseStudyScope(o.what), base, o.sets);
  std::optional<Scenario> verified = LoadVerifiedBase(st, o);
  CheckMemory("reproduce", EstimateReproduce(st), limit);
  if (!st.runs.empty())
    CheckDisk("reproduce", EstimateReproduceOutput(st, verified, o.plots), ParseMaxDisk(o.max_disk, o.out),
              st.runs.front().scenario);
  RequireGnuplot(o, st);
  OutputDir out(o.out, o.force, "reproduce");
  PrintStudyWarnings(st, verified);
  const int failed = RunAndWriteRuns(st, out, o.plots);
  ReproduceIndex x;
  x.study = &st;
  x.root = out.path();
  x.tables = WriteTables(st, out);
  x.claims = WriteClaims(st, out);
  x.assumptions = WriteAssumptions(st, out);
  x.figures = WriteFigures(st, out);
  x.verify = WriteVerify(verified, out);
  WriteText(out / "reproduce.json", ReproduceJson(o, x).dump(2) + "\n");
  WriteText(out / "index.html", IndexHtml(x));
  out.Commit();
  PrintSummary(x, out.final_path());
  return failed ? 1 : 0;
}

}  // namespace concord

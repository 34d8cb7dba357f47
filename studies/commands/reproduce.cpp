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

// Theorem 1's conditions on the base scenario (reproduce all): verify/ beside the study.
std::optional<VerificationSummary> WriteVerify(const Study& st, const ReproduceOptions& o, const OutputDir& out) {
  if (!st.verify) return std::nullopt;
  std::cerr << "reproduce: verifying Theorem 1's conditions on the base scenario ...\n";
  CreateFolders(out.path() / "verify");
  LoadOptions options;
  options.shared_sets = o.sets.size();  // judged over the study's runs (PlanStudy)
  return WriteVerification(out.path() / "verify", LoadCommandScenario(st.base, o.sets, options),
                           {{"by", "reproduce all"}}, nullptr);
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

}  // namespace

int RunReproduce(const ReproduceOptions& o) {
  const std::string base =
      o.scenario.empty() ? (fs::path(SourceDir()) / "data/paper/scenario.yaml").string() : o.scenario;
  // Every run's scenario is validated before anything is written.
  const MemoryLimit limit = UseMaxMemory(o.max_memory);
  Study st = PlanStudy(ParseStudyScope(o.what), base, o.sets);
  CheckMemory("reproduce", EstimateReproduce(st), limit);
  RequireGnuplot(o, st);
  OutputDir out(o.out, o.force, "reproduce");
  const int failed = RunAndWriteRuns(st, out, o.plots);
  ReproduceIndex x;
  x.study = &st;
  x.root = out.path();
  x.tables = WriteTables(st, out);
  x.claims = WriteClaims(st, out);
  x.assumptions = WriteAssumptions(st, out);
  x.figures = WriteFigures(st, out);
  x.verify = WriteVerify(st, o, out);
  WriteText(out / "reproduce.json", ReproduceJson(o, x).dump(2) + "\n");
  WriteText(out / "index.html", IndexHtml(x));
  out.Commit();
  PrintSummary(x, out.final_path());
  return failed ? 1 : 0;
}

}  // namespace concord

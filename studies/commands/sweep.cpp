// concord sweep: every point of a spec, in threads and over MPI ranks, journalled so that a killed
// sweep resumes (studies/sweep/journal.h); results ordered by point index whatever the order of
// completion. spec -> plan -> journal -> run (threads, ranks) -> outputs: the outputs are written
// through OutputDir (temporary folder renamed into place) and the journal folder is then removed.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "lib/scenario/scenario.h"
#include "lib/scenario/yaml_reader.h"
#include "solvers/common/errors.h"
#include "solvers/common/names.h"
#include "studies/commands/commands.h"
#include "studies/common/load_scenario.h"
#include "studies/common/output_dir.h"
#include "studies/common/progress.h"
#include "studies/common/resources.h"
#include "studies/common/warnings.h"
#include "studies/report/plots.h"
#include "studies/sweep/cluster.h"
#include "studies/sweep/columns.h"
#include "studies/sweep/journal.h"
#include "studies/sweep/outputs.h"
#include "studies/sweep/point.h"
#include "studies/sweep/report.h"
#include "studies/sweep/runner.h"
#include "studies/sweep/spec.h"
#include "studies/sweep/status.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

// The spec read and expanded, the base scenario loaded, the columns known. Every rank makes the
// same plan; a bad spec fails on every rank.
struct SweepPlan {
  SweepSpec spec;
  std::vector<SweepPoint> points;
  YAML::Node base_root;  // the base scenario as read
  Scenario base;
  std::vector<std::string> columns;
  bool plots = false;  // heat maps drawn
  std::vector<NamedRun> kinds;  // the first point of each kind (RefuseSetsNoPointUses): the warnings
};

// Each heat map's value and boundary must be a column of results.csv.
void CheckHeatmapColumns(const SweepPlan& plan, const std::string& spec_file) {
  const auto& columns = plan.columns;
  for (std::size_t k = 0; k < plan.spec.heatmaps.size(); ++k) {
    const auto& h = plan.spec.heatmaps[k];
    for (const auto* c : {&h.value, &h.boundary}) {
      if (c->empty() || std::find(columns.begin(), columns.end(), *c) != columns.end()) continue;
      const std::string near = NearestName(*c, columns);
      throw InputError(spec_file, fmt::format("heatmaps[{}].{}", k + 1, c == &h.value ? "value" : "boundary"),
                       fmt::format("'{}' is not a results.csv column{}", *c,
                                   near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  }
}

SweepPlan PlanSweep(const SweepOptions& o) {
  SweepPlan plan;
  plan.spec = LoadSweepSpec(o.spec);
  if (o.jobs < 1 || o.jobs > 1024) throw InputError(fmt::format("--jobs {}", o.jobs), "", "expected 1..1024 threads");
  plan.points = ExpandPoints(plan.spec);
  if (plan.points.empty()) throw InputError(o.spec, "axes", "the spec has no points");
  plan.base_root = LoadYamlFile(plan.spec.base);
  plan.kinds = RefuseSetsNoPointUses(plan.spec, plan.points, plan.base_root);
  LoadOptions shared;  // a set is judged over the points (above), not on the base alone
  shared.shared_sets = kAllSetsShared;
  plan.base = ParseCommandScenario(plan.base_root, plan.spec.base, plan.spec.sets, shared);
  plan.columns = SweepColumns(plan.spec, plan.base.followers());
  CheckHeatmapColumns(plan, o.spec);
  plan.plots = o.plots && !plan.spec.heatmaps.empty();
  if (plan.plots && !GnuplotAvailable())
    throw InputError("sweep", "heatmaps", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); "
                                          "remove the heat maps or pass --no-plots");
  return plan;
}

// The heaviest of the base, the first and the last point (axes vary the sizes monotonically in
// practice: agents.n, output.dt, horizon), with o.jobs of them at once. A point that does not
// load is that point's failure later, not the spec's.
MemoryEstimate EstimateSweep(const SweepPlan& plan, int jobs) {
  MemoryEstimate heaviest;
  const auto consider = [&](const Scenario& s) {
    MemoryEstimate e = EstimateSweepCommand(s, plan.points.size(), jobs, plan.spec.analysis_dt);
    if (e.bytes() > heaviest.bytes()) heaviest = std::move(e);
  };
  consider(plan.base);
  for (const SweepPoint* p : {&plan.points.front(), &plan.points.back()}) {
    try {
      LoadOptions shared;
      shared.shared_sets = kAllSetsShared;
      consider(ParseScenario(plan.base_root, plan.spec.base, p->sets, shared));
    } catch (const InputError&) {
    }
  }
  return heaviest;
}

// Bounds of what a sweep writes per cell and per point (docs/errors.md, "Disk"): a results.csv
// cell is a number at its longest (or a law, a status); a results.jsonl cell adds its key and
// punctuation; a failed point's reason (an error message) is bounded apart; a summary.html cell
// adds its <td></td>.
constexpr double kCsvCellBytes = kLongestNumberBytes + 1;
constexpr double kJsonCellBytes = kLongestNumberBytes + 64 + 6;
constexpr double kHtmlCellBytes = kLongestNumberBytes + 10;
constexpr double kReasonBytes = 1024.0;
constexpr double kTimingRowBytes = 64.0;
// A heat map's .gp, .dat files and SVG frame, and per point its cell in the .dat files and the SVG.
constexpr double kHeatmapFixedBytes = 32.0 * 1024;
constexpr double kHeatmapPerPointBytes = 512.0;
// sweep.json and summary.html's fixed parts, and per column its definition in both.
constexpr double kSweepFixedBytes = 32.0 * 1024;
constexpr double kSweepPerColumnBytes = 256.0;

// What a sweep writes: per point its row of results.csv, results.jsonl, timings.csv, summary.html
// and its journal line (in DIR's journal folder until the end), and with robot files its
// robots/point_<i>.csv; the heat maps (inlined again in summary.html) and sweep.json.
MemoryEstimate EstimateSweepOutput(const SweepPlan& plan) {
  const double P = static_cast<double>(plan.points.size()), C = static_cast<double>(plan.columns.size());
  const int N = plan.base.followers();
  MemoryEstimate e;
  e.Add(fmt::format("results.csv ({:.4g} points x {:.4g} columns)", P, C), P * (C * kCsvCellBytes + kReasonBytes) + C * 64);
  e.Add("results.jsonl", P * (C * kJsonCellBytes + kReasonBytes));
  e.Add("the journal", P * (C * kJsonCellBytes + kReasonBytes));
  e.Add("summary.html's rows and timings.csv", P * (C * kHtmlCellBytes + kReasonBytes + kTimingRowBytes));
  if (RobotFiles(plan.spec, N)) {
    SweepSpec columns = plan.spec;
    columns.per_robot = PerRobotLayout::kColumns;
    const double per_robot = static_cast<double>(SweepColumns(columns, 1).size() - SweepColumns(columns, 0).size());
    e.Add(fmt::format("robots/ ({:.4g} points x {} robots)", P, N), P * (N * (per_robot + 1) * kCsvCellBytes + per_robot * 64));
  }
  if (plan.plots)
    e.Add("heat maps, inlined in summary.html",
          2 * static_cast<double>(plan.spec.heatmaps.size()) * (kHeatmapFixedBytes + P * kHeatmapPerPointBytes));
  e.Add("sweep.json and summary.html", kSweepFixedBytes + C * kSweepPerColumnBytes);
  return e;
}

// The file the base's gains come from (a gains file, or a gains family's designs): in the fingerprint.
std::string GainsSourceFile(const Scenario& base) {
  return base.gains_file.empty() && base.gains_family ? base.gains_family->file : base.gains_file;
}

// Rank 0 checks DIR and finds or starts the journal; its verdict (0, or the exit code it reports)
// reaches every rank.
int OpenJournalOnRoot(const Cluster& cluster, const SweepOptions& o, const SweepPlan& plan, SweepJournal& journal) {
  std::vector<int> status = {0};
  if (cluster.rank() == 0) {
    try {
      OpenSweepJournal({o.out, o.spec, o.force, o.resume,
                        SweepFingerprint(plan.spec, plan.points, plan.columns, GainsSourceFile(plan.base)),
                        plan.columns.size(), plan.points.size()},
                       journal);
    } catch (const std::exception& e) {  // 2 bad input, 1 a journal that cannot be written
      status = {ExitCode(e)};
      cluster.Broadcast(status);
      throw;
    } catch (...) {
      status = {3};
      cluster.Broadcast(status);
      throw;
    }
  }
  cluster.Broadcast(status);
  return status[0];
}

// Points a resumed journal holds already, on every rank.
std::set<int> DoneEverywhere(const Cluster& cluster, const SweepJournal& journal) {
  std::vector<int> ids;
  for (const auto& [i, e] : journal.done) ids.push_back(i);
  cluster.Broadcast(ids);
  return {ids.begin(), ids.end()};
}

std::unique_ptr<Progress> StartProgress(const Cluster& cluster, const SweepOptions& o, const SweepPlan& plan,
                                        const SweepShare& share, std::size_t done) {
  if (cluster.rank() != 0 || o.quiet) return nullptr;
  std::cerr << fmt::format("sweep {}: {} points ({} to run{}{}), {} thread{}{}\n", plan.spec.name, plan.points.size(),
                           share.todo, done == 0 ? "" : fmt::format(", {} done before", done),
                           plan.spec.gains == GainsPolicy::kResynthesise ? ", gains re-synthesised per point" : "", o.jobs,
                           o.jobs > 1 ? "s" : "",
                           cluster.distributed() ? fmt::format(" on each of {} MPI ranks", cluster.size()) : "");
  return std::make_unique<Progress>("sweep", plan.points.size(), done);
}

// On rank 0, every point done: the outputs, then the journal folder goes.
int WriteOutputs(const Cluster& cluster, const SweepOptions& o, const SweepPlan& plan, const SweepJournal& journal) {
  if (journal.done.size() != plan.points.size())
    throw std::runtime_error(fmt::format("{} of {} points have results", journal.done.size(), plan.points.size()));
  std::vector<JournalEntry> entries;
  std::vector<SweepPointResult> results;
  for (const auto& [i, e] : journal.done) {
    entries.push_back(e);
    results.push_back(e.result);
  }
  OutputDir out(o.out, o.force, "sweep");
  const SweepTotals totals = WriteSweepResults(out.path(), plan.columns, entries);
  const fs::path robots = journal.partial / "robots";
  if (RobotFiles(plan.spec, plan.base.followers()) && fs::exists(robots)) RenamePath(robots, out / "robots");
  SweepRunRecord record{o.spec, plan.points.size(), o.jobs, cluster.size(), o.resume, o.force, o.plots};
  record.robot_files = RobotFiles(plan.spec, plan.base.followers());
  WriteText(out / "sweep.json", SweepJson(plan.spec, record, totals.counts, plan.columns, plan.base).dump(2) + "\n");
  WriteSweepReport(out.path(), plan.spec, plan.columns, results, plan.plots);
  out.Commit();
  std::error_code ec;
  fs::remove_all(journal.partial, ec);
  if (!o.quiet)
    std::cout << fmt::format("sweep {}: {} points: {} ok, {} diverged, {} failed ({:.3g} s of point time)\n"
                             "results: {}\nsummary: {}\n",
                             plan.spec.name, results.size(), totals.counts[PointStatus::kOk],
                             totals.counts[PointStatus::kDiverged], totals.counts[PointStatus::kFailed], totals.wall_s,
                             (out.final_path() / "results.csv").string(), (out.final_path() / "summary.html").string());
  return 0;
}

int RunSweepOn(const Cluster& cluster, const SweepOptions& o) {
  const MemoryLimit limit = UseMaxMemory(o.max_memory);
  const SweepPlan plan = PlanSweep(o);
  CheckMemory("sweep", EstimateSweep(plan, o.jobs), limit);
  CheckDisk("sweep", EstimateSweepOutput(plan), ParseMaxDisk(o.max_disk, o.out), plan.base);
  SweepContext ctx;
  ctx.spec = &plan.spec;
  ctx.base_root = plan.base_root;
  ctx.followers = plan.base.followers();
  ctx.run_progress = !o.quiet;
  SweepJournal journal;
  if (const int status = OpenJournalOnRoot(cluster, o, plan, journal)) return status;  // rank 0 reports
  if (cluster.rank() == 0) PrintWarnings(WarningsOfRuns(plan.kinds, "point", /*every=*/false));
  const SweepShare share = ShareOfRank(plan.points, DoneEverywhere(cluster, journal), cluster);
  std::unique_ptr<Progress> progress = StartProgress(cluster, o, plan, share, journal.done.size());
  RunShare(cluster, ctx, share, o.jobs, plan.columns.size(), plan.points.size(),
           [&](const JournalEntry& e, const std::string& line) {
             if (e.result.robots_csv.empty()) {
               journal.file.Append(line);
               journal.done[e.result.index] = e;
             } else {  // the per-robot table to its file first: a journalled point has its file
               const fs::path file = JournalRobotsCsv(journal.partial, e.result.index);
               CreateFolders(file.parent_path());
               WriteText(file, e.result.robots_csv);
               JournalEntry kept = e;
               kept.result.robots_csv.clear();
               journal.file.Append(JournalLine(kept.result, kept.rank));
               journal.done[e.result.index] = std::move(kept);
             }
             if (progress) progress->Tick(e.result.status);
           });
  if (cluster.rank() != 0) return 0;
  if (progress) progress->Finish();
  journal.file.Close();
  return WriteOutputs(cluster, o, plan, journal);
}

}  // namespace

int RunSweep(const SweepOptions& o) {
  Cluster cluster;  // MPI_Init only under a launcher
  if (cluster.rank() == 0) return RunSweepOn(cluster, o);
  try {
    return RunSweepOn(cluster, o);
  } catch (const InputError&) {
    return 2;  // every rank reads the spec; rank 0 reports what is wrong with it
  }
}

}  // namespace concord

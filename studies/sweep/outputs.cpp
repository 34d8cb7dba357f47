#include "studies/sweep/outputs.h"

#include <fmt/format.h>

#include "studies/common/common.h"
#include "studies/common/output_dir.h"
#include "studies/sweep/columns.h"
#include "studies/sweep/point.h"

namespace concord {

namespace fs = std::filesystem;

SweepTotals WriteSweepResults(const fs::path& dir, const std::vector<std::string>& columns,
                              const std::vector<JournalEntry>& entries) {
  std::string csv = CsvLine(columns) + "\n", jsonl, timings = "index,status,wall_s,rank\n";
  SweepTotals totals;
  for (const auto& [r, rank] : entries) {
    csv += CsvLine(r.cells) + "\n";
    jsonl += r.json + "\n";
    timings += fmt::format("{},{},{:.6f},{}\n", r.index, ToString(r.status), r.wall_s, rank);
    totals.counts.Add(r.status);
    totals.wall_s += r.wall_s;
  }
  WriteText(dir / "results.csv", csv);
  WriteText(dir / "results.jsonl", jsonl);
  WriteText(dir / "timings.csv", timings);
  return totals;
}

namespace {

nlohmann::json AxesJson(const SweepSpec& spec) {
  nlohmann::json axes = nlohmann::json::array();
  for (const auto& a : spec.axes)
    axes.push_back({{"key", a.key}, {"kind", ToString(a.kind)}, {"values", a.values}, {"from", a.from}, {"to", a.to},
                    {"n", a.n}, {"scale", ToString(a.scale)}});
  return axes;
}

nlohmann::json SynthesisJson(const SweepSynthesis& s) {
  return {{"form", s.form},       {"objective", s.objective}, {"qmin", s.qmin},
          {"epsilon", s.epsilon}, {"normalise", s.normalise}, {"backend", s.backend},
          {"gain_convention", s.gain_convention}};
}

nlohmann::json FilesJson(bool robot_files) {
  nlohmann::json files = {
      {"results.csv", "one row per point, ordered by index; numbers written with 17 significant digits"},
      {"results.jsonl", "one JSON object per point, same order"},
      {"timings.csv", "wall time per point (not part of the results, so results compare bit for bit)"},
      {"heatmaps/", "SVG heat maps with their .dat and gnuplot .gp"},
      {"summary.html", "self-contained summary page"}};
  if (robot_files) files["robots/"] = "point_<index>.csv: one row per robot, the per-robot metrics of each point";
  return files;
}

}  // namespace

nlohmann::json SweepJson(const SweepSpec& spec, const SweepRunRecord& run, const StatusCounts& counts,
                         const std::vector<std::string>& columns, const Scenario& base) {
  nlohmann::json j = {{"schema", "concord.sweep/1"},
          {"name", spec.name},
          {"description", spec.description},
          {"spec_file", fs::absolute(run.spec_file).lexically_normal().string()},
          {"spec", YamlToJson(spec.yaml)},
          {"base", spec.base},
          {"laws", spec.laws},
          {"axes", AxesJson(spec)},
          {"sets", spec.sets},
          {"samples", {{"method", ToString(spec.samples.method)}, {"n", spec.samples.n}}},
          {"seed", spec.seed},
          {"gains", ToString(spec.gains)},
          {"synthesis", SynthesisJson(spec.synthesis)},
          {"divergence_threshold", spec.divergence_threshold},
          {"analysis_dt", spec.analysis_dt},
          {"points", run.points},
          {"status_counts", counts.ToJson()},
          {"columns", columns},
          {"column_definitions", SweepColumnDefinitions(run.robot_files)},
          {"files", FilesJson(run.robot_files)},
          {"options", {{"jobs", run.jobs}, {"ranks", run.ranks}, {"resume", run.resume}, {"force", run.force},
                       {"plots", run.plots}}},
          {"base_scenario", ToJson(base)},
          {"versions", VersionsJson()}};
  if (spec.per_robot != PerRobotLayout::kAuto || run.robot_files)  // absent for the sweeps before the key
    j["per_robot"] = run.robot_files ? "files" : "columns";
  return j;
}

}  // namespace concord

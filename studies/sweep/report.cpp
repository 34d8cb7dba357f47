#include "studies/sweep/report.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "studies/common/common.h"
#include "studies/common/output_dir.h"
#include "studies/report/html.h"
#include "studies/sweep/heatmap.h"
#include "studies/sweep/status.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

// At most this many points in the page's table (results.csv holds every one), and this many of
// an axis's values in its row.
constexpr std::size_t kShownPoints = 500, kShownValues = 12;

using ColumnIndex = std::function<std::size_t(const std::string&)>;

std::string Head(const SweepSpec& spec, std::size_t points, bool robot_files) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<title>concord sweep: " + HtmlEscape(spec.name) + "</title>\n<style>\n";
  h += "body{font-family:sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222}\n";
  h += "table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}td,th{border:1px solid #ccc;padding:3px 7px;text-align:right}\n";
  h += "th{background:#f0f0f0}td.l,th.l{text-align:left}.ok{background:#e3f4e3}.diverged{background:#fde2c8}.failed{background:#f8d0d0}\n";
  h += "figure{margin:1em 0}figure svg{width:100%;height:auto}figcaption{font-size:0.9em;color:#444}\n";
  h += ".wrap{overflow-x:auto}\n</style></head><body>\n";
  h += "<h1>Sweep " + HtmlEscape(spec.name) + "</h1>\n";
  if (!spec.description.empty()) h += "<p>" + HtmlEscape(spec.description) + "</p>\n";
  h += fmt::format("<p>{} points on base scenario <code>{}</code>; gains {}; seed {}. Files: "
                   "<code>results.csv</code>, <code>results.jsonl</code>, <code>timings.csv</code>, "
                   "<code>sweep.json</code>, <code>heatmaps/</code>{}.</p>\n",
                   points, HtmlEscape(spec.base), HtmlEscape(ToString(spec.gains)), spec.seed,
                   robot_files ? ", <code>robots/</code> (each point's per-robot metrics)" : "");
  return h;
}

// An axis's values, short (results.csv has every digit).
std::string AxisValues(const SweepSpec& spec, const SweepAxis& a) {
  if (a.kind == AxisKind::kSampled)
    return fmt::format("{} samples ({}, {} scale) in [{}, {}]", spec.samples.n, ToString(spec.samples.method), ToString(a.scale), a.from,
                       a.to);
  std::string vals;
  for (std::size_t k = 0; k < a.values.size() && k < kShownValues; ++k) {
    const double v = CellNumber(a.values[k]);
    vals += (k ? ", " : "") + (std::isfinite(v) ? fmt::format("{:.6g}", v) : a.values[k]);
  }
  if (a.values.size() > kShownValues) vals += fmt::format(", ... ({} values)", a.values.size());
  return vals;
}

std::string AxesTable(const SweepSpec& spec) {
  std::string h = "<h2>Axes</h2>\n<table><tr><th class=l>key</th><th class=l>kind</th><th class=l>values</th></tr>\n";
  for (const auto& a : spec.axes)
    h += "<tr><td class=l><code>" + HtmlEscape(a.key) + "</code></td><td class=l>" +
         HtmlEscape(ToString(a.kind) + (a.kind == AxisKind::kRange ? " (" + std::string(ToString(a.scale)) + ")" : "")) + "</td><td class=l>" +
         HtmlEscape(AxisValues(spec, a)) + "</td></tr>\n";
  return h + "</table>\n";
}

// Per law: the points of each status, those the margin of (20) certifies, those with V-dot <= 0.
std::string OutcomeTable(const std::vector<SweepPointResult>& results, const ColumnIndex& col) {
  struct Outcome {
    StatusCounts counts;
    int certified = 0, vdot_ok = 0;
  };
  std::map<std::string, Outcome> by_law;
  for (const auto& r : results) {
    Outcome& o = by_law[r.cells[col("law")]];
    o.counts.Add(r.status);
    o.certified += CellNumber(r.cells[col("margin_min")]) > 0;
    o.vdot_ok += CellNumber(r.cells[col("vdot_nonpositive_fraction")]) == 1.0;
  }
  std::string h = "<h2>Outcome per law</h2>\n<table><tr><th class=l>law</th><th>ok</th><th>diverged</th><th>failed</th>"
                  "<th>margin of (20) &gt; 0 throughout</th><th>V&#775; &le; 0 throughout</th></tr>\n";
  for (const auto& [law, o] : by_law)
    h += fmt::format("<tr><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                     HtmlEscape(law), o.counts[PointStatus::kOk], o.counts[PointStatus::kDiverged],
                     o.counts[PointStatus::kFailed], o.certified, o.vdot_ok);
  return h + "</table>\n";
}

std::string HeatmapSection(const SweepSpec& spec, const std::vector<HeatmapOutcome>& maps, bool plots) {
  if (spec.heatmaps.empty()) return "";
  std::string h = "<h2>Heat maps</h2>\n";
  if (!plots) h += "<p>Not drawn (--no-plots).</p>\n";
  for (const auto& m : maps)
    h += "<figure>" + m.svg + "<figcaption>" + HtmlEscape(m.caption) +
         (m.note.empty() ? "" : " (" + HtmlEscape(m.note) + ")") +
         (m.svg.empty() ? "" : " &mdash; data and script: <code>heatmaps/" + HtmlEscape(m.name) + ".dat</code>, <code>.gp</code>") +
         "</figcaption></figure>\n";
  return h;
}

std::string PointsTable(const SweepSpec& spec, const std::vector<SweepPointResult>& results, const ColumnIndex& col) {
  std::vector<std::string> show = {"index", "law"};
  for (const auto& a : spec.axes) show.push_back(a.key);
  for (const char* c : {"status", "diverged_time", "margin_min", "vdot_nonpositive_fraction", "ise_sum", "peak_u_max",
                        "static_holds", "r_LG_eig_margin", "reason"})
    show.push_back(c);
  std::string h = fmt::format("<h2>Points</h2>\n<p>{}</p>\n<div class=wrap><table><tr>",
                              results.size() > kShownPoints
                                  ? fmt::format("The first {} points; results.csv holds every one.", kShownPoints)
                                  : std::string("Every point."));
  for (const auto& c : show) h += "<th" + std::string(c == "reason" ? " class=l" : "") + ">" + HtmlEscape(c) + "</th>";
  h += "</tr>\n";
  for (std::size_t k = 0; k < results.size() && k < kShownPoints; ++k) {
    const auto& r = results[k];
    h += "<tr class=" + HtmlEscape(ToString(r.status)) + ">";
    for (const auto& c : show) {
      std::string v = r.cells[col(c)];
      const double d = CellNumber(v);
      if (std::isfinite(d) && c != "index" && v.size() > 10) v = fmt::format("{:.6g}", d);
      h += "<td" + std::string(c == "reason" || c == "law" ? " class=l" : "") + ">" + HtmlEscape(v) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table></div>\n";
}

std::string Foot() {
  return "<p style=\"font-size:0.85em;color:#666\">concord " + HtmlEscape(ConcordVersion()) +
         ". Margin of (20): the negated right-hand side of the bound, positive where it certifies V&#775; &le; 0 "
         "(README, verify).</p>\n</body></html>\n";
}

}  // namespace

void WriteSweepReport(const fs::path& dir, const SweepSpec& spec, const std::vector<std::string>& columns,
                      const std::vector<SweepPointResult>& results, bool plots) {
  std::vector<HeatmapOutcome> maps;
  if (plots) {
    CreateFolders(dir / "heatmaps");
    for (std::size_t k = 0; k < spec.heatmaps.size(); ++k)
      maps.push_back(WriteHeatmap(dir / "heatmaps", spec, columns, results, spec.heatmaps[k], k));
  }
  const ColumnIndex col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  WriteText(dir / "summary.html", Head(spec, results.size(), std::find(columns.begin(), columns.end(), "robots_csv") != columns.end()) + AxesTable(spec) + OutcomeTable(results, col) +
                                      HeatmapSection(spec, maps, plots) + PointsTable(spec, results, col) + Foot());
}

}  // namespace concord

#include "studies/sweep/report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "studies/common/common.h"
#include "studies/report/html.h"
#include "studies/common/output_dir.h"
#include "studies/report/plots.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

std::string GpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

double Value(const std::string& cell) {
  if (cell.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() ? v : NAN;
}

struct HeatmapOutcome {
  std::string name, caption, svg, note;
};

HeatmapOutcome WriteHeatmap(const fs::path& dir, const SweepSpec& spec, const std::vector<std::string>& columns,
                            const std::vector<SweepPointResult>& results, const SweepHeatmap& h, std::size_t k) {
  HeatmapOutcome out;
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  const std::string law = h.law.empty() ? spec.laws.front() : h.law;
  auto sanitize = [](std::string s) {
    for (char& c : s)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
  };
  out.name = fmt::format("heatmap{}_{}_{}_{}", k + 1, sanitize(h.value), sanitize(h.x), sanitize(h.y));
  const SweepAxis* ax = nullptr;
  const SweepAxis* ay = nullptr;
  std::string fixed;
  std::map<std::size_t, std::string> others;  // other grid axes held at their first value
  for (const auto& a : spec.axes) {
    if (a.key == h.x) ax = &a;
    else if (a.key == h.y) ay = &a;
    else if (a.kind != "sampled") {
      others[col(a.key)] = a.values.front();
      fixed += fmt::format(", {} = {}", a.key, a.values.front());
    }
  }
  const bool scatter = ax->kind == "sampled" || ay->kind == "sampled";
  const std::size_t cx = col(h.x), cy = col(h.y), cv = col(h.value), claw = col("law");
  const std::size_t cb = h.boundary.empty() ? columns.size() : col(h.boundary);
  std::vector<const SweepPointResult*> sel;
  // A diverged or failed point's metrics cover only part of the run: it gets no colour, a cross.
  std::string not_ok = fmt::format("# {}\t{}\tstatus\n", h.x, h.y);
  std::size_t n_not_ok = 0;
  for (const auto& r : results) {
    if (r.cells[claw] != law) continue;
    bool keep = true;
    for (const auto& [c, v] : others) keep = keep && r.cells[c] == v;
    if (!keep) continue;
    if (r.status == "ok") {
      sel.push_back(&r);
    } else {
      not_ok += fmt::format("{}\t{}\t{}\n", r.cells[cx], r.cells[cy], r.status);
      ++n_not_ok;
    }
  }
  out.caption = fmt::format("{} over {} and {} (law {}{}){}", h.value, h.x, h.y, law, fixed,
                            h.boundary.empty() ? "" : fmt::format("; black line: {} = {:g}, where the condition "
                                                                  "stops holding", h.boundary, h.level));
  std::string data = fmt::format("# {}\t{}\t{}\t{}\n", h.x, h.y, h.value, h.boundary.empty() ? "-" : h.boundary);
  std::string cells = fmt::format("# {}\t{}\tx_low\tx_high\ty_low\ty_high\t{}\n", h.x, h.y, h.value);
  std::pair<double, double> cell_x{NAN, NAN}, cell_y{NAN, NAN};  // the cells' extent
  if (scatter) {
    for (const auto* r : sel)
      data += fmt::format("{}\t{}\t{}\t{}\n", r->cells[cx], r->cells[cy], ExactNumber(Value(r->cells[cv])),
                          cb < columns.size() ? ExactNumber(Value(r->cells[cb])) : "NaN");
  } else {
    if (ax->values.size() < 2 || ay->values.size() < 2) {
      out.note = "a heat map needs at least two values on each axis";
      return out;
    }
    // Grid blocks: one per x value, y varying inside (gnuplot's grid format, for the contour), and
    // one cell per point centred on it, reaching halfway to its neighbours (geometric halfway on a
    // log axis), so every colour is a point's own value.
    std::map<std::pair<std::string, std::string>, const SweepPointResult*> at;
    for (const auto* r : sel) at[{r->cells[cx], r->cells[cy]}] = r;
    auto edges = [](const SweepAxis& a) {
      std::vector<double> v;
      for (const auto& s : a.values) v.push_back(Value(s));
      const bool lg = a.scale == "log";
      auto mid = [&](double p, double q) { return lg ? std::sqrt(p * q) : 0.5 * (p + q); };
      std::vector<double> e(v.size() + 1);
      for (std::size_t k = 1; k < v.size(); ++k) e[k] = mid(v[k - 1], v[k]);
      e[0] = lg ? v[0] * v[0] / e[1] : 2 * v[0] - e[1];
      e[v.size()] = lg ? v.back() * v.back() / e[v.size() - 1] : 2 * v.back() - e[v.size() - 1];
      return e;
    };
    const std::vector<double> ex = edges(*ax), ey = edges(*ay);
    cell_x = {ex.front(), ex.back()};
    cell_y = {ey.front(), ey.back()};
    for (std::size_t i = 0; i < ax->values.size(); ++i) {
      const std::string& xv = ax->values[i];
      for (std::size_t j = 0; j < ay->values.size(); ++j) {
        const std::string& yv = ay->values[j];
        auto it = at.find({xv, yv});
        const double v = it == at.end() ? NAN : Value(it->second->cells[cv]);
        const double b = it == at.end() || cb >= columns.size() ? NAN : Value(it->second->cells[cb]);
        data += fmt::format("{}\t{}\t{}\t{}\n", xv, yv, std::isfinite(v) ? ExactNumber(v) : "NaN",
                            std::isfinite(b) ? ExactNumber(b) : "NaN");
        if (std::isfinite(v))
          cells += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\n", xv, yv, ExactNumber(ex[i]), ExactNumber(ex[i + 1]),
                               ExactNumber(ey[j]), ExactNumber(ey[j + 1]), ExactNumber(v));
      }
      data += "\n";
    }
  }
  WriteText(dir / (out.name + ".dat"), data);
  if (!scatter) WriteText(dir / (out.name + ".cells.dat"), cells);
  const std::string nfile = out.name + ".not_ok.dat";
  if (n_not_ok) WriteText(dir / nfile, not_ok);
  const std::string not_ok_plot =
      n_not_ok ? ", \\\n     " + GpQuote(nfile) + " using 1:2 with points pt 2 ps 1.2 lw 2 lc rgb 'black' title " +
                     GpQuote("diverged or failed (no value)")
               : std::string();
  if (n_not_ok) out.caption += fmt::format("; crosses: {} diverged or failed points, left without a colour", n_not_ok);
  std::string gp = "# concord sweep heat map: edit and run `gnuplot " + out.name + ".gp` in this folder.\n";
  gp += "set terminal svg size 900,680 dynamic enhanced font 'sans,13' background rgb 'white'\n";
  gp += "set output " + GpQuote(out.name + ".svg") + "\n";
  gp += "set title " + GpQuote(fmt::format("{} (law {}{})", h.value, law, fixed)) + " noenhanced\n";
  gp += "set xlabel " + GpQuote(h.x) + " noenhanced\nset ylabel " + GpQuote(h.y) + " noenhanced\n";
  gp += "set datafile missing 'NaN'\nset key outside top center horizontal noenhanced\n";
  gp += "set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')\n";
  if (ax->scale == "log") gp += "set logscale x\n";
  if (ay->scale == "log") gp += "set logscale y\n";
  auto bounds = [](const SweepAxis& a) {
    if (a.kind == "sampled") return std::make_pair(a.from, a.to);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& v : a.values) {
      lo = std::min(lo, Value(v));
      hi = std::max(hi, Value(v));
    }
    return std::make_pair(lo, hi);
  };
  // The colour range of the value alone (the point markers and the boundary sit at z = 0).
  double vlo = INFINITY, vhi = -INFINITY;
  for (const auto* r : sel) {
    const double v = Value(r->cells[cv]);
    if (std::isfinite(v)) {
      vlo = std::min(vlo, v);
      vhi = std::max(vhi, v);
    }
  }
  if (vlo < vhi) gp += fmt::format("set cbrange [{}:{}]\n", ExactNumber(vlo), ExactNumber(vhi));
  auto [x0, x1] = bounds(*ax);
  auto [y0, y1] = bounds(*ay);
  if (!scatter) {  // show whole cells
    std::tie(x0, x1) = cell_x;
    std::tie(y0, y1) = cell_y;
  }
  if (x0 < x1) gp += fmt::format("set xrange [{}:{}]\n", ExactNumber(x0), ExactNumber(x1));
  if (y0 < y1) gp += fmt::format("set yrange [{}:{}]\n", ExactNumber(y0), ExactNumber(y1));
  if (scatter) {
    gp += fmt::format("plot {} using 1:2:3 with points pt 7 ps 1.3 palette title {}{}\n", GpQuote(out.name + ".dat"),
                      GpQuote(h.value + " (sampled points)"), not_ok_plot);
    if (!h.boundary.empty()) out.note = "sampled axes: no boundary line (the points are not on a grid)";
  } else {
    const std::string bfile = out.name + ".boundary.dat";
    if (!h.boundary.empty()) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto* r : sel) {
        const double b = Value(r->cells[cb]);
        if (std::isfinite(b)) {
          lo = std::min(lo, b);
          hi = std::max(hi, b);
        }
      }
      if (!(lo <= h.level && h.level <= hi))
        out.note = fmt::format("{} is in [{:.6g}, {:.6g}] on this grid, {} the level {:g} everywhere: no boundary to draw",
                               h.boundary, lo, hi, hi < h.level ? "below" : "above", h.level);
    }
    if (!h.boundary.empty()) {
      gp += "# The boundary: the level set of the boundary column (4th), traced by gnuplot's contour.\n";
      gp += "set contour base\nunset surface\nset cntrparam linear\n";
      gp += fmt::format("set cntrparam levels discrete {}\n", ExactNumber(h.level));
      gp += "set table " + GpQuote(bfile) + "\n";
      gp += "splot " + GpQuote(out.name + ".dat") + " using 1:2:4 notitle\n";
      gp += "unset table\nunset contour\nset surface\n";
      gp += "# The cells: one per point, centred on it (" + out.name + ".cells.dat).\n";
    }
    gp += "plot " + GpQuote(out.name + ".cells.dat") +
          " using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder fc palette notitle";
    gp += ", \\\n     " + GpQuote(out.name + ".dat") + " using 1:2 with points pt 7 ps 0.35 lc rgb '#444444' title 'sweep points'";
    if (!h.boundary.empty())
      gp += ", \\\n     " + GpQuote(bfile) +
            fmt::format(" using 1:2 with lines lw 3 lc rgb 'black' title {}",
                        GpQuote(fmt::format("{} = {:g}", h.boundary, h.level)));
    gp += not_ok_plot;
    gp += "\n";
  }
  WriteText(dir / (out.name + ".gp"), gp);
  RunGnuplot(dir, out.name + ".gp");
  out.svg = InlineSvg(dir / (out.name + ".svg"));
  return out;
}

}  // namespace

void WriteSweepReport(const fs::path& dir, const SweepSpec& spec, const std::vector<std::string>& columns,
                      const std::vector<SweepPointResult>& results, bool plots) {
  std::vector<HeatmapOutcome> maps;
  if (plots) {
    fs::create_directories(dir / "heatmaps");
    for (std::size_t k = 0; k < spec.heatmaps.size(); ++k)
      maps.push_back(WriteHeatmap(dir / "heatmaps", spec, columns, results, spec.heatmaps[k], k));
  }
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  std::map<std::string, std::map<std::string, int>> by_law;  // law -> status -> count
  std::map<std::string, int> certified, vdot_ok;
  for (const auto& r : results) {
    const std::string& law = r.cells[col("law")];
    by_law[law][r.status] += 1;
    certified[law] += Value(r.cells[col("margin_min")]) > 0;
    vdot_ok[law] += Value(r.cells[col("vdot_nonpositive_fraction")]) == 1.0;
  }
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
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
                   "<code>sweep.json</code>, <code>heatmaps/</code>.</p>\n",
                   results.size(), HtmlEscape(spec.base), HtmlEscape(spec.gains), spec.seed);
  h += "<h2>Axes</h2>\n<table><tr><th class=l>key</th><th class=l>kind</th><th class=l>values</th></tr>\n";
  for (const auto& a : spec.axes) {
    std::string vals;
    if (a.kind == "sampled") vals = fmt::format("{} samples ({}, {} scale) in [{}, {}]", spec.samples.n, spec.samples.method, a.scale, a.from, a.to);
    else
      for (std::size_t k = 0; k < a.values.size() && k < 12; ++k) {
        const double v = Value(a.values[k]);  // short in the page; results.csv has every digit
        vals += (k ? ", " : "") + (std::isfinite(v) ? fmt::format("{:.6g}", v) : a.values[k]);
      }
    if (a.kind != "sampled" && a.values.size() > 12) vals += fmt::format(", ... ({} values)", a.values.size());
    h += "<tr><td class=l><code>" + HtmlEscape(a.key) + "</code></td><td class=l>" + HtmlEscape(a.kind + (a.kind == "range" ? " (" + a.scale + ")" : "")) +
         "</td><td class=l>" + HtmlEscape(vals) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Outcome per law</h2>\n<table><tr><th class=l>law</th><th>ok</th><th>diverged</th><th>failed</th>"
       "<th>margin of (20) &gt; 0 throughout</th><th>V&#775; &le; 0 throughout</th></tr>\n";
  for (auto& [law, c] : by_law)
    h += fmt::format("<tr><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", HtmlEscape(law),
                     c["ok"], c["diverged"], c["failed"], certified[law], vdot_ok[law]);
  h += "</table>\n";
  if (!spec.heatmaps.empty()) {
    h += "<h2>Heat maps</h2>\n";
    if (!plots) h += "<p>Not drawn (--no-plots).</p>\n";
    for (const auto& m : maps) {
      h += "<figure>" + m.svg + "<figcaption>" + HtmlEscape(m.caption) + (m.note.empty() ? "" : " (" + HtmlEscape(m.note) + ")") +
           (m.svg.empty() ? "" : " &mdash; data and script: <code>heatmaps/" + HtmlEscape(m.name) + ".dat</code>, <code>.gp</code>") +
           "</figcaption></figure>\n";
    }
  }
  // The points (the first 500; results.csv holds them all).
  std::vector<std::string> show = {"index", "law"};
  for (const auto& a : spec.axes) show.push_back(a.key);
  for (const char* c : {"status", "diverged_time", "margin_min", "vdot_nonpositive_fraction", "ise_sum", "peak_u_max",
                        "static_holds", "r_LG_eig_margin", "reason"})
    show.push_back(c);
  h += fmt::format("<h2>Points</h2>\n<p>{}</p>\n<div class=wrap><table><tr>",
                   results.size() > 500 ? "The first 500 points; results.csv holds every one." : "Every point.");
  for (const auto& c : show) h += "<th" + std::string(c == "reason" ? " class=l" : "") + ">" + HtmlEscape(c) + "</th>";
  h += "</tr>\n";
  for (std::size_t k = 0; k < results.size() && k < 500; ++k) {
    const auto& r = results[k];
    h += "<tr class=" + HtmlEscape(r.status) + ">";
    for (const auto& c : show) {
      std::string v = r.cells[col(c)];
      const double d = Value(v);
      if (std::isfinite(d) && c != "index" && v.size() > 10) v = fmt::format("{:.6g}", d);
      h += "<td" + std::string(c == "reason" || c == "law" ? " class=l" : "") + ">" + HtmlEscape(v) + "</td>";
    }
    h += "</tr>\n";
  }
  h += "</table></div>\n<p style=\"font-size:0.85em;color:#666\">concord " + HtmlEscape(ConcordVersion()) +
       ". Margin of (20): the negated right-hand side of the bound, positive where it certifies V&#775; &le; 0 "
       "(README, verify).</p>\n</body></html>\n";
  WriteText(dir / "summary.html", h);
}

}  // namespace concord

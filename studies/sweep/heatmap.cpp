#include "studies/sweep/heatmap.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "studies/common/output_dir.h"
#include "studies/report/html.h"
#include "studies/report/plots.h"
#include "studies/sweep/status.h"

namespace concord {

namespace fs = std::filesystem;

double CellNumber(const std::string& cell) {
  if (cell.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() ? v : NAN;
}

std::vector<double> CellEdges(const SweepAxis& a) {
  std::vector<double> v;
  for (const auto& s : a.values) v.push_back(CellNumber(s));
  const bool lg = a.scale == AxisScale::kLog;
  auto mid = [&](double p, double q) { return lg ? std::sqrt(p * q) : 0.5 * (p + q); };
  std::vector<double> e(v.size() + 1);
  for (std::size_t k = 1; k < v.size(); ++k) e[k] = mid(v[k - 1], v[k]);
  e[0] = lg ? v[0] * v[0] / e[1] : 2 * v[0] - e[1];
  e[v.size()] = lg ? v.back() * v.back() / e[v.size() - 1] : 2 * v.back() - e[v.size() - 1];
  return e;
}

namespace {

using Range = std::pair<double, double>;

std::string GpQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string Sanitize(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// The points a heat map draws and where their values sit in a results row.
struct Selection {
  std::string law;
  std::string fixed;  // ", key = value" of each other grid axis, held at its first value
  const SweepAxis* ax = nullptr;
  const SweepAxis* ay = nullptr;
  bool scatter = false;  // a sampled axis: points, not a grid
  std::size_t cx = 0, cy = 0, cv = 0;
  std::size_t cb = 0;     // the boundary column; columns.size() when there is none
  bool has_boundary = false;
  std::vector<const SweepPointResult*> ok, not_ok;
};

Selection Select(const SweepSpec& spec, const std::vector<std::string>& columns,
                 const std::vector<SweepPointResult>& results, const SweepHeatmap& h) {
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  Selection s;
  s.law = h.law.empty() ? spec.laws.front() : h.law;
  std::map<std::size_t, std::string> others;  // column -> the value held
  for (const auto& a : spec.axes) {
    if (a.key == h.x) s.ax = &a;
    else if (a.key == h.y) s.ay = &a;
    else if (a.kind != AxisKind::kSampled) {
      others[col(a.key)] = a.values.front();
      s.fixed += fmt::format(", {} = {}", a.key, a.values.front());
    }
  }
  s.scatter = s.ax->kind == AxisKind::kSampled || s.ay->kind == AxisKind::kSampled;
  s.cx = col(h.x);
  s.cy = col(h.y);
  s.cv = col(h.value);
  s.has_boundary = !h.boundary.empty();
  s.cb = s.has_boundary ? col(h.boundary) : columns.size();
  const std::size_t claw = col("law");
  for (const auto& r : results) {
    if (r.cells[claw] != s.law) continue;
    bool keep = true;
    for (const auto& [c, v] : others) keep = keep && r.cells[c] == v;
    if (!keep) continue;
    (r.status == PointStatus::kOk ? s.ok : s.not_ok).push_back(&r);
  }
  return s;
}

std::string Caption(const Selection& s, const SweepHeatmap& h) {
  return fmt::format("{} over {} and {} (law {}{}){}", h.value, h.x, h.y, s.law, s.fixed,
                     h.boundary.empty() ? ""
                                        : fmt::format("; black line: {} = {:g}, where the condition stops holding",
                                                      h.boundary, h.level));
}

std::string Exact(double v) { return std::isfinite(v) ? ExactNumber(v) : "NaN"; }

// ---- Data files -----------------------------------------------------------------------------

std::string DataHeader(const SweepHeatmap& h) {
  return fmt::format("# {}\t{}\t{}\t{}\n", h.x, h.y, h.value, h.boundary.empty() ? "-" : h.boundary);
}

// Sampled axes: one line per ok point.
std::string ScatterData(const Selection& s, const SweepHeatmap& h, std::size_t ncols) {
  std::string data = DataHeader(h);
  for (const auto* r : s.ok)
    data += fmt::format("{}\t{}\t{}\t{}\n", r->cells[s.cx], r->cells[s.cy], ExactNumber(CellNumber(r->cells[s.cv])),
                        s.cb < ncols ? ExactNumber(CellNumber(r->cells[s.cb])) : "NaN");
  return data;
}

// A grid: one block per x value with y varying inside (gnuplot's grid format, for the contour),
// and one cell per point with a finite value.
struct GridData {
  std::string data, cells;
  Range cell_x, cell_y;  // the cells' extent
};

GridData Grid(const Selection& s, const SweepHeatmap& h, std::size_t ncols) {
  GridData g;
  g.data = DataHeader(h);
  g.cells = fmt::format("# {}\t{}\tx_low\tx_high\ty_low\ty_high\t{}\n", h.x, h.y, h.value);
  std::map<std::pair<std::string, std::string>, const SweepPointResult*> at;
  for (const auto* r : s.ok) at[{r->cells[s.cx], r->cells[s.cy]}] = r;
  const std::vector<double> ex = CellEdges(*s.ax), ey = CellEdges(*s.ay);
  g.cell_x = {ex.front(), ex.back()};
  g.cell_y = {ey.front(), ey.back()};
  for (std::size_t i = 0; i < s.ax->values.size(); ++i) {
    const std::string& xv = s.ax->values[i];
    for (std::size_t j = 0; j < s.ay->values.size(); ++j) {
      const std::string& yv = s.ay->values[j];
      auto it = at.find({xv, yv});
      const double v = it == at.end() ? NAN : CellNumber(it->second->cells[s.cv]);
      const double b = it == at.end() || s.cb >= ncols ? NAN : CellNumber(it->second->cells[s.cb]);
      g.data += fmt::format("{}\t{}\t{}\t{}\n", xv, yv, Exact(v), Exact(b));
      if (std::isfinite(v))
        g.cells += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\n", xv, yv, ExactNumber(ex[i]), ExactNumber(ex[i + 1]),
                               ExactNumber(ey[j]), ExactNumber(ey[j + 1]), ExactNumber(v));
    }
    g.data += "\n";
  }
  return g;
}

std::string NotOkData(const Selection& s, const SweepHeatmap& h) {
  std::string text = fmt::format("# {}\t{}\tstatus\n", h.x, h.y);
  for (const auto* r : s.not_ok) text += fmt::format("{}\t{}\t{}\n", r->cells[s.cx], r->cells[s.cy], ToString(r->status));
  return text;
}

// ---- Boundary -------------------------------------------------------------------------------

// The range of a column over the ok points' finite values.
Range FiniteRange(const Selection& s, std::size_t column) {
  Range r{INFINITY, -INFINITY};
  for (const auto* p : s.ok) {
    const double v = CellNumber(p->cells[column]);
    if (std::isfinite(v)) r = {std::min(r.first, v), std::max(r.second, v)};
  }
  return r;
}

// Why no boundary is drawn on a grid: the level is outside the column's range. Empty otherwise.
std::string BoundaryNote(const Selection& s, const SweepHeatmap& h) {
  if (!s.has_boundary) return "";
  const auto [lo, hi] = FiniteRange(s, s.cb);
  if (lo <= h.level && h.level <= hi) return "";
  return fmt::format("{} is in [{:.6g}, {:.6g}] on this grid, {} the level {:g} everywhere: no boundary to draw",
                     h.boundary, lo, hi, hi < h.level ? "below" : "above", h.level);
}

// ---- Gnuplot script -------------------------------------------------------------------------

Range AxisBounds(const SweepAxis& a) {
  if (a.kind == AxisKind::kSampled) return {a.from, a.to};
  Range r{INFINITY, -INFINITY};
  for (const auto& v : a.values) r = {std::min(r.first, CellNumber(v)), std::max(r.second, CellNumber(v))};
  return r;
}

std::string ScriptHeader(const std::string& name, const Selection& s, const SweepHeatmap& h) {
  std::string gp = "# concord sweep heat map: edit and run `gnuplot " + name + ".gp` in this folder.\n";
  gp += "set terminal svg size 900,680 dynamic enhanced font 'sans,13' background rgb 'white'\n";
  gp += "set output " + GpQuote(name + ".svg") + "\n";
  gp += "set title " + GpQuote(fmt::format("{} (law {}{})", h.value, s.law, s.fixed)) + " noenhanced\n";
  gp += "set xlabel " + GpQuote(h.x) + " noenhanced\nset ylabel " + GpQuote(h.y) + " noenhanced\n";
  gp += "set datafile missing 'NaN'\nset key outside top center horizontal noenhanced\n";
  gp += "set palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')\n";
  if (s.ax->scale == AxisScale::kLog) gp += "set logscale x\n";
  if (s.ay->scale == AxisScale::kLog) gp += "set logscale y\n";
  return gp;
}

// The colour range of the value alone (the point markers and the boundary sit at z = 0), and the
// axes' ranges: whole cells on a grid, the axes' bounds for sampled points.
std::string Ranges(const Selection& s, const GridData* grid) {
  std::string gp;
  const auto [vlo, vhi] = FiniteRange(s, s.cv);
  if (vlo < vhi) gp += fmt::format("set cbrange [{}:{}]\n", ExactNumber(vlo), ExactNumber(vhi));
  const Range x = grid ? grid->cell_x : AxisBounds(*s.ax);
  const Range y = grid ? grid->cell_y : AxisBounds(*s.ay);
  if (x.first < x.second) gp += fmt::format("set xrange [{}:{}]\n", ExactNumber(x.first), ExactNumber(x.second));
  if (y.first < y.second) gp += fmt::format("set yrange [{}:{}]\n", ExactNumber(y.first), ExactNumber(y.second));
  return gp;
}

std::string NotOkPlot(const std::string& name, const Selection& s) {
  if (s.not_ok.empty()) return "";
  return ", \\\n     " + GpQuote(name + ".not_ok.dat") + " using 1:2 with points pt 2 ps 1.2 lw 2 lc rgb 'black' title " +
         GpQuote("diverged or failed (no value)");
}

std::string ScatterPlot(const std::string& name, const Selection& s, const SweepHeatmap& h) {
  return fmt::format("plot {} using 1:2:3 with points pt 7 ps 1.3 palette title {}{}\n", GpQuote(name + ".dat"),
                     GpQuote(h.value + " (sampled points)"), NotOkPlot(name, s));
}

// The boundary (the level set of the data's 4th column, traced into a table by gnuplot's
// contour), then the cells, the points and the boundary line.
std::string GridPlot(const std::string& name, const Selection& s, const SweepHeatmap& h) {
  const std::string bfile = name + ".boundary.dat";
  std::string gp;
  if (s.has_boundary) {
    gp += "# The boundary: the level set of the boundary column (4th), traced by gnuplot's contour.\n";
    gp += "set contour base\nunset surface\nset cntrparam linear\n";
    gp += fmt::format("set cntrparam levels discrete {}\n", ExactNumber(h.level));
    gp += "set table " + GpQuote(bfile) + "\n";
    gp += "splot " + GpQuote(name + ".dat") + " using 1:2:4 notitle\n";
    gp += "unset table\nunset contour\nset surface\n";
    gp += "# The cells: one per point, centred on it (" + name + ".cells.dat).\n";
  }
  gp += "plot " + GpQuote(name + ".cells.dat") +
        " using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder fc palette notitle";
  gp += ", \\\n     " + GpQuote(name + ".dat") + " using 1:2 with points pt 7 ps 0.35 lc rgb '#444444' title 'sweep points'";
  if (s.has_boundary)
    gp += ", \\\n     " + GpQuote(bfile) +
          fmt::format(" using 1:2 with lines lw 3 lc rgb 'black' title {}",
                      GpQuote(fmt::format("{} = {:g}", h.boundary, h.level)));
  return gp + NotOkPlot(name, s) + "\n";
}

}  // namespace

HeatmapOutcome WriteHeatmap(const fs::path& dir, const SweepSpec& spec, const std::vector<std::string>& columns,
                            const std::vector<SweepPointResult>& results, const SweepHeatmap& h, std::size_t k) {
  HeatmapOutcome out;
  out.name = fmt::format("heatmap{}_{}_{}_{}", k + 1, Sanitize(h.value), Sanitize(h.x), Sanitize(h.y));
  const Selection s = Select(spec, columns, results, h);
  out.caption = Caption(s, h);
  std::string gp;
  if (s.scatter) {
    WriteText(dir / (out.name + ".dat"), ScatterData(s, h, columns.size()));
    gp = ScriptHeader(out.name, s, h) + Ranges(s, nullptr) + ScatterPlot(out.name, s, h);
    if (s.has_boundary) out.note = "sampled axes: no boundary line (the points are not on a grid)";
  } else {
    if (s.ax->values.size() < 2 || s.ay->values.size() < 2) {
      out.note = "a heat map needs at least two values on each axis";
      return out;
    }
    const GridData g = Grid(s, h, columns.size());
    WriteText(dir / (out.name + ".dat"), g.data);
    WriteText(dir / (out.name + ".cells.dat"), g.cells);
    gp = ScriptHeader(out.name, s, h) + Ranges(s, &g) + GridPlot(out.name, s, h);
    out.note = BoundaryNote(s, h);
  }
  if (!s.not_ok.empty()) {
    WriteText(dir / (out.name + ".not_ok.dat"), NotOkData(s, h));
    out.caption += fmt::format("; crosses: {} diverged or failed points, left without a colour", s.not_ok.size());
  }
  WriteText(dir / (out.name + ".gp"), gp);
  RunGnuplot(dir, out.name + ".gp");
  out.svg = InlineSvg(dir / (out.name + ".svg"));
  return out;
}

}  // namespace concord

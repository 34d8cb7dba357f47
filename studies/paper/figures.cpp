// The analogues of the paper's Figs 4-15, from concord's runs, as SVG with data and gnuplot script.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/network/state_layout.h"
#include "studies/paper/study.h"
#include "studies/common/output_dir.h"
#include "studies/report/plots.h"
#include "studies/common/simulate_outputs.h"

namespace concord {

namespace {

// At most ~2,000 points a curve keeps the index page light; the runs' own plots hold every sample.
std::size_t Stride(std::size_t n) { return std::max<std::size_t>(1, (n + 1999) / 2000); }

class FigureWriter {
 public:
  FigureWriter(const std::filesystem::path& dir) : dir_(dir) {}

  // One plot of a run: value(k, i) for robots i (0: the leader) on the output grid.
  template <class Value>
  void Plot(const StudyRun& run, const std::string& name, const std::string& paper, const std::string& what,
            const std::string& ylabel, bool with_leader, Value value) {
    const Trajectory& tr = run.result.trajectory;
    PlotSpec p;
    p.name = name;
    p.title = fmt::format("{} ({}): {}", what, paper, run.title);
    p.ylabel = ylabel;
    p.shaded = FaultWindowShades(run.scenario);
    const std::size_t stride = Stride(tr.size());
    for (std::size_t k = 0; k < tr.size(); k += stride) p.x.push_back(tr.t[k]);
    for (int i = with_leader ? 0 : 1; i <= run.result.followers; ++i) {
      p.series.push_back(i == 0 ? "leader" : fmt::format("robot {}", i));
      std::vector<double> col;
      for (std::size_t k = 0; k < tr.size(); k += stride) col.push_back(value(k, i));
      p.y.push_back(std::move(col));
    }
    WritePlot(dir_, p);
    figures_.push_back({name, paper, what + ": " + run.title});
  }

  void Positions(const StudyRun& run, const std::string& fig, const std::string& stem) {
    const int px = run.scenario.leader.px_index, vx = run.scenario.leader.vx_index;
    const Trajectory& tr = run.result.trajectory;
    Plot(run, stem + "a_px", fig + "(a)", "p_x", "p_x [m]", true,
         [&](std::size_t k, int i) { return tr.Y(k, StateLayoutOf(run.result).Robot(i, px)); });
    Plot(run, stem + "b_vx", fig + "(b)", "v_x", "v_x [m/s]", true,
         [&](std::size_t k, int i) { return tr.Y(k, StateLayoutOf(run.result).Robot(i, vx)); });
  }

  // The adaptive gain with that role of every follower; nothing when the law has no such state.
  void Gain(const StudyRun& run, AdaptiveRole role, const std::string& name, const std::string& paper) {
    const int a = MakeLaw(run.scenario.law, run.result.n, run.result.m)->AdaptiveIndex(role);
    if (a < 0) return;
    const std::string& gain = run.result.adaptive_names[a];
    const Trajectory& tr = run.result.trajectory;
    Plot(run, name, paper, "adaptive gain " + gain, gain, false,
         [&](std::size_t k, int i) { return tr.Y(k, StateLayoutOf(run.result).Adaptive(i, a)); });
  }

  void InputX(const StudyRun& run, const std::string& name, const std::string& paper) {
    const Trajectory& tr = run.result.trajectory;
    const int m = run.result.m;
    Plot(run, name, paper, "control input u_x", "u_x", false,
         [&](std::size_t k, int i) { return tr.U(k, (i - 1) * m); });
  }

  // Fig. 4: each faulty robot's f_x and f_y (signals on one component summed), closed windows.
  void Faults(const StudyRun& run) {
    const FaultModel faults = BuildFaults(run.scenario);
    std::map<std::pair<int, int>, std::vector<int>> by;  // (robot, component) -> signals
    for (std::size_t s = 0; s < faults.signals().size(); ++s)
      by[{faults.signals()[s].robot, faults.signals()[s].component}].push_back(static_cast<int>(s));
    if (by.empty()) return;
    PlotSpec p;
    p.name = "fig04_faults";
    p.title = "Fault signals (Fig. 4): " + run.title;
    p.ylabel = "f";
    const double T = run.scenario.horizon;
    const int samples = 2000;
    for (int k = 0; k <= samples; ++k) p.x.push_back(T * k / samples);
    const int px = run.scenario.leader.px_index, vx = run.scenario.leader.vx_index;
    for (const auto& [key, signals] : by) {
      const int c = key.second;
      const std::string comp = c == vx ? "f_x" : c == vx + 1 ? "f_y" : c == px ? "f_px" : fmt::format("f[{}]", c);
      p.series.push_back(fmt::format("{}{}", comp, key.first));
      std::vector<double> col;
      for (double t : p.x) {
        double v = 0.0;
        for (int s : signals) v += faults.Value(s, t);
        col.push_back(v);
      }
      p.y.push_back(std::move(col));
    }
    WritePlot(dir_, p);
    figures_.push_back({p.name, "Fig. 4", "fault signals f_xi, f_yi: " + run.title});
  }

  std::vector<StudyFigure> figures_;

 private:
  std::filesystem::path dir_;
};

// A directed graph drawn as SVG: leader and followers on a line, each edge j -> i (i hears j) an
// arc above the line, arrow at the receiver; edges to the next robot are straight.
std::string TopologySvg(const Graph& g, const std::string& title) {
  const int N = g.size();
  const double dx = 90, y0 = 150, r = 18, w = dx * (N + 1) + 40;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} 200\" font-family=\"sans-serif\" "
      "font-size=\"14\">\n<defs><marker id=\"arrow\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" "
      "markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\"><path d=\"M0,0 L10,5 L0,10 z\"/>"
      "</marker></defs>\n<text x=\"10\" y=\"20\">{}</text>\n",
      w, title);
  auto x = [&](int i) { return 40 + dx * i; };
  auto edge = [&](int from, int to) {
    const double x1 = x(from), x2 = x(to);
    const double dir = x2 > x1 ? 1.0 : -1.0;
    if (std::abs(to - from) == 1) {
      svg += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\" "
                         "marker-end=\"url(#arrow)\"/>\n",
                         x1 + dir * r, y0, x2 - dir * r, y0);
    } else {
      const double h = 30.0 * std::abs(to - from);
      svg += fmt::format("<path d=\"M{},{} C{},{} {},{} {},{}\" fill=\"none\" stroke=\"#c00\" "
                         "stroke-dasharray=\"6 4\" marker-end=\"url(#arrow)\"/>\n",
                         x1, y0 - r, x1, y0 - r - h, x2, y0 - r - h, x2, y0 - r);
    }
  };
  for (int i = 1; i <= N; ++i) {
    if (g.g(i) > 0) edge(0, i);
    for (const auto& nb : g.InNeighbours(i)) edge(nb.j, i);
  }
  for (int i = 0; i <= N; ++i) {
    const bool removed = i > 0 && g.removed(i);
    svg += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"black\"/>"
                       "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       x(i), y0, r, i == 0 ? "#ddd" : removed ? "#fbe3e3" : "white", x(i), y0 + 5, i);
  }
  svg += fmt::format("<text x=\"10\" y=\"195\" font-size=\"12\">0: leader; an arrow j &#8594; i: robot i "
                     "hears robot j (a_ij &gt; 0); dashed: links skipping a robot</text>\n</svg>\n");
  return svg;
}

}  // namespace

std::vector<StudyFigure> WriteStudyFigures(const std::filesystem::path& dir, const Study& study) {
  FigureWriter w(dir);
  using L = PaperLaw;
  using S = Severity;
  auto with = [&](const RunId& id, auto f) {
    if (const StudyRun* r = study.Find(id)) f(*r);
  };
  with(RunId(L::kProposed, S::kLow), [&](const StudyRun& r) {
    WriteText(dir / "fig03_topology.svg", TopologySvg(r.scenario.graph, "Fig. 3 (assumed): " + r.scenario.topology));
    w.figures_.push_back({"fig03_topology", "Fig. 3", "the communication graph of the runs (assumed: the paper does "
                                                      "not print it)"});
    w.Faults(r);
  });
  with(RunId(L::kNone, S::kLow), [&](const StudyRun& r) { w.Positions(r, "Fig. 5", "fig05"); });
  with(RunId(L::kHu, S::kLow), [&](const StudyRun& r) { w.Positions(r, "Fig. 6", "fig06"); });
  with(RunId(L::kLv, S::kLow), [&](const StudyRun& r) { w.Positions(r, "Fig. 7", "fig07"); });
  with(RunId(L::kProposed, S::kLow), [&](const StudyRun& r) {
    w.Positions(r, "Fig. 8", "fig08");
    w.Gain(r, AdaptiveRole::kCouplingGain, "fig09a_c", "Fig. 9(a)");
    w.Gain(r, AdaptiveRole::kFeedbackGain, "fig09b_beta", "Fig. 9(b)");
  });
  with(RunId(L::kHu, S::kHigh), [&](const StudyRun& r) { w.Positions(r, "Fig. 10", "fig10"); });
  with(RunId(L::kProposed, S::kHigh), [&](const StudyRun& r) { w.Positions(r, "Fig. 11", "fig11"); });
  with(RunId(L::kHu, S::kLow), [&](const StudyRun& r) { w.InputX(r, "fig12a_ux_hu", "Fig. 12(a)"); });
  with(RunId(L::kLv, S::kLow), [&](const StudyRun& r) { w.InputX(r, "fig12b_ux_lv", "Fig. 12(b)"); });
  with(RunId(L::kProposed, S::kLow), [&](const StudyRun& r) { w.InputX(r, "fig12c_ux_proposed", "Fig. 12(c)"); });
  // The graph each isolation run ends with (withdrawn robots shaded, their links gone under `cut`).
  auto graph_end = [&](const StudyRun& r, const std::string& name, const std::string& paper) {
    WriteText(dir / (name + ".svg"), TopologySvg(r.result.events.graph_end, "after the run: " + r.title));
    w.figures_.push_back({name, paper, "the graph at the end of the run (shaded: withdrawn robots): " + r.title});
  };
  with(RunId::Table3Case("isolation_fig3"), [&](const StudyRun& r) {
    w.Positions(r, "Fig. 13", "fig13");
    graph_end(r, "fig13c_graph_end", "Fig. 13 (graph)");
  });
  with(RunId::Table3Case("isolation_fig3_stopped_broadcast"), [&](const StudyRun& r) { w.Positions(r, "Fig. 13", "fig13sb"); });
  with(RunId::Table3Case("isolation_fig14"), [&](const StudyRun& r) {
    WriteText(dir / "fig14_topology.svg", TopologySvg(r.scenario.graph, "Fig. 14: " + r.scenario.topology));
    w.figures_.push_back({"fig14_topology", "Fig. 14", "the modified topology: Fig. 3 plus the link 1 -> 3"});
    w.Positions(r, "Fig. 15", "fig15");
    w.Gain(r, AdaptiveRole::kCouplingGain, "fig15c_c", "Fig. 15(c)");
    w.Gain(r, AdaptiveRole::kFeedbackGain, "fig15d_beta", "Fig. 15(d)");
    graph_end(r, "fig15e_graph_end", "Fig. 15 (graph)");
  });
  return w.figures_;
}

}  // namespace concord

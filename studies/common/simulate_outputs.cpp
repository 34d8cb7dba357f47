#include "studies/common/simulate_outputs.h"

#include <map>
#include <set>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"
#include "studies/common/output_dir.h"
#include "studies/report/plots.h"

namespace concord {

namespace {

std::string StateName(int k, int n) {
  static const char* names[] = {"px", "py", "vx", "vy"};
  return n == 4 ? names[k] : fmt::format("x{}", k);
}
std::string InputName(int k, int m) {
  static const char* names[] = {"ux", "uy"};
  return m == 2 ? names[k] : fmt::format("u{}", k);
}

std::string TrajectoryCsv(const SimulationResult& r) {
  const Trajectory& tr = r.trajectory;
  const int n = r.n, m = r.m, N = r.followers, na = static_cast<int>(r.adaptive_names.size());
  const StateLayout layout = StateLayoutOf(r);
  std::string out = "t";
  for (int k = 0; k < n; ++k) out += ",leader_" + StateName(k, n);
  for (int i = 1; i <= N; ++i) {
    for (int k = 0; k < n; ++k) out += fmt::format(",r{}_{}", i, StateName(k, n));
    for (int k = 0; k < m; ++k) out += fmt::format(",r{}_{}", i, InputName(k, m));
    for (const auto& a : r.adaptive_names) out += fmt::format(",r{}_{}", i, a);
  }
  out += "\n";
  fmt::memory_buffer buf;
  for (std::size_t s = 0; s < tr.size(); ++s) {
    fmt::format_to(std::back_inserter(buf), "{}", tr.t[s]);
    for (int k = 0; k < n; ++k) fmt::format_to(std::back_inserter(buf), ",{}", tr.Y(s, k));
    for (int i = 1; i <= N; ++i) {
      for (int k = 0; k < n; ++k) fmt::format_to(std::back_inserter(buf), ",{}", tr.Y(s, layout.Robot(i, k)));
      for (int k = 0; k < m; ++k) fmt::format_to(std::back_inserter(buf), ",{}", tr.U(s, (i - 1) * m + k));
      for (int a = 0; a < na; ++a)
        fmt::format_to(std::back_inserter(buf), ",{}", tr.Y(s, layout.Adaptive(i, a)));
    }
    buf.push_back('\n');
  }
  return out + fmt::to_string(buf);
}

void WritePlots(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r) {
  const Trajectory& tr = r.trajectory;
  const int m = r.m, N = r.followers, na = static_cast<int>(r.adaptive_names.size());
  const StateLayout layout = StateLayoutOf(r);
  const std::vector<PlotSpec::Shade> windows = FaultWindowShades(s);
  const std::string tag = fmt::format("law {}, {}", s.law.name, r.integration.options.name);
  auto series = [&](auto value, bool with_leader, const std::string& name, const std::string& title,
                    const std::string& ylabel) {
    PlotSpec p;
    p.name = name;
    p.title = title + " (" + tag + "; shaded: fault windows)";
    p.ylabel = ylabel;
    p.x = tr.t;
    p.shaded = windows;
    for (int i = with_leader ? 0 : 1; i <= N; ++i) {
      p.series.push_back(i == 0 ? "leader" : fmt::format("robot {}", i));
      std::vector<double> col(tr.size());
      for (std::size_t k = 0; k < tr.size(); ++k) col[k] = value(k, i);
      p.y.push_back(std::move(col));
    }
    WritePlot(dir, p);
  };
  const int px = s.leader.px_index;
  const int vx = s.leader.vx_index;
  series([&](std::size_t k, int i) { return tr.Y(k, layout.Robot(i, px)); }, true, "px",
         "Position p_x", "p_x [m]");
  series([&](std::size_t k, int i) { return tr.Y(k, layout.Robot(i, vx)); }, true, "vx", "Velocity v_x",
         "v_x [m/s]");
  series([&](std::size_t k, int i) { return tr.U(k, (i - 1) * m); }, false, "ux", "Control input u_x",
         "u_x");
  for (int a = 0; a < na; ++a)
    series([&](std::size_t k, int i) { return tr.Y(k, layout.Adaptive(i, a)); }, false,
           "gain_" + r.adaptive_names[a], "Adaptive gain " + r.adaptive_names[a], r.adaptive_names[a]);
}

}  // namespace

std::vector<PlotSpec::Shade> FaultWindowShades(const Scenario& s) {
  std::map<std::pair<double, double>, std::set<int>> by_window;
  if (s.faults.enabled)
    for (const auto& f : s.faults.signals) by_window[{f.t_on, std::min(f.t_off, s.horizon)}].insert(f.robot);
  std::vector<PlotSpec::Shade> windows;
  for (const auto& [w, robots] : by_window) {
    std::string label = "fault";
    for (int i : robots) label += fmt::format(" f{}", i);
    windows.push_back({w.first, w.second, label});
  }
  return windows;
}

void WriteSimulationOutputs(const std::filesystem::path& dir, const Scenario& s,
                            const SimulationResult& r, bool plots) {
  WriteText(dir / "metrics.json", MetricsJson(s, r).dump(2) + "\n");
  WriteText(dir / "trajectory.csv", TrajectoryCsv(r));
  WriteText(dir / "scenario.resolved.yaml",
            "# The effective scenario of this run: every default written out.\n" + ToYamlString(s));
  WriteDesignedGains(dir, s);  // gains.synthesise: the gains designed when loaded
  if (plots && !r.trajectory.t.empty()) WritePlots(dir / "plots", s, r);
}

}  // namespace concord

#include "studies/common/simulate_outputs.h"

#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"
#include "studies/common/output_dir.h"
#include "studies/common/trajectory_writer.h"
#include "studies/report/plots.h"

namespace concord {

// The plotted columns of a run — p_x and v_x of the leader and the recorded robots, their u_x and
// adaptive states — on every stride-th grid point, the stride chosen so that at most kValues
// values are kept (1 for the paper's runs: every point).
class PlotRecorder final : public SampleSink {
 public:
  static constexpr double kValues = 4e6;
  explicit PlotRecorder(const Scenario& s) : s_(s) {}

  void Begin(const SimulationResult& r) override {
    robots_ = ColumnsOf(s_, r).robots;
    layout_ = StateLayoutOf(r);
    m_ = r.m;
    names_ = r.adaptive_names;
    const std::size_t R = robots_.size(), na = names_.size();
    px_.assign(R + 1, {});
    vx_.assign(R + 1, {});
    ux_.assign(R, {});
    gains_.assign(na, std::vector<std::vector<double>>(R));
    const double points = std::floor(s_.horizon / s_.integrator.output_dt) + 1;
    const double values = points * static_cast<double>(2 * (R + 1) + R * (1 + na));
    stride_ = std::max(1L, static_cast<long>(std::ceil(values / kValues)));
  }

  void Sample(double t, const double* y, const double* u, const double*) override {
    if (k_++ % stride_ != 0) return;
    t_.push_back(t);
    const int px = s_.leader.px_index, vx = s_.leader.vx_index;
    px_[0].push_back(y[layout_.Robot(0, px)]);
    vx_[0].push_back(y[layout_.Robot(0, vx)]);
    for (std::size_t j = 0; j < robots_.size(); ++j) {
      const int i = robots_[j];
      px_[j + 1].push_back(y[layout_.Robot(i, px)]);
      vx_[j + 1].push_back(y[layout_.Robot(i, vx)]);
      ux_[j].push_back(u[(i - 1) * m_]);
      for (std::size_t a = 0; a < names_.size(); ++a)
        gains_[a][j].push_back(y[layout_.Adaptive(i, static_cast<int>(a))]);
    }
  }

  bool empty() const { return t_.empty(); }

  void Write(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r) const {
    const std::vector<PlotSpec::Shade> windows = FaultWindowShades(s);
    const std::string tag = fmt::format("law {}, {}", s.law.name, r.integration.options.name);
    auto plot = [&](const std::vector<std::vector<double>>& cols, bool with_leader, const std::string& name,
                    const std::string& title, const std::string& ylabel) {
      PlotSpec p;
      p.name = name;
      p.title = title + " (" + tag + "; shaded: fault windows)";
      p.ylabel = ylabel;
      p.x = t_;
      p.shaded = windows;
      if (with_leader) p.series.push_back("leader");
      for (int i : robots_) p.series.push_back(fmt::format("robot {}", i));
      p.y = cols;
      WritePlot(dir, p);
    };
    plot(px_, true, "px", "Position p_x", "p_x [m]");
    plot(vx_, true, "vx", "Velocity v_x", "v_x [m/s]");
    plot(ux_, false, "ux", "Control input u_x", "u_x");
    for (std::size_t a = 0; a < names_.size(); ++a)
      plot(gains_[a], false, "gain_" + names_[a], "Adaptive gain " + names_[a], names_[a]);
  }

 private:
  const Scenario& s_;
  std::vector<int> robots_;
  StateLayout layout_{0, 0, 0};
  int m_ = 0;
  std::vector<std::string> names_;
  long stride_ = 1, k_ = 0;
  std::vector<double> t_;
  std::vector<std::vector<double>> px_, vx_, ux_;  // px_, vx_: [0] the leader
  std::vector<std::vector<std::vector<double>>> gains_;  // [adaptive state][robot]
};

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

namespace {

// metrics.json (and metrics_robots.csv for large N), scenario.resolved.yaml and the plots.
void WriteSummary(const std::filesystem::path& dir, const Scenario& s, const SimulationResult& r,
                  const PlotRecorder* plots) {
  if (r.followers > kRobotsInMetricsJson) {
    WriteText(dir / "metrics_robots.csv", MetricsRobotsCsv(r));
    WriteText(dir / "metrics.json", MetricsJson(s, r, "metrics_robots.csv").dump(2) + "\n");
  } else {
    WriteText(dir / "metrics.json", MetricsJson(s, r).dump(2) + "\n");
  }
  WriteText(dir / "scenario.resolved.yaml",
            "# The effective scenario of this run: every default written out.\n" + ToYamlString(s));
  WriteDesignedGains(dir, s);  // gains.synthesise: the gains designed when loaded
  if (plots && !plots->empty()) plots->Write(dir / "plots", s, r);
}

}  // namespace

void WriteSimulationOutputs(const std::filesystem::path& dir, const Scenario& s,
                            const SimulationResult& r, bool plots) {
  std::unique_ptr<TrajectoryWriter> writer = TrajectoryWriter::Make(dir, s);
  writer->WriteAll(r);
  std::optional<PlotRecorder> recorder;
  if (plots) {
    recorder.emplace(s);
    recorder->Begin(r);
    const Trajectory& tr = r.trajectory;
    for (std::size_t k = 0; k < tr.size(); ++k)
      recorder->Sample(tr.t[k], tr.y.data() + k * tr.state_size, tr.u.data() + k * tr.inputs, nullptr);
  }
  WriteSummary(dir, s, r, recorder ? &*recorder : nullptr);
}

StreamedOutputs::StreamedOutputs(const std::filesystem::path& dir, const Scenario& s, bool plots)
    : dir_(dir), s_(s), writer_(TrajectoryWriter::Make(dir, s)) {
  if (plots) plots_ = std::make_unique<PlotRecorder>(s);
}

StreamedOutputs::~StreamedOutputs() = default;

SimulationOptions StreamedOutputs::Options() {
  SimulationOptions o;
  o.keep_trajectory = false;
  o.sinks.push_back(writer_.get());
  if (plots_) o.sinks.push_back(plots_.get());
  return o;
}

void StreamedOutputs::Finish(const SimulationResult& r) {
  writer_->Finish();
  WriteSummary(dir_, s_, r, plots_.get());
}

}  // namespace concord

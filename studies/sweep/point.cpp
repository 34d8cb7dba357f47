#include "studies/sweep/point.h"

#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "lib/network/simulation.h"
#include "lib/scenario/scenario.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "studies/common/load_scenario.h"
#include "studies/common/progress.h"
#include "studies/sweep/failing.h"
#include "studies/verify/checks/r_lg.h"
#include "studies/verify/dynamic_recorder.h"
#include "synthesis/network_r.h"
#include "synthesis/request.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace {

// The graph as its pinning and weighted in-neighbour lists: what H = L + G is made of, in
// O(N + edges) (a dense H is 800 MB at N = 10,000).
void AppendGraph(std::string& key, const Graph& g) {
  key += fmt::format("[graph {}", g.size());
  for (int i = 1; i <= g.size(); ++i) {
    key += fmt::format(";{}:", i);
    key += ExactNumber(g.g(i));
    for (const auto& nb : g.InNeighbours(i)) {
      key += fmt::format(",{}:", nb.j);
      key += ExactNumber(nb.w);
    }
  }
  key += "]";
}

void AppendMatrix(std::string& key, const Eigen::MatrixXd& M) {
  key += fmt::format("[{}x{}", M.rows(), M.cols());
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j) {
      key += ',';
      key += ExactNumber(M(i, j));
    }
  key += "]";
}

// Robots' gains re-designed by the synthesis library (synth's choices, the spec's options).
void Resynthesise(const SweepSpec& spec, Scenario& s) {
  const SweepSynthesis& w = spec.synthesis;
  const synthesis::SynthOptions so = synthesis::ResolveRequest(
      {w.form, w.objective, w.qmin, w.epsilon, w.normalise, w.backend, "slsqp", w.gain_convention},
      {"sweep spec", "synthesis"}).options;
  GainSet gains = s.gains;
  gains.convention = so.gain_convention;
  gains.source = "resynthesised per point";
  for (const auto& [id, a] : s.robots) {
    const auto r = synthesis::SynthesizeAgent(id, a.A, a.B, so);
    if (!synthesis::Usable(r))
      throw std::runtime_error(fmt::format("synthesis of robot {} ({} {} by {}): {}{}", id, so.form, so.objective,
                                           r.backend, r.status, r.message.empty() ? "" : ", " + r.message));
    AgentGains g;
    g.P = r.P;
    g.K = r.K;
    g.Gamma = r.Gamma;
    g.K_file = r.K;
    g.Gamma_file = r.Gamma;
    g.Q = r.Q;
    gains.robots[id] = g;
  }
  s.gains = gains;
}

// The sweep's view of a run while it integrates: the first sample whose state leaves the
// divergence threshold (or is not finite), and until then the dynamic checks' analysis on the
// analysis grid (every k-th output sample and the last, k = round(analysis_dt / output.dt)),
// streamed by a DynamicRecorder: a point keeps no samples of the state, whatever analysis_dt
// and the horizon (a sample is about 1 MB at N = 10,000).
class PointRecorder final : public SampleSink {
 public:
  PointRecorder(const Scenario& s, double dt, double output_dt, double threshold)
      : threshold_(threshold),
        analysis_(s, ProofQbarMin(s), output_dt > 0 ? std::max(1L, std::lround(std::min(dt / output_dt, 1e15))) : 1) {}
  void Begin(const SimulationResult& r) override {
    state_size_ = r.trajectory.state_size;
    analysis_.Begin(r);
  }
  void Sample(double t, const double* y, const double* u, const double* q) override {
    if (blow_up_) return;  // a diverged point has no Lyapunov figures: stop analysing
    for (int j = 0; j < state_size_; ++j)
      if (!std::isfinite(y[j]) || std::abs(y[j]) > threshold_) {
        blow_up_ = {t, j, std::abs(y[j])};
        return;
      }
    analysis_.Sample(t, y, u, q);
  }
  DynamicRecord Analysis(const SimulationResult& r) { return analysis_.Finish(r); }
  struct BlowUp {
    double t;
    int component;
    double value;
  };
  const std::optional<BlowUp>& blow_up() const { return blow_up_; }

 private:
  double threshold_;
  int state_size_ = 0;
  DynamicRecorder analysis_;
  std::optional<BlowUp> blow_up_;
};

const ConditionCheck* Find(const std::vector<ConditionCheck>& v, CheckId id, const std::string& reading = "") {
  for (const auto& c : v)
    if (c.id == id && (reading.empty() || c.reading == reading)) return &c;
  return nullptr;
}

// Diverged: the integrator's failure, or a state that leaves the threshold (or is not finite).
void FindDivergence(const SweepSpec& spec, const SimulationResult& sim, const PointRecorder& rec, PointOutcome& o) {
  o.status = PointStatus::kOk;
  if (!sim.ok()) {
    o.status = PointStatus::kDiverged;
    o.diverged_time = sim.integration.t_reached;
    o.reason = fmt::format("integrator {}: {}", ode::ToString(sim.integration.status), sim.integration.message);
    return;
  }
  if (const auto& b = rec.blow_up()) {
    o.status = PointStatus::kDiverged;
    o.diverged_time = b->t;
    o.reason = fmt::format("|state {}| = {:.6g} exceeds divergence_threshold {:g}", b->component, b->value,
                           spec.divergence_threshold);
  }
}

// counted: results.jsonl gets a count per check id instead of every label (failing.h).
PointOutcome::Statics StaticsOf(const std::vector<ConditionCheck>& checks, bool counted) {
  PointOutcome::Statics st;
  for (const auto& c : checks) {
    if (c.fails()) {
      ++st.failing;
      if (!counted) st.failing_labels.push_back(c.Label());
    }
    if (c.id == CheckId::kLmiProofForm) st.lmi_proof_min = std::min(st.lmi_proof_min, c.margin);
    if (c.id == CheckId::kLmiForm8) st.lmi_form8_min = std::min(st.lmi_form8_min, c.margin);
  }
  if (const auto* eig = Find(checks, CheckId::kRLgGeI, "eigenvalues")) st.r_lg_eig_margin = eig->margin;
  if (const auto* sym = Find(checks, CheckId::kRLgGeI, "symmetric_part")) st.r_lg_sym_margin = sym->margin;
  if (const auto* tree = Find(checks, CheckId::kSpanningTree)) st.spanning_tree = tree->holds;
  if (counted) st.failing_counts = FailingCountsJson(CountFailing(checks));
  return st;
}

// V of (9), the bound (20) and the dynamic checks on the analysis grid (d: PointRecorder's).
PointOutcome::Lyapunov LyapunovOf(const Scenario& s, const SimulationResult& sim, const DynamicRecord& d) {
  const LyapunovSeries& L = d.lyapunov;
  const BoundSeries& B = d.bound;
  PointOutcome::Lyapunov ly;
  ly.summary = Summarise(L, B);
  ly.vdot_samples = std::max<double>(1.0, static_cast<double>(L.t.size()));
  ly.bound_samples = std::max<double>(1.0, static_cast<double>(B.t.size()));
  for (const auto& c : DynamicConditions(s, sim, L, B, &d.ranges)) {
    if (c.id == CheckId::kCGtGamma1) ly.c_gt_gamma1_min = std::min(ly.c_gt_gamma1_min, c.margin);
    if (c.id == CheckId::kGainsBounded) ly.gains_bounded = ly.gains_bounded && c.holds;
    // Not decided (the run ends before the last fault window closes): no bound, an empty cell.
    if (c.id == CheckId::kUltimateBoundXi) ly.xi_ultimate_bound = c.decided ? c.margin : NAN;
  }
  return ly;
}

PointOutcome EvaluatePoint(SweepContext& ctx, const SweepPoint& p) {
  const SweepSpec& spec = *ctx.spec;
  PointOutcome o;
  o.point = &p;
  try {
    LoadOptions shared;  // a set some point uses is fine (RefuseSetsNoPointUses refused the others)
    shared.shared_sets = kAllSetsShared;
    Scenario s = ParseCommandScenario(ctx.base_root, spec.base, p.sets, shared);
    if (spec.gains == GainsPolicy::kResynthesise) Resynthesise(spec, s);
    PointRecorder rec(s, spec.analysis_dt, s.integrator.output_dt, spec.divergence_threshold);
    SimulationOptions so;
    so.keep_trajectory = false;
    so.sinks = {&rec};
    std::optional<RunProgress> progress;  // silent unless the run lasts (a minute in a log)
    if (ctx.run_progress) so.sinks.push_back(&progress.emplace(fmt::format("sweep point {}", p.index), s.horizon));
    SimulationResult sim = Simulate(s, so);
    if (progress) progress->Finish();
    FindDivergence(spec, sim, rec, o);
    o.simulation = PointOutcome::Simulation{sim.integration, sim.robots};
    // Static conditions (cached), and the dynamic ones along the run when it did not blow up.
    o.statics = StaticsOf(ctx.statics.Get(s), RobotFiles(spec, ctx.followers));
    if (o.status == PointStatus::kOk) o.lyapunov = LyapunovOf(s, sim, rec.Analysis(sim));
  } catch (const std::exception& e) {  // a bad value, a failed synthesis: the point's failure
    o.status = PointStatus::kFailed;
    o.reason = e.what();
  }
  return o;
}

}  // namespace

std::vector<ConditionCheck> StaticConditionCache::Get(const Scenario& s) {
  // Everything StaticConditions reads except law.r, which only r_LG_ge_I uses (re-evaluated below).
  std::string key = s.gains.convention;
  for (const auto& [i, a] : s.robots) {
    const AgentGains& g = s.gains.robots.at(i);
    key += fmt::format("|{}", i);
    for (const Eigen::MatrixXd* M : {&a.A, &a.B, &g.P, &g.K_file, &g.Gamma_file}) AppendMatrix(key, *M);
  }
  AppendGraph(key, s.graph);
  std::shared_ptr<Entry> e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& slot = entries_[key];
    if (!slot) slot = std::make_shared<Entry>();
    e = slot;
  }
  std::call_once(e->once, [&] { e->checks = StaticConditions(s); });
  std::vector<ConditionCheck> checks = e->checks;
  for (auto& c : checks)
    if (c.id == CheckId::kRLgGeI) c = RLgCheck(s.graph, s.law.Robots("r").all, c.reading, /*prove=*/false);
  return checks;
}

std::string CsvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) line += ',';
    const std::string& c = cells[k];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      line += c;
    } else {
      line += '"';
      for (char ch : c) {
        if (ch == '"') line += "\"\"";
        else if (ch == '\n' || ch == '\r') line += ' ';
        else line += ch;
      }
      line += '"';
    }
  }
  return line;
}

SweepPointResult RunSweepPoint(SweepContext& ctx, const SweepPoint& p) {
  const auto t0 = std::chrono::steady_clock::now();
  const PointOutcome o = EvaluatePoint(ctx, p);
  SweepPointResult res;
  res.index = p.index;
  res.status = o.status;
  res.diverged_time = o.diverged_time;
  res.reason = o.reason;
  const bool files = RobotFiles(*ctx.spec, ctx.followers);
  res.cells = SweepCells(*ctx.spec, ctx.followers, o);
  res.json = SweepRecord(*ctx.spec, o, files).dump();
  if (files) res.robots_csv = SweepRobotsCsv(o);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace concord

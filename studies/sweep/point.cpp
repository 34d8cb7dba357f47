#include "studies/sweep/point.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/theorem1/eq09_lyapunov.h"
#include "lib/theorem1/eq20_bound.h"
#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"
#include "studies/verify/checks/r_lg.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Summary and Lyapunov columns, after index, law, the axes, status, diverged_time, reason.
const std::vector<std::pair<std::string, std::string>>& SummaryColumns() {
  static const std::vector<std::pair<std::string, std::string>> c = {
      {"t_reached", "time the integration reached, s"},
      {"steps", "accepted integrator steps"},
      {"ise_sum", "sum over robots of the ISE of v_xi - v_x0"},
      {"iae_sum", "sum over robots of the IAE of v_xi - v_x0"},
      {"energy_sum", "sum over robots of the integral of ||u_i||^2"},
      {"peak_u_max", "largest peak ||u_i|| over robots"},
      {"margin_min", "minimum over the output grid of the margin of (20) (positive: (20) certifies V-dot <= 0)"},
      {"margin_min_t", "time of margin_min, s"},
      {"margin_positive_fraction", "fraction of output times where the margin of (20) is positive"},
      {"vdot_nonpositive_fraction", "fraction of output times where V-dot <= 0 (V of (9), exact V-dot)"},
      {"vdot_max", "largest V-dot over the output grid"},
      {"step14_inside_fraction", "fraction of output times where step (14)'s norm is inside (0, 1)"},
      {"c_gt_gamma1_margin", "min over robots and time of c_i - gamma_i1 (empty: the law has no c)"},
      {"gains_bounded", "1 when every adaptive gain settles over the last 10 % of the run"},
      {"xi_ultimate_bound", "max |xi| after the last fault window"},
      {"static_holds", "1 when every static condition of verify holds"},
      {"static_failing", "number of static checks that do not hold"},
      {"r_LG_eig_margin", "r min Re lambda(L + G) - 1 (r(L + G) >= I, eigenvalue reading)"},
      {"r_LG_sym_margin", "r lambda_min(sym(L + G)) - 1 (symmetric-part reading)"},
      {"lmi_proof_min", "min over robots of the largest lambda_min(Q) the P_i admit, proof form"},
      {"lmi_form8_min", "min over robots of the largest lambda_min(Q) the P_i admit, form (8)"},
      {"spanning_tree", "1 when the graph has a spanning tree rooted at the leader"},
  };
  return c;
}

const std::vector<std::pair<std::string, std::string>>& RobotColumns() {
  static const std::vector<std::pair<std::string, std::string>> c = {
      {"ise", "ISE of v_xi - v_x0"},
      {"iae", "IAE of v_xi - v_x0"},
      {"ise_position", "ISE of p_xi - p_x0 - d_xi"},
      {"iae_position", "IAE of p_xi - p_x0 - d_xi"},
      {"energy", "integral of ||u_i||^2"},
      {"peak_u", "max ||u_i|| over accepted steps"},
      {"convergence_first", "convergence time of the first phase (from t = 0), s; empty: not converged"},
      {"convergence_last", "convergence time of the last phase (after the last fault window), s"},
  };
  return c;
}

std::string Num(double v) { return ExactNumber(v); }
std::string Flag(bool b) { return b ? "1" : "0"; }

nlohmann::json JNum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// A --set value as JSON (numbers stay numbers).
nlohmann::json ValueJson(const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (!v.empty() && end == v.c_str() + v.size() && std::isfinite(d)) return d;
  return v;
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
  synthesis::SynthOptions so;
  so.form = spec.synthesis.form;
  so.objective = spec.synthesis.objective;
  so.qmin = spec.synthesis.qmin;
  so.epsilon = spec.synthesis.epsilon;
  so.normalise = spec.synthesis.normalise;
  so.backend = spec.synthesis.backend;
  so.gain_convention = spec.synthesis.gain_convention;
  GainSet gains = s.gains;
  gains.convention = so.gain_convention;
  gains.source = "resynthesised per point";
  for (const auto& [id, a] : s.robots) {
    const auto r = synthesis::SynthesizeAgent(id, a.A, a.B, so);
    if (!r.certificate.passed || (r.status != "optimal" && r.status != "feasible"))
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

// Every k-th output sample (and the last), k = round(dt / output_dt); empty when k <= 1.
SimulationResult Decimate(const SimulationResult& r, double dt, double output_dt) {
  SimulationResult out;
  const long k = output_dt > 0 ? std::lround(dt / output_dt) : 0;
  if (k <= 1 || r.trajectory.size() < 3) return out;
  out.integration = r.integration;  // everything but the trajectory, which is thinned
  out.robots = r.robots;
  out.adaptive_names = r.adaptive_names;
  out.readings = r.readings;
  out.n = r.n;
  out.m = r.m;
  out.followers = r.followers;
  const Trajectory& a = r.trajectory;
  Trajectory& b = out.trajectory;
  b.state_size = a.state_size;
  b.inputs = a.inputs;
  b.quadratures = a.quadratures;
  const std::size_t n = a.size(), kept = n / static_cast<std::size_t>(k) + 2;
  b.t.reserve(kept);
  b.y.reserve(kept * a.state_size);
  b.u.reserve(kept * a.inputs);
  b.q.reserve(kept * a.quadratures);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % static_cast<std::size_t>(k) != 0 && i + 1 != n) continue;
    b.t.push_back(a.t[i]);
    b.y.insert(b.y.end(), a.y.begin() + i * a.state_size, a.y.begin() + (i + 1) * a.state_size);
    if (a.inputs) b.u.insert(b.u.end(), a.u.begin() + i * a.inputs, a.u.begin() + (i + 1) * a.inputs);
    if (a.quadratures) b.q.insert(b.q.end(), a.q.begin() + i * a.quadratures, a.q.begin() + (i + 1) * a.quadratures);
  }
  return out;
}

const ConditionCheck* Find(const std::vector<ConditionCheck>& v, CheckId id, const std::string& reading = "") {
  for (const auto& c : v)
    if (c.id == id && (reading.empty() || c.reading == reading)) return &c;
  return nullptr;
}

}  // namespace

std::vector<ConditionCheck> StaticConditionCache::Get(const Scenario& s) {
  // Everything StaticConditions reads except law.r, which only r_LG_ge_I uses (patched below).
  std::string key = s.gains.convention;
  for (const auto& [i, a] : s.robots) {
    const AgentGains& g = s.gains.robots.at(i);
    key += fmt::format("|{}", i);
    for (const Eigen::MatrixXd* M : {&a.A, &a.B, &g.P, &g.K_file, &g.Gamma_file}) AppendMatrix(key, *M);
  }
  AppendMatrix(key, s.graph.H());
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
    if (c.id == CheckId::kRLgGeI) c = RLgCheck(s.graph, s.law.r.all, c.reading);
  return checks;
}

std::vector<std::string> SweepColumns(const SweepSpec& spec, int followers) {
  std::vector<std::string> c = {"index", "law"};
  for (const auto& a : spec.axes) c.push_back(a.key);
  for (const char* s : {"status", "diverged_time", "reason"}) c.push_back(s);
  for (const auto& [name, what] : SummaryColumns()) c.push_back(name);
  for (int i = 1; i <= followers; ++i)
    for (const auto& [name, what] : RobotColumns()) c.push_back(fmt::format("{}_{}", name, i));
  return c;
}

nlohmann::json SweepColumnDefinitions() {
  nlohmann::json d = {{"index", "point index (the order of results.csv)"},
                      {"law", "control law of the point"},
                      {"<axis key>", "the value the axis set at this point (as applied with --set)"},
                      {"status", "ok | diverged | failed"},
                      {"diverged_time", "diverged: time of the blow-up (|state| > divergence_threshold, non-finite) "
                                        "or of the integrator's failure, s"},
                      {"reason", "diverged, failed: why"}};
  for (const auto& [name, what] : SummaryColumns()) d[name] = what;
  for (const auto& [name, what] : RobotColumns()) d[name + "_<i>"] = what + " (robot i)";
  return d;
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
  const SweepSpec& spec = *ctx.spec;
  const auto t0 = std::chrono::steady_clock::now();
  SweepPointResult res;
  res.index = p.index;
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < spec.axes.size(); ++k) params[spec.axes[k].key] = ValueJson(p.values[k]);
  nlohmann::json rec = {{"index", p.index}, {"law", p.law}, {"params", params}, {"sets", p.sets}};

  std::map<std::string, std::string> cell;  // column -> text; missing: empty
  cell["index"] = std::to_string(p.index);
  cell["law"] = p.law;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) cell[spec.axes[k].key] = p.values[k];

  try {
    Scenario s = ParseScenario(ctx.base_root, spec.base, p.sets);
    if (spec.gains == "resynthesise") Resynthesise(spec, s);
    const SimulationResult sim = Simulate(s);
    const Trajectory& tr = sim.trajectory;
    // Diverged: the integrator's failure, or a state that leaves the threshold (or is not finite).
    res.status = "ok";
    if (!sim.ok()) {
      res.status = "diverged";
      res.diverged_time = sim.integration.t_reached;
      res.reason = fmt::format("integrator {}: {}", ode::ToString(sim.integration.status), sim.integration.message);
    } else {
      for (std::size_t k = 0; k < tr.size() && res.status == "ok"; ++k) {
        for (int j = 0; j < tr.state_size; ++j) {
          const double v = tr.Y(k, j);
          if (!std::isfinite(v) || std::abs(v) > spec.divergence_threshold) {
            res.status = "diverged";
            res.diverged_time = tr.t[k];
            res.reason = fmt::format("|state {}| = {:.6g} exceeds divergence_threshold {:g}", j, std::abs(v),
                                     spec.divergence_threshold);
            break;
          }
        }
      }
    }
    cell["t_reached"] = Num(sim.integration.t_reached);
    cell["steps"] = std::to_string(sim.integration.stats.steps);
    double ise = 0, iae = 0, energy = 0, peak = 0;
    nlohmann::json robots = nlohmann::json::array();
    for (const auto& m : sim.robots) {
      ise += m.ise;
      iae += m.iae;
      energy += m.energy;
      peak = std::max(peak, m.peak_u);
      const std::string sfx = fmt::format("_{}", m.id);
      cell["ise" + sfx] = Num(m.ise);
      cell["iae" + sfx] = Num(m.iae);
      cell["ise_position" + sfx] = Num(m.ise_p);
      cell["iae_position" + sfx] = Num(m.iae_p);
      cell["energy" + sfx] = Num(m.energy);
      cell["peak_u" + sfx] = Num(m.peak_u);
      nlohmann::json conv = nlohmann::json::array();
      for (const auto& c : m.convergence) conv.push_back(c.time ? JNum(*c.time) : nlohmann::json(nullptr));
      if (!m.convergence.empty() && m.convergence.front().time) cell["convergence_first" + sfx] = Num(*m.convergence.front().time);
      if (!m.convergence.empty() && m.convergence.back().time) cell["convergence_last" + sfx] = Num(*m.convergence.back().time);
      robots.push_back({{"id", m.id}, {"ise", JNum(m.ise)}, {"iae", JNum(m.iae)}, {"ise_position", JNum(m.ise_p)},
                        {"iae_position", JNum(m.iae_p)}, {"control_energy", JNum(m.energy)},
                        {"peak_u", JNum(m.peak_u)}, {"convergence", conv}});
    }
    cell["ise_sum"] = Num(ise);
    cell["iae_sum"] = Num(iae);
    cell["energy_sum"] = Num(energy);
    cell["peak_u_max"] = Num(peak);
    rec["metrics"] = {{"robots", robots}, {"ise_sum", JNum(ise)}, {"iae_sum", JNum(iae)},
                      {"energy_sum", JNum(energy)}, {"peak_u_max", JNum(peak)}};
    rec["integrator"] = {{"status", ode::ToString(sim.integration.status)}, {"t_reached", sim.integration.t_reached},
                         {"steps", sim.integration.stats.steps}, {"rhs_evals", sim.integration.stats.rhs_evals},
                         {"restarts", sim.integration.stats.restarts}};

    // Static conditions (cached), and the dynamic ones along the run when it did not blow up.
    const auto statics = ctx.statics.Get(s);
    int failing = 0;
    nlohmann::json failing_ids = nlohmann::json::array();
    double lmi_proof = INFINITY, lmi_form8 = INFINITY;
    for (const auto& c : statics) {
      if (!c.holds) {
        ++failing;
        failing_ids.push_back(c.Label());
      }
      if (c.id == CheckId::kLmiProofForm) lmi_proof = std::min(lmi_proof, c.margin);
      if (c.id == CheckId::kLmiForm8) lmi_form8 = std::min(lmi_form8, c.margin);
    }
    cell["static_holds"] = Flag(failing == 0);
    cell["static_failing"] = std::to_string(failing);
    const auto* eig = Find(statics, CheckId::kRLgGeI, "eigenvalues");
    const auto* sym = Find(statics, CheckId::kRLgGeI, "symmetric_part");
    const auto* tree = Find(statics, CheckId::kSpanningTree);
    if (eig) cell["r_LG_eig_margin"] = Num(eig->margin);
    if (sym) cell["r_LG_sym_margin"] = Num(sym->margin);
    if (tree) cell["spanning_tree"] = Flag(tree->holds);
    cell["lmi_proof_min"] = Num(lmi_proof);
    cell["lmi_form8_min"] = Num(lmi_form8);
    rec["static"] = {{"holds", failing == 0}, {"failing", failing_ids},
                     {"r_LG_eig_margin", eig ? JNum(eig->margin) : nlohmann::json(nullptr)},
                     {"r_LG_sym_margin", sym ? JNum(sym->margin) : nlohmann::json(nullptr)},
                     {"lmi_proof_min", JNum(lmi_proof)}, {"lmi_form8_min", JNum(lmi_form8)}};
    if (res.status == "ok") {
      const SimulationResult coarse = Decimate(sim, spec.analysis_dt, s.integrator.output_dt);
      const SimulationResult& an = coarse.trajectory.size() ? coarse : sim;
      const LyapunovSeries L = LyapunovAlong(s, an);
      const BoundSeries B = BoundAlong(s, an, ProofQbarMin(s));
      const auto dyn = DynamicConditions(s, an, L, B);
      const SeriesSummary sum = Summarise(L, B);
      const std::size_t nonpos = sum.vdot_nonpositive, mpos = sum.margin_positive, s14 = sum.step14_inside;
      const double vmax = sum.vdot_max, mmin = sum.margin_min, tmin = sum.margin_min_t;
      const double nl = std::max<double>(1.0, static_cast<double>(L.t.size()));
      const double nb = std::max<double>(1.0, static_cast<double>(B.t.size()));
      double cmin = INFINITY;
      bool bounded = true;
      double ub = kNaN;
      for (const auto& c : dyn) {
        if (c.id == CheckId::kCGtGamma1) cmin = std::min(cmin, c.margin);
        if (c.id == CheckId::kGainsBounded) bounded = bounded && c.holds;
        if (c.id == CheckId::kUltimateBoundXi) ub = c.margin;
      }
      cell["margin_min"] = Num(mmin);
      cell["margin_min_t"] = Num(tmin);
      cell["margin_positive_fraction"] = Num(static_cast<double>(mpos) / nb);
      cell["vdot_nonpositive_fraction"] = Num(static_cast<double>(nonpos) / nl);
      cell["vdot_max"] = Num(vmax);
      cell["step14_inside_fraction"] = Num(static_cast<double>(s14) / nb);
      if (std::isfinite(cmin)) cell["c_gt_gamma1_margin"] = Num(cmin);
      cell["gains_bounded"] = Flag(bounded);
      cell["xi_ultimate_bound"] = Num(ub);
      rec["lyapunov"] = {{"margin_min", JNum(mmin)}, {"margin_min_t", JNum(tmin)},
                         {"margin_positive_fraction", static_cast<double>(mpos) / nb},
                         {"vdot_nonpositive_fraction", static_cast<double>(nonpos) / nl}, {"vdot_max", JNum(vmax)},
                         {"step14_inside_fraction", static_cast<double>(s14) / nb},
                         {"c_gt_gamma1_margin", JNum(cmin)}, {"gains_bounded", bounded},
                         {"xi_ultimate_bound", JNum(ub)}};
    }
  } catch (const std::exception& e) {  // a bad value, a failed synthesis: the point's failure
    res.status = "failed";
    res.reason = e.what();
  }
  cell["status"] = res.status;
  if (res.status == "diverged") cell["diverged_time"] = Num(res.diverged_time);
  cell["reason"] = res.reason;
  rec["status"] = res.status;
  rec["diverged_time"] = res.status == "diverged" ? JNum(res.diverged_time) : nlohmann::json(nullptr);
  rec["reason"] = res.reason;
  for (const auto& col : SweepColumns(spec, ctx.followers)) {
    auto it = cell.find(col);
    res.cells.push_back(it == cell.end() ? std::string() : it->second);
  }
  res.json = rec.dump();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace concord

#include "lib/network/simulation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "lib/network/network.h"

namespace concord {

std::vector<PhaseConvergence> ConvergenceTimes(const std::vector<double>& t,
                                               const std::vector<double>& e, double band,
                                               const std::vector<double>& phase_starts,
                                               const std::vector<double>& phase_ends) {
  std::vector<PhaseConvergence> out;
  for (std::size_t p = 0; p < phase_starts.size(); ++p) {
    PhaseConvergence c;
    c.start = phase_starts[p];
    c.end = phase_ends[p];
    // Last sample in the phase outside the band; convergence is where the error re-enters.
    std::optional<std::size_t> last_out;
    std::optional<std::size_t> last_in_phase;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] < c.start - 1e-12 || t[k] > c.end + 1e-12) continue;
      last_in_phase = k;
      if (!(std::abs(e[k]) <= band)) last_out = k;
    }
    if (!last_in_phase) {
      out.push_back(c);
      continue;
    }
    if (!last_out) {
      c.time = 0.0;
    } else if (*last_out != *last_in_phase) {
      const std::size_t k = *last_out;
      const double a = std::abs(e[k]), b = std::abs(e[k + 1]);
      // |e| crosses the band between samples k and k + 1.
      const double frac = (std::isfinite(a) && a != b) ? std::clamp((a - band) / (a - b), 0.0, 1.0) : 1.0;
      c.time = t[k] + frac * (t[k + 1] - t[k]) - c.start;
    }
    out.push_back(c);
  }
  return out;
}

namespace {

std::string RobotList(const std::vector<int>& ids) {
  std::string out;
  for (int i : ids) out += (out.empty() ? "" : ", ") + std::to_string(i);
  return out;
}

// Active followers the leader does not reach (withdrawn robots relay nothing).
std::vector<int> Unreachable(const Platoon& p) {
  std::vector<int> out;
  for (int i : p.graph.UnreachableFromLeader())
    if (p.mode(i) == Participation::kActive) out.push_back(i);
  return out;
}

std::string EdgeText(const TopologyEdit::Edge& e, bool weighted) {
  if (weighted && e.w != 1.0) return fmt::format("[{}, {}, {}]", e.i, e.j, e.w);
  return fmt::format("[{}, {}]", e.i, e.j);
}

// The piecewise run: each state event (band entry or exit before isolation is armed, a threshold
// crossing after) or time event (arming, planned edit) ends a piece; the platoon is edited and a
// new PlatoonSystem (which assumes a fixed graph) continues from the state and quadratures.
class PiecewiseRun {
 public:
  PiecewiseRun(const Scenario& s, Platoon& platoon, ControlLaw& law, SimulationResult& r)
      : s_(s), p_(platoon), law_(law), r_(r), N_(static_cast<int>(platoon.followers.size())) {
    p_.participation.assign(N_, Participation::kActive);
  }

  // record(t, y, q, u) for each output sample.
  using Record = std::function<void(double, const double*, const double*, const double*)>;
  void Run(std::vector<double> y, std::vector<double>& q_total, std::vector<double>& peak_u,
           const Record& record);

 private:
  std::vector<RootMonitor> Monitors() const;
  void Withdraw(int i, double t, double signal, std::vector<double>& y);
  void WithdrawAbove(double t, std::vector<double>& y);  // signals already at the threshold
  void ApplyEdits(double t);
  void CheckTree(double t, bool& tree, std::vector<int>& unreachable, const std::string& after);

  const Scenario& s_;
  Platoon& p_;
  ControlLaw& law_;
  SimulationResult& r_;
  int N_;
  bool armed_ = false;
  std::optional<double> all_in_since_;
  std::size_t next_edit_ = 0;
  std::vector<int> withdrawn_now_;
  const std::vector<double>* q_ = nullptr;  // quadratures so far
};

std::vector<RootMonitor> PiecewiseRun::Monitors() const {
  std::vector<RootMonitor> m;
  if (!s_.isolation.enabled) return m;
  for (int i = 1; i <= N_; ++i) {
    if (p_.mode(i) != Participation::kActive) continue;
    if (!armed_) {
      m.push_back({RootMonitor::Kind::kBand, i, s_.metrics.band});
    } else {
      m.push_back({s_.isolation.signal == "u" ? RootMonitor::Kind::kUAbove : RootMonitor::Kind::kVxAbove, i,
                   s_.isolation.threshold.at(i)});
    }
  }
  return m;
}

void PiecewiseRun::CheckTree(double t, bool& tree, std::vector<int>& unreachable, const std::string& after) {
  unreachable = Unreachable(p_);
  tree = unreachable.empty();
  if (!tree && !r_.events.spanning_tree_lost_at) {
    r_.events.spanning_tree_lost_at = t;
    r_.warnings.push_back(fmt::format("t = {}: after {}, robots {} no longer reach the leader (no directed "
                                      "spanning tree; they run on)", t, after, RobotList(unreachable)));
  }
}

void PiecewiseRun::Withdraw(int i, double t, double signal, std::vector<double>& y) {
  const bool instant = s_.isolation.braking == "instant";
  p_.participation[i - 1] = instant ? Participation::kStopped : Participation::kCoasting;
  if (instant) {
    // Braked to rest: the actuated (velocity) components of x_i are zeroed.
    const Agent& a = p_.followers[i - 1];
    const int off = a.n() * i;
    for (int k = 0; k < a.n(); ++k)
      if (a.B.row(k).cwiseAbs().maxCoeff() > 0.0) y[off + k] = 0.0;
  }
  if (s_.isolation.reading == "cut") {
    p_.graph.RemoveRobot(i);  // nobody hears it any more
  } else {
    // stopped_broadcast: it stops listening, its neighbours keep hearing its (stopped) state.
    std::vector<int> from;
    for (const auto& nb : p_.graph.InNeighbours(i)) from.push_back(nb.j);
    for (int j : from) p_.graph.RemoveEdge(i, j);
    p_.graph.SetPinning(i, 0.0);
  }
  IsolationRecord rec;
  rec.robot = i;
  rec.t = t;
  rec.signal = signal;
  rec.threshold = s_.isolation.threshold.at(i);
  rec.metrics.assign(q_->begin() + kMetricCount * (i - 1), q_->begin() + kMetricCount * i);
  CheckTree(t, rec.spanning_tree, rec.unreachable, fmt::format("robot {} withdrew", i));
  r_.events.isolations.push_back(rec);
  withdrawn_now_.push_back(i);
}

void PiecewiseRun::WithdrawAbove(double t, std::vector<double>& y) {
  // A graph edit or another withdrawal can put a signal over its threshold at once (u), and the
  // arming can find one there: root functions only see crossings, so check the level here.
  for (int round = 0; round < N_; ++round) {
    PlatoonSystem sys(p_, law_);
    sys.SetMonitors(Monitors());
    int found = 0;
    double value = 0.0;
    for (int k = 0; k < sys.RootCount(); ++k) {
      const double v = sys.MonitorSignal(k, t, y.data());
      if (v >= sys.monitors()[k].level) {
        found = sys.monitors()[k].robot;
        value = v;
        break;
      }
    }
    if (found == 0) return;
    Withdraw(found, t, value, y);
  }
}

void PiecewiseRun::ApplyEdits(double t) {
  const auto& edits = s_.topology_edits;
  while (next_edit_ < edits.size() && edits[next_edit_].t <= t) {
    const TopologyEdit& e = edits[next_edit_++];
    GraphEditRecord rec;
    rec.t = t;
    for (const auto& x : e.remove) {
      const std::string what = "remove " + EdgeText(x, false);
      if (x.j == 0) {
        if (p_.graph.removed(x.i)) {
          rec.skipped.push_back(what + ": robot " + std::to_string(x.i) + " has withdrawn");
          continue;
        }
        if (p_.graph.g(x.i) <= 0.0) {
          rec.skipped.push_back(what + ": no such edge");
          continue;
        }
        p_.graph.SetPinning(x.i, 0.0);
      } else {
        if (p_.graph.a(x.i, x.j) <= 0.0) {
          rec.skipped.push_back(what + ": no such edge");
          continue;
        }
        p_.graph.RemoveEdge(x.i, x.j);
      }
      rec.applied.push_back(what);
    }
    for (const auto& x : e.add) {
      const std::string what = "add " + EdgeText(x, true);
      const int gone = p_.mode(x.i) != Participation::kActive ? x.i
                       : (x.j > 0 && p_.graph.removed(x.j)) ? x.j : 0;
      if (gone != 0) {
        rec.skipped.push_back(what + ": robot " + std::to_string(gone) + " has withdrawn");
        continue;
      }
      if (x.j == 0) {
        p_.graph.SetPinning(x.i, x.w);
      } else {
        p_.graph.SetEdge(x.i, x.j, x.w);
      }
      rec.applied.push_back(what);
    }
    for (const auto& k : rec.skipped) r_.warnings.push_back(fmt::format("topology_edits at t = {}: {}: skipped", t, k));
    CheckTree(t, rec.spanning_tree, rec.unreachable, "a planned topology edit");
    r_.events.edits.push_back(rec);
  }
}

void PiecewiseRun::Run(std::vector<double> y, std::vector<double>& q_total, std::vector<double>& peak_u,
                       const Record& record) {
  const double horizon = s_.horizon;
  const double tol = 1e-12 * std::max(1.0, horizon);
  ode::IntegrationResult& total = r_.integration;
  total = ode::IntegrationResult();
  total.options = s_.integrator;
  const IsolationOptions& iso = s_.isolation;
  const int Q = kMetricCount * N_;
  q_total.assign(Q, 0.0);
  q_ = &q_total;
  ode::IntegratorOptions opt = s_.integrator;
  opt.output_origin = 0.0;  // one grid k * dt over every piece
  double t = 0.0;

  auto inside_now = [&](PlatoonSystem& sys, const std::vector<double>& yy, double tt) {
    for (int k = 0; k < sys.RootCount(); ++k)
      if (sys.MonitorSignal(k, tt, yy.data()) > s_.metrics.band) return false;
    return true;
  };
  if (iso.enabled) {
    PlatoonSystem sys(p_, law_);
    sys.SetMonitors(Monitors());
    if (inside_now(sys, y, 0.0)) all_in_since_ = 0.0;
  }

  // Time events due at t: the arming (dwell seconds after the last band entry), planned edits.
  auto time_events = [&]() {
    if (iso.enabled && !armed_ && all_in_since_ && *all_in_since_ + iso.dwell <= t + tol) {
      armed_ = true;
      r_.events.converged_at = all_in_since_;
      r_.events.armed_at = t;
      WithdrawAbove(t, y);
    }
    if (next_edit_ < s_.topology_edits.size() && s_.topology_edits[next_edit_].t <= t + tol) {
      ApplyEdits(t);
      if (armed_) WithdrawAbove(t, y);
    }
  };
  time_events();  // a zero dwell can arm at t = 0

  bool first = true;
  while (t < horizon - tol) {
    double t_stop = horizon;
    std::string end = "horizon";
    if (next_edit_ < s_.topology_edits.size() && s_.topology_edits[next_edit_].t < t_stop) {
      t_stop = s_.topology_edits[next_edit_].t;
      end = "edit";
    }
    if (iso.enabled && !armed_ && all_in_since_ && *all_in_since_ + iso.dwell < t_stop) {
      t_stop = *all_in_since_ + iso.dwell;
      end = "armed";
    }
    // One step budget for the whole run, as for a single integration.
    opt.max_steps = s_.integrator.max_steps - total.stats.steps;
    if (opt.max_steps < 1 || r_.events.pieces.size() >= 1'000'000) {
      total.status = ode::IntegratorStatus::kTooMuchWork;
      total.message = fmt::format("{}: more than max_steps = {} steps (or 1e6 pieces) before t = {} (stopped at "
                                  "t = {})", s_.integrator.name, s_.integrator.max_steps, horizon, t);
      return;
    }
    PlatoonSystem system(p_, law_);
    system.SetMonitors(Monitors());
    PlatoonSystem observer(p_, law_);
    opt.output_at_t0 = first;
    opt.output_at_t1 = end == "horizon";
    first = false;
    const std::vector<double> q_base = q_total;
    std::vector<double> qs(Q);
    const ode::IntegrationResult res = ode::MakeIntegrator(opt)->Integrate(
        system, t, t_stop, y, [&](double to, const double* yo, const double* qo) {
          for (int k = 0; k < Q; ++k) qs[k] = q_base[k] + qo[k];
          record(to, yo, qs.data(), observer.Controls(to, yo));
        });
    for (int i = 0; i < N_; ++i) peak_u[i] = std::max(peak_u[i], system.peak_u()[i]);
    auto& st = total.stats;
    st.steps += res.stats.steps;
    st.rhs_evals += res.stats.rhs_evals;
    st.jac_evals += res.stats.jac_evals;
    st.linear_setups += res.stats.linear_setups;
    st.error_test_failures += res.stats.error_test_failures;
    st.nonlinear_conv_failures += res.stats.nonlinear_conv_failures;
    st.restarts += res.stats.restarts + (r_.events.pieces.empty() ? 0 : 1);
    st.wall_time_s += res.stats.wall_time_s;
    PieceRecord piece;
    piece.t0 = t;
    piece.t1 = res.t_reached;
    piece.steps = res.stats.steps;
    total.t_reached = res.t_reached;
    if (!res.ok()) {
      total.status = res.status;
      total.message = res.message;
      piece.end = "failed";
      piece.spanning_tree = Unreachable(p_).empty();
      r_.events.pieces.push_back(piece);
      return;
    }
    y = res.y_end;
    for (int k = 0; k < Q; ++k) q_total[k] += res.q_end[k];
    t = res.t_reached;
    if (res.stopped_at_event()) {
      const auto& found = res.event->roots;
      if (!armed_) {
        // Band entries and exits: who is inside now (crossings by their direction).
        bool all = true;
        for (int k = 0; k < system.RootCount(); ++k) {
          const bool in = found[k] != 0 ? found[k] > 0 : system.MonitorSignal(k, t, y.data()) <= s_.metrics.band;
          all = all && in;
        }
        if (!all) all_in_since_.reset();
        else if (!all_in_since_) all_in_since_ = t;
        piece.end = "band";
      } else {
        std::vector<std::pair<int, double>> out;
        for (int k = 0; k < system.RootCount(); ++k)
          if (found[k] > 0) out.push_back({system.monitors()[k].robot, system.MonitorSignal(k, t, y.data())});
        for (const auto& [i, v] : out) Withdraw(i, t, v, y);
        WithdrawAbove(t, y);
        piece.end = "isolation";
      }
    } else {
      piece.end = end;
      if (end == "horizon") t = horizon;
    }
    time_events();
    piece.withdrawn = withdrawn_now_;
    withdrawn_now_.clear();
    piece.spanning_tree = Unreachable(p_).empty();
    r_.events.pieces.push_back(piece);
  }
  total.status = ode::IntegratorStatus::kOk;
  total.t_reached = horizon;
}

// The first time every follower has been inside the band for dwell seconds, on the samples.
std::optional<double> SampledConvergence(const Trajectory& tr, const Platoon& p, double band, double dwell) {
  const int N = static_cast<int>(p.followers.size());
  std::optional<double> since;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    bool all = true;
    for (int i = 1; i <= N && all; ++i) {
      const int vx = p.followers[i - 1].vx_index;
      all = std::abs(tr.Y(k, p.leader.n() * i + vx) - tr.Y(k, vx)) <= band;
    }
    if (!all) {
      since.reset();
    } else {
      if (!since) since = tr.t[k];
      if (tr.t[k] - *since >= dwell) return since;
    }
  }
  return std::nullopt;
}

}  // namespace

SimulationResult Simulate(const Scenario& s) {
  Platoon platoon = BuildPlatoon(s);
  const int n = platoon.leader.n(), m = platoon.leader.m();
  auto law = MakeLaw(s.law, n, m);
  const int N = static_cast<int>(platoon.followers.size());

  SimulationResult r;
  r.n = n;
  r.m = m;
  r.followers = N;
  r.adaptive_names = law->AdaptiveNames();
  r.readings = law->Readings();
  r.events.options = s.isolation;
  r.events.piecewise = s.isolation.enabled || !s.topology_edits.empty();
  std::vector<double> y0, peak_u(N, 0.0), q_total;
  int state_size = 0;
  {
    PlatoonSystem probe(platoon, *law);
    y0 = probe.InitialState();
    state_size = probe.StateSize();
  }
  Trajectory& tr = r.trajectory;
  tr.state_size = state_size;
  tr.inputs = N * m;
  tr.quadratures = kMetricCount * N;
  const std::size_t expected = static_cast<std::size_t>(s.horizon / s.integrator.output_dt) + 2;
  tr.t.reserve(expected);
  tr.y.reserve(expected * tr.state_size);
  tr.u.reserve(expected * tr.inputs);
  tr.q.reserve(expected * tr.quadratures);

  // The observer evaluates the controls on its own copy so it never disturbs the integrator's
  // (controls do not depend on the faults, so it needs no segment). Rebuilt when the platoon changes.
  auto record = [&](double t, const double* y, const double* q, const double* u) {
    tr.t.push_back(t);
    tr.y.insert(tr.y.end(), y, y + tr.state_size);
    tr.q.insert(tr.q.end(), q, q + tr.quadratures);
    tr.u.insert(tr.u.end(), u, u + tr.inputs);
  };

  if (!r.events.piecewise) {
    PlatoonSystem system(platoon, *law);
    PlatoonSystem observer(platoon, *law);
    auto integrator = ode::MakeIntegrator(s.integrator);
    r.integration = integrator->Integrate(system, 0.0, s.horizon, y0,
                                          [&](double t, const double* y, const double* q) {
                                            record(t, y, q, observer.Controls(t, y));
                                          });
    peak_u = system.peak_u();
  } else {
    PiecewiseRun run(s, platoon, *law, r);
    run.Run(y0, q_total, peak_u, record);
  }
  r.events.graph_end = platoon.graph;

  // Phases: t = 0 and every window close; each ends at the next window event or the horizon.
  const double t_end = tr.t.empty() ? 0.0 : tr.t.back();
  std::vector<double> events = platoon.faults.WindowOpenTimes(0.0, s.horizon);
  const auto closes = platoon.faults.WindowCloseTimes(0.0, s.horizon);
  events.insert(events.end(), closes.begin(), closes.end());
  events.push_back(s.horizon);
  std::sort(events.begin(), events.end());
  std::vector<double> starts{0.0}, ends;
  for (double c : closes)
    if (c < s.horizon) starts.push_back(c);
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  for (double st : starts) {
    auto it = std::upper_bound(events.begin(), events.end(), st + 1e-12);
    ends.push_back(std::min(it == events.end() ? s.horizon : *it, t_end));
  }

  const std::optional<double> steady_from =
      s.isolation.enabled ? r.events.converged_at
                          : SampledConvergence(tr, platoon, s.metrics.band, s.isolation.dwell);

  const std::size_t K = tr.size();
  std::vector<double> e(K);
  for (int i = 1; i <= N; ++i) {
    const Agent& a = platoon.followers[i - 1];
    RobotMetrics rm;
    rm.id = i;
    const double* q = nullptr;
    if (r.events.piecewise && r.ok()) {
      q = q_total.data() + kMetricCount * (i - 1);
    } else if (K > 0) {
      q = tr.q.data() + (K - 1) * tr.quadratures + kMetricCount * (i - 1);
    }
    if (q) {
      rm.ise_horizon = q[kIseV];
      rm.iae_horizon = q[kIaeV];
    }
    for (const auto& rec : r.events.isolations) {
      if (rec.robot != i) continue;
      rm.isolated_at = rec.t;
      q = rec.metrics.data();  // a withdrawn robot's metrics stop at its withdrawal
    }
    if (q) {
      rm.ise = q[kIseV];
      rm.iae = q[kIaeV];
      rm.ise_p = q[kIseP];
      rm.iae_p = q[kIaeP];
      rm.energy = q[kEnergy];
    }
    const double t_last = rm.isolated_at.value_or(s.horizon);
    rm.peak_u = peak_u[i - 1];
    std::vector<double> ti, ei;  // samples while the robot takes part
    for (std::size_t k = 0; k < K; ++k) {
      double uu = 0.0;
      for (int j = 0; j < m; ++j) uu += tr.U(k, (i - 1) * m + j) * tr.U(k, (i - 1) * m + j);
      rm.peak_u = std::max(rm.peak_u, std::sqrt(uu));  // the output grid counts as steps too
      e[k] = tr.Y(k, n * i + a.vx_index) - tr.Y(k, a.vx_index);
      if (tr.t[k] <= t_last) {
        ti.push_back(tr.t[k]);
        ei.push_back(e[k]);
      }
    }
    // A withdrawn robot has no phase that starts after its withdrawal.
    std::vector<double> starts_i, ends_i;
    for (std::size_t p = 0; p < starts.size(); ++p)
      if (starts[p] < t_last || !rm.isolated_at) {
        starts_i.push_back(starts[p]);
        ends_i.push_back(std::min(ends[p], t_last));
      }
    rm.convergence = ConvergenceTimes(rm.isolated_at ? ti : tr.t, rm.isolated_at ? ei : e, s.metrics.band,
                                      starts_i, ends_i);

    // Section II.C: windows as written, and the steady-state criterion on the run.
    FaultClass& fc = rm.fault;
    for (const auto& sig : platoon.faults.signals()) {
      if (sig.robot != i || sig.severity == 0.0) continue;
      if (std::isinf(sig.t_off)) fc.windows = "permanent";
      else if (fc.windows == "none") fc.windows = "intermittent";
    }
    fc.from = steady_from;
    if (steady_from) {
      const double thr = s.isolation.threshold.at(i);
      for (std::size_t k = 0; k < K; ++k) {
        if (tr.t[k] < *steady_from || tr.t[k] > t_last) continue;
        double uu = 0.0;
        for (int j = 0; j < m; ++j) uu += tr.U(k, (i - 1) * m + j) * tr.U(k, (i - 1) * m + j);
        const double sig = s.isolation.signal == "u" ? std::sqrt(uu) : std::abs(tr.Y(k, n * i + a.vx_index));
        fc.peak_signal = std::max(fc.peak_signal, sig);
        fc.peak_error = std::max(fc.peak_error, std::abs(e[k]));
      }
      for (const auto& rec : r.events.isolations)
        if (rec.robot == i) fc.peak_signal = std::max(fc.peak_signal, rec.signal);
      if (rm.isolated_at || fc.peak_signal >= thr) {
        fc.steady_state = "permanent";
      } else if (fc.peak_error > s.metrics.band) {
        fc.steady_state = "intermittent";
      } else {
        fc.steady_state = "none";
      }
    }
    r.robots.push_back(rm);
  }
  return r;
}

}  // namespace concord

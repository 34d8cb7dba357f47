// The qualitative claims of the paper's Section IV, each decided on concord's runs by a criterion
// written out with the claim. A claim whose runs are not part of the reproduction stays undecided.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/paper/study.h"

namespace concord {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// Convergence time (absolute t) in the phase that starts at `start`; +inf when the robot does
// not enter the band for good by the phase's end, or no phase starts there.
double ConvergedAt(const StudyRun& run, int robot, double start) {
  for (const auto& m : run.result.robots)
    if (m.id == robot)
      for (const auto& c : m.convergence)
        if (std::abs(c.start - start) < 1e-9) return c.time ? c.start + *c.time : kNever;
  return kNever;
}

const RobotMetrics* Metrics(const StudyRun& run, int robot) {
  for (const auto& m : run.result.robots)
    if (m.id == robot) return &m;
  return nullptr;
}

// Largest |u_x| of robot i on [t0, t1] over the output grid.
double PeakUx(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  double peak = 0.0;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (tr.t[k] >= t0 && tr.t[k] <= t1) peak = std::max(peak, std::abs(tr.U(k, (robot - 1) * run.result.m)));
  return peak;
}

// Over the output samples in [t0, t1]: the sum of |u_x(k+1) - u_x(k)| of robot i (total
// variation) and the largest |u_x(k+1) - u_x(k)| / dt (steepest change).
std::pair<double, double> VariationUx(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  const int col = (robot - 1) * run.result.m;
  double tv = 0.0, steep = 0.0;
  for (std::size_t k = 1; k < tr.size(); ++k)
    if (tr.t[k - 1] >= t0 && tr.t[k] <= t1) {
      const double d = std::abs(tr.U(k, col) - tr.U(k - 1, col));
      tv += d;
      steep = std::max(steep, d / (tr.t[k] - tr.t[k - 1]));
    }
  return {tv, steep};
}

// Value of state column j at the last sample at or before t.
double At(const StudyRun& run, int column, double t) {
  const Trajectory& tr = run.result.trajectory;
  std::size_t k = 0;
  while (k + 1 < tr.size() && tr.t[k + 1] <= t + 1e-12) ++k;
  return tr.Y(k, column);
}

// First time in [t0, t1] that |v_xi - v_x0| comes back inside the band after having been outside
// it (context beside the "for good" times; the platoon starts inside, at rest in formation); +inf
// if it does not.
double FirstEntry(const StudyRun& run, int robot, double t0, double t1) {
  const Trajectory& tr = run.result.trajectory;
  const int vx = run.scenario.leader.vx_index;
  bool left = false;
  for (std::size_t k = 0; k < tr.size() && tr.t[k] <= t1; ++k) {
    const bool inside = std::abs(tr.Y(k, StateLayoutOf(run.result).Robot(robot, vx)) - tr.Y(k, vx)) <= run.scenario.metrics.band;
    if (!inside) left = true;
    else if (left && tr.t[k] >= t0) return tr.t[k];
  }
  return kNever;
}

// Per robot a claim's check says yes, no, or cannot tell; the claim is supported when every robot
// says yes, not supported when one says no, and not decided otherwise.
struct Tally {
  bool no = false, open = false;
  void Add(std::optional<bool> v) {
    if (!v) open = true;
    else if (!*v) no = true;
  }
  std::optional<bool> Verdict() const {
    if (no) return false;
    if (open) return std::nullopt;
    return true;
  }
};

std::string T(double t) { return std::isinf(t) ? std::string("never") : fmt::format("{:.2f} s", t); }

// The time the robot-2 fault window closes (the phase after it), from the scenario.
double F2Close(const StudyRun& run) {
  double close = 0.0;
  for (const auto& f : run.scenario.faults.signals)
    if (f.robot == 2) close = std::max(close, std::min(f.t_off, run.scenario.horizon));
  return close;
}

double FirstFault(const StudyRun& run) {
  double first = run.scenario.horizon;
  for (const auto& f : run.scenario.faults.signals) first = std::min(first, f.t_on);
  return first;
}

class ClaimBuilder {
 public:
  explicit ClaimBuilder(const Study& s) : s_(s) {}

  // Runs the check when every run it needs is present (and simulated to its horizon).
  template <class Check>
  void Add(Claim c, const std::vector<std::string>& needs, Check check) {
    std::vector<const StudyRun*> runs;
    for (const auto& id : needs) {
      const StudyRun* r = s_.Find(id);
      if (!r) {
        c.evidence = "not decided: run '" + id + "' is not part of this reproduction (use `reproduce all`)";
        claims_.push_back(c);
        return;
      }
      if (!r->result.ok()) {
        c.evidence = "not decided: run '" + id + "' failed before its horizon";
        claims_.push_back(c);
        return;
      }
      runs.push_back(r);
    }
    check(c, runs);
    claims_.push_back(c);
  }
  std::vector<Claim> claims_;

 private:
  const Study& s_;
};

std::vector<int> Followers(const StudyRun& r, int from = 1) {
  std::vector<int> ids;
  for (const auto& m : r.result.robots)
    if (m.id >= from) ids.push_back(m.id);
  return ids;
}

}  // namespace

std::vector<Claim> CheckClaims(const Study& study) {
  ClaimBuilder b(study);

  b.Add({"no-adaptation-misses-30s", "Section IV, Fig. 5",
         "the robots were unable to achieve convergence within 30 s [without the adaptive law]",
         "law none, low severity: no follower's |v_xi - v_x0| is inside the band for good before the first fault "
         "starts (the first phase's convergence time is empty for every follower)"},
        {"none-low"}, [](Claim& c, const auto& r) {
          bool all = true;
          for (int i : Followers(*r[0])) {
            const double t = ConvergedAt(*r[0], i, 0.0);
            c.values[std::to_string(i)] = std::isinf(t) ? nlohmann::json(nullptr) : nlohmann::json(t);
            c.evidence += fmt::format("robot {}: {}; ", i, T(t));
            all = all && std::isinf(t);
          }
          c.supported = all;
          c.evidence = fmt::format("first fault at {} s; converged: ", FirstFault(*r[0])) + c.evidence;
        });

  // Lv against the others: "for good" convergence in the first phase decides; the first entry
  // into the band is listed beside it as context.
  auto lv_slower = [](std::vector<std::string> others) {
    return [others](Claim& c, const auto& r) {
      Tally tally;
      const double end = FirstFault(*r[0]);
      for (int i : Followers(*r[0])) {
        const double lv = ConvergedAt(*r[0], i, 0.0);
        nlohmann::json v = {{"lv", std::isinf(lv) ? nlohmann::json(nullptr) : nlohmann::json(lv)},
                            {"lv_first_entry", std::isinf(FirstEntry(*r[0], i, 0, end)) ? nlohmann::json(nullptr)
                                                                                 : nlohmann::json(FirstEntry(*r[0], i, 0, end))}};
        c.evidence += fmt::format("robot {}: Lv {} (first entry {})", i, T(lv), T(FirstEntry(*r[0], i, 0, end)));
        for (std::size_t k = 0; k < others.size(); ++k) {
          const double o = ConvergedAt(*r[k + 1], i, 0.0);
          v[others[k]] = std::isinf(o) ? nlohmann::json(nullptr) : nlohmann::json(o);
          c.evidence += fmt::format(", {} {} (first entry {})", others[k], T(o), T(FirstEntry(*r[k + 1], i, 0, end)));
          // Neither converging in the phase cannot tell which is slower.
          tally.Add(std::isinf(lv) && std::isinf(o) ? std::nullopt : std::optional<bool>(lv > o));
        }
        c.evidence += "; ";
        c.values[std::to_string(i)] = v;
      }
      c.supported = tally.Verdict();
      c.evidence = fmt::format("first phase [0, {} s]; ", end) + c.evidence;
    };
  };
  b.Add({"lv-slower-than-proposed", "Section IV, Figs 7(b) and 8(b)",
         "the adaptive law proposed in [28] (Lv) has a slower convergence performance than that of the proposed "
         "adaptive law",
         "low severity: every follower's first-phase convergence time (inside the band for good) under Lv's law is "
         "later than under the proposed law (never converging counts as later; neither converging in the phase "
         "leaves that robot undecided)"},
        {"lv-low", "proposed-low"}, lv_slower({"proposed"}));
  b.Add({"lv-slowest-to-converge", "Section IV, Figs 6(b), 7(b) and 8(b)",
         "Lv's law is the slowest of the three to converge (slower than the proposed law, which Hu's outweighs)",
         "low severity: every follower's first-phase convergence time under Lv's law is later than under both the "
         "proposed law and Hu's (never converging counts as later; neither converging leaves that pair undecided)"},
        {"lv-low", "proposed-low", "hu-low"}, lv_slower({"proposed", "hu"}));

  auto ise_compare = [](const std::string& a_name, const std::string& b_name, int from) {
    return [=](Claim& c, const auto& r) {
      bool all = true;
      for (int i : Followers(*r[0], from)) {
        const double a = Metrics(*r[0], i)->ise, bv = Metrics(*r[1], i)->ise;
        c.values[std::to_string(i)] = {{a_name, a}, {b_name, bv}};
        c.evidence += fmt::format("robot {}: {} {:.4g}, {} {:.4g}; ", i, a_name, a, b_name, bv);
        all = all && a < bv;
      }
      c.supported = all;
    };
  };
  b.Add({"hu-tracks-better-at-low-severity", "Section IV, Fig. 6(b) and Table 2",
         "consensus results for [30] (Hu) outweighed the proposed law",
         "low severity: ISE of v_xi - v_x0 under Hu's law is below the proposed law's for robots 2-5 (Table 2's "
         "pattern)"},
        {"hu-low", "proposed-low"}, ise_compare("hu", "proposed", 2));
  b.Add({"proposed-beats-hu-at-high-severity", "Section IV, Table 2",
         "the proposed adaptive law outperforms Hu's law [30] for relatively large fault magnitudes",
         "high severity (10 x f_2): ISE under the proposed law is below Hu's for robots 2-5"},
        {"proposed-high", "hu-high"}, ise_compare("proposed", "hu", 2));
  b.Add({"proposed-beats-lv-at-low-severity", "Section IV, Table 2",
         "[the proposed law] outperforms Lv's law [28] for small fault magnitudes",
         "low severity: ISE under the proposed law is below Lv's for every follower"},
        {"proposed-low", "lv-low"}, ise_compare("proposed", "lv", 1));

  b.Add({"hu-twice-slower-at-high-severity", "Section IV, Figs 10 and 11",
         "with a larger magnitude of f_x2 and f_y2, [30] produces a longer convergence time, more than twice that "
         "of the proposed adaptive law",
         "high severity: for robots 2-5, the time from the close of f_2's window to entering the band for good "
         "(within that phase) under Hu's law exceeds twice the proposed law's; a robot neither law brings into "
         "the band is undecided, one only Hu's law does counts against"},
        {"hu-high", "proposed-high"}, [](Claim& c, const auto& r) {
          const double t0 = F2Close(*r[1]);
          Tally tally;
          for (int i : Followers(*r[0], 2)) {
            const double hu = ConvergedAt(*r[0], i, t0) - t0, pr = ConvergedAt(*r[1], i, t0) - t0;
            c.values[std::to_string(i)] = {{"hu", std::isinf(hu) ? nlohmann::json(nullptr) : nlohmann::json(hu)},
                                           {"proposed", std::isinf(pr) ? nlohmann::json(nullptr) : nlohmann::json(pr)}};
            c.evidence += fmt::format("robot {}: Hu {}, proposed {}; ", i, T(hu), T(pr));
            tally.Add(std::isinf(pr) ? (std::isinf(hu) ? std::nullopt : std::optional<bool>(false))
                                     : std::optional<bool>(hu > 2.0 * pr));
          }
          c.supported = tally.Verdict();
          c.evidence = fmt::format("after t = {} s: ", t0) + c.evidence;
        });

  b.Add({"proposed-same-convergence-time-at-high-severity", "Section IV, Figs 8(b) and 11(b)",
         "the proposed adaptive law produces the same convergence time as in the previous results in Fig. 8(b)",
         "for every follower, the convergence time after f_2's window closes at high severity is within 10 % of "
         "the low-severity one (only one finite: not the same; neither: undecided)"},
        {"proposed-high", "proposed-low"}, [](Claim& c, const auto& r) {
          const double t0 = F2Close(*r[0]);
          Tally tally;
          for (int i : Followers(*r[0])) {
            const double hi = ConvergedAt(*r[0], i, t0) - t0, lo = ConvergedAt(*r[1], i, t0) - t0;
            c.values[std::to_string(i)] = {{"high", std::isinf(hi) ? nlohmann::json(nullptr) : nlohmann::json(hi)},
                                           {"low", std::isinf(lo) ? nlohmann::json(nullptr) : nlohmann::json(lo)}};
            c.evidence += fmt::format("robot {}: high {}, low {}; ", i, T(hi), T(lo));
            tally.Add(std::isinf(hi) && std::isinf(lo) ? std::nullopt
                                                       : std::optional<bool>(!std::isinf(hi) && !std::isinf(lo) &&
                                                                             std::abs(hi - lo) <= 0.1 * lo));
          }
          c.supported = tally.Verdict();
          c.evidence = fmt::format("after t = {} s: ", t0) + c.evidence;
        });

  b.Add({"adaptive-gains-settle", "Section IV, Fig. 9",
         "the coupling gains c_i and beta_i for the proposed law converged to a new finite value",
         "low severity: over the last 10 % of the run every follower's c_i and beta_i change by less than "
         "1e-3 x max(1, |final value|)"},
        {"proposed-low"}, [](Claim& c, const auto& r) {
          const StudyRun& run = *r[0];
          const int N = run.result.followers;
          const int na = static_cast<int>(run.result.adaptive_names.size());
          const double T1 = run.result.trajectory.t.back(), T0 = 0.9 * T1;
          bool all = true;
          for (int i = 1; i <= N; ++i)
            for (int a = 0; a < na; ++a) {
              const int col = StateLayoutOf(run.result).Adaptive(i, a);
              const double end = At(run, col, T1), before = At(run, col, T0);
              const double change = std::abs(end - before);
              const bool settled = change < 1e-3 * std::max(1.0, std::abs(end));
              all = all && settled;
              const std::string name = run.result.adaptive_names[a];
              c.values[std::to_string(i)][name] = {{"final", end}, {"change_last_10pct", change}};
              if (!settled) c.evidence += fmt::format("robot {} {}: {:.4g} -> {:.4g}; ", i, name, before, end);
            }
          c.supported = all;
          if (all) c.evidence = "every gain settled";
          else c.evidence = fmt::format("still moving over [{:.0f}, {:.0f}] s: ", T0, T1) + c.evidence;
        });

  b.Add({"robot1-unaffected-by-f2", "Section IV, Table 2",
         "robot 1's indices are the same at low and high severity (0.008551 vs 0.00855)",
         "under the proposed and Hu's laws robot 1's ISE at high severity equals the low-severity one to 1e-9 "
         "relative (in the chain robot 1 hears only the leader)"},
        {"proposed-low", "proposed-high", "hu-low", "hu-high"}, [](Claim& c, const auto& r) {
          const double p0 = Metrics(*r[0], 1)->ise, p1 = Metrics(*r[1], 1)->ise;
          const double h0 = Metrics(*r[2], 1)->ise, h1 = Metrics(*r[3], 1)->ise;
          c.values = {{"proposed", {p0, p1}}, {"hu", {h0, h1}}};
          c.supported = std::abs(p1 - p0) <= 1e-9 * p0 && std::abs(h1 - h0) <= 1e-9 * h0;
          c.evidence = fmt::format("proposed {:.6g} / {:.6g}; Hu {:.6g} / {:.6g}", p0, p1, h0, h1);
        });

  // "High effort" against "smooth and non-fluctuating": how fast u_x2 changes decides (its steepest
  // change between output samples); the total variation and the peak, which at t = 50 s is the
  // compensation of f_2's end under every law, are listed beside it.
  b.Add({"hu-effort-not-smooth-at-50s", "Section IV, Fig. 12",
         "Hu's law produced high control effort at 50 s during the fault occurrence period, in contrast to the "
         "smooth and non-fluctuating control input u_x2 obtained using Lv's law and the proposed law",
         "low severity: the steepest change of robot 2's u_x2 over [45, 55] s (largest |du_x2| / dt between "
         "output samples) under Hu's law exceeds both Lv's and the proposed law's"},
        {"hu-low", "lv-low", "proposed-low"}, [](Claim& c, const auto& r) {
          double tv[3], steep[3], peak[3];
          for (int k = 0; k < 3; ++k) {
            std::tie(tv[k], steep[k]) = VariationUx(*r[k], 2, 45, 55);
            peak[k] = PeakUx(*r[k], 2, 45, 55);
          }
          c.values = {{"steepest_change", {{"hu", steep[0]}, {"lv", steep[1]}, {"proposed", steep[2]}}},
                      {"total_variation", {{"hu", tv[0]}, {"lv", tv[1]}, {"proposed", tv[2]}}},
                      {"peak", {{"hu", peak[0]}, {"lv", peak[1]}, {"proposed", peak[2]}}}};
          c.supported = steep[0] > steep[1] && steep[0] > steep[2];
          c.evidence = fmt::format("steepest |du_x2/dt| on [45, 55] s: Hu {:.4g}, Lv {:.4g}, proposed {:.4g} (total "
                                   "variation {:.4g}, {:.4g}, {:.4g}; peak |u_x2| {:.4g}, {:.4g}, {:.4g})",
                                   steep[0], steep[1], steep[2], tv[0], tv[1], tv[2], peak[0], peak[1], peak[2]);
        });

  b.Add({"overshoot-at-start", "Section IV, Fig. 12(a) and (c)",
         "both Hu's law and the proposed law exhibit very high overshoot in the beginning instances",
         "low severity: the largest |u_xi| over the followers on [0, 5] s under Hu's law and under the proposed "
         "law each exceed Lv's"},
        {"hu-low", "lv-low", "proposed-low"}, [](Claim& c, const auto& r) {
          double peak[3] = {0, 0, 0};
          for (int k = 0; k < 3; ++k)
            for (int i : Followers(*r[k])) peak[k] = std::max(peak[k], PeakUx(*r[k], i, 0, 5));
          c.values = {{"hu", peak[0]}, {"lv", peak[1]}, {"proposed", peak[2]}};
          c.supported = peak[0] > peak[1] && peak[2] > peak[1];
          c.evidence = fmt::format("max |u_xi| on [0, 5] s: Hu {:.4g}, Lv {:.4g}, proposed {:.4g}", peak[0], peak[1],
                                   peak[2]);
        });

  // Isolation (Section IV, Figs 13-15, Table 3).
  auto withdrew = [](const StudyRun& r, int robot) { return Metrics(r, robot) && Metrics(r, robot)->isolated_at; };
  // |v_xi - v_x0| at the horizon; a withdrawn robot counts as outside the band.
  auto final_error = [](const StudyRun& r, int robot) {
    const int n = r.result.n, vx = r.scenario.leader.vx_index;
    const double t = r.result.trajectory.t.back();
    return std::abs(At(r, n * robot + vx, t) - At(r, vx, t));
  };
  b.Add({"isolated-robot-stops", "Section IV, Fig. 13",
         "robot 2 automatically initiates self-removal from the MRS and stops moving",
         "in both isolation runs robot 2 withdraws (its monitored signal crosses the threshold) and its v_x is 0 "
         "at the horizon (instant braking makes v_x = 0 by construction: the test is that the withdrawal happens)"},
        {"isolation-fig3", "isolation-fig14"}, [&](Claim& c, const auto& r) {
          bool all = true;
          for (const StudyRun* run : r) {
            const auto* m = Metrics(*run, 2);
            const double v = At(*run, run->result.n * 2 + run->scenario.leader.vx_index, run->result.trajectory.t.back());
            c.values[run->id] = {{"isolated_at", m && m->isolated_at ? nlohmann::json(*m->isolated_at) : nlohmann::json(nullptr)},
                                 {"final_vx", v}};
            c.evidence += m && m->isolated_at ? fmt::format("{}: withdrew at {:.4f} s, final v_x2 = {:.3g}; ", run->id,
                                                            *m->isolated_at, v)
                                              : fmt::format("{}: robot 2 never withdrew; ", run->id);
            all = all && m && m->isolated_at && v == 0.0;
          }
          c.supported = all;
        });
  b.Add({"chain-isolation-cascades", "Section IV, Fig. 13 and Table 3",
         "the ejection of robot 2 [in the chain] ... a cascading effect on the remaining robots that are indirectly "
         "connected to robot 2 leads to a failed mission",
         "isolation in the Fig. 3 chain: robot 2 withdraws and each of robots 3-5 ends outside the band "
         "(|v_xi - v_x0| > metrics.band at the horizon, or withdrawn too)"},
        {"isolation-fig3"}, [&](Claim& c, const auto& r) {
          const StudyRun& run = *r[0];
          bool all = withdrew(run, 2);
          for (int i : Followers(run, 3)) {
            const bool out = withdrew(run, i) || final_error(run, i) > run.scenario.metrics.band;
            c.values[std::to_string(i)] = {{"withdrew", withdrew(run, i)}, {"final_error", final_error(run, i)}};
            c.evidence += withdrew(run, i) ? fmt::format("robot {}: withdrew at {:.4f} s; ", i, *Metrics(run, i)->isolated_at)
                                           : fmt::format("robot {}: final |v_x error| {:.3g}; ", i, final_error(run, i));
            all = all && out;
          }
          c.supported = all;
        });
  b.Add({"added-link-spares-the-others", "Section IV, Fig. 15",
         "with the additional communication link, the isolated faulty robot 2 does not affect the remaining healthy "
         "robots",
         "isolation in the Fig. 14 topology: robot 2 withdraws, none of robots 3-5 withdraws, and each ends inside "
         "the band"},
        {"isolation-fig14"}, [&](Claim& c, const auto& r) {
          const StudyRun& run = *r[0];
          bool all = withdrew(run, 2);
          for (int i : Followers(run, 3)) {
            const bool in = !withdrew(run, i) && final_error(run, i) <= run.scenario.metrics.band;
            c.values[std::to_string(i)] = {{"withdrew", withdrew(run, i)}, {"final_error", final_error(run, i)}};
            c.evidence += withdrew(run, i) ? fmt::format("robot {}: withdrew; ", i)
                                           : fmt::format("robot {}: final |v_x error| {:.3g}; ", i, final_error(run, i));
            all = all && in;
          }
          c.supported = all;
        });
  b.Add({"isolation-with-added-link-beats-before-isolation", "Section IV, Table 3",
         "the proposed adaptive law with modified topology is much more acceptable for efficient and robust "
         "fault-tolerant control (Table 3: robots 3-5 lower ISE after isolation with Fig. 14 than before isolation)",
         "ISE over the run of robots 3-5 in the Fig. 14 isolation run is below their ISE in the low-severity run "
         "without isolation (Table 3's 'before isolation')"},
        {"isolation-fig14", "proposed-low"}, [&](Claim& c, const auto& r) {
          bool all = true;
          for (int i : Followers(*r[0], 3)) {
            const double after = Metrics(*r[0], i)->ise_horizon, before = Metrics(*r[1], i)->ise;
            c.values[std::to_string(i)] = {{"isolation_fig14", after}, {"before_isolation", before}};
            c.evidence += fmt::format("robot {}: {:.4g} vs {:.4g}; ", i, after, before);
            all = all && after < before;
          }
          c.supported = all;
        });

  return b.claims_;
}

}  // namespace concord

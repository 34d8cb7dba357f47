#include "studies/verify/conditions.h"

#include <cmath>

#include <fmt/format.h>

#include "lib/laws/law.h"
#include "lib/network/simulation.h"
#include "solvers/linalg/certificates.h"
#include "synthesis/network_r.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace {

// The printed K and Gamma carry 4 decimals: relative agreement to 1e-3 is what the rounding
// carried through the product allows (DESIGN.md).
constexpr double kConsistencyTol = 1e-3;
constexpr double kSymmetryTol = 1e-12;

ConditionCheck Robot(const std::string& id, int i, bool holds, double margin, std::string detail,
                     std::string reading = "") {
  return {id, fmt::format("robot {}", i), i, holds, margin, std::move(detail), std::move(reading)};
}

ConditionCheck Network(const std::string& id, bool holds, double margin, std::string detail, std::string reading = "") {
  return {id, "network", 0, holds, margin, std::move(detail), std::move(reading)};
}

void Consistency(std::vector<ConditionCheck>& out, const std::string& id, int i, const Eigen::MatrixXd& file,
                 const Eigen::MatrixXd& computed, const std::string& formula) {
  if (file.size() == 0) {
    out.push_back(Robot(id, i, true, kConsistencyTol,
                        fmt::format("not in the gains file: {} is computed from P", formula)));
    return;
  }
  const double d = (file - computed).norm() / std::max(file.norm(), 1e-300);
  out.push_back(Robot(id, i, d <= kConsistencyTol, kConsistencyTol - d,
                      fmt::format("||file - ({})||_F / ||file||_F = {:.3e} (tolerance {:g}: the printed rounding)",
                                  formula, d, kConsistencyTol)));
}

}  // namespace

std::vector<ConditionCheck> StaticConditions(const Scenario& s) {
  std::vector<ConditionCheck> out;
  std::vector<double> admitted_form8, admitted_proof, lmax_p;
  for (const auto& [i, a] : s.robots) {
    const AgentGains& g = s.gains.robots.at(i);
    const Eigen::MatrixXd& P = g.P;
    const double asym = (P - P.transpose()).norm() / std::max(P.norm(), 1e-300);
    out.push_back(Robot("P_symmetric", i, asym <= kSymmetryTol, kSymmetryTol - asym,
                        fmt::format("||P - P^T||_F / ||P||_F = {:.3e}", asym)));
    const Eigen::VectorXd ev = linalg::SymmetricPartEigenvalues(P);
    out.push_back(Robot("P_positive_definite", i, ev(0) > 0, ev(0),
                        fmt::format("eigenvalues of (P + P^T)/2: [{:.6g} .. {:.6g}]", ev(0), ev(ev.size() - 1)),
                        "symmetric part (P is used as given)"));
    lmax_p.push_back(ev(ev.size() - 1));
    for (const std::string form : {"form8", "proof"}) {
      const double q = synthesis::AdmittedQmin(form, a.A, a.B, P);
      (form == "form8" ? admitted_form8 : admitted_proof).push_back(q);
      out.push_back(Robot(form == "form8" ? "lmi_form8" : "lmi_proof_form", i, q > 0, q,
                          fmt::format("-lambda_max of the symmetric part of {} = {:.6g}: the largest lambda_min(Q) "
                                      "these P admit{}",
                                      form == "form8" ? "A P + P A^T - 2 B B^T"
                                                      : "A^T P + P A - 2 P B B^T P",
                                      q, q > 0 ? "" : " (none)"),
                          "symmetric part of the condition matrix, Q = 0"));
      // Theorem 1 asks lambda_min(Q) > 2: reached by these P, and reachable by any P?
      std::string sup;
      if (form == "form8") {
        const auto bound = synthesis::Form8NullSpaceBound(a.A, a.B);
        synthesis::SynthOptions o;
        o.form = "form8";
        o.objective = "max-qmin";
        const auto best = synthesis::SynthesizeAgent(i, a.A, a.B, o);
        sup = fmt::format("supremum over every P: {}{}",
                          best.supremum ? fmt::format("{:.9g} (concord synth max-qmin, {})", *best.supremum, best.status)
                                        : std::string("not found"),
                          bound ? fmt::format("; bound for every P from the null space of A^T: {:.9g}", *bound) : "");
      } else {
        sup = "supremum over every P: unbounded (the Riccati equation reaches any Q)";
      }
      out.push_back(Robot("qmin_gt_2", i, q > 2, q - 2,
                          fmt::format("these P admit lambda_min(Q) up to {:.6g}; {}", q, sup), form));
    }
    const Eigen::MatrixXd K = GainK(P, a.B, s.gains.convention);
    const Eigen::MatrixXd G = GainGamma(P, a.B, s.gains.convention);
    Consistency(out, "K_consistent", i, g.K_file, K, s.gains.convention == "inverse" ? "-B^T P^-1" : "-B^T P");
    Consistency(out, "Gamma_consistent", i, g.Gamma_file, G,
                s.gains.convention == "inverse" ? "P^-1 B B^T P^-1" : "P B B^T P");
    const auto c = linalg::ControllabilityRank(a.A, a.B);
    out.push_back(Robot("controllable", i, c.full_rank, c.full_rank ? c.smallest_kept_rel : -1.0 * (c.n - c.rank),
                        fmt::format("rank of [B, AB, ...] = {} of {} (smallest kept singular value {:.3e} relative)",
                                    c.rank, c.n, c.smallest_kept_rel),
                        "Assumption 2"));
    const double eta = ev(ev.size() - 1) > 0 ? std::max(admitted_proof.back(), admitted_form8.back()) / ev(ev.size() - 1) : 0.0;
    out.push_back(Robot("convergence_rate", i, eta > 0, eta,
                        fmt::format("eta = lambda_min(Q) / lambda_max(P) = {:.6g} with the largest lambda_min(Q) "
                                    "these P admit under either form (form8 {:.6g}, proof {:.6g})",
                                    eta, admitted_form8.back(), admitted_proof.back()),
                        "Remark 2, per robot"));
  }
  // Network.
  const Graph& gr = s.graph;
  const auto lost = gr.UnreachableFromLeader();
  std::string lost_text;
  for (int i : lost) lost_text += fmt::format("{}{}", lost_text.empty() ? "" : ", ", i);
  out.push_back(Network("spanning_tree", lost.empty(), lost.empty() ? 1.0 : -static_cast<double>(lost.size()),
                        lost.empty() ? "every follower is reachable from the leader"
                                     : "followers " + lost_text + " cannot be reached from the leader",
                        "Assumption 1"));
  const Eigen::MatrixXd H = gr.H();
  const double hasym = (H - H.transpose()).norm();
  const double hmin = linalg::MinEigSym(H);
  out.push_back(Network("lemma1_LG_symmetric_pd", hasym == 0.0 && hmin > 0, hasym == 0.0 ? hmin : -hasym,
                        fmt::format("||(L + G) - (L + G)^T||_F = {:.6g}; lambda_min of the symmetric part {:.6g}{}",
                                    hasym, hmin,
                                    hasym == 0.0 ? "" : ": L + G of a directed graph is not symmetric, as Lemma 1 claims"),
                        "Lemma 1 as printed"));
  for (const std::string reading : {"eigenvalues", "symmetric_part"}) {
    const auto rr = synthesis::MinimalR(gr, reading);
    const double r = s.law.r.all;
    const double margin = r * rr.lambda - 1.0;
    out.push_back(Network("r_LG_ge_I", margin >= 0, margin,
                          fmt::format("r = {} gives r * {:.6g} - 1 = {:.6g}; {}", r, rr.lambda, margin, rr.detail),
                          reading));
  }
  return out;
}

double ProofQbarMin(const Scenario& s) {
  double qbar = INFINITY;
  for (const auto& [i, a] : s.robots) qbar = std::min(qbar, synthesis::AdmittedQmin("proof", a.A, a.B, s.gains.robots.at(i).P));
  return qbar;
}

std::vector<ConditionCheck> DynamicConditions(const Scenario& s, const SimulationResult& r, const LyapunovSeries& L,
                                              const BoundSeries& B) {
  const SeriesSummary sum = Summarise(L, B);
  const std::size_t positive = sum.vdot_positive;
  const double vmax = sum.vdot_max, tmax = sum.vdot_max_t;
  std::vector<std::pair<double, double>> intervals;  // where V-dot > 0
  for (std::size_t k = 0; k < L.t.size(); ++k)
    if (L.Vdot[k] > 0) {
      if (!intervals.empty() && k > 0 && L.Vdot[k - 1] > 0) intervals.back().second = L.t[k];
      else intervals.emplace_back(L.t[k], L.t[k]);
    }
  const double frac = L.t.empty() ? 0.0 : static_cast<double>(positive) / static_cast<double>(L.t.size());
  std::string list;
  for (std::size_t k = 0; k < intervals.size() && k < 8; ++k)
    list += fmt::format("{}[{:.3f}, {:.3f}]", k ? ", " : "", intervals[k].first, intervals[k].second);
  if (intervals.size() > 8) list += fmt::format(" and {} more", intervals.size() - 8);
  std::vector<ConditionCheck> out;
  out.push_back(Network("Vdot_nonpositive", positive == 0, -vmax,
                  fmt::format("V-dot > 0 at {:.4g} % of the output times{}{}; max V-dot {:.6g} at t = {:.4g} s "
                              "(law {}, gamma1 {}, gamma2 {}, over 0..{} s)",
                              100.0 * frac, intervals.empty() ? "" : ", in ", list, vmax, tmax, s.law.name,
                              ToString(s.lyapunov.gamma1), ToString(s.lyapunov.gamma2), r.integration.t_reached),
                  "V of (9), V-dot exact from the right-hand side"));

  // The bound (20) term by term.
  const double qbar = ProofQbarMin(s);
  const double mmin = sum.margin_min, tmin = sum.margin_min_t;
  const std::size_t mpos = sum.margin_positive, s14 = sum.step14_inside;
  const double s14min = sum.step14_min, s14max = sum.step14_max;
  const double K = std::max<double>(1.0, static_cast<double>(B.t.size()));
  out.push_back(Network("dynamic_margin", mmin > 0, mmin,
                        fmt::format("min margin(t) {:.6g} at t = {:.4g} s; positive at {:.4g} % of the output times; "
                                    "lambda_min(Qbar) = {:.6g}",
                                    mmin, tmin, 100.0 * mpos / K, qbar),
                        "(20) with Kronecker blocks, spectral norms; Q_i: the largest the P_i admit (proof form); "
                        "R and Pi0 use absolute states (they depend on the origin)"));
  out.push_back(Network("step14_norm", s14 == B.t.size(), std::min(s14min, 1.0 - s14max),
                        fmt::format("||(c + w)(L + G) + (c - gamma1)(L + G)^2|| in [{:.6g}, {:.6g}]; inside (0, 1) at "
                                    "{:.4g} % of the output times",
                                    s14min, s14max, 100.0 * s14 / K),
                        "spectral norm of the N x N matrix"));
  // c_i > gamma_i1 and the boundedness of the adaptive gains.
  const auto law = MakeLaw(s.law, r.n, r.m);
  const auto names = law->AdaptiveNames();
  const int coupling = law->AdaptiveIndex(AdaptiveRole::kCouplingGain);
  const Trajectory& tr = r.trajectory;
  const int base = r.n * (r.followers + 1), na = static_cast<int>(names.size());
  for (int a = 0; a < na; ++a) {
    for (int i = 1; i <= r.followers; ++i) {
      const int col = base + na * (i - 1) + a;
      double lo = INFINITY, hi = -INFINITY, late_lo = INFINITY, late_hi = -INFINITY;
      for (std::size_t k = 0; k < tr.size(); ++k) {
        const double v = tr.Y(k, col);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        if (tr.t[k] >= 0.9 * tr.t.back()) {
          late_lo = std::min(late_lo, v);
          late_hi = std::max(late_hi, v);
        }
      }
      if (a == coupling) {
        const double g1 = s.lyapunov.gamma1.at(i);
        out.push_back(Robot("c_gt_gamma1", i, lo > g1, lo - g1,
                            fmt::format("min c_{}(t) = {:.6g} against gamma_{}1 = {:.6g}", i, lo, i, g1), "Remark 2"));
      }
      const double drift = (late_hi - late_lo) / std::max(1.0, std::abs(late_hi));
      out.push_back(Robot("gains_bounded", i, std::isfinite(hi) && std::isfinite(lo) && drift < 1e-2, 1e-2 - drift,
                          fmt::format("{}_{} in [{:.6g}, {:.6g}] over the run; over its last 10 % it moves by {:.3g} "
                                      "(relative): {}",
                                      names[a], i, lo, hi, drift, drift < 1e-2 ? "settled" : "not settled"),
                          names[a]));
    }
  }
  // Ultimate bound of |xi| after the last fault window closes.
  double last_close = 0.0;
  bool permanent = false;
  for (const auto& f : s.faults.signals) {
    if (std::isinf(f.t_off)) permanent = true;
    else last_close = std::max(last_close, f.t_off);
  }
  double ub = 0.0;
  for (std::size_t k = 0; k < B.t.size(); ++k)
    if (B.t[k] >= last_close) ub = std::max(ub, std::sqrt(B.xi_norm2[k]));
  out.push_back(Network("ultimate_bound_xi", !permanent && last_close < tr.t.back(), ub,
                        permanent ? "a permanent fault never ends: no ultimate bound after the last fault"
                                  : fmt::format("max |xi(t)| = {:.6g} over t >= {:.4g} s (after the last fault window)",
                                                ub, last_close),
                        "margin: the bound itself, max |xi| after the last fault (a size, not a pass/fail)"));
  return out;
}

}  // namespace concord

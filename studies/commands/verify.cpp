// concord verify: which conditions of Theorem 1 hold for given gains and scenario, by how much.
// Static and dynamic conditions, as report.json and a self-contained report.html.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/scenario.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"
#include "studies/verify/conditions.h"
#include "studies/common/output_dir.h"
#include "studies/report/plots.h"
#include "studies/verify/report_html.h"
#include "studies/verify/verification.h"

namespace concord {

VerificationSummary WriteVerification(const std::filesystem::path& dir, const Scenario& s,
                                      const nlohmann::json& options, std::ostream* table) {
  std::vector<ConditionCheck> checks = StaticConditions(s);
  const SimulationResult sim = Simulate(s);
  const LyapunovSeries lyap = LyapunovAlong(s, sim);
  const BoundSeries bound = BoundAlong(s, sim, ProofQbarMin(s));
  const auto dynamic = DynamicConditions(s, sim, lyap, bound);
  checks.insert(checks.end(), dynamic.begin(), dynamic.end());
  nlohmann::json conditions = nlohmann::json::array();
  VerificationSummary summary;
  summary.checks = checks.size();
  summary.simulation_ok = sim.ok();
  if (table && !std::isinf(FixedNetworkUntil(sim)))
    *table << fmt::format("  dynamic checks over [0, {:.6g}) s: the network changes then (withdrawal or graph edit)\n",
                          FixedNetworkUntil(sim));
  if (table)
    *table << fmt::format("  {:<24} {:<9} {:<6} {:>13}  {}\n", "check", "scope", "holds", "margin", "reading");
  for (const auto& c : checks) {
    conditions.push_back({{"id", ToString(c.id)}, {"scope", c.scope()}, {"holds", c.holds}, {"margin", c.margin},
                          {"detail", c.detail}, {"reading", c.reading}});
    if (!c.holds)
      summary.failing.push_back(c.Label());
    if (table)
      *table << fmt::format("  {:<24} {:<9} {:<6} {:>13.6g}  {}\n", ToString(c.id), c.scope(), c.holds ? "yes" : "NO", c.margin,
                            c.reading);
  }
  summary.holding = checks.size() - summary.failing.size();
  const nlohmann::json doc = {
      {"schema", "concord.verify/1"},
      {"summary",
       {{"checks", checks.size()}, {"holding", summary.holding}, {"failing", summary.failing},
        {"verdict", summary.failing.empty() ? "every static condition holds"
                                            : "some conditions of Theorem 1 do not hold"}}},
      {"conditions", conditions},
      {"dynamic_checks_until",
       std::isinf(FixedNetworkUntil(sim))
           ? nlohmann::json(nullptr)
           : nlohmann::json({{"t", FixedNetworkUntil(sim)},
                             {"why", "the first withdrawal or applied graph edit: after it the network of (9) and "
                                     "(20) is a different one, so V, V-dot and (20) are evaluated before it only"}})},
      {"html", "report.html"},
      {"series", "series.csv: t, V, V-dot and the terms of (20) on the output grid"},
      {"simulation", {{"status", sim.ok() ? "ok" : "failed"}, {"integrator", IntegrationJson(sim.integration)}}},
      {"gains", s.gains_file},
      {"options", options},
      {"scenario", ToJson(s)},
      {"overrides", s.overrides},
      {"versions", VersionsJson()}};
  WriteText(dir / "report.json", doc.dump(2) + "\n");
  WriteVerifyHtml(dir, s, sim, checks, lyap, bound);
  // Every series behind the dynamic checks, on the full output grid.
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "t,V,Vdot,xi_norm2,qmin_xi2_term,phi_term,R,F,Pi0,margin,step14_norm\n");
  for (std::size_t k = 0; k < lyap.t.size(); ++k)
    fmt::format_to(std::back_inserter(csv), "{},{},{},{},{},{},{},{},{},{},{}\n", lyap.t[k], lyap.V[k], lyap.Vdot[k],
                   bound.xi_norm2[k], bound.q_term[k], bound.phi_term[k], bound.R[k], bound.F[k], bound.Pi0[k],
                   bound.margin[k], bound.step14[k]);
  WriteText(dir / "series.csv", fmt::to_string(csv));
  return summary;
}

int RunVerify(const VerifyOptions& o) {
  const Scenario s = LoadCommandScenario(o.scenario, o.sets, o.gains);
  if (!GnuplotAvailable())
    throw InputError("verify", "", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox): the report needs it");
  OutputDir out(o.out, o.force);
  std::cout << fmt::format("verify: {} with gains {}\n", o.scenario, s.gains_file);
  const nlohmann::json options = {
      {"strict", o.strict}, {"gains", o.gains.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.gains)}};
  const VerificationSummary v = WriteVerification(out.path(), s, options, &std::cout);
  out.Commit();
  std::cout << fmt::format("{} of {} checks hold\nreport: {}\n", v.holding, v.checks,
                           (out.final_path() / "report.html").string());
  return (o.strict && !v.failing.empty()) ? 1 : 0;
}

}  // namespace concord

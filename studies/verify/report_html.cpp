#include "studies/verify/report_html.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "lib/network/state_layout.h"
#include "studies/common/common.h"
#include "studies/report/html.h"
#include "studies/common/output_dir.h"
#include "studies/common/proof_json.h"
#include "studies/report/plots.h"
#include "studies/common/simulate_outputs.h"

namespace concord {

namespace fs = std::filesystem;

void WriteVerifyHtml(const fs::path& dir, const Scenario& s, const SimulationResult& r,
                     const std::vector<ConditionCheck>& checks, const DynamicRecord& d) {
  const LyapunovSeries& L = d.lyapunov;
  const BoundSeries& B = d.bound;
  const fs::path plots = dir / "plots";
  const auto windows = FaultWindowShades(s);
  std::vector<std::pair<std::string, std::string>> figures;  // (name, caption)
  auto plot = [&](const std::string& name, const std::string& title, const std::string& ylabel,
                  std::vector<std::string> series, std::vector<std::vector<double>> y, bool logy) {
    // At most ~2,000 points a curve keeps the page light; the .dat files hold what is drawn.
    const std::size_t stride = std::max<std::size_t>(1, (L.t.size() + 1999) / 2000);
    PlotSpec p;
    p.name = name;
    p.title = title;
    p.ylabel = ylabel;
    for (std::size_t k = 0; k < L.t.size(); k += stride) p.x.push_back(L.t[k]);
    p.series = std::move(series);
    for (auto& col : y) {
      std::vector<double> d;
      for (std::size_t k = 0; k < col.size(); k += stride) d.push_back(col[k]);
      p.y.push_back(std::move(d));
    }
    p.shaded = windows;
    p.logy = logy;
    WritePlot(plots, p);
    figures.emplace_back(name, title);
  };
  plot("V", "Lyapunov function V of (9)", "V", {"V"}, {L.V}, false);
  plot("Vdot", "V-dot, exact from the right-hand side (> 0: V grows)", "dV/dt", {"V-dot"}, {L.Vdot}, false);
  auto floor = [](std::vector<double> v) {
    for (auto& x : v) x = std::max(std::abs(x), 1e-12);
    return v;
  };
  plot("bound20", "Terms of the bound (20), magnitudes (log scale)", "term",
       {"lambda_min(Q) |xi|^2", "2 |xi|^2", "phi term", "R", "F", "Pi0"},
       {floor(B.q_term), floor([&] { auto v = B.xi_norm2; for (auto& x : v) x *= 2; return v; }()), floor(B.phi_term),
        floor(B.R), floor(B.F), floor(B.Pi0)},
       true);
  plot("xi", "Consensus error |xi_i|", "|xi_i|", d.xi.names, d.xi.y, false);
  for (std::size_t a = 0; a < r.adaptive_names.size(); ++a)
    plot("gain_" + r.adaptive_names[a], "Adaptive gain " + r.adaptive_names[a], r.adaptive_names[a], d.gains[a].names,
         d.gains[a].y, false);

  int failing = 0;
  int undecided = 0;
  for (const auto& c : checks) {
    failing += c.fails();
    undecided += !c.decided;
  }
  std::string h;
  h += HtmlHead("concord verify: " + s.file);
  h += "<h1>Verification of Theorem 1's conditions</h1>\n";
  h += fmt::format("<p id=\"verdict\" class=\"{}\"><strong>Verdict:</strong> {} of {} checks hold; {}.</p>\n",
                   failing ? "fail" : "pass", checks.size() - failing - undecided, checks.size(),
                   failing ? fmt::format("{} do not", failing) : std::string("every condition holds"));
  if (undecided)
    h += fmt::format("<p id=\"not-decided\" class=\"fail\"><strong>{} checks are not decided:</strong> the evidence "
                     "does not cover what they speak of (each row says why).</p>\n", undecided);
  h += "<p>Scenario <code>" + HtmlEscape(s.file) + "</code>, gains <code>" + HtmlEscape(s.gains_file) + "</code>, law <code>" +
       HtmlEscape(s.law.name) + "</code>, integrator <code>" + HtmlEscape(r.integration.options.name) + "</code> (" +
       HtmlEscape(ode::ToString(r.integration.status)) + fmt::format(" at t = {}", r.integration.t_reached) +
       "). concord " + HtmlEscape(ConcordVersion()) + ". The margin is positive where a check holds. The paper's printed "
       "matrices and claims are checked, not assumed.</p>\n";
  h += "<h2>Conditions</h2>\n<table id=\"conditions\"><colgroup><col style=\"width:17%\"><col style=\"width:9%\">"
       "<col style=\"width:8%\"><col style=\"width:11%\"><col style=\"width:35%\"><col style=\"width:20%\"></colgroup>\n";
  h += "<tr><th>check</th><th>scope</th><th>holds</th><th>margin</th><th>detail</th><th>reading</th></tr>\n";
  for (const auto& c : checks) {
    // A definiteness claim's proof goes under its detail: proven with the method, or why not.
    const std::string proof =
        c.proof ? fmt::format("<br><span class=\"proof {}\" data-proven=\"{}\">{}</span>", c.proof->proven ? "proven" : "unproven",
                              c.proof->proven ? "true" : "false", HtmlEscape(ProofText(*c.proof)))
                : std::string();
    h += fmt::format("<tr class=\"check {}\" data-id=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{:.6g}</td><td>{}{}</td><td>{}</td></tr>\n",
                     !c.decided ? "undecided" : c.holds ? "pass" : "fail", HtmlEscape(ToString(c.id)), HtmlEscape(ToString(c.id)),
                     HtmlEscape(c.scope()), !c.decided ? "not decided" : c.holds ? "yes" : "NO",
                     c.margin, HtmlEscape(c.detail), proof, HtmlEscape(c.reading));
  }
  h += "</table>\n<h2>Along the trajectory</h2>\n<p>Shaded: fault windows (labelled with the faulty robots).";
  if (!std::isinf(FixedNetworkUntil(r)))
    h += fmt::format(" <strong id=\"dynamic-window\">V, V-dot and (20) are evaluated before t = {:.6g} s only:</strong> a "
                     "robot withdrew or the graph was edited then, and after it the network of (9) is a different one.",
                     FixedNetworkUntil(r));
  h += "</p>\n";
  for (const auto& [name, caption] : figures)
    h += "<figure class=\"plot\" id=\"plot-" + name + "\">" + InlineSvg(plots / (name + ".svg")) +
         "<figcaption>" + HtmlEscape(caption) + "</figcaption></figure>\n";
  h += "</body></html>\n";
  WriteText(dir / "report.html", h);
}

}  // namespace concord

#include "studies/report/reproduce_index.h"

#include <fmt/format.h>

#include "studies/common/common.h"
#include "studies/report/html.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

std::string TableTitle(const StudyTable& t) { return t.name == "table2" ? "Table 2" : "Table 3"; }

std::string CssClass(Decision d) {
  return d == Decision::kSupported ? "pass" : d == Decision::kNotSupported ? "fail" : "undecided";
}
std::string HtmlText(Decision d) {
  return d == Decision::kSupported ? "yes" : d == Decision::kNotSupported ? "no" : "not decided";
}

std::string Intro(const ReproduceIndex& x) {
  std::string h = "<h1>The paper's study, reproduced beside the paper</h1>\n";
  h += "<p>Mohd Subha et al., \"Distributed Adaptive Cooperative Control With Fault Compensation Mechanism for "
       "Heterogeneous Multi-Robot System\", IEEE Access 2021, Section IV. Base scenario <code>" +
       HtmlEscape(x.study->base) + "</code>; concord " + HtmlEscape(ConcordVersion()) +
       ". Nothing is tuned toward the paper's values: where they differ, this page says by how much.</p>\n";
  h += "<nav>";
  for (const auto& t : x.tables) h += "<a href=\"#" + t.name + "\">" + TableTitle(t) + "</a>";
  h += "<a href=\"#claims\">Claims</a>";
  if (!x.figures.empty()) h += "<a href=\"#figures\">Figures</a>";
  h += "<a href=\"#assumptions\">Assumptions</a>";
  if (x.verify) h += "<a href=\"verify/report.html\">Verification report</a>";
  h += "<a href=\"#runs\">Runs</a></nav>\n";
  return h;
}

std::string Verdicts(const ReproduceIndex& x) {
  int yes = 0, no = 0, open = 0;
  for (const auto& c : x.claims)
    (c.decision == Decision::kSupported ? yes : c.decision == Decision::kNotSupported ? no : open)++;
  std::string h = fmt::format(
      "<p id=\"verdict\" class=\"{}\"><strong>Claims of Section IV:</strong> {} supported by concord's runs, {} not "
      "supported{}.</p>\n",
      no ? "fail" : "pass", yes, no, open ? fmt::format(", {} not decided", open) : std::string());
  if (x.verify)
    h += fmt::format("<p class=\"{}\"><strong>Theorem 1's conditions</strong> for the printed gains: {} of {} checks "
                     "hold &mdash; <a href=\"verify/report.html\">verification report</a> "
                     "(<a href=\"verify/report.json\">JSON</a>).</p>\n",
                     x.verify->failing.empty() ? "pass" : "fail", x.verify->holding, x.verify->checks);
  return h;
}

std::string Tables(const ReproduceIndex& x) {
  std::string h;
  for (const auto& t : x.tables) {
    const bool t2 = t.name == "table2";
    h += std::string("<h2 id=\"") + t.name + "-title\">" + TableTitle(t) + "</h2>\n<p>" +
         (t2 ? "ISE and IAE of v_xi &minus; v_x0 per robot, per law, at low severity and with f_2 ten times larger "
               "(\"high\"). "
             : "The proposed law's ISE and IAE before and after robot 2 is isolated, in the Fig. 3 chain and in the "
               "Fig. 14 topology. ") +
         "diff = (concord &minus; paper) / |paper|; green within 10 %. Files: <a href=\"" + t.name + ".csv\">" + t.name +
         ".csv</a>, <a href=\"" + t.name + ".json\">" + t.name + ".json</a>.</p>\n" + t.html;
  }
  return h;
}

std::string Claims(const ReproduceIndex& x) {
  std::string h = "<h2 id=\"claims\">Claims of Section IV</h2>\n<p>Each claim with the criterion concord applies (fixed in "
                  "code, the same for every run, not adjusted to the outcome) and the evidence. Files: "
                  "<a href=\"claims.csv\">claims.csv</a>, <a href=\"claims.json\">claims.json</a>.</p>\n";
  h += "<table id=\"claims-table\"><colgroup><col style=\"width:16%\"><col style=\"width:11%\"><col style=\"width:9%\">"
       "<col style=\"width:22%\"><col style=\"width:21%\"><col style=\"width:21%\"></colgroup>\n"
       "<tr><th>claim</th><th>source</th><th>supported</th><th>statement</th><th>criterion</th><th>evidence</th></tr>\n";
  for (const auto& c : x.claims)
    h += fmt::format("<tr class=\"claim {}\" data-id=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                     "<td>{}</td></tr>\n",
                     CssClass(c.decision), HtmlEscape(c.id), HtmlEscape(c.id), HtmlEscape(c.source),
                     HtmlText(c.decision), HtmlEscape(c.statement), HtmlEscape(c.criterion), HtmlEscape(c.evidence));
  return h + "</table>\n";
}

std::string Figures(const ReproduceIndex& x) {
  if (x.figures.empty()) return "";
  std::string h = "<h2 id=\"figures\">Figures</h2>\n<p>The analogues of the paper's figures from concord's runs (shaded: fault "
                  "windows). Each has its data (.dat) and gnuplot script (.gp) in <code>figures/</code>.</p>\n";
  const fs::path dir = x.root / "figures";
  for (const auto& f : x.figures)
    h += "<figure class=\"plot\" id=\"" + f.name + "\">" + InlineSvg(dir / (f.name + ".svg")) + "<figcaption>" +
         HtmlEscape(f.paper) + ": " + HtmlEscape(f.caption) + " (<a href=\"figures/" + f.name + ".svg\">svg</a>" +
         (fs::exists(dir / (f.name + ".dat"))
              ? ", <a href=\"figures/" + f.name + ".dat\">data</a>, <a href=\"figures/" + f.name + ".gp\">gnuplot</a>"
              : std::string()) +
         ")</figcaption></figure>\n";
  return h;
}

std::string Assumptions(const ReproduceIndex& x) {
  std::string h = "<h2 id=\"assumptions\">What the paper leaves out</h2>\n<p>The value each run used, and why "
                  "(<a href=\"assumptions.json\">assumptions.json</a>).</p>\n<table><colgroup><col style=\"width:18%\">"
                  "<col style=\"width:24%\"><col style=\"width:24%\"><col style=\"width:34%\"></colgroup>"
                  "<tr><th>key</th><th>what</th><th>value</th><th>why</th></tr>\n";
  for (const auto& a : x.assumptions)
    h += "<tr><td><code>" + HtmlEscape(a["key"].get<std::string>()) + "</code></td><td>" +
         HtmlEscape(a["what"].get<std::string>()) + "</td><td><code>" +
         HtmlEscape(a.contains("value") ? a["value"].dump() : a["value_per_run"].dump()) + "</code></td><td>" +
         HtmlEscape(a["why"].get<std::string>()) + "</td></tr>\n";
  return h + "</table>\n";
}

std::string Runs(const ReproduceIndex& x) {
  std::string h = "<h2 id=\"runs\">Runs</h2>\n<table><tr><th>run</th><th>overrides of the base scenario</th><th>status</th>"
                  "<th>files</th></tr>\n";
  for (const auto& r : x.study->runs) {
    std::string sets;
    for (const auto& s : r.scenario.overrides) sets += (sets.empty() ? "" : ", ") + s;
    const std::string& id = r.id.str();
    h += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td><a href=\"runs/{}/metrics.json\">metrics"
                     "</a>, <a href=\"runs/{}/trajectory.csv\">trajectory</a>, <a href=\"runs/{}/scenario.resolved.yaml\">"
                     "scenario</a></td></tr>\n",
                     HtmlEscape(r.title), HtmlEscape(sets),
                     r.result.ok() ? "ok" : fmt::format("failed at t = {}", r.result.integration.t_reached), id, id, id);
  }
  return h + "</table>\n";
}

}  // namespace

std::string IndexHtml(const ReproduceIndex& x) {
  return HtmlHead("concord: the paper's study reproduced", ".num{text-align:right}nav a{margin-right:1rem}\n") +
         Intro(x) + Verdicts(x) + Tables(x) + Claims(x) + Figures(x) + Assumptions(x) + Runs(x) + "</body></html>\n";
}

}  // namespace concord

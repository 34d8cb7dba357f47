// concord reproduce table2|table3|figures|all: the paper's study beside the paper, in one folder
// with an HTML index (tables, claims, figures, assumptions, and for `all` the verification).
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/report/html.h"
#include "studies/common/output_dir.h"
#include "studies/paper/study.h"
#include "studies/report/plots.h"
#include "studies/common/simulate_outputs.h"
#include "studies/verify/verification.h"

namespace concord {

namespace {

namespace fs = std::filesystem;

std::string ClaimsCsv(const std::vector<Claim>& claims) {
  auto q = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
  };
  std::string csv = "id,source,supported,statement,criterion,evidence\n";
  for (const auto& c : claims)
    csv += fmt::format("{},{},{},{},{},{}\n", c.id, q(c.source),
                       c.supported ? (*c.supported ? "yes" : "no") : "undecided", q(c.statement), q(c.criterion),
                       q(c.evidence));
  return csv;
}

nlohmann::json ClaimsJson(const std::vector<Claim>& claims) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : claims)
    a.push_back({{"id", c.id}, {"source", c.source}, {"statement", c.statement}, {"criterion", c.criterion},
                 {"supported", c.supported ? nlohmann::json(*c.supported) : nlohmann::json(nullptr)},
                 {"evidence", c.evidence}, {"values", c.values}});
  return a;
}

std::string IndexHtml(const Study& st, const std::vector<StudyTable>& tables, const std::vector<Claim>& claims,
                      const std::vector<StudyFigure>& figures, const nlohmann::json& assumptions,
                      const std::optional<VerificationSummary>& verify, const fs::path& root) {
  std::string h = HtmlHead("concord: the paper's study reproduced",
                           ".num{text-align:right}nav a{margin-right:1rem}\n");
  h += "<h1>The paper's study, reproduced beside the paper</h1>\n";
  h += "<p>Mohd Subha et al., \"Distributed Adaptive Cooperative Control With Fault Compensation Mechanism for "
       "Heterogeneous Multi-Robot System\", IEEE Access 2021, Section IV. Base scenario <code>" +
       HtmlEscape(st.base) + "</code>; concord " + HtmlEscape(ConcordVersion()) +
       ". Nothing is tuned toward the paper's values: where they differ, this page says by how much.</p>\n";
  h += "<nav>";
  for (const auto& t : tables) h += "<a href=\"#" + t.name + "\">" + (t.name == "table2" ? "Table 2" : "Table 3") + "</a>";
  h += "<a href=\"#claims\">Claims</a>";
  if (!figures.empty()) h += "<a href=\"#figures\">Figures</a>";
  h += "<a href=\"#assumptions\">Assumptions</a>";
  if (verify) h += "<a href=\"verify/report.html\">Verification report</a>";
  h += "<a href=\"#runs\">Runs</a></nav>\n";

  int yes = 0, no = 0, open = 0;
  for (const auto& c : claims) (c.supported ? (*c.supported ? yes : no) : open)++;
  h += fmt::format("<p id=\"verdict\" class=\"{}\"><strong>Claims of Section IV:</strong> {} supported by concord's "
                   "runs, {} not supported{}.</p>\n",
                   no ? "fail" : "pass", yes, no, open ? fmt::format(", {} not decided", open) : std::string());
  if (verify)
    h += fmt::format("<p class=\"{}\"><strong>Theorem 1's conditions</strong> for the printed gains: {} of {} checks "
                     "hold &mdash; <a href=\"verify/report.html\">verification report</a> "
                     "(<a href=\"verify/report.json\">JSON</a>).</p>\n",
                     verify->failing.empty() ? "pass" : "fail", verify->holding, verify->checks);

  for (const auto& t : tables) {
    const bool t2 = t.name == "table2";
    h += std::string("<h2 id=\"") + t.name + "-title\">" + (t2 ? "Table 2" : "Table 3") + "</h2>\n<p>" +
         (t2 ? "ISE and IAE of v_xi &minus; v_x0 per robot, per law, at low severity and with f_2 ten times larger "
               "(\"high\"). "
             : "The proposed law's ISE and IAE before and after robot 2 is isolated, in the Fig. 3 chain and in the "
               "Fig. 14 topology. ") +
         "diff = (concord &minus; paper) / |paper|; green within 10 %. Files: <a href=\"" + t.name + ".csv\">" + t.name +
         ".csv</a>, <a href=\"" + t.name + ".json\">" + t.name + ".json</a>.</p>\n" + t.html;
  }

  h += "<h2 id=\"claims\">Claims of Section IV</h2>\n<p>Each claim with the criterion concord applies (fixed in "
       "code, the same for every run, not adjusted to the outcome) and the evidence. Files: "
       "<a href=\"claims.csv\">claims.csv</a>, <a href=\"claims.json\">claims.json</a>.</p>\n";
  h += "<table id=\"claims-table\"><colgroup><col style=\"width:16%\"><col style=\"width:11%\"><col style=\"width:9%\">"
       "<col style=\"width:22%\"><col style=\"width:21%\"><col style=\"width:21%\"></colgroup>\n"
       "<tr><th>claim</th><th>source</th><th>supported</th><th>statement</th><th>criterion</th><th>evidence</th></tr>\n";
  for (const auto& c : claims)
    h += fmt::format("<tr class=\"claim {}\" data-id=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                     "<td>{}</td></tr>\n",
                     c.supported ? (*c.supported ? "pass" : "fail") : "undecided", HtmlEscape(c.id), HtmlEscape(c.id),
                     HtmlEscape(c.source), c.supported ? (*c.supported ? "yes" : "no") : "not decided",
                     HtmlEscape(c.statement), HtmlEscape(c.criterion), HtmlEscape(c.evidence));
  h += "</table>\n";

  if (!figures.empty()) {
    h += "<h2 id=\"figures\">Figures</h2>\n<p>The analogues of the paper's figures from concord's runs (shaded: fault "
         "windows). Each has its data (.dat) and gnuplot script (.gp) in <code>figures/</code>.</p>\n";
    for (const auto& f : figures)
      h += "<figure class=\"plot\" id=\"" + f.name + "\">" + InlineSvg(root / "figures" / (f.name + ".svg")) +
           "<figcaption>" + HtmlEscape(f.paper) + ": " + HtmlEscape(f.caption) + " (<a href=\"figures/" + f.name +
           ".svg\">svg</a>" +
           (fs::exists(root / "figures" / (f.name + ".dat"))
                ? ", <a href=\"figures/" + f.name + ".dat\">data</a>, <a href=\"figures/" + f.name + ".gp\">gnuplot</a>"
                : std::string()) +
           ")</figcaption></figure>\n";
  }

  h += "<h2 id=\"assumptions\">What the paper leaves out</h2>\n<p>The value each run used, and why "
       "(<a href=\"assumptions.json\">assumptions.json</a>).</p>\n<table><colgroup><col style=\"width:18%\">"
       "<col style=\"width:24%\"><col style=\"width:24%\"><col style=\"width:34%\"></colgroup>"
       "<tr><th>key</th><th>what</th><th>value</th><th>why</th></tr>\n";
  for (const auto& a : assumptions)
    h += "<tr><td><code>" + HtmlEscape(a["key"].get<std::string>()) + "</code></td><td>" +
         HtmlEscape(a["what"].get<std::string>()) + "</td><td><code>" +
         HtmlEscape(a.contains("value") ? a["value"].dump() : a["value_per_run"].dump()) + "</code></td><td>" +
         HtmlEscape(a["why"].get<std::string>()) + "</td></tr>\n";
  h += "</table>\n";

  h += "<h2 id=\"runs\">Runs</h2>\n<table><tr><th>run</th><th>overrides of the base scenario</th><th>status</th>"
       "<th>files</th></tr>\n";
  for (const auto& r : st.runs) {
    std::string sets;
    for (const auto& s : r.scenario.overrides) sets += (sets.empty() ? "" : ", ") + s;
    h += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td><a href=\"runs/{}/metrics.json\">metrics"
                     "</a>, <a href=\"runs/{}/trajectory.csv\">trajectory</a>, <a href=\"runs/{}/scenario.resolved.yaml\">"
                     "scenario</a></td></tr>\n",
                     HtmlEscape(r.title), HtmlEscape(sets),
                     r.result.ok() ? "ok" : fmt::format("failed at t = {}", r.result.integration.t_reached), r.id, r.id,
                     r.id);
  }
  h += "</table>\n</body></html>\n";
  return h;
}

}  // namespace

int RunReproduce(const ReproduceOptions& o) {
  const std::string base =
      o.scenario.empty() ? (fs::path(SourceDir()) / "data/paper/scenario.yaml").string() : o.scenario;
  // Every run's scenario is validated before anything is written.
  Study st = PlanStudy(o.what, base, o.sets);
  if ((o.plots || st.figures || st.verify) && !GnuplotAvailable())
    throw InputError("reproduce " + o.what, "",
                     "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox)" +
                         std::string(st.figures || st.verify ? "" : "; pass --no-plots"));
  OutputDir out(o.out, o.force);
  RunStudy(st, [](std::size_t k, std::size_t n, const StudyRun& r) {
    std::cerr << fmt::format("reproduce: [{}/{}] {} ...\n", k + 1, n, r.title);
  });
  int failed = 0;
  for (const auto& r : st.runs) {
    const fs::path dir = out.path() / "runs" / r.id;
    fs::create_directories(dir);
    WriteSimulationOutputs(dir, r.scenario, r.result, o.plots);
    failed += !r.result.ok();
  }
  std::vector<StudyTable> tables;
  if (st.table2) tables.push_back(Table2(st));
  if (st.table3) tables.push_back(Table3(st));
  for (const auto& t : tables) {
    WriteText(out / (t.name + ".json"), t.json.dump(2) + "\n");
    WriteText(out / (t.name + ".csv"), t.csv);
    WriteText(out / (t.name + ".txt"), t.text);
  }
  const std::vector<Claim> claims = CheckClaims(st);
  WriteText(out / "claims.json", nlohmann::json({{"schema", "concord.reproduce.claims/1"}, {"claims", ClaimsJson(claims)}}).dump(2) + "\n");
  WriteText(out / "claims.csv", ClaimsCsv(claims));
  const nlohmann::json assumptions = StudyAssumptions(st);
  WriteText(out / "assumptions.json",
            nlohmann::json({{"schema", "concord.reproduce.assumptions/1"}, {"assumptions", assumptions}}).dump(2) + "\n");
  std::vector<StudyFigure> figures;
  if (st.figures) {
    fs::create_directories(out.path() / "figures");
    figures = WriteStudyFigures(out.path() / "figures", st);
  }
  std::optional<VerificationSummary> verify;
  if (st.verify) {
    std::cerr << "reproduce: verifying Theorem 1's conditions on the base scenario ...\n";
    fs::create_directories(out.path() / "verify");
    verify = WriteVerification(out.path() / "verify", LoadScenario(base, o.sets), {{"by", "reproduce all"}}, nullptr);
  }
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : st.runs)
    runs.push_back({{"id", r.id}, {"title", r.title}, {"overrides", r.scenario.overrides}, {"why", r.why},
                    {"status", r.result.ok() ? "ok" : "failed"}, {"t_reached", r.result.integration.t_reached},
                    {"dir", "runs/" + r.id}});
  nlohmann::json fig = nlohmann::json::array();
  for (const auto& f : figures) fig.push_back({{"name", f.name}, {"paper", f.paper}, {"caption", f.caption}});
  nlohmann::json doc = {{"schema", "concord.reproduce/2"},
                        {"what", o.what},
                        {"scenario", base},
                        {"overrides", o.sets},
                        {"runs", runs},
                        {"tables", [&] {
                           nlohmann::json a = nlohmann::json::array();
                           for (const auto& t : tables) a.push_back(t.name);
                           return a;
                         }()},
                        {"figures", fig},
                        {"claims", ClaimsJson(claims)},
                        {"assumptions", assumptions},
                        {"index", "index.html"},
                        {"versions", VersionsJson()}};
  if (verify)
    doc["verification"] = {{"report", "verify/report.html"}, {"checks", verify->checks}, {"holding", verify->holding},
                           {"failing", verify->failing}};
  WriteText(out / "reproduce.json", doc.dump(2) + "\n");
  WriteText(out / "index.html", IndexHtml(st, tables, claims, figures, assumptions, verify, out.path()));
  out.Commit();

  for (const auto& t : tables) std::cout << (t.name == "table2" ? "Table 2" : "Table 3") << ": concord beside the paper\n" << t.text << "\n";
  std::cout << "Claims of Section IV:\n";
  for (const auto& c : claims)
    std::cout << fmt::format("  {:<48} {}\n", c.id, c.supported ? (*c.supported ? "supported" : "NOT supported") : "not decided");
  if (verify) std::cout << fmt::format("Theorem 1's conditions: {} of {} checks hold\n", verify->holding, verify->checks);
  const double horizon = st.runs.empty() ? 100.0 : st.runs.front().scenario.horizon;
  if (horizon != 100.0)
    std::cout << fmt::format("note: the paper's values are over 0..100 s; these runs end at {} s\n", horizon);
  std::cout << "index: " << (out.final_path() / "index.html").string() << "\n";
  return failed ? 1 : 0;
}

}  // namespace concord

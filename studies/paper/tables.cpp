// Tables 2 and 3: concord's runs beside the paper's printed values, per robot.
#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "studies/common/common.h"
#include "studies/report/html.h"
#include "studies/paper/study.h"

namespace concord {

namespace {

struct PaperValue {
  bool present = false;
  double ise = 0.0, iae = 0.0;
};

// The [ise, iae] pair at a path of a paper table; absent when any step is missing or null.
PaperValue PaperAt(const YAML::Node& table, const std::vector<std::string>& path) {
  PaperValue v;
  // Step by step: yaml-cpp throws on a lookup through a missing key (Lv has no "high" column).
  YAML::Node row;
  row.reset(table);
  for (const std::string& key : path) {
    if (!row.IsMap() || !row[key]) return v;
    row.reset(row[key]);  // rebind the handle; operator= would overwrite the table
  }
  if (row.IsSequence() && row.size() == 2) {
    v.present = true;
    v.ise = row[0].as<double>();
    v.iae = row[1].as<double>();
  }
  return v;
}

// One table row: concord's value (absent: isolated robot or failed run) beside the paper's.
struct Row {
  std::vector<std::string> keys;  // e.g. law, severity (table 2) or case (table 3)
  int robot = 0;
  std::optional<double> ise, iae;
  PaperValue paper;
  std::string status;  // ok, or why concord's value is missing/partial
};

std::optional<double> Rel(std::optional<double> c, const PaperValue& p, bool ise) {
  if (!c || !p.present) return std::nullopt;
  const double paper = ise ? p.ise : p.iae;
  return (*c - paper) / std::abs(paper);
}

nlohmann::json Cell(std::optional<double> c, const PaperValue& p, bool ise) {
  auto opt = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"concord", opt(c)},
          {"paper", p.present ? nlohmann::json(ise ? p.ise : p.iae) : nlohmann::json(nullptr)},
          {"relative_difference", opt(Rel(c, p, ise))}};
}

std::string Num(std::optional<double> v, const char* spec = "{}") {
  return v ? fmt::format(fmt::runtime(spec), *v) : std::string();
}

nlohmann::json RowsJson(const std::vector<std::string>& key_names, const std::vector<Row>& rows) {
  nlohmann::json jrows = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json j = nlohmann::json::object();
    for (std::size_t k = 0; k < key_names.size(); ++k) j[key_names[k]] = r.keys[k];
    j["robot"] = r.robot;
    j["ise"] = Cell(r.ise, r.paper, true);
    j["iae"] = Cell(r.iae, r.paper, false);
    j["status"] = r.status;
    jrows.push_back(j);
  }
  return jrows;
}

std::string RowsCsv(const std::vector<std::string>& key_names, const std::vector<Row>& rows) {
  std::string csv;
  for (const auto& k : key_names) csv += k + ",";
  csv += "robot,ise_concord,ise_paper,ise_rel_diff,iae_concord,iae_paper,iae_rel_diff,status\n";
  for (const auto& r : rows) {
    for (const auto& k : r.keys) csv += k + ",";
    csv += fmt::format("{},{},{},{},{},{},{},{}\n", r.robot, Num(r.ise), r.paper.present ? fmt::format("{}", r.paper.ise) : "",
                       Num(Rel(r.ise, r.paper, true)), Num(r.iae),
                       r.paper.present ? fmt::format("{}", r.paper.iae) : "", Num(Rel(r.iae, r.paper, false)), r.status);
  }
  return csv;
}

std::string Percent(std::optional<double> v) { return v ? fmt::format("{:+.0f}%", 100.0 * *v) : std::string(); }
std::string Value4(std::optional<double> v) { return v ? fmt::format("{:.4g}", *v) : std::string("n/a"); }

std::string RowsText(const std::vector<std::string>& key_names, const std::vector<Row>& rows) {
  // Each key column as wide as its longest entry.
  std::vector<std::size_t> width;
  for (std::size_t k = 0; k < key_names.size(); ++k) {
    width.push_back(key_names[k].size());
    for (const auto& r : rows) width[k] = std::max(width[k], r.keys[k].size());
  }
  std::string text;
  for (std::size_t k = 0; k < key_names.size(); ++k) text += fmt::format("{:<{}} ", key_names[k], width[k]);
  text += fmt::format("{:>5} | {:>11} {:>11} {:>6} | {:>11} {:>11} {:>6}\n", "robot", "ISE concord", "ISE paper",
                      "diff", "IAE concord", "IAE paper", "diff");
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.keys.size(); ++k) text += fmt::format("{:<{}} ", r.keys[k], width[k]);
    text += fmt::format("{:>5} | {:>11} {:>11} {:>6} | {:>11} {:>11} {:>6}{}\n", r.robot, Value4(r.ise),
                        r.paper.present ? fmt::format("{:.4g}", r.paper.ise) : "-", Percent(Rel(r.ise, r.paper, true)),
                        Value4(r.iae), r.paper.present ? fmt::format("{:.4g}", r.paper.iae) : "-",
                        Percent(Rel(r.iae, r.paper, false)), r.status == "ok" ? "" : "  (" + r.status + ")");
  }
  return text;
}

std::string RowsHtml(const std::string& name, const std::vector<std::string>& key_names, const std::vector<Row>& rows) {
  std::string html = "<table class=\"paper-table\" id=\"" + name + "\"><tr>";
  for (const auto& k : key_names) html += "<th>" + HtmlEscape(k) + "</th>";
  html += "<th>robot</th><th>ISE concord</th><th>ISE paper</th><th>diff</th><th>IAE concord</th>"
          "<th>IAE paper</th><th>diff</th><th>status</th></tr>\n";
  // Within 10 % of the paper: "close"; the class only colours the cell.
  auto cls = [](std::optional<double> v) { return !v ? "" : std::abs(*v) <= 0.1 ? " class=\"pass\"" : " class=\"fail\""; };
  for (const auto& r : rows) {
    const auto rise = Rel(r.ise, r.paper, true), riae = Rel(r.iae, r.paper, false);
    html += "<tr>";
    for (const auto& k : r.keys) html += "<td>" + HtmlEscape(k) + "</td>";
    html += fmt::format("<td>{}</td><td>{}</td><td>{}</td><td{}>{}</td><td>{}</td><td>{}</td><td{}>{}</td><td>{}</td></tr>\n",
                        r.robot, Value4(r.ise), r.paper.present ? fmt::format("{:.4g}", r.paper.ise) : "&ndash;",
                        cls(rise), Percent(rise), Value4(r.iae),
                        r.paper.present ? fmt::format("{:.4g}", r.paper.iae) : "&ndash;", cls(riae), Percent(riae),
                        HtmlEscape(r.status));
  }
  return html + "</table>\n";
}

StudyTable Render(const std::string& name, const std::vector<std::string>& key_names, const std::vector<Row>& rows,
                  nlohmann::json doc) {
  StudyTable t;
  t.name = name;
  t.csv = RowsCsv(key_names, rows);
  t.text = RowsText(key_names, rows);
  t.html = RowsHtml(name, key_names, rows);
  doc["rows"] = RowsJson(key_names, rows);
  doc["versions"] = VersionsJson();
  t.json = doc;
  return t;
}

std::string RunStatus(const StudyRun& run) {
  return run.result.ok() ? "ok" : fmt::format("failed at t = {}", run.result.integration.t_reached);
}

nlohmann::json Readings(const StudyRun& run) {
  nlohmann::json rd = nlohmann::json::object();
  for (const auto& [key, value] : run.result.readings) rd[key] = value;
  return rd;
}

}  // namespace

StudyTable Table2(const Study& study) {
  std::vector<Row> rows;
  nlohmann::json runs = nlohmann::json::object();
  double horizon = 0.0;
  for (const PaperLaw paper_law : kPaperLaws)
    for (const Severity severity : kSeverities) {
      const StudyRun* run = study.Find(RunId(paper_law, severity));
      if (!run) continue;
      const std::string law = ToString(paper_law), sev = ToString(severity);
      horizon = run->scenario.horizon;
      runs[run->id.str()] = {{"overrides", run->scenario.overrides}, {"readings", Readings(*run)}, {"status", RunStatus(*run)}};
      for (const auto& m : run->result.robots) {
        Row r;
        r.keys = {law, sev};
        r.robot = m.id;
        r.ise = m.ise;
        r.iae = m.iae;
        r.paper = PaperAt(study.table2_paper, {"laws", law, sev, std::to_string(m.id)});
        r.status = RunStatus(*run);
        rows.push_back(r);
      }
    }
  nlohmann::json doc = {
      {"schema", "concord.reproduce.table2/2"},
      {"paper_table", study.table2_file},
      {"scenario", study.base},
      {"horizon", horizon},
      {"runs", runs},
      {"note", "ISE and IAE of v_xi - v_x0 over the run. low severity: the scenario as given; high: "
               "faults.robot_scale.2 = 10 (f_2 ten times larger). 'none' is the no-adaptation baseline "
               "(Fig. 5), absent from Table 2. Nothing is tuned toward the paper's values; "
               "relative_difference = (concord - paper) / |paper|."}};
  return Render("table2", {"law", "severity"}, rows, doc);
}

// Table 3's values are over the whole run: a robot that withdraws (stops) keeps accumulating its
// error -v_x0 (the paper's 68 for the chain's robots 3-5 is about 1 (m/s)^2 times the ~68 s they
// stand still). The robot the paper marks n/a gets n/a here too.
StudyTable Table3(const Study& study) {
  std::vector<Row> rows;
  nlohmann::json runs = nlohmann::json::object();
  // The paper's "before isolation" case, then every isolation run of table3.yaml in its order.
  std::vector<std::tuple<std::string, RunId, std::string>> cases = {
      {"before_isolation", RunId(PaperLaw::kProposed, Severity::kLow), "before_isolation"}};
  for (const auto& r : study.runs)
    if (!r.table3_case.empty()) cases.emplace_back(r.table3_case, r.id, r.paper_case);
  for (const auto& [name, id, paper_case] : cases) {
    const StudyRun* run = study.Find(id);
    if (!run) continue;
    runs[name] = {{"run", id.str()}, {"paper_case", paper_case}, {"overrides", run->scenario.overrides},
                  {"status", RunStatus(*run)}};
    for (const auto& m : run->result.robots) {
      Row r;
      r.keys = {name};
      r.robot = m.id;
      r.paper = PaperAt(study.table3_paper, {"cases", paper_case, std::to_string(m.id)});
      const bool paper_na = !r.paper.present && study.table3_paper["cases"][paper_case];
      if (!paper_na) {
        r.ise = m.ise_horizon;
        r.iae = m.iae_horizon;
      }
      r.status = RunStatus(*run);
      if (m.isolated_at)
        r.status += fmt::format("; withdrew at t = {:.4f} s{}", *m.isolated_at,
                                paper_na ? fmt::format(" (ISE {:.4g}, IAE {:.4g} until then)", m.ise, m.iae) : "");
      rows.push_back(r);
    }
  }
  nlohmann::json doc = {
      {"schema", "concord.reproduce.table3/1"},
      {"paper_table", study.table3_file},
      {"scenario", study.base},
      {"runs", runs},
      {"note", "ISE and IAE of v_xi - v_x0 over the whole run; a withdrawn robot stands still and keeps its error "
               "-v_x0 (ise_to_horizon of metrics.json). The robot the paper marks n/a is n/a here, with its values "
               "until its withdrawal in the status. Isolation runs: data/paper/table3.yaml, runs."}};
  return Render("table3", {"case"}, rows, doc);
}

}  // namespace concord

#include "studies/paper/study.h"

#include <filesystem>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/option_use.h"
#include "lib/scenario/yaml_reader.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"

namespace concord {

namespace fs = std::filesystem;

std::string ToString(PaperLaw law) {
  switch (law) {
    case PaperLaw::kProposed: return "proposed";
    case PaperLaw::kHu: return "hu";
    case PaperLaw::kLv: return "lv";
    case PaperLaw::kNone: return "none";
  }
  CONCORD_THROW_UNLESS(false, "unknown PaperLaw");
}

std::string Title(PaperLaw law) {
  switch (law) {
    case PaperLaw::kProposed: return "proposed law";
    case PaperLaw::kHu: return "Hu's law";
    case PaperLaw::kLv: return "Lv's law";
    case PaperLaw::kNone: return "no adaptation";
  }
  CONCORD_THROW_UNLESS(false, "unknown PaperLaw");
}

std::string ToString(Severity severity) { return severity == Severity::kLow ? "low" : "high"; }

RunId::RunId(PaperLaw law, Severity severity) : text_(ToString(law) + "-" + ToString(severity)) {}

RunId RunId::Table3Case(const std::string& name) {
  std::string id = name;
  for (auto& c : id)
    if (c == '_') c = '-';
  return RunId(std::move(id));
}

StudyScope ParseStudyScope(const std::string& what) {
  if (what == "table2") return StudyScope::kTable2;
  if (what == "table3") return StudyScope::kTable3;
  if (what == "figures") return StudyScope::kFigures;
  if (what == "all") return StudyScope::kAll;
  throw InputError("reproduce " + what, "", "expected table2, table3, figures or all");
}

const StudyRun* Study::Find(const RunId& id) const {
  for (const auto& r : runs)
    if (r.id == id) return &r;
  return nullptr;
}

namespace {

// Adds a run unless one of that id is planned already.
void AddRun(Study& st, const std::vector<std::string>& user_sets, StudyRun r) {
  if (st.Find(r.id)) return;
  std::vector<std::string> all = user_sets;
  all.insert(all.end(), r.sets.begin(), r.sets.end());
  // The user's sets reach every run: one a run does not use is refused only if no run uses it.
  LoadOptions options;
  options.shared_sets = user_sets.size();
  r.scenario = LoadCommandScenario(st.base, all, options);
  st.runs.push_back(std::move(r));
}

// Table 2's runs: every law at both severities; table3 alone needs only its "before isolation"
// case, the proposed law at low severity.
void AddTable2Runs(Study& st, const std::vector<std::string>& user_sets) {
  const bool every = st.table2 || st.figures;
  for (const PaperLaw law : kPaperLaws)
    for (const Severity sev : kSeverities) {
      if (!every && !(law == PaperLaw::kProposed && sev == Severity::kLow)) continue;
      StudyRun r;
      r.id = RunId(law, sev);
      r.title = Title(law) + ", " + ToString(sev) + " severity";
      r.sets = {"law.name=" + ToString(law)};
      if (sev == Severity::kHigh) r.sets.push_back("faults.robot_scale.2=10");
      r.why = sev == Severity::kLow ? "Table 2 (low severity: the faults of Section IV as given)"
                                    : "Table 2 (high severity: f_x2 and f_y2 ten times larger)";
      AddRun(st, user_sets, std::move(r));
    }
}

// table3.yaml's runs: the overrides of each isolation case, and why.
void AddTable3Runs(Study& st, const std::vector<std::string>& user_sets) {
  const YAML::Node& t3 = st.table3_paper;  // const lookups never insert
  const YAML::Node node = t3["runs"];
  if (!node || !node.IsMap()) throw InputError(st.table3_file, "runs", "a map of isolation cases");
  for (const auto& kv : node) {
    const std::string name = kv.first.as<std::string>();
    const std::string field = "runs." + name;
    const YAML::Node c = kv.second;
    if (!c["sets"] || !c["sets"].IsSequence())
      throw InputError(st.table3_file, field + ".sets", "a list of KEY=VALUE overrides");
    StudyRun r;
    r.id = RunId::Table3Case(name);
    for (const auto& v : c["sets"]) r.sets.push_back(v.as<std::string>());
    r.title = c["title"] ? c["title"].as<std::string>() : name;
    r.why = c["why"] ? c["why"].as<std::string>() : "";
    r.table3_case = name;
    r.paper_case = c["paper_case"] ? c["paper_case"].as<std::string>() : name;
    AddRun(st, user_sets, std::move(r));
  }
}

// A user's --set that no run of the study uses (reproduce table2 --set isolation.reading=...,
// whose runs all have isolation off): refused, with the first run's reason.
void RefuseSetsNoRunUses(const Study& st, const std::vector<std::string>& user_sets) {
  std::vector<const Scenario*> runs;
  for (const auto& r : st.runs) runs.push_back(&r.scenario);
  const std::optional<UnusedSet> u = SetUnusedByEveryRun(user_sets, runs);
  if (!u) return;
  throw InputError("--set " + u->set, u->key,
                   fmt::format("has no effect in any of the study's {} runs (run {}: {}); remove it, or choose "
                               "what uses it",
                               runs.size(), st.runs.front().id.str(), u->why));
}

// The node at a dotted path of the resolved scenario; '*' maps every child. Null when absent.
nlohmann::json Lookup(const nlohmann::json& node, const std::vector<std::string>& path, std::size_t k = 0) {
  if (k == path.size()) return node;
  if (!node.is_object()) return nullptr;
  if (path[k] == "*") {
    nlohmann::json all = nlohmann::json::object();
    for (const auto& [key, child] : node.items()) all[key] = Lookup(child, path, k + 1);
    return all;
  }
  auto it = node.find(path[k]);
  return it == node.end() ? nlohmann::json(nullptr) : Lookup(*it, path, k + 1);
}

std::vector<std::string> Split(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t a = 0;
  while (true) {
    const auto b = key.find('.', a);
    parts.push_back(key.substr(a, b - a));
    if (b == std::string::npos) return parts;
    a = b + 1;
  }
}


// A file of data/paper, strictly read, its schema: checked.
YAML::Node LoadPaperFile(const std::string& path, const std::string& kind) {
  YAML::Node doc = LoadYamlFile(path);
  auto source = std::make_shared<YamlSource>();
  source->file = path;
  YamlReader top(doc, source, "");
  ReadSchemaVersion(top, kind, 1);
  return doc;
}

}  // namespace

Study PlanStudy(StudyScope scope, const std::string& base, const std::vector<std::string>& sets) {
  Study st;
  st.base = base;
  st.table2 = scope == StudyScope::kTable2 || scope == StudyScope::kAll;
  st.table3 = scope == StudyScope::kTable3 || scope == StudyScope::kAll;
  st.figures = scope == StudyScope::kFigures || scope == StudyScope::kAll;
  st.verify = scope == StudyScope::kAll;
  const fs::path paper = fs::path(SourceDir()) / "data/paper";
  st.table2_file = (paper / "table2.yaml").string();
  st.table3_file = (paper / "table3.yaml").string();
  st.table2_paper = LoadPaperFile(st.table2_file, "concord.paper_table");
  st.table3_paper = LoadPaperFile(st.table3_file, "concord.paper_table");
  AddTable2Runs(st, sets);
  if (st.table3 || st.figures) AddTable3Runs(st, sets);
  RefuseSetsNoRunUses(st, sets);
  return st;
}

void RunStudy(Study& study, const std::function<void(std::size_t, std::size_t, const StudyRun&)>& progress) {
  for (std::size_t k = 0; k < study.runs.size(); ++k) {
    if (progress) progress(k, study.runs.size(), study.runs[k]);
    study.runs[k].result = Simulate(study.runs[k].scenario);
  }
}

nlohmann::json StudyAssumptions(const Study& study) {
  const fs::path file = fs::path(SourceDir()) / "data/paper/assumptions.yaml";
  const YAML::Node doc = LoadPaperFile(file.string(), "concord.paper_assumptions");
  std::vector<nlohmann::json> resolved;
  for (const auto& r : study.runs) resolved.push_back(ToJson(r.scenario));
  nlohmann::json out = nlohmann::json::array();
  for (const YAML::Node& a : doc["assumptions"]) {
    const std::string key = a["key"].as<std::string>();
    const auto path = Split(key);
    // One value when every run agrees, else the value per run.
    nlohmann::json per_run = nlohmann::json::object();
    bool same = true;
    for (std::size_t k = 0; k < resolved.size(); ++k) {
      per_run[study.runs[k].id.str()] = Lookup(resolved[k], path);
      if (k && per_run[study.runs[k].id.str()] != per_run[study.runs[0].id.str()]) same = false;
    }
    nlohmann::json entry = {{"key", key}, {"what", a["what"].as<std::string>()}, {"why", a["why"].as<std::string>()}};
    if (resolved.empty())
      entry["value"] = nullptr;
    else if (same)
      entry["value"] = per_run[study.runs[0].id.str()];
    else
      entry["value_per_run"] = per_run;
    out.push_back(entry);
  }
  return out;
}

}  // namespace concord

#include "studies/paper/study.h"

#include <filesystem>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/yaml_reader.h"
#include "studies/common/common.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

const char* kLaws[] = {"proposed", "hu", "lv", "none"};
const char* kSeverities[] = {"low", "high"};

std::string LawTitle(const std::string& law) {
  if (law == "proposed") return "proposed law";
  if (law == "hu") return "Hu's law";
  if (law == "lv") return "Lv's law";
  return "no adaptation";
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

}  // namespace

const StudyRun* Study::Find(const std::string& id) const {
  for (const auto& r : runs)
    if (r.id == id) return &r;
  return nullptr;
}

Study PlanStudy(const std::string& what, const std::string& base, const std::vector<std::string>& sets) {
  if (what != "table2" && what != "table3" && what != "figures" && what != "all")
    throw InputError("reproduce " + what, "", "expected table2, table3, figures or all");
  Study st;
  st.base = base;
  st.table2 = what == "table2" || what == "all";
  st.table3 = what == "table3" || what == "all";
  st.figures = what == "figures" || what == "all";
  st.verify = what == "all";
  const fs::path paper = fs::path(SourceDir()) / "data/paper";
  st.table2_file = (paper / "table2.yaml").string();
  st.table3_file = (paper / "table3.yaml").string();
  st.table2_paper = LoadYamlFile(st.table2_file);
  st.table3_paper = LoadYamlFile(st.table3_file);

  auto add = [&](const std::string& id, const std::string& title, std::vector<std::string> run_sets,
                 const std::string& why) {
    if (st.Find(id)) return;
    StudyRun r;
    r.id = id;
    r.title = title;
    r.why = why;
    r.sets = run_sets;
    std::vector<std::string> all = sets;
    all.insert(all.end(), run_sets.begin(), run_sets.end());
    r.scenario = LoadScenario(base, all);
    st.runs.push_back(std::move(r));
  };
  const bool every = st.table2 || st.figures;
  for (const std::string law : kLaws)
    for (const std::string sev : kSeverities) {
      if (!every && !(law == "proposed" && sev == "low")) continue;
      std::vector<std::string> s = {"law.name=" + law};
      if (sev == "high") s.push_back("faults.robot_scale.2=10");
      add(law + "-" + sev, LawTitle(law) + ", " + sev + " severity", s,
          sev == "low" ? "Table 2 (low severity: the faults of Section IV as given)"
                       : "Table 2 (high severity: f_x2 and f_y2 ten times larger)");
    }
  if (st.table3 || st.figures) {
    // table3.yaml's runs: the overrides of each isolation case, and why.
    const YAML::Node& t3 = st.table3_paper;  // const lookups never insert
    const YAML::Node node = t3["runs"];
    if (!node || !node.IsMap()) throw InputError(st.table3_file, "runs", "a map of isolation cases");
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      const std::string field = "runs." + name;
      const YAML::Node c = kv.second;
      if (!c["sets"] || !c["sets"].IsSequence())
        throw InputError(st.table3_file, field + ".sets", "a list of KEY=VALUE overrides");
      std::vector<std::string> s;
      for (const auto& v : c["sets"]) s.push_back(v.as<std::string>());
      const std::string title = c["title"] ? c["title"].as<std::string>() : name;
      const std::string why = c["why"] ? c["why"].as<std::string>() : "";
      std::string id = name;
      for (auto& c : id)
        if (c == '_') c = '-';
      add(id, title, s, why);
      StudyRun& run = st.runs.back();
      run.table3_case = name;
      run.paper_case = c["paper_case"] ? c["paper_case"].as<std::string>() : name;
    }
  }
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
  const YAML::Node doc = LoadYamlFile(file.string());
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
      per_run[study.runs[k].id] = Lookup(resolved[k], path);
      if (k && per_run[study.runs[k].id] != per_run[study.runs[0].id]) same = false;
    }
    nlohmann::json entry = {{"key", key}, {"what", a["what"].as<std::string>()}, {"why", a["why"].as<std::string>()}};
    if (resolved.empty())
      entry["value"] = nullptr;
    else if (same)
      entry["value"] = per_run[study.runs[0].id];
    else
      entry["value_per_run"] = per_run;
    out.push_back(entry);
  }
  return out;
}

}  // namespace concord

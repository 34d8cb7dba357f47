// The paper's study (Section IV): the runs behind Tables 2-3 and Figs 4-15, the tables beside the
// paper's printed values, the figures' analogues, and each qualitative claim checked on the runs.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

namespace concord {

struct StudyRun {
  std::string id;     // e.g. "proposed-low", "isolation-fig3"
  std::string title;  // e.g. "proposed law, low severity"
  std::vector<std::string> sets;  // applied to the base scenario, after the user's
  std::string why;                // where the run's setup comes from
  std::string table3_case;        // its case of Table 3 (table3.yaml runs), empty for Table 2's runs
  std::string paper_case;         // the paper's case it is compared with (default: table3_case)
  Scenario scenario;
  SimulationResult result;
};

struct Study {
  bool table2 = false, table3 = false, figures = false, verify = false;
  std::string base;  // base scenario file
  std::vector<StudyRun> runs;
  std::string table2_file, table3_file;
  YAML::Node table2_paper, table3_paper;
  const StudyRun* Find(const std::string& id) const;
};

// what: table2 | table3 | figures | all. Loads and validates every run's scenario (InputError on
// a bad base scenario or override); runs nothing.
Study PlanStudy(const std::string& what, const std::string& base, const std::vector<std::string>& sets);
// Simulates every run; progress(k, n, run) is called before each.
void RunStudy(Study& study, const std::function<void(std::size_t, std::size_t, const StudyRun&)>& progress);

// A table beside the paper's values, in every format written.
struct StudyTable {
  std::string name;  // table2 | table3
  nlohmann::json json;
  std::string csv, text, html;
};
StudyTable Table2(const Study& study);
StudyTable Table3(const Study& study);

struct StudyFigure {
  std::string name;    // file stem in figures/
  std::string paper;   // "Fig. 8(b)"
  std::string caption;
};
// Writes figures/*.svg with their .dat and .gp into dir; needs gnuplot.
std::vector<StudyFigure> WriteStudyFigures(const std::filesystem::path& dir, const Study& study);

// One of the paper's qualitative claims and whether concord's runs support it.
struct Claim {
  Claim() = default;
  Claim(std::string id_, std::string source_, std::string statement_, std::string criterion_)
      : id(std::move(id_)), source(std::move(source_)), statement(std::move(statement_)),
        criterion(std::move(criterion_)) {}
  std::string id;
  std::string source;     // where the paper makes it
  std::string statement;  // the claim, in the paper's words where possible
  std::string criterion;  // how concord decides it, exactly
  std::optional<bool> supported;  // empty: not decided (its runs were not part of this reproduction)
  std::string evidence;           // the numbers behind the decision
  nlohmann::json values;
};
std::vector<Claim> CheckClaims(const Study& study);

// What the paper leaves out, the value each run used, and why (from data/paper/assumptions.yaml).
nlohmann::json StudyAssumptions(const Study& study);

}  // namespace concord

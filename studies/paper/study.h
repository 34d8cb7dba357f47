// The paper's study (Section IV): the runs behind Tables 2-3 and Figs 4-15, the tables beside the
// paper's printed values, the figures' analogues, and each qualitative claim checked on the runs
// (studies/paper/claims.h).
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

namespace concord {

// The four laws of Table 2 (with Fig. 5's no-adaptation baseline), in the table's order.
enum class PaperLaw { kProposed, kHu, kLv, kNone };
inline constexpr std::array<PaperLaw, 4> kPaperLaws = {PaperLaw::kProposed, PaperLaw::kHu, PaperLaw::kLv,
                                                       PaperLaw::kNone};
std::string ToString(PaperLaw law);  // the law's scenario name: proposed | hu | lv | none
std::string Title(PaperLaw law);     // "proposed law", "Hu's law", "Lv's law", "no adaptation"

// Table 2's severities: the faults as given (low), or f_2 ten times larger (high).
enum class Severity { kLow, kHigh };
inline constexpr std::array<Severity, 2> kSeverities = {Severity::kLow, Severity::kHigh};
std::string ToString(Severity severity);  // low | high

// A run of the study: one of Table 2's (a law at a severity) or a case of data/paper/table3.yaml's
// runs. Its text ("proposed-low", "isolation-fig3") names the run's folder runs/ID and its key in
// every output.
class RunId {
 public:
  RunId() = default;  // no run yet
  RunId(PaperLaw law, Severity severity);
  static RunId Table3Case(const std::string& name);  // isolation_fig3 -> isolation-fig3
  const std::string& str() const { return text_; }
  bool operator==(const RunId& other) const = default;

 private:
  explicit RunId(std::string text) : text_(std::move(text)) {}
  std::string text_;
};

struct StudyRun {
  RunId id;
  std::string title;              // e.g. "proposed law, low severity"
  std::vector<std::string> sets;  // applied to the base scenario, after the user's
  std::string why;                // where the run's setup comes from
  std::string table3_case;        // its case of Table 3 (table3.yaml runs), empty for Table 2's runs
  std::string paper_case;         // the paper's case it is compared with (default: table3_case)
  Scenario scenario;
  SimulationResult result;
};

// What `reproduce` is asked for; parsed once from the command line.
enum class StudyScope { kTable2, kTable3, kFigures, kAll };
// InputError naming `reproduce WHAT` and the four choices.
StudyScope ParseStudyScope(const std::string& what);

struct Study {
  bool table2 = false, table3 = false, figures = false, verify = false;
  std::string base;  // base scenario file
  std::vector<StudyRun> runs;
  std::string table2_file, table3_file;
  YAML::Node table2_paper, table3_paper;
  const StudyRun* Find(const RunId& id) const;
};

// Loads and validates every run's scenario of the scope (InputError on a bad base scenario or
// override); runs nothing.
Study PlanStudy(StudyScope scope, const std::string& base, const std::vector<std::string>& sets);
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

// What the paper leaves out, the value each run used, and why (from data/paper/assumptions.yaml).
nlohmann::json StudyAssumptions(const Study& study);

}  // namespace concord

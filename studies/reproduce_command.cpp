// concord reproduce table2: the paper's Table 2 beside concord's runs of the same setup.
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "lib/errors.h"
#include "lib/simulation.h"
#include "lib/yaml_reader.h"
#include "studies/commands.h"
#include "studies/common.h"
#include "studies/output_dir.h"
#include "studies/plots.h"
#include "studies/simulate_outputs.h"

namespace concord {

namespace {

namespace fs = std::filesystem;

struct PaperValue {
  bool present = false;
  double ise = 0.0, iae = 0.0;
};

// table2.yaml: laws.<law>.<severity>.<robot> = [ise, iae]
PaperValue PaperTable2(const YAML::Node& t, const std::string& law, const std::string& sev, int robot) {
  PaperValue v;
  // Step by step: yaml-cpp throws on a lookup through a missing key (Lv has no "high" column).
  YAML::Node row;
  row.reset(t);
  for (const std::string& key : {std::string("laws"), law, sev, std::to_string(robot)}) {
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

nlohmann::json Cell(double concord, const PaperValue& p, bool ise) {
  nlohmann::json c = {{"concord", concord}};
  if (p.present) {
    const double paper = ise ? p.ise : p.iae;
    c["paper"] = paper;
    c["relative_difference"] = (concord - paper) / std::abs(paper);
  } else {
    c["paper"] = nullptr;
    c["relative_difference"] = nullptr;
  }
  return c;
}

std::string Rel(double concord, const PaperValue& p, bool ise) {
  if (!p.present) return "";
  const double paper = ise ? p.ise : p.iae;
  return fmt::format("{:+.0f}%", 100.0 * (concord - paper) / std::abs(paper));
}

}  // namespace

int RunReproduce(const ReproduceOptions& o) {
  if (o.what != "table2")
    throw InputError("reproduce " + o.what, "", "this version reproduces 'table2' only");
  const std::string scenario =
      o.scenario.empty() ? (fs::path(SourceDir()) / "data/paper/scenario.yaml").string() : o.scenario;
  const std::string table_file = (fs::path(SourceDir()) / "data/paper/table2.yaml").string();
  const YAML::Node table = LoadYamlFile(table_file);

  const std::vector<std::string> laws = {"proposed", "hu", "lv", "none"};
  const std::vector<std::string> severities = {"low", "high"};
  // Validate every run's scenario before writing anything.
  std::vector<Scenario> runs;
  for (const auto& law : laws)
    for (const auto& sev : severities) {
      std::vector<std::string> sets = o.sets;
      sets.push_back("law.name=" + law);
      if (sev == "high") sets.push_back("faults.robot_scale.2=10");
      runs.push_back(LoadScenario(scenario, sets));
    }
  if (o.plots && !GnuplotAvailable())
    throw InputError("--plots", "", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); pass --no-plots");
  OutputDir out(o.out, o.force);
  const double horizon = runs.front().horizon;
  nlohmann::json readings = nlohmann::json::object();  // per law, the readings every run applied

  nlohmann::json rows = nlohmann::json::array();
  std::string csv = "law,severity,robot,ise_concord,ise_paper,ise_rel_diff,iae_concord,iae_paper,iae_rel_diff,status\n";
  std::string text = fmt::format("{:<9} {:<5} {:>5} | {:>11} {:>11} {:>6} | {:>11} {:>11} {:>6}\n", "law",
                                 "sev.", "robot", "ISE concord", "ISE paper", "diff", "IAE concord",
                                 "IAE paper", "diff");
  int failed = 0;
  std::size_t k = 0;
  for (const auto& law : laws)
    for (const auto& sev : severities) {
      const Scenario& s = runs[k++];
      std::cerr << fmt::format("reproduce: [{}/{}] law {}, {} severity ...\n", k, runs.size(), law, sev);
      const SimulationResult r = Simulate(s);
      nlohmann::json rd = nlohmann::json::object();
      for (const auto& [key, value] : r.readings) rd[key] = value;
      readings[law] = rd;
      const fs::path dir = out.path() / "runs" / (law + "-" + sev);
      fs::create_directories(dir);
      WriteSimulationOutputs(dir, s, r, o.plots);
      const std::string status = r.ok() ? "ok" : "failed at t = " + fmt::format("{}", r.integration.t_reached);
      if (!r.ok()) ++failed;
      for (const auto& m : r.robots) {
        const PaperValue p = PaperTable2(table, law, sev, m.id);
        rows.push_back({{"law", law}, {"severity", sev}, {"robot", m.id}, {"ise", Cell(m.ise, p, true)},
                        {"iae", Cell(m.iae, p, false)}, {"status", status}});
        auto num = [&](bool ise) { return p.present ? fmt::format("{}", ise ? p.ise : p.iae) : std::string(); };
        auto rel = [&](double c, bool ise) {
          return p.present ? fmt::format("{}", (c - (ise ? p.ise : p.iae)) / std::abs(ise ? p.ise : p.iae)) : std::string();
        };
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", law, sev, m.id, m.ise, num(true), rel(m.ise, true),
                           m.iae, num(false), rel(m.iae, false), r.ok() ? "ok" : "failed");
        text += fmt::format("{:<9} {:<5} {:>5} | {:>11.4g} {:>11} {:>6} | {:>11.4g} {:>11} {:>6}{}\n", law, sev,
                            m.id, m.ise, p.present ? fmt::format("{:.4g}", p.ise) : "-", Rel(m.ise, p, true),
                            m.iae, p.present ? fmt::format("{:.4g}", p.iae) : "-", Rel(m.iae, p, false),
                            r.ok() ? "" : "  (" + status + ")");
      }
    }
  nlohmann::json doc = {
      {"schema", "concord.reproduce.table2/1"},
      {"paper_table", table_file},
      {"scenario", scenario},
      {"overrides", o.sets},
      {"horizon", horizon},
      {"readings", readings},
      {"note", "low severity: the scenario as given; high: faults.robot_scale.2 = 10 (f_2 ten times "
               "larger). 'none' is the no-adaptation baseline (Fig. 5), absent from Table 2. Nothing "
               "is tuned toward the paper's values; relative_difference = (concord - paper) / |paper|."},
      {"rows", rows},
      {"versions", VersionsJson()}};
  WriteText(out / "table2.json", doc.dump(2) + "\n");
  WriteText(out / "table2.csv", csv);
  std::string reading_text;
  for (const auto& [law, rd] : readings.items()) {
    reading_text += law + ":";
    for (const auto& [k, v] : rd.items()) reading_text += " " + k + "=" + v.get<std::string>() + ";";
    reading_text += "\n";
  }
  WriteText(out / "table2.txt", fmt::format("Table 2 over 0..{} s (the paper's: 0..100 s)\n", horizon) + text +
                                    "\nreadings:\n" + reading_text);
  out.Commit();
  std::cout << fmt::format("Table 2 (ISE and IAE of v_xi - v_x0 over 0..{} s): concord beside the paper\n", horizon) << text;
  if (horizon != 100.0)
    std::cout << fmt::format("note: the paper's values are over 0..100 s; these runs end at {} s\n", horizon);
  std::cout << "outputs: " << out.final_path().string() << "\n";
  return failed ? 1 : 0;
}

}  // namespace concord

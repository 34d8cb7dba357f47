// What each harness does with one input, shared with the g++ regression test
// (tests/scenario/test_fuzz_regressions.cpp) so that a regression replays exactly what failed.
// Each function runs one stage and lets its exceptions escape; the caller decides what is fine.
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "lib/model/gains.h"
#include "lib/scenario/scenario.h"
#include "studies/sweep/spec.h"
#include "tests/fuzz/fuzz_common.h"

namespace concord::fuzz {

// scenario: LoadScenario as the commands call it, then the resolved YAML and the JSON every
// output embeds (what a command writes before any work).
inline void RunScenario(const std::string& path) {
  const Scenario s = LoadScenario(path);
  (void)ToYamlString(s);
  (void)ToJson(s).dump();
}

// set: each line of the text one --set (at most 16) on the paper scenario (WorkDir()/in).
inline std::vector<std::string> SetLines(const std::string& text) {
  std::vector<std::string> sets;
  for (std::size_t start = 0; start <= text.size() && sets.size() < 16;) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    sets.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return sets;
}
inline void RunSet(const std::string& text) {
  const Scenario s = LoadScenario((WorkDir() / "in" / "scenario.yaml").string(), SetLines(text));
  (void)ToYamlString(s);
  (void)ToJson(s).dump();
}

// gains: LoadGains; then, for a file that loads, CompleteGains against the paper's five robots
// under law.gains_from = from ("P" or "file") and the gains file written back.
inline const std::map<int, Agent>& PaperRobots() {
  static const std::map<int, Agent> robots = LoadScenario((WorkDir() / "in" / "scenario.yaml").string()).robots;
  return robots;
}
inline void CompleteAndWrite(const GainSet& loaded, const char* from) {
  GainSet g = loaded;
  CompleteGains(g, PaperRobots(), from);
  (void)GainsToYaml(g, "fuzz");
}

// sweep_spec: LoadSweepSpec (which loads the base scenario with the spec's overrides and each
// axis' first value), then the expansion into points, as `concord sweep` does before any point
// runs. (Only fuzz_sweep_spec and the g++ test link the spec reader.)
inline void RunSweepSpec(const std::string& path) { (void)ExpandPoints(LoadSweepSpec(path)); }

}  // namespace concord::fuzz

// A scenario's warnings on stderr, in every command that loads one (docs/errors.md, "Warnings"):
// each distinct line once per process, however many runs a command derives from the same file.
#pragma once

#include <string>
#include <vector>

#include "lib/scenario/scenario.h"

namespace concord {

// One run of a command of several (a study's run, a sweep's point) and its name in a warning.
struct NamedRun {
  NamedRun(std::string name, const Scenario& s)
      : name(std::move(name)), warnings(s.warnings), file_key_warnings(s.unused_file_key_warnings) {}
  std::string name;  // "hu-low", "0"
  std::vector<std::string> warnings, file_key_warnings;
};

// The warnings of a command of several runs, one line each: a key of the file without effect is a
// warning only when it has none in every run (as it is); one the other runs use is none. Any other
// warning is as it is when every run has it and every run is given (every), else it names the runs
// that have it ("runs hu-low, hu-high: ..."; noun "run" or "point").
std::vector<std::string> WarningsOfRuns(const std::vector<NamedRun>& runs, const std::string& noun, bool every = true);

// Prints each line not printed before by this process on stderr, as "concord: warning: LINE".
void PrintWarnings(const std::vector<std::string>& lines);

}  // namespace concord

#include "studies/common/warnings.h"

#include <algorithm>
#include <iostream>
#include <mutex>
#include <set>

namespace concord {

namespace {

bool Has(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

}  // namespace

std::vector<std::string> WarningsOfRuns(const std::vector<NamedRun>& runs, const std::string& noun, bool every) {
  std::vector<std::string> seen, out;
  for (const NamedRun& r : runs)
    for (const std::string& w : r.warnings) {
      if (Has(seen, w)) continue;
      seen.push_back(w);
      std::vector<std::string> with;
      bool file_key = false;
      for (const NamedRun& q : runs) {
        if (!Has(q.warnings, w)) continue;
        with.push_back(q.name);
        file_key = file_key || Has(q.file_key_warnings, w);
      }
      if (file_key) {
        if (with.size() == runs.size()) out.push_back(w);
        continue;  // else the key has an effect in the other runs
      }
      if (every && with.size() == runs.size()) {
        out.push_back(w);
        continue;
      }
      std::string names;
      for (const auto& n : with) names += (names.empty() ? "" : ", ") + n;
      out.push_back(noun + (with.size() > 1 ? "s " : " ") + names + ": " + w);
    }
  return out;
}

void PrintWarnings(const std::vector<std::string>& lines) {
  static std::mutex mutex;
  static std::set<std::string>* printed = new std::set<std::string>;  // never destroyed: outlives teardown
  std::lock_guard<std::mutex> lock(mutex);
  for (const std::string& line : lines)
    if (printed->insert(line).second) std::cerr << "concord: warning: " << line << "\n";
}

}  // namespace concord

// End-to-end test helpers: run the built `concord` binary, read what it wrote.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace concord_test {

namespace fs = std::filesystem;

inline const std::string kConcord = std::string(CONCORD_BINARY_DIR) + "/concord";
inline const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

struct Run {
  int code = -1;
  std::string out, err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The suite's folder under the temporary folder, one per process (suites of two checkouts may run
// at once).
inline fs::path SuiteDir(const std::string& suite) {
  return fs::temp_directory_path() / ("concord_test_" + suite + "_" + std::to_string(getpid()));
}

// A fresh, empty path under the temporary folder (its parent exists).
inline fs::path Scratch(const std::string& suite, const std::string& name) {
  const fs::path d = SuiteDir(suite) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// The suite's folder, emptied once per process.
inline fs::path FreshSuiteDir(const std::string& suite) {
  const fs::path p = SuiteDir(suite);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A shell command with its stdout and stderr captured through the suite's folder.
inline Run Shell(const std::string& suite, const std::string& cmd) {
  const fs::path dir = SuiteDir(suite);
  fs::create_directories(dir);
  const int status = std::system((cmd + " >" + (dir / "stdout").string() + " 2>" + (dir / "stderr").string()).c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(dir / "stdout");
  r.err = Slurp(dir / "stderr");
  return r;
}

inline Run Concord(const std::string& suite, const std::string& args) { return Shell(suite, kConcord + " " + args); }

// A CSV without quoted commas, as rows of named fields.
inline std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) row[header[k]] = f[k];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace concord_test

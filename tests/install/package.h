// Helpers of the install tests: where the fixture installed the package (install_package.cmake),
// running shell commands, configuring and building a project against the package.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "../common/concord_cli.h"

namespace concord_package {

namespace fs = std::filesystem;

inline const fs::path kWork = CONCORD_PACKAGE_WORK;
inline const fs::path kPrefix = kWork / "prefix";
inline const fs::path kInstalledConcord = kPrefix / "bin/concord";
inline const fs::path kInstalledPaper = kPrefix / "share/concord/data/paper/scenario.yaml";

struct Run {
  int code = -1;
  std::string out, err;
};

inline std::string Quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Runs a shell command; its output is kept in logs/<name>.out and .err.
inline Run Shell(const fs::path& logs, const std::string& name, const std::string& command) {
  fs::create_directories(logs);
  const fs::path out = logs / (name + ".out"), err = logs / (name + ".err");
  const std::string line = command + " >" + Quoted(out) + " 2>" + Quoted(err) + " </dev/null";
  const int status = std::system(line.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, concord_test::Slurp(out), concord_test::Slurp(err)};
}

// Configures source into a fresh build folder against the installed package only, with this
// build's compiler and launcher, and builds it.
struct ProjectBuild {
  Run configure, build;
  bool ok() const { return configure.code == 0 && build.code == 0; }
  std::string Failure() const {
    return configure.code != 0 ? "configuring failed:\n" + configure.out + configure.err
                               : "building failed:\n" + build.out + build.err;
  }
};

inline ProjectBuild BuildAgainstPackage(const fs::path& source, const fs::path& build, const fs::path& logs) {
  fs::remove_all(build);
  const std::string cmake = Quoted(CONCORD_CMAKE_COMMAND);
  std::string line = cmake + " -S " + Quoted(source) + " -B " + Quoted(build) + " -DCMAKE_PREFIX_PATH=" +
                     Quoted(kPrefix) + " -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=" +
                     Quoted(CONCORD_CXX_COMPILER);
  if (!std::string(CONCORD_CXX_COMPILER_LAUNCHER).empty())
    line += " -DCMAKE_CXX_COMPILER_LAUNCHER=" + Quoted(CONCORD_CXX_COMPILER_LAUNCHER);
  ProjectBuild b;
  b.configure = Shell(logs, "configure", line);
  if (b.configure.code == 0) b.build = Shell(logs, "build", cmake + " --build " + Quoted(build) + " -j2");
  return b;
}

// The fixture ran (ctest runs install_package first; run alone, a test finds no prefix).
inline bool Installed() { return fs::exists(kPrefix / "lib/cmake/concord/concord-config.cmake"); }
inline const char* kNotInstalled = "no package under the prefix: run through ctest (the install_package fixture)";

}  // namespace concord_package

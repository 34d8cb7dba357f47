// `cmake --install` and find_package(concord) from outside: the package installs what it
// promises, examples/custom_law builds out of tree against it, its law runs (k = 1 gives the
// built-in `none` law's metrics bit for bit; another k moves them), its option is named by the
// scenario's messages, and the installed concord reads the data installed with it.
#define BOOST_TEST_MODULE installed_package
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "package.h"

namespace fs = std::filesystem;
using concord_package::kInstalledConcord;
using concord_package::kInstalledPaper;
using concord_package::kPrefix;
using concord_package::Quoted;
using concord_package::Run;
using concord_test::Slurp;

namespace {

const fs::path kExampleBuild = concord_package::kWork / "custom_law-build";
const fs::path kRuns = concord_package::kWork / "custom_law-runs";
const fs::path kExample = kExampleBuild / "custom_law";

Run Shell(const std::string& name, const std::string& command) {
  return concord_package::Shell(kRuns, name, command);
}

// examples/custom_law built against the installed package, once for the module.
const concord_package::ProjectBuild& Example() {
  static const concord_package::ProjectBuild build = [] {
    fs::remove_all(kRuns);
    return concord_package::BuildAgainstPackage(fs::path(CONCORD_SOURCE_DIR) / "examples/custom_law", kExampleBuild,
                                                kRuns);
  }();
  return build;
}

void RequireExample() {
  BOOST_REQUIRE_MESSAGE(concord_package::Installed(), concord_package::kNotInstalled);
  BOOST_REQUIRE_MESSAGE(Example().ok(), "examples/custom_law against the package: " << Example().Failure());
}

Run RunExample(const std::string& name, const fs::path& scenario, const std::string& sets) {
  return Shell(name, Quoted(kExample) + " " + Quoted(scenario) + " " + Quoted(kRuns / (name + ".json")) + " " + sets);
}

nlohmann::json Metrics(const std::string& name) { return nlohmann::json::parse(Slurp(kRuns / (name + ".json"))); }

// The installed concord's simulate of the installed paper scenario under `law`: its metrics.json.
nlohmann::json ConcordMetrics(const std::string& law) {
  const fs::path out = kRuns / ("concord-" + law);
  const Run r = Shell("concord-" + law, Quoted(kInstalledConcord) + " simulate " + Quoted(kInstalledPaper) +
                                            " --out " + Quoted(out) + " --force --no-plots --law " + law);
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  return nlohmann::json::parse(Slurp(out / "metrics.json"));
}

}  // namespace

BOOST_AUTO_TEST_CASE(install_puts_headers_archives_package_executable_and_data_in_place) {
  BOOST_REQUIRE_MESSAGE(concord_package::Installed(), concord_package::kNotInstalled);
  for (const char* f : {"include/concord/lib/laws/registry.h", "include/concord/lib/scenario/schema.h",
                        "include/concord/solvers/common/errors.h", "include/concord/solvers/ode/backend.h",
                        "include/concord/synthesis/synthesis.h", "include/concord/studies/common/common.h",
                        "include/concord/studies/verify/verification.h", "lib/libconcord_solvers.a",
                        "lib/libconcord_core.a", "lib/libconcord_synthesis.a", "lib/libconcord_studies.a",
                        "lib/cmake/concord/concord-config.cmake", "lib/cmake/concord/concord-config-version.cmake",
                        "lib/cmake/concord/concord-targets.cmake", "bin/concord",
                        "share/concord/data/paper/scenario.yaml", "share/concord/data/paper/published_gains.yaml"})
    BOOST_TEST(fs::exists(kPrefix / f), "not installed: " << f);
  // Sources and the command line's main stay behind.
  BOOST_TEST(!fs::exists(kPrefix / "include/concord/lib/laws/registry.cpp"));
  BOOST_TEST(!fs::exists(kPrefix / "include/concord/studies/cli"));
  // Every exported target, each under its namespaced name.
  const std::string targets = Slurp(kPrefix / "lib/cmake/concord/concord-targets.cmake");
  for (const char* t : {"concord::solvers", "concord::core", "concord::synthesis", "concord::studies"})
    BOOST_TEST(targets.find(std::string("add_library(") + t + " STATIC IMPORTED)") != std::string::npos, t);
  // Relocatable: nothing of the package points back into the source or the build tree.
  for (const auto& e : fs::directory_iterator(kPrefix / "lib/cmake/concord")) {
    const std::string text = Slurp(e.path());
    BOOST_TEST(text.find(CONCORD_SOURCE_DIR) == std::string::npos, e.path() << " names the source tree");
    BOOST_TEST(text.find(CONCORD_BINARY_DIR) == std::string::npos, e.path() << " names the build tree");
  }
}

BOOST_AUTO_TEST_CASE(custom_law_builds_out_of_tree_against_the_package) {
  RequireExample();
  BOOST_TEST(fs::exists(kExample));
  // find_package(concord) found the installed package, not the build tree.
  const std::string cache = Slurp(kExampleBuild / "CMakeCache.txt");
  BOOST_TEST(cache.find("concord_DIR:PATH=" + (kPrefix / "lib/cmake/concord").string()) != std::string::npos);
}

BOOST_AUTO_TEST_CASE(fixed_gain_with_k_1_gives_the_none_laws_metrics_bit_for_bit) {
  RequireExample();
  const Run r = RunExample("k1", kInstalledPaper, "");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const nlohmann::json mine = Metrics("k1"), none = ConcordMetrics("none");
  BOOST_TEST(mine["schema"] == "concord.simulate/1");
  BOOST_TEST(mine["status"] == "ok");
  BOOST_TEST(mine["law"] == "fixed_gain");
  BOOST_TEST(mine["readings"]["law.k"] == "1");
  BOOST_TEST(mine["scenario"]["law"]["k"] == 1);
  BOOST_REQUIRE_EQUAL(mine["robots"].size(), 5u);
  // nlohmann compares numbers exactly: every metric of every robot, bit for bit.
  for (std::size_t i = 0; i < 5; ++i)
    BOOST_TEST(mine["robots"][i] == none["robots"][i], "robot " << i + 1 << ": " << mine["robots"][i].dump()
                                                               << " against none's " << none["robots"][i].dump());
  BOOST_TEST(mine["isolation"] == none["isolation"]);
  for (const char* key : {"steps", "rhs_evals", "error_test_failures"})
    BOOST_TEST(mine["integrator"]["statistics"][key] == none["integrator"]["statistics"][key], key);
  BOOST_TEST(mine["integrator"]["t_reached"] == none["integrator"]["t_reached"]);
}

BOOST_AUTO_TEST_CASE(another_k_moves_every_robots_metrics) {
  RequireExample();
  const Run r = RunExample("k2", kInstalledPaper, "law.k=2");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  BOOST_TEST(r.out.find("law fixed_gain (k = 2)") != std::string::npos, r.out);
  const nlohmann::json mine = Metrics("k2"), none = ConcordMetrics("none");
  BOOST_TEST(mine["readings"]["law.k"] == "2");
  BOOST_TEST(mine["scenario"]["law"]["k"] == 2);
  BOOST_REQUIRE_EQUAL(mine["robots"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const double ise = mine["robots"][i]["ise"], ise_none = none["robots"][i]["ise"];
    const double energy = mine["robots"][i]["control_energy"], energy_none = none["robots"][i]["control_energy"];
    BOOST_TEST(ise != ise_none, "robot " << i + 1 << ": ISE unchanged by k = 2");
    BOOST_TEST(energy != energy_none, "robot " << i + 1 << ": control energy unchanged by k = 2");
  }
}

BOOST_AUTO_TEST_CASE(an_unknown_key_under_law_names_the_laws_option) {
  RequireExample();
  const Run set = RunExample("kk-set", kInstalledPaper, "law.kk=2");
  BOOST_TEST(set.code == 2);
  BOOST_TEST(set.err.find("--set law.kk: unknown key; did you mean 'law.k'?") != std::string::npos, set.err);

  // In a file: file:line:column of the key.
  const fs::path dir = kRuns / "kk-file";
  fs::create_directories(dir);
  fs::copy_file(kInstalledPaper.parent_path() / "published_gains.yaml", dir / "published_gains.yaml",
                fs::copy_options::overwrite_existing);
  std::string text = Slurp(kInstalledPaper);
  const std::size_t law = text.find("\nlaw:\n");
  BOOST_REQUIRE(law != std::string::npos);
  text.insert(law + 6, "  kk: 2\n");
  std::ofstream(dir / "scenario.yaml") << text;
  int line = 1;
  for (std::size_t k = 0; k < law + 6; ++k) line += text[k] == '\n';
  const Run file = RunExample("kk-file", dir / "scenario.yaml", "");
  BOOST_TEST(file.code == 2);
  const std::string expected = (dir / "scenario.yaml").string() + ":" + std::to_string(line) +
                               ":3: law.kk: unknown key; did you mean 'law.k'?";
  BOOST_TEST(file.err.find(expected) != std::string::npos, file.err << " (expected " << expected << ")");
}

BOOST_AUTO_TEST_CASE(the_laws_range_check_applies) {
  RequireExample();
  const Run r = RunExample("k-negative", kInstalledPaper, "law.k=-1");
  BOOST_TEST(r.code == 2);
  BOOST_TEST(r.err.find("--set law.k: expected a positive number, found -1") != std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(the_installed_concord_reads_the_data_installed_with_it) {
  BOOST_REQUIRE_MESSAGE(concord_package::Installed(), concord_package::kNotInstalled);
  const fs::path out = kRuns / "reproduce";
  // No --scenario: the paper's scenario, tables and assumptions come from SourceDir().
  const Run r = Shell("reproduce", Quoted(kInstalledConcord) + " reproduce table2 --out " + Quoted(out) +
                                       " --force --no-plots --set horizon=1");
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const std::string table2 = Slurp(out / "table2.json");
  const std::string data = (kPrefix / "share/concord/data/paper").string();
  BOOST_TEST(table2.find('"' + data + "/scenario.yaml\"") != std::string::npos, table2.substr(0, 2000));
  BOOST_TEST(table2.find('"' + data + "/table2.yaml\"") != std::string::npos);
  BOOST_TEST(table2.find(std::string(CONCORD_SOURCE_DIR) + "/data/") == std::string::npos);
}

// Every command prints a scenario file's key without effect once on stderr (docs/errors.md,
// "Warnings"), and verify, reproduce and sweep refuse before any work a request whose estimated
// output is above --max-disk (docs/errors.md, "Disk"), with an estimate that bounds what they
// really write from above, within the documented factor.
#define BOOST_TEST_MODULE warnings_and_disk
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/child_process.h"
#include "../common/concord_cli.h"
#include "studies/common/warnings.h"

namespace fs = std::filesystem;
using concord_test::kPaper;
using concord_test::Slurp;

namespace {

const fs::path kDir = concord_test::FreshSuiteDir("warnings_and_disk");
const std::string kWarning = "concord: warning: isolation.reading has no effect: isolation is off";

struct Result {
  int code = -1;
  std::string out, err;
};

Result Concord(const std::vector<std::string>& args) {
  static int n = 0;
  const fs::path out = kDir / ("stdout" + std::to_string(n)), err = kDir / ("stderr" + std::to_string(n++));
  const concord_test::Ended e = concord_test::WaitFor(concord_test::StartConcord(args, out, err));
  return {e.signaled ? -1 : e.code, Slurp(out), Slurp(err)};
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The paper's scenario with its gains named absolutely, plus extra (YAML lines).
std::string PaperWith(const std::string& name, const std::string& extra) {
  std::string text = Slurp(kPaper);
  const std::string gains = "gains: published_gains.yaml";
  text.replace(text.find(gains), gains.size(),
               "gains: " + (fs::path(kPaper).parent_path() / "published_gains.yaml").string());
  const fs::path file = kDir / name;
  std::ofstream(file) << text << extra;
  return file.string();
}

// A file whose isolation.reading has no effect (isolation is off), and one without such a key.
const std::string kUnused = PaperWith("unused.yaml", "isolation: {reading: stopped_broadcast}\n");
const std::string kClean = PaperWith("clean.yaml", "");

std::string Spec(const std::string& name, const std::string& base, const std::string& laws) {
  const fs::path file = kDir / name;
  std::ofstream(file) << "base: " << base << "\nlaws: [" << laws
                      << "]\nset: {horizon: 1, faults.noise_sigma: 0}\naxes:\n  - {key: law.r, values: [1, 2, 3]}\n";
  return file.string();
}

// The command lines of every command on scenario, each writing into out.
std::vector<std::vector<std::string>> EveryCommand(const std::string& scenario, const std::string& out) {
  return {{"simulate", scenario, "--out", out + "-simulate", "--no-plots", "--set", "horizon=1"},
          {"synth", scenario, "--out", out + "-synth", "--robots", "1"},
          {"verify", scenario, "--out", out + "-verify", "--set", "horizon=1"},
          {"reproduce", "table2", "--scenario", scenario, "--out", out + "-reproduce", "--no-plots", "--set", "horizon=1"},
          {"sweep", Spec(fs::path(scenario).stem().string() + "_spec.yaml", scenario, "proposed, hu"), "--out",
           out + "-sweep", "--no-plots"}};
}

// The bytes of every file below dir.
double FileBytes(const fs::path& dir) {
  double bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) bytes += static_cast<double>(e.file_size());
  return bytes;
}

// args (writing into out) run once; then the estimate must be refused by a limit of one byte less
// than what was written, and accepted by factor times it (the second run stops at the existing
// --out, after the disk check, before any work).
void CheckEstimateBounds(const std::string& command, std::vector<std::string> args, const fs::path& out, double factor) {
  args.insert(args.end(), {"--out", out.string()});
  const Result first = Concord(args);
  BOOST_TEST_REQUIRE((first.code == 0 || first.code == 1), command << ": " << first.err);
  const double written = FileBytes(out);
  BOOST_TEST_REQUIRE(written > 0.0);
  auto with_limit = [&](double limit) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--max-disk", std::to_string(static_cast<long long>(limit))});
    return Concord(a);
  };
  const Result below = with_limit(written - 1);
  BOOST_TEST(below.code == 2, command);
  BOOST_TEST(below.err.find("--max-disk: " + command + ": this request writes an estimated") != std::string::npos,
             command << " did not refuse a limit below what it writes (" << written << " B): " << below.err);
  const Result within = with_limit(std::floor(factor * written));
  BOOST_TEST(within.err.find("--max-disk") == std::string::npos,
             command << ": the estimate is above " << factor << " x " << written << " B: " << within.err);
  BOOST_TEST(within.err.find("exists") != std::string::npos, command << ": " << within.err);
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_command_prints_a_file_key_without_effect_once) {
  // docs/errors.md: file-key-unused-warning-every-command
  for (const auto& args : EveryCommand(kUnused, (kDir / "unused").string())) {
    const Result r = Concord(args);
    BOOST_TEST(r.code == 0, args[0] << ": " << r.err);
    BOOST_TEST(Count(r.err, kWarning) == 1u, args[0] << ": " << r.err);
  }
  for (const auto& args : EveryCommand(kClean, (kDir / "clean").string())) {
    const Result r = Concord(args);
    BOOST_TEST(r.code == 0, args[0] << ": " << r.err);
    BOOST_TEST(r.err.find("warning") == std::string::npos, args[0] << ": " << r.err);
  }
}

BOOST_AUTO_TEST_CASE(a_file_key_some_run_uses_is_no_warning) {
  // table3's isolation runs use isolation.reading; its run before isolation does not.
  const Result r = Concord({"reproduce", "table3", "--scenario", kUnused, "--out", (kDir / "t3").string(),
                            "--no-plots", "--set", "horizon=1"});
  BOOST_TEST((r.code == 0 || r.code == 1), r.err);
  BOOST_TEST(r.err.find("warning") == std::string::npos, r.err);
}

BOOST_AUTO_TEST_CASE(warnings_of_several_runs_are_judged_over_the_runs) {
  using concord::NamedRun;
  concord::Scenario a, b;
  a.warnings = {"k has no effect: x", "robot 1: y", "both"};
  a.unused_file_key_warnings = {"k has no effect: x"};
  b.warnings = {"both"};
  const std::vector<NamedRun> runs = {NamedRun("a", a), NamedRun("b", b)};
  // The key is used in run b: no warning; robot 1's warning names its run; one both have is plain.
  BOOST_TEST((concord::WarningsOfRuns(runs, "run") == std::vector<std::string>{"run a: robot 1: y", "both"}));
  // Not every run given (a sweep's kinds): every warning but the file key's names its runs.
  BOOST_TEST((concord::WarningsOfRuns(runs, "point", false) ==
              std::vector<std::string>{"point a: robot 1: y", "points a, b: both"}));
  b.warnings.push_back("k has no effect: x");
  b.unused_file_key_warnings = {"k has no effect: x"};
  const std::vector<NamedRun> both = {NamedRun("a", a), NamedRun("b", b)};
  BOOST_TEST(concord::WarningsOfRuns(both, "point", false).front() == "k has no effect: x");
}

BOOST_AUTO_TEST_CASE(verify_reproduce_and_sweep_estimate_their_output_from_above_within_the_factor) {
  CheckEstimateBounds("verify", {"verify", kPaper, "--set", "horizon=20"}, kDir / "disk-verify", 3.0);
  CheckEstimateBounds("reproduce", {"reproduce", "all", "--set", "horizon=20"}, kDir / "disk-reproduce", 3.0);
  const fs::path spec = kDir / "disk_spec.yaml";
  std::ofstream(spec) << "base: " << kPaper
                      << "\nlaws: [proposed]\nset: {horizon: 20, faults.noise_sigma: 0}\naxes:\n"
                         "  - {key: law.r, values: [1, 2]}\n  - {key: law.phi, values: [1, 2]}\n"
                         "heatmaps:\n  - {x: law.r, y: law.phi, value: ise_sum}\n";
  CheckEstimateBounds("sweep", {"sweep", spec.string()}, kDir / "disk-sweep", 4.0);
}

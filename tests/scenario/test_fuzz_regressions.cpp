// The fuzzers' findings (tests/fuzz/regressions/, README.md there) replayed through the harness'
// own code (tests/fuzz/targets.h) in the ordinary build: each input gives the outcome
// expected.tsv records — an InputError naming that field, or a load that succeeds — and never
// another exception (exit 3). The manifest and the folders must agree, so that a finding cannot
// be added without saying what concord must answer.
#define BOOST_TEST_MODULE fuzz_regressions
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "tests/fuzz/targets.h"

namespace fs = std::filesystem;
using concord::InputError;

namespace {

const fs::path kDir = fs::path(CONCORD_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
const std::set<std::string> kHarnesses{"scenario", "gains", "sweep_spec", "set"};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<std::string, std::string> Manifest() {
  std::map<std::string, std::string> m;
  std::ifstream in(kDir / "expected.tsv");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    BOOST_REQUIRE_MESSAGE(tab != std::string::npos, "expected.tsv: no tab in '" << line << "'");
    m[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return m;
}

// The stages the harness runs on one input, each of which must end in InputError or success.
std::vector<std::function<void()>> Stages(const std::string& harness, const fs::path& file) {
  const std::string text = ReadFile(file);
  const std::string path = concord::fuzz::WriteInput(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  if (harness == "scenario") return {[path] { concord::fuzz::RunScenario(path); }};
  if (harness == "set") return {[text] { concord::fuzz::RunSet(text); }};
  if (harness == "sweep_spec") return {[path] { concord::fuzz::RunSweepSpec(path); }};
  auto loaded = std::make_shared<concord::GainSet>();
  return {[path, loaded] { *loaded = concord::LoadGains(path); },
          [loaded] { concord::fuzz::CompleteAndWrite(*loaded, "P"); },
          [loaded] { concord::fuzz::CompleteAndWrite(*loaded, "file"); }};
}

}  // namespace

BOOST_AUTO_TEST_CASE(manifest_lists_every_input_and_nothing_else) {
  std::set<std::string> files;
  for (const auto& h : kHarnesses)
    if (fs::exists(kDir / h))
      for (const auto& e : fs::directory_iterator(kDir / h)) files.insert(h + "/" + e.path().filename().string());
  std::set<std::string> listed;
  for (const auto& [k, v] : Manifest()) listed.insert(k);
  BOOST_TEST(files == listed, "tests/fuzz/regressions: the folders and expected.tsv differ");
}

BOOST_AUTO_TEST_CASE(every_finding_is_refused_with_its_field_or_loads) {
  for (const auto& [entry, expected] : Manifest()) {
    BOOST_TEST_CONTEXT(entry << " (expected: " << expected << ")") {
      const std::string harness = entry.substr(0, entry.find('/'));
      BOOST_REQUIRE(kHarnesses.count(harness));
      std::vector<std::string> fields;  // the InputError of each stage that refused
      const auto stages = Stages(harness, kDir / entry);
      for (std::size_t k = 0; k < stages.size(); ++k) {
        try {
          stages[k]();
        } catch (const InputError& e) {
          fields.push_back(e.field());
          if (k == 0) break;  // gains: a file that does not load is not completed (as in the harness)
        } catch (const std::exception& e) {
          BOOST_ERROR("not an InputError (exit 3): " << e.what());
          break;
        }
      }
      if (expected == "ok") {
        BOOST_TEST(fields.empty(), "refused: " << (fields.empty() ? "" : fields.front()));
      } else {
        bool named = false;
        for (const auto& f : fields) named = named || f.rfind(expected, 0) == 0;
        BOOST_TEST(named, "no stage refused it naming " << expected << " (" << fields.size() << " refusals)");
      }
    }
  }
}

// The seed corpora (tests/fuzz/corpus/) replayed the same way through the g++ build: no seed may
// end in anything but success or an InputError, and the seeds written to reach a part of the
// loaders must load, so that the fuzzers start from inside it. The gains family (gains_family.cpp)
// was at 0 % under the fuzzers while its only seed (scenario/family.yaml) stopped at its topology.
BOOST_AUTO_TEST_CASE(every_seed_loads_or_is_refused_and_the_family_seeds_load) {
  const fs::path corpus = fs::path(CONCORD_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  const std::set<std::string> must_load{"scenario/family_cycle.yaml", "scenario/family_by_mass.yaml",
                                        "scenario/family_seeded.yaml", "set/family_cycle", "set/family_by_mass"};
  std::set<std::string> loaded;
  int seeds = 0;
  for (const std::string& harness : kHarnesses)
    for (const auto& e : fs::directory_iterator(corpus / harness)) {
      const std::string entry = harness + "/" + e.path().filename().string();
      ++seeds;
      bool ok = true;
      for (const auto& stage : Stages(harness, e.path())) {
        try {
          stage();
        } catch (const InputError& err) {
          ok = false;
          if (must_load.count(entry)) BOOST_ERROR(entry << " is refused: " << err.what());
          break;
        } catch (const std::exception& err) {
          BOOST_ERROR(entry << ": not an InputError (exit 3): " << err.what());
          ok = false;
          break;
        }
      }
      if (ok) loaded.insert(entry);
    }
  BOOST_TEST(seeds > 400);
  for (const std::string& entry : must_load) BOOST_TEST(loaded.count(entry) == 1u, entry << " did not load");
  // What loaded is a family, each robot's design drawn from the file's designs.
  const fs::path in = concord::fuzz::WorkDir() / "in";
  for (const char* name : {"family_cycle.yaml", "family_by_mass.yaml", "family_seeded.yaml"}) {
    fs::copy_file(corpus / "scenario" / name, in / name, fs::copy_options::overwrite_existing);
    const concord::Scenario s = concord::LoadScenario((in / name).string());
    BOOST_TEST_REQUIRE(s.gains_family.has_value(), name);
    BOOST_TEST(s.gains_family->drawn.size() == s.robots.size(), name);
    BOOST_TEST(s.gains_family->design_ids.size() >= 3u, name);
  }
}

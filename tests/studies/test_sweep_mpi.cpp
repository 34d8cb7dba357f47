// A sweep over 2 MPI ranks gives the local results. Its own executable so that a machine without
// mpirun reports the test as skipped (exit 77, ctest's SKIP_RETURN_CODE in tests/CMakeLists.txt),
// never as passed.
#define BOOST_TEST_MODULE sweep_mpi
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../common/concord_cli.h"
#include "../common/mpirun.h"

namespace fs = std::filesystem;
using namespace concord_test;  // kConcord, kPaper, Run, Slurp, HasMpirun, MpirunTwoRanks

namespace {

Run Shell(const std::string& cmd) { return concord_test::Shell("sweep_mpi", cmd); }

}  // namespace

BOOST_AUTO_TEST_CASE(mpirun_with_2_ranks_gives_the_local_results) {
  if (!HasMpirun()) SkipWithoutMpirun();
  const fs::path dir = concord_test::FreshSuiteDir("sweep_mpi");
  const fs::path spec = dir / "mpi.yaml";
  std::ofstream(spec) << "base: " << kPaper << R"(
laws: [proposed]
set: {horizon: 6, faults.noise_sigma: 0}
axes:
  - {key: law.r, values: [1, 5]}
  - {key: lyapunov.gamma2, range: {from: 0.5, to: 2, n: 3, scale: log}}
)";
  const fs::path local = dir / "mpi-local", dist = dir / "mpi-2ranks";
  const Run r1 = Shell(kConcord + " sweep " + spec.string() + " --out " + local.string() + " --no-plots");
  BOOST_REQUIRE_MESSAGE(r1.code == 0, r1.err);
  const Run r2 = Shell(MpirunTwoRanks("sweep " + spec.string() + " --out " + dist.string() + " --no-plots --jobs 1"));
  BOOST_REQUIRE_MESSAGE(r2.code == 0, r2.out + r2.err);
  BOOST_TEST(Slurp(local / "results.csv") == Slurp(dist / "results.csv"));
  const auto doc = nlohmann::json::parse(Slurp(dist / "sweep.json"));
  BOOST_TEST(doc["options"]["ranks"] == 2, "not distributed: " << doc["options"]);
  // Both ranks computed points.
  bool rank1 = false;
  std::stringstream lines(Slurp(dist / "timings.csv"));
  for (std::string l; std::getline(lines, l);) rank1 = rank1 || (l.size() > 2 && l.substr(l.size() - 2) == ",1");
  BOOST_TEST(rank1, "rank 1 ran no point");
}

// Memory bounded before work starts (issue 11, docs/errors.md "Memory"): --max-memory parsed
// strictly, the estimate's parts recomputed independently, a refusal with exit 2 that writes
// nothing, the scale goals under the default limit, and the estimate against peak RSS measured
// by wait4 on a child. Disk bounded the same way (docs/errors.md "Disk"): --max-disk parsed like
// --max-memory, the free space read independently, the estimate recomputed, a refusal that writes
// nothing, and the estimate against the bytes simulate really writes (CSV and HDF5).
#define BOOST_TEST_MODULE resources
#include <boost/test/unit_test.hpp>

#include <sys/resource.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "../common/concord_cli.h"
#include "../common/expect_input_error.h"
#include "lib/scenario/limits.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "studies/common/resources.h"
#include "studies/report/plots.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
const std::string kPlatoon = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml";
constexpr double kGiB = 1024.0 * 1024 * 1024;

using concord_test::Has;
using concord_test::Refusal;

double Item(const MemoryEstimate& e, const std::string& prefix) {
  for (const auto& i : e.items)
    if (i.what.rfind(prefix, 0) == 0) return i.bytes;
  return -1;
}

// Peak RSS in bytes of the child running argv (wait4: this child's own rusage).
double PeakRss(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  BOOST_REQUIRE(wait4(pid, &status, 0, &ru) == pid);
  BOOST_REQUIRE_MESSAGE(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the measured run failed: " + argv[1]);
  return static_cast<double>(ru.ru_maxrss) * 1024;
}

}  // namespace

BOOST_AUTO_TEST_CASE(max_memory_sizes_parse_strictly) {
  BOOST_TEST(ParseMaxMemory("4G").bytes == 4 * kGiB);
  BOOST_TEST(ParseMaxMemory("512M").bytes == 512.0 * 1024 * 1024);
  BOOST_TEST(ParseMaxMemory("512MiB").bytes == 512.0 * 1024 * 1024);
  BOOST_TEST(ParseMaxMemory("1.5k").bytes == 1536.0);
  BOOST_TEST(ParseMaxMemory("2T").bytes == 2 * 1024 * kGiB);
  BOOST_TEST(ParseMaxMemory("1000").bytes == 1000.0);
  BOOST_TEST(std::isinf(ParseMaxMemory("none").bytes));
  for (const char* bad : {"2x", "-1", "0", "G", "1e400", "nan", "4 G", "4GG", ".", "inf"})
    BOOST_TEST(Has(Refusal([&] { ParseMaxMemory(bad); }), "is not a size"), bad);
  // The default: half of what is available, a finite positive number on any Linux machine.
  const MemoryLimit d = ParseMaxMemory("");
  BOOST_TEST(d.bytes > 0);
  BOOST_TEST(std::isfinite(d.bytes));
  BOOST_TEST(Has(d.source, "half of the available memory"));
}

BOOST_AUTO_TEST_CASE(bytes_are_printed_in_binary_units) {
  BOOST_TEST(BytesText(900) == "900 B");
  BOOST_TEST(BytesText(1536) == "1.5 KiB");
  BOOST_TEST(BytesText(3 * kGiB) == "3 GiB");
  BOOST_TEST(BytesText(INFINITY) == "more than 1.8e308 B");
}

BOOST_AUTO_TEST_CASE(the_trajectory_in_memory_is_recomputed_independently) {
  // The paper: n = 4, N = 5, two adaptive states (c, beta), m = 2, five quadratures per robot.
  const Scenario s = LoadScenario(kPaper, {"horizon=10", "output.dt=1e-3"});
  const double states = 4 * 6 + 2 * 5, inputs = 2 * 5, quadratures = 5 * 5;
  const double samples = std::floor(10 / 1e-3) + 2;
  const MemoryEstimate v = EstimateVerifyCommand(s);
  BOOST_TEST(Item(v, "trajectory in memory") == samples * (1 + states + inputs + quadratures) * 8);
  // simulate streams it: no trajectory item, only the writer's buffers.
  const MemoryEstimate sim = EstimateSimulateCommand(s);
  BOOST_TEST(Item(sim, "trajectory in memory") == -1);
  BOOST_TEST(Item(sim, "trajectory writer buffers") > 0);
  BOOST_TEST(sim.bytes() < v.bytes());
  BOOST_TEST(sim.bytes() == [&] {
    double sum = 0;
    for (const auto& i : sim.items) sum += i.bytes;
    return sum;
  }());
}

BOOST_AUTO_TEST_CASE(a_dense_jacobian_is_counted_and_refused) {
  // cvode-bdf, dense: 2 (S x S) doubles; N = 10,000 gives S = 4 x 10,001 + 2 x 10,000 = 60,004.
  const Scenario s = LoadScenario(kPlatoon, {"agents.n=10000", "integrator.name=cvode-bdf"});
  const double S = 60004;
  const MemoryEstimate e = EstimateSimulateCommand(s);
  BOOST_TEST(Item(e, "dense Jacobian") == 2 * S * S * 8);
  const std::string r = Refusal([&] { CheckMemory("simulate", e, ParseMaxMemory("10G")); });
  BOOST_TEST(Has(r, "--max-memory: simulate: this request needs an estimated 53.9 GiB (dense Jacobian"), r);
  BOOST_TEST(Has(r, "the limit is 10 GiB (--max-memory 10G)"), r);
  BOOST_TEST(Has(r, "--max-memory 54G"), r);
  // klu stores the pattern only: far below.
  const Scenario klu = LoadScenario(kPlatoon, {"agents.n=10000", "integrator.name=cvode-bdf", "integrator.linear_solver=klu"});
  BOOST_TEST(EstimateSimulateCommand(klu).bytes() < kGiB);
  BOOST_CHECK_NO_THROW(CheckMemory("simulate", e, ParseMaxMemory("none")));
  // Just at the estimate passes, one byte below is refused.
  BOOST_CHECK_NO_THROW(CheckMemory("simulate", e, MemoryLimit{e.bytes(), "x"}));
  BOOST_TEST(!Refusal([&] { CheckMemory("simulate", e, MemoryLimit{std::nextafter(e.bytes(), 0.0), "x"}); }).empty());
}

BOOST_AUTO_TEST_CASE(counts_beyond_any_machine_never_wrap) {
  // 10^300 samples (horizon 1e300 over 1 s... refused by the limits before; here the estimator
  // alone): the bytes grow to +inf or a huge double, never wrap to a small number.
  Scenario s = LoadScenario(kPaper, {"horizon=1"});
  s.horizon = 1e300;
  s.integrator.output_dt = 1e-300;
  const MemoryEstimate e = EstimateVerifyCommand(s);
  BOOST_TEST(!(e.bytes() < 1e300));
  BOOST_TEST(!Refusal([&] { CheckMemory("verify", e, ParseMaxMemory("1T")); }).empty());
  BOOST_TEST(std::isinf(GridSamples(1, 0)));
}

BOOST_AUTO_TEST_CASE(the_scale_goals_pass_under_the_default_limit) {
  // N = 10,000, the random topology: simulate streams, synth (care) keeps per-robot designs,
  // verify keeps 1,002 samples of 130,005 values (1.04 GB). Each is below 2 GiB, so on a machine
  // with at least 4 GiB available the default limit (half) takes them.
  const Scenario s =
      LoadScenario(kPlatoon, {"agents.n=10000", "topology={generator: random, k: 3, seed: 1}"}, LoadOptions{"", true});
  const double sim = EstimateSimulateCommand(s).bytes(), syn = EstimateSynthCommand(s, 0, 1).bytes(),
               ver = EstimateVerifyCommand(s).bytes();
  BOOST_TEST_MESSAGE("N = 10,000: simulate " << BytesText(sim) << ", synth " << BytesText(syn) << ", verify " << BytesText(ver));
  BOOST_TEST(sim < 1 * kGiB);
  BOOST_TEST(syn < 1 * kGiB);
  BOOST_TEST(ver < 2 * kGiB);
  BOOST_TEST(Item(EstimateVerifyCommand(s), "trajectory in memory") == 1002.0 * (1 + 4 * 10001 + 2 * 10000 + 2 * 10000 + 5 * 10000) * 8);
  const MemoryLimit limit = ParseMaxMemory("");
  if (limit.bytes >= 2 * kGiB) {
    BOOST_CHECK_NO_THROW(CheckMemory("simulate", EstimateSimulateCommand(s), limit));
    BOOST_CHECK_NO_THROW(CheckMemory("verify", EstimateVerifyCommand(s), limit));
    BOOST_CHECK_NO_THROW(CheckMemory("synth", EstimateSynthCommand(s, 0, 1), limit));
  }
}

BOOST_AUTO_TEST_CASE(every_command_refuses_with_exit_2_and_writes_nothing) {
  const std::string sweep = std::string(CONCORD_SOURCE_DIR) + "/data/studies/phi.yaml";
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"simulate", "simulate " + kPaper + " --no-plots"}, {"verify", "verify " + kPaper},
      {"synth", "synth " + kPaper}, {"reproduce", "reproduce table2 --no-plots"}, {"sweep", "sweep " + sweep + " --no-plots"}};
  for (const auto& [name, cmd] : commands) {
    const fs::path out = concord_test::Scratch("resources", "refused_" + name);
    const concord_test::Run r = concord_test::Concord("resources", cmd + " --max-memory 1M --out " + out.string());
    BOOST_TEST(r.code == 2, name + ": " + r.err);
    BOOST_TEST(Has(r.err, "concord: error: --max-memory: " + name + ": this request needs an estimated"), r.err);
    BOOST_TEST(Has(r.err, "the limit is 1 MiB (--max-memory 1M)"), r.err);
    BOOST_TEST(!fs::exists(out), name);
  }
  const fs::path out = concord_test::Scratch("resources", "bad_size");
  const concord_test::Run bad = concord_test::Concord("resources", "simulate " + kPaper + " --no-plots --max-memory lots --out " + out.string());
  BOOST_TEST(bad.code == 2);
  BOOST_TEST(Has(bad.err, "--max-memory: 'lots' is not a size"), bad.err);
  // none and a generous size run.
  const fs::path ok = concord_test::Scratch("resources", "none");
  BOOST_TEST(concord_test::Concord("resources", "simulate " + kPaper + " --no-plots --set horizon=1 --max-memory none --out " + ok.string()).code == 0);
}

// The estimate against the peak RSS of the run, within a factor of 2 either way, on cases where
// one part dominates (the trajectory kept by verify, a dense Jacobian) and where none does.
// AddressSanitizer's shadow memory and redzones multiply the resident size (2-3x here): the
// estimate is of the Release binary, so under ASan this case is reported skipped.
boost::test_tools::assertion_result NotUnderAddressSanitizer(boost::unit_test::test_unit_id) {
#ifdef __SANITIZE_ADDRESS__
  boost::test_tools::assertion_result r(false);
  r.message() << "peak RSS under AddressSanitizer is not the Release binary's";
  return r;
#else
  return true;
#endif
}

BOOST_AUTO_TEST_CASE(the_estimate_is_within_a_factor_of_2_of_the_measured_peak,
                     *boost::unit_test::precondition(NotUnderAddressSanitizer)) {
  struct Case {
    std::string command;
    std::string scenario;
    std::vector<std::string> sets;
  };
  const std::vector<Case> cases = {
      {"simulate", kPaper, {"horizon=5"}},
      {"verify", kPaper, {"horizon=5", "output.dt=1e-4"}},
      {"simulate", kPlatoon, {"agents.n=200", "horizon=0.2", "integrator.name=cvode-bdf"}},
  };
  int k = 0;
  for (const auto& c : cases) {
    Scenario s = LoadScenario(c.scenario, c.sets);
    const double estimate = (c.command == "verify" ? EstimateVerifyCommand(s) : EstimateSimulateCommand(s)).bytes();
    std::vector<std::string> argv = {concord_test::kConcord, c.command, c.scenario, "--out",
                                     concord_test::Scratch("resources", "measured" + std::to_string(k++)).string()};
    if (c.command == "simulate") argv.push_back("--no-plots");
    for (const auto& set : c.sets) argv.insert(argv.end(), {"--set", set});
    const double measured = PeakRss(argv);
    BOOST_TEST_MESSAGE(c.command << " " << c.sets.back() << ": estimate " << BytesText(estimate) << ", peak RSS "
                                 << BytesText(measured));
    BOOST_TEST(estimate <= 2 * measured, c.command + " " + c.sets.back());
    BOOST_TEST(estimate >= measured / 2, c.command + " " + c.sets.back());
  }
}

BOOST_AUTO_TEST_CASE(generated_robots_are_checked_before_they_are_built) {
  // 10^7 robots (within agents.n's 1..10^7) allocated until std::bad_alloc (exit 3) while loading.
  SetLoadMemoryLimit({1 * kGiB, "--max-memory 1G"});
  const std::string e = Refusal([] { LoadScenario(kPlatoon, {"agents.n=10000000"}); });
  BOOST_TEST(Has(e, "agents.n: 10000000 robots need at least 4.1e+10 bytes (4096 each, a lower bound for every command); the limit is 1.07e+09 "
                    "bytes (--max-memory 1G; --max-memory overrides it)"),
             e);
  // 262,144 robots x 4 KiB is exactly 1 GiB: kept; one more is refused.
  SetLoadMemoryLimit({262144.0 * 4096, "edge"});
  BOOST_TEST(!Has(Refusal([] { LoadScenario(kPlatoon, {"agents.n=262144", "horizon=0"}); }), "robots need at least"));
  BOOST_TEST(Has(Refusal([] { LoadScenario(kPlatoon, {"agents.n=262145", "horizon=0"}); }), "robots need at least"));
  SetLoadMemoryLimit({});
  // The CLI: exit 2 at once, nothing written (it ran 51 s into std::bad_alloc under a 3 GB ulimit).
  const fs::path out = concord_test::Scratch("resources", "n1e7");
  const concord_test::Run r =
      concord_test::Concord("resources", "simulate " + kPlatoon + " --no-plots --set agents.n=10000000 --max-memory 1G --out " + out.string());
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(Has(r.err, "agents.n: 10000000 robots need at least"), r.err);
  BOOST_TEST(!fs::exists(out));
}

BOOST_AUTO_TEST_CASE(max_disk_sizes_parse_like_max_memory) {
  const fs::path here = fs::temp_directory_path();
  BOOST_TEST(ParseMaxDisk("4G", here).bytes == 4 * kGiB);
  BOOST_TEST(ParseMaxDisk("1.5k", here).bytes == 1536.0);
  BOOST_TEST(ParseMaxDisk("512MiB", here).source == "--max-disk 512MiB");
  BOOST_TEST(std::isinf(ParseMaxDisk("none", here).bytes));
  for (const char* bad : {"2x", "-1", "0", "G", "1e400", "nan", "4 G", "inf"}) {
    const std::string e = Refusal([&] { ParseMaxDisk(bad, here); });
    BOOST_TEST(Has(e, "--max-disk: '" + std::string(bad) + "' is not a size"), e);
  }
  // The default: the free space of the nearest existing parent's filesystem, read here by statvfs.
  const fs::path existing = concord_test::Scratch("resources", "disk_default").parent_path();
  const fs::path out = existing / "disk_default" / "a" / "b";
  struct statvfs v {};
  BOOST_REQUIRE(statvfs(existing.c_str(), &v) == 0);
  const double free_space = static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
  const DiskLimit d = ParseMaxDisk("", out);
  BOOST_TEST(d.bytes > 0);
  BOOST_TEST(std::abs(d.bytes - free_space) <= 64 * 1024 * 1024);  // other helpers write meanwhile
  BOOST_TEST(Has(d.source, "the free space of " + existing.string() + "'s filesystem"), d.source);
}

BOOST_AUTO_TEST_CASE(the_disk_estimate_is_recomputed_independently) {
  // The paper over 1 s at output.dt 0.01: 102 grid samples at most (101 written), 1 + 4 + 5 x
  // (4 + 2 + 2) = 45 columns, 25 bytes a value with its separator, 64 a header name.
  Scenario s = LoadScenario(kPaper, {"horizon=1"});
  BOOST_TEST(Item(EstimateSimulateOutput(s, false), "trajectory.csv") == 102.0 * 45 * 25 + 45 * 64);
  BOOST_TEST(Item(EstimateSimulateOutput(s, false), "plots") == -1);
  BOOST_TEST(Item(EstimateSimulateOutput(s, true), "plots") > 0);
  // Robots 2 and 4 (1 + 4 + 2 x 8 = 21 columns), every 10th of 102 samples from the first: 11 rows.
  s = LoadScenario(kPaper, {"horizon=1", "output.robots=[2, 4]", "output.decimate=10"});
  BOOST_TEST(Item(EstimateSimulateOutput(s, false), "trajectory.csv") == 11.0 * 21 * 25 + 21 * 64);
  // HDF5: whole blocks of 1024 rows (34 state columns: 2^20 / (8 x 34) > 1024) of 45 doubles.
  s = LoadScenario(kPaper, {"horizon=1", "output.format=hdf5"});
  BOOST_TEST(Item(EstimateSimulateOutput(s, false), "trajectory.h5 (") == 1024.0 * 45 * 8 + 3 * 256 + 64 * 1024);
  // Counts beyond any disk never wrap: refused by any finite limit.
  s.horizon = 1e300;
  s.integrator.output_dt = 1e-300;
  const MemoryEstimate e = EstimateSimulateOutput(s, true);
  BOOST_TEST(e.bytes() >= 1e300);  // not NaN either
  const std::string refusal = Refusal([&] { CheckDisk("simulate", e, ParseMaxDisk("1T", "."), s); });
  BOOST_TEST(Has(refusal, "--max-disk: simulate: this request writes an estimated"), refusal);
  BOOST_TEST(Has(refusal, "output.dt = 1e-300"), refusal);
  BOOST_TEST(Has(refusal, "horizon = 1e+300 s"), refusal);
  BOOST_CHECK_NO_THROW(CheckDisk("simulate", e, ParseMaxDisk("none", "."), s));
}

BOOST_AUTO_TEST_CASE(a_request_above_the_disk_limit_is_refused_and_none_lets_it_run) {
  const fs::path out = concord_test::Scratch("resources", "disk_refused");
  const concord_test::Run r = concord_test::Concord(
      "resources", "simulate " + kPaper + " --no-plots --set output.dt=1e-6 --max-disk 1G --out " + out.string());
  BOOST_TEST(r.code == 2, r.err);
  BOOST_TEST(Has(r.err, "concord: error: --max-disk: simulate: this request writes an estimated"), r.err);
  BOOST_TEST(Has(r.err, "(output.dt = 1e-06, output.decimate = 1, horizon = 100 s); the limit is 1 GiB (--max-disk 1G)"), r.err);
  BOOST_TEST(!fs::exists(out));
  // The same request made short runs with no limit at all.
  const concord_test::Run ok = concord_test::Concord(
      "resources", "simulate " + kPaper + " --no-plots --set output.dt=1e-3 --set horizon=0.5 --max-disk none --out " + out.string());
  BOOST_TEST(ok.code == 0, ok.err);
  BOOST_TEST(fs::exists(out / "trajectory.csv"));
}

// The bytes of every file under dir.
double WrittenBytes(const fs::path& dir) {
  double bytes = 0;
  for (const auto& f : fs::recursive_directory_iterator(dir))
    if (f.is_regular_file()) bytes += static_cast<double>(f.file_size());
  return bytes;
}

BOOST_AUTO_TEST_CASE(the_disk_estimate_bounds_the_written_bytes_within_3x) {
  struct Case {
    std::vector<std::string> sets;
    bool plots = false;
  };
  std::vector<Case> cases = {
      {{"horizon=20"}},
      {{"horizon=20", "output.format=hdf5"}},
      {{"horizon=20", "output.robots=[1, 3]", "output.decimate=3"}},
      {{"horizon=20", "output.robots=[2, 5]", "output.decimate=7", "output.format=hdf5"}},
      {{"horizon=20", "output.dt=0.001", "output.format=hdf5"}}};
  if (GnuplotAvailable()) cases.push_back({{"horizon=20"}, true});
  for (const auto& c : cases) {
    std::string cmd = "simulate " + kPaper + (c.plots ? "" : " --no-plots") + " --max-disk none";
    std::string name = c.plots ? "plots" : "";
    for (const auto& set : c.sets) {
      cmd += " --set '" + set + "'";
      name += " " + set;
    }
    const fs::path out = concord_test::Scratch("resources", "disk_bound");
    const concord_test::Run r = concord_test::Concord("resources", cmd + " --out " + out.string());
    BOOST_REQUIRE_MESSAGE(r.code == 0, name + ": " + r.err);
    const double written = WrittenBytes(out);
    const double estimate = EstimateSimulateOutput(LoadScenario(kPaper, c.sets), c.plots).bytes();
    BOOST_TEST_MESSAGE(name << ": estimate " << BytesText(estimate) << ", written " << BytesText(written));
    BOOST_TEST(estimate >= written, name);
    BOOST_TEST(estimate <= 3 * written, name);
  }
}

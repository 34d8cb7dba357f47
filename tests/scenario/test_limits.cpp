// Values that parse but cannot run are refused up front with exit 2, naming the field, the value
// and the limit (issue 11, docs/errors.md "Error table"); each limit is tested at its edge.
#define BOOST_TEST_MODULE limits
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "../common/concord_cli.h"
#include "../common/expect_input_error.h"
#include "lib/laws/options.h"
#include "lib/network/simulation.h"
#include "lib/scenario/limits.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"
#include "studies/sweep/spec.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

using concord_test::Has;
using concord_test::Refusal;

Scenario Load(std::vector<std::string> sets) { return LoadScenario(kPaper, sets); }

std::string WriteSpec(const std::string& name, const std::string& axes) {
  const fs::path dir = concord_test::SuiteDir("limits");
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << "name: s\nbase: " << kPaper << "\nlaws: [proposed]\naxes:\n" << axes;
  return p.string();
}

}  // namespace

BOOST_AUTO_TEST_CASE(saturating_products_never_wrap) {
  BOOST_TEST(SaturatingProduct({100000, 100000, 100000}) == 100000ull * 100000 * 100000);
  BOOST_TEST(SaturatingProduct({100000, 100000, 100000, 100000}) == UINT64_MAX);  // 10^20 > 2^64
  BOOST_TEST(SaturatingProduct({UINT64_MAX, 0}) == 0u);
  BOOST_TEST(SaturatingProduct({std::uint64_t{1} << 32, std::uint64_t{1} << 32}) == UINT64_MAX);
  BOOST_TEST(SaturatingProduct({std::uint64_t{1} << 32, (std::uint64_t{1} << 32) - 1}) ==
             (std::uint64_t{1} << 32) * ((std::uint64_t{1} << 32) - 1));
  BOOST_TEST(PhysicalMemoryBytes() > 0u);
}

BOOST_AUTO_TEST_CASE(a_fixed_step_needs_steps_within_the_budget) {
  // horizon 1, step 1/16: exactly 16 steps; a budget of 16 takes it, 15 cannot.
  const std::vector<std::string> base = {"horizon=1", "integrator.name=rk4", "integrator.step=0.0625"};
  auto with = [&](const std::string& extra) {
    std::vector<std::string> s = base;
    s.push_back(extra);
    return s;
  };
  BOOST_CHECK_NO_THROW(Load(with("integrator.max_steps=16")));
  const std::string e = Refusal([&] { Load(with("integrator.max_steps=15")); });
  BOOST_TEST(Has(e, "integrator.step: 0.0625 s needs at least 16 steps over the horizon 1 s; "
                    "integrator.max_steps allows 15"),
             e);
  // The case of issue 11: a step of 1e-300 ran one step and reported "ok".
  const std::string tiny = Refusal([] { Load({"horizon=1", "integrator.name=euler", "integrator.step=1e-300"}); });
  BOOST_TEST(Has(tiny, "integrator.step: 1e-300 s is too short for the horizon 1 s: at least 1e+300 steps, beyond 2^52"), tiny);
  // 1e-12 (10^12 steps against the default budget of 5,000,000) ran for ever.
  BOOST_TEST(Has(Refusal([] { Load({"horizon=1", "integrator.name=rk4", "integrator.step=1e-12"}); }),
                 "integrator.max_steps allows 5000000"));
  // The adaptive default ignores step, so a short one is no refusal of the budget there; a --set
  // of it is refused as a key without effect (lib/scenario/option_use.h, test_option_use.cpp).
  const std::string unused = Refusal([] { Load({"horizon=1", "integrator.step=1e-12"}); });
  BOOST_TEST(!Has(unused, "max_steps allows"), unused);
  BOOST_TEST(Has(unused, "integrator.step: has no effect: dopri5 chooses its own steps"), unused);
}

BOOST_AUTO_TEST_CASE(the_step_count_edge_at_2_pow_52) {
  // horizon 1: a step of 2^-52 is 2^52 steps (kept), 2^-53 twice as many (refused), both within
  // a budget of 10^18.
  const std::string budget = "integrator.max_steps=1e18";
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "integrator.name=rk4", "integrator.step=2.220446049250313e-16", budget}));
  const std::string e =
      Refusal([&] { Load({"horizon=1", "integrator.name=rk4", "integrator.step=1.1102230246251565e-16", budget}); });
  BOOST_TEST(Has(e, "beyond 2^52 (the spacing of times near the horizon); expected at least 2.2204460492503131e-16 s"), e);
}

BOOST_AUTO_TEST_CASE(an_integer_beyond_long_is_refused_not_wrapped) {
  // 1e19 was converted to LONG_MIN (undefined) and reported as "expected an integer >= 1".
  const std::string e = Refusal([] { Load({"integrator.max_steps=1e19"}); });
  BOOST_TEST(Has(e, "integrator.max_steps: expected an integer in -9223372036854775808..9223372036854775807, found 1e+19"), e);
  BOOST_TEST(Has(Refusal([] { Load({"integrator.max_steps=9223372036854775808"}); }), "expected an integer in"));
  BOOST_CHECK_NO_THROW(Load({"integrator.max_steps=9223372036854774784"}));  // the largest double below 2^63
}

BOOST_AUTO_TEST_CASE(a_max_step_needs_steps_within_the_budget) {
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "integrator.max_step=0.0625", "integrator.max_steps=16"}));
  const std::string e = Refusal([] { Load({"horizon=1", "integrator.max_step=0.0625", "integrator.max_steps=15"}); });
  BOOST_TEST(Has(e, "integrator.max_step: 0.0625 s needs at least 16 steps over the horizon 1 s"), e);
  BOOST_TEST(Has(Refusal([] { Load({"horizon=1", "integrator.max_step=4.9e-324"}); }), "beyond 2^52"));
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "integrator.max_step=0"}));  // 0: no cap
}

BOOST_AUTO_TEST_CASE(the_sample_period_keeps_its_index_exact) {
  // horizon 1: T = 2^-53 gives an index of exactly 2^53 (kept), 2^-54 twice that (refused).
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "faults.sample_period=1.1102230246251565e-16"}));
  const std::string e = Refusal([] { Load({"horizon=1", "faults.sample_period=5.551115123125783e-17"}); });
  BOOST_TEST(Has(e, "faults.sample_period: 5.551115123125783e-17 s is too short for the horizon 1 s"), e);
  BOOST_TEST(Has(e, "expected at least 1.1102230246251565e-16 s"), e);
  // The case that hung: a denormal period.
  BOOST_TEST(Has(Refusal([] { Load({"horizon=1", "faults.sample_period=4.9e-324"}); }), "would exceed 2^53"));
  // Without fault signals the period is never read, and stays accepted as before.
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "faults.enabled=false", "faults.sample_period=4.9e-324"}));
}

BOOST_AUTO_TEST_CASE(an_output_grid_beyond_memory_is_refused) {
  // 10^10 samples of the paper's run, kept in memory: far more than any machine's memory; it was
  // a std::bad_alloc (exit 3) from reserving them.
  const Scenario s = Load({"horizon=1", "output.dt=1e-10"});
  const std::string e = Refusal([&] { Simulate(s); });
  BOOST_TEST(Has(e, "output.dt: 1e-10 s gives 1e+10 samples of"), e);
  BOOST_TEST(Has(e, "held in memory; this machine has"), e);
  // The same grid streamed (no in-memory trajectory) is not refused by this check.
  BOOST_TEST(s.integrator.output_dt == 1e-10);
}

BOOST_AUTO_TEST_CASE(generated_edges_beyond_an_int_or_memory_are_refused) {
  const std::string platoon = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml";
  // knearest over 65,536 robots with k >= n: 65536 * 65537 / 2 = 2,147,516,416 edges, the first
  // count of this family above INT_MAX (65,535 robots give 2,147,450,880).
  const std::string e = Refusal([&] {
    LoadScenario(platoon, {"agents.n=65536", "topology={generator: knearest, k: 65536}"});
  });
  BOOST_TEST(Has(e, "topology.k: k = 65536 gives 2147516416 edges over 65536 robots; the network indexes at most 2147483647"), e);
  // random: at least N (1 + min(k, N - 2)) edges
  const std::string r = Refusal([&] {
    LoadScenario(platoon, {"agents.n=100000", "topology={generator: random, k: 1000000000, seed: 1}"});
  });
  BOOST_TEST(Has(r, "topology.k: k = 1000000000 gives 9999900000 edges over 100000 robots"), r);
  // the file's own k = 3 stays
  BOOST_CHECK_NO_THROW(LoadScenario(platoon, {"agents.n=1000"}));
}

BOOST_AUTO_TEST_CASE(law_options_refuse_invalid_yaml) {
  const std::string e = Refusal([] { LawOptions::Parse("name: [proposed\n"); });
  BOOST_TEST(Has(e, "law options:"), e);
  BOOST_TEST(Has(e, "law: invalid YAML"), e);
}

BOOST_AUTO_TEST_CASE(sweep_points_beyond_an_int_are_refused) {
  // Four axes of 100,000 values: 10^20 points wrapped size_t; now a saturated count, refused.
  std::string axes;
  for (const char* key : {"law.phi", "law.r", "law.beta0", "law.c0"})
    axes += std::string("  - key: ") + key + "\n    range: {from: 1, to: 2, n: 100000}\n";
  const std::string e = Refusal([&] { LoadSweepSpec(WriteSpec("points_1e20.yaml", axes)); });
  BOOST_TEST(Has(e, "axes: the spec has more than 1.8e19 points (laws x axis values x samples); at most 2147483647"), e);
  // 100,000 x 21,475 is the first product of these axes above INT_MAX.
  const std::string just = "  - key: law.phi\n    range: {from: 1, to: 2, n: 100000}\n"
                           "  - key: law.r\n    range: {from: 1, to: 2, n: 21475}\n";
  BOOST_TEST(Has(Refusal([&] { LoadSweepSpec(WriteSpec("points_int.yaml", just)); }), "the spec has 2147500000 points"));
  // 10^9 points fit an int, but not their list in memory.
  const std::string big = "  - key: law.phi\n    range: {from: 1, to: 2, n: 100000}\n"
                          "  - key: law.r\n    range: {from: 1, to: 2, n: 10000}\n";
  const std::string m = Refusal([&] { LoadSweepSpec(WriteSpec("points_memory.yaml", big)); });
  BOOST_TEST(Has(m, "axes: the spec's 1000000000 points need at least"), m);
  // A spec of 20 points stays.
  BOOST_CHECK_NO_THROW(LoadSweepSpec(std::string(CONCORD_SOURCE_DIR) + "/data/studies/phi.yaml"));
}

BOOST_AUTO_TEST_CASE(the_cli_refuses_with_exit_2_and_writes_nothing) {
  const fs::path out = concord_test::SuiteDir("limits") / "out";
  fs::remove_all(out);
  const concord_test::Run r = concord_test::Concord(
      "limits", "simulate " + kPaper + " --no-plots --set horizon=1 --set integrator.name=euler --set integrator.step=1e-300 --out " +
                    out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(Has(r.err, "integrator.step: 1e-300 s is too short"), r.err);
  BOOST_TEST(!fs::exists(out));
}

namespace {
struct HasGnuplot {
  boost::test_tools::assertion_result operator()(boost::unit_test::test_unit_id) {
    return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  }
};
}  // namespace

// A run whose values were all non-finite (leader.x0 = 1e300: it stopped at t = 0) was exit 3:
// gnuplot refused the plot ("all points y value undefined"). That input is refused now (exit 2,
// physical magnitudes); the largest values still allowed give a first sample that is finite and
// a run that stops at once: the run's own failure (exit 1), its plots drawn from that sample.
BOOST_AUTO_TEST_CASE(a_run_that_stops_at_once_still_plots, *boost::unit_test::precondition(HasGnuplot())) {
  const fs::path out = concord_test::SuiteDir("limits") / "nan_plots";
  fs::remove_all(out);
  const concord_test::Run refused = concord_test::Concord(
      "limits", "simulate " + kPaper + " --set horizon=1 --set 'leader.x0=[1e300,0,0,0]' --out " + out.string());
  BOOST_TEST(refused.code == 2, refused.err);
  BOOST_TEST(Has(refused.err, "leader.x0: entry 1: 1e+300 is larger than the closed loop can multiply"), refused.err);
  BOOST_TEST(!fs::exists(out));
  const concord_test::Run r = concord_test::Concord(
      "limits", "simulate " + kPaper + " --set horizon=1 --set 'leader.x0=[1e38,0,0,0]' --set law.r=1e38 --out " + out.string());
  BOOST_TEST(r.code == 1, r.err);
  BOOST_TEST(Has(r.err, "simulation stopped early"), r.err);
  BOOST_TEST(fs::exists(out / "plots" / "ux.svg"));
}

// Physical values keep to 2^-126..2^127 (or 0), so that no product of the closed loop's terms
// overflows or divides by a subnormal from the values alone (lib/scenario/limits.h).
BOOST_AUTO_TEST_CASE(physical_magnitudes_are_bounded_at_their_edges) {
  const std::string max = fmt::format("{}", kMagnitudeMax), above = fmt::format("{}", std::nextafter(kMagnitudeMax, INFINITY));
  const std::string min = fmt::format("{}", kMagnitudeMin), below = fmt::format("{}", std::nextafter(kMagnitudeMin, 0.0));
  BOOST_TEST(max == "1.7014118346046923e+38");
  BOOST_TEST(min == "1.1754943508222875e-38");
  for (const std::string key : {"law.r", "law.phi", "robots.2.mass", "leader.mass", "faults.scale", "lyapunov.gamma1"}) {
    BOOST_CHECK_NO_THROW(Load({key + "=" + max}));
    BOOST_CHECK_NO_THROW(Load({key + "=" + min}));
    const std::string e = Refusal([&] { Load({key + "=" + above}); });
    BOOST_TEST(Has(e, key + ": " + above + " is larger than the closed loop can multiply: expected 0 or a magnitude in "
                                           "2^-126..2^127 (1.1754943508222875e-38..1.7014118346046923e+38)"),
               key + " " + e);
    BOOST_TEST(Has(Refusal([&] { Load({key + "=" + below}); }), key + ": " + below + " is smaller than"), key);
  }
  // Subnormal and per-robot values, vector and list entries, a fault term.
  BOOST_TEST(Has(Refusal([] { Load({"robots.2.mass=5e-324"}); }), "robots.2.mass: 5e-324 is smaller"));
  BOOST_TEST(Has(Refusal([] { Load({"law.r={all: 5, 3: 1e39}"}); }), "law.r.3: 1e+39 is larger"));
  BOOST_TEST(Has(Refusal([] { Load({"leader.x0=[0, 0, 1e300, 0]"}); }), "leader.x0: entry 3: 1e+300 is larger"));
  BOOST_TEST(Has(Refusal([] { Load({"robots.1.offset=[1e-300, 0, 0, 0]"}); }), "robots.1.offset: entry 1: 1e-300 is smaller"));
  BOOST_TEST(Has(Refusal([] { Load({"faults.signals=[{robot: 1, component: vx, window: [1, 2], constant: 1e39}]"}); }),
                 "faults.signals[1].constant: 1e+39 is larger"));
  // 0 stays a value (no fault, a zero initial state); times and tolerances have their own limits.
  BOOST_CHECK_NO_THROW(Load({"leader.x0=[0, 0, 0, 0]", "faults.scale=0", "integrator.rtol=1e-300"}));
  // A gains file's entries.
  const fs::path dir = concord_test::SuiteDir("limits");
  fs::create_directories(dir);
  const fs::path gains = dir / "huge_gains.yaml";
  std::ofstream(gains) << "robots:\n  1: {P: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1e39, 0], [0, 0, 0, 1]]}\n";
  const std::string g = Refusal([&] { LoadScenario(kPaper, {}, gains.string()); });
  BOOST_TEST(Has(g, "robots.1.P: entry (3, 3): 1e+39 is larger"), g);
}

BOOST_AUTO_TEST_CASE(integers_above_2_pow_53_are_read_exactly_or_refused) {
  // Written with digits: exact (it was rounded to 2^53 through a double).
  BOOST_TEST(Load({"integrator.max_steps=9007199254740993"}).integrator.max_steps == 9007199254740993L);
  BOOST_TEST(Load({"integrator.max_steps=9223372036854775807"}).integrator.max_steps == 9223372036854775807L);
  // In a double's form above 2^53: not an exact integer, refused.
  // In a double's form above 2^53: kept when the double is exactly the text (1e18 is), refused
  // when the double rounded it (9.007199254740995e15 reads as ...996).
  const std::string e = Refusal([] { Load({"integrator.max_steps=9.007199254740995e15"}); });
  BOOST_TEST(Has(e, "is above 2^53 = 9007199254740992, where '9.007199254740995e15' is not exactly a double"), e);
  BOOST_TEST(Has(e, "integrator.max_steps: "), e);
  BOOST_TEST(Load({"integrator.max_steps=1e18"}).integrator.max_steps == 1000000000000000000L);
  BOOST_TEST(Load({"integrator.max_steps=1.5e18"}).integrator.max_steps == 1500000000000000000L);
  BOOST_CHECK_NO_THROW(Load({"integrator.max_steps=9.007199254740992e15"}));  // 2^53 itself
}

BOOST_AUTO_TEST_CASE(the_output_grid_is_bounded_at_the_key) {
  // horizon 1: output.dt 1e-15 is 10^15 points (kept for the memory check to judge), 1e-16 is 10^16.
  const std::string e = Refusal([] { Load({"horizon=1", "output.dt=1e-16"}); });
  BOOST_TEST(Has(e, "output.dt: 1e-16 s gives 1e+16 grid points over the horizon 1 s; at most 1e15 (the event driver's bound)"), e);
  BOOST_TEST((Has(e, "scenario.yaml") || Has(e, "--set")), e);
  BOOST_CHECK_NO_THROW(Load({"horizon=1", "output.dt=1e-15"}));
}

// concord synth --jobs K: the same gains.yaml and synth.json (but for wall times) for any K.
#define BOOST_TEST_MODULE synth_jobs
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "tests/common/synth_json.h"

using namespace concord_test;

BOOST_AUTO_TEST_CASE(outputs_do_not_depend_on_the_number_of_jobs) {
  const std::string scenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
  for (const std::string backend : {"care", "ipopt"}) {
    const fs::path one = Scratch("synth_jobs", "one_" + backend), three = Scratch("synth_jobs", "three_" + backend);
    const std::string args = " --objective min-trace --qmin 1 --backend " + backend;
    const Run a = Concord("synth_jobs", "synth " + scenario + " --out " + one.string() + args);
    const Run b = Concord("synth_jobs", "synth " + scenario + " --out " + three.string() + args + " --jobs 3");
    BOOST_REQUIRE(a.code == 0);
    BOOST_REQUIRE(b.code == 0);
    BOOST_TEST(a.out.substr(0, a.out.rfind("outputs:")) == b.out.substr(0, b.out.rfind("outputs:")));
    BOOST_TEST(Slurp(one / "gains.yaml") == Slurp(three / "gains.yaml"));
    BOOST_TEST(SynthJsonUntimed(one) == SynthJsonUntimed(three));
  }
  const Run bad = Concord("synth_jobs", "synth " + scenario + " --out " + Scratch("synth_jobs", "bad").string() + " --jobs 0");
  BOOST_TEST(bad.code == 2);
}

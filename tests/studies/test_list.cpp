#define BOOST_TEST_MODULE list
#include <boost/test/unit_test.hpp>

#include <map>
#include <sstream>

#include "lib/laws/registry.h"
#include "lib/model/topologies.h"
#include "lib/scenario/scenario.h"
#include "solvers/nlp/solver.h"
#include "solvers/ode/backend.h"
#include "solvers/ode/integrator.h"
#include "studies/commands/commands.h"
#include "studies/verify/checks/check.h"
#include "synthesis/backends/backend.h"
#include "../common/concord_cli.h"

using namespace concord;

namespace {

// Every plug-in of every registry, as (registry, name).
std::vector<std::pair<std::string, std::string>> Registered() {
  std::vector<std::pair<std::string, std::string>> all;
  for (const auto& n : Laws().Names()) all.push_back({"law", n});
  for (const auto& n : ode::Integrators().Names()) all.push_back({"integrator", n});
  for (const auto& n : synthesis::SynthBackends().Names()) all.push_back({"backend", n});
  for (const auto& n : nlp::Solvers().Names()) all.push_back({"nlp", n});
  for (const auto& n : Topologies().Names()) all.push_back({"topology", n});
  for (const auto& n : VerifyChecks().Names()) all.push_back({"check", n});
  return all;
}

}  // namespace

BOOST_AUTO_TEST_CASE(concord_list_prints_every_registered_plugin_once) {
  const concord_test::Run r = concord_test::Concord("list", "--list");
  BOOST_TEST(r.code == 0, r.err);
  const auto all = Registered();
  BOOST_TEST(all.size() >= 4u + 5u + 5u + 5u + 18u);
  // Each kind's section: from its header to the next one.
  const std::map<std::string, std::string> header = {{"law", "laws ("}, {"integrator", "integrators ("},
                                                     {"backend", "synthesis backends ("}, {"nlp", "NLP solvers ("},
                                                     {"topology", "topologies ("}, {"check", "verify checks ("}};
  auto section = [&](const std::string& kind) {
    const auto from = r.out.find(header.at(kind));
    BOOST_TEST_REQUIRE(from != std::string::npos);
    std::size_t end = r.out.size();
    for (const auto& [k, h] : header) {
      const auto at = r.out.find("\n" + h, from);
      if (at != std::string::npos) end = std::min(end, at + 1);
    }
    return r.out.substr(from, end - from);
  };
  for (const auto& [kind, name] : all) {
    const std::string text = section(kind), line = "\n  " + name + " ";
    const auto at = text.find(line);
    BOOST_TEST(at != std::string::npos, kind << " " << name << " is not listed");
    BOOST_TEST(text.find(line, at + 1) == std::string::npos, kind << " " << name << " is listed twice");
  }
  // The library call prints the same text.
  std::ostringstream s;
  RunList(s);
  BOOST_TEST(s.str() == r.out);
}

BOOST_AUTO_TEST_CASE(every_registered_plugin_is_reachable_by_name) {
  const std::string paper = concord_test::kPaper;
  for (const auto& name : Laws().Names()) {
    const Scenario s = LoadScenario(paper, {"law.name=" + name});
    BOOST_TEST(MakeLaw(s.law, 4, 2)->name() == name);
  }
  for (const auto& name : ode::Integrators().Names()) {
    const Scenario s = LoadScenario(paper, {"integrator.name=" + name});
    BOOST_TEST(ode::MakeIntegrator(s.integrator)->Name() == name);
  }
  for (const auto& name : Topologies().Names()) {
    const std::string value = Topologies().Get(name).seeded ? name + ":7" : name;
    const Scenario s = LoadScenario(paper, {"topology=" + value, "faults.noise_sigma=0"});
    BOOST_TEST(s.topology == value);
    BOOST_TEST(s.graph.size() == 5);
  }
  for (const auto& b : synthesis::SynthBackends().Entries()) {
    BOOST_TEST(static_cast<bool>(b.supports), b.name);
    BOOST_TEST(!b.summary.empty(), b.name);
  }
  for (const auto& c : VerifyChecks().Entries()) {
    BOOST_TEST(std::string(ToString(c.id)) == c.name);
    BOOST_TEST(static_cast<bool>(c.run), c.name);
  }
}

BOOST_AUTO_TEST_CASE(an_unknown_name_never_falls_through) {
  const std::string paper = concord_test::kPaper;
  for (const char* key : {"law.name=nonesuch", "integrator.name=nonesuch", "topology=nonesuch"})
    BOOST_CHECK_THROW(LoadScenario(paper, {key}), InputError);
  BOOST_CHECK_THROW(Laws().Get("nonesuch"), InputError);
  BOOST_CHECK_THROW(ode::Integrators().Get("nonesuch"), InputError);
  BOOST_CHECK_THROW(synthesis::SynthBackends().Get("nonesuch"), InputError);
  BOOST_CHECK_THROW(VerifyChecks().Get("nonesuch"), InputError);
}

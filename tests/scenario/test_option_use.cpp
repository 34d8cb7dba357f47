// Every option given is used or refused: a --set of a key the effective scenario does not use is
// an InputError naming it; the file's template keys (integrator, law) run as they did; its other
// keys without effect are warnings.
#define BOOST_TEST_MODULE option_use
#include <boost/test/unit_test.hpp>

#include <functional>
#include <string>
#include <vector>

#include "lib/scenario/option_use.h"
#include "lib/scenario/scenario.h"
#include "solvers/common/errors.h"

using namespace concord;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";

Scenario Load(const std::vector<std::string>& sets) { return LoadScenario(kPaper, sets); }

// The InputError's message, or "" when fn did not throw one.
std::string Refusal(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

BOOST_AUTO_TEST_CASE(an_integrator_option_its_backend_ignores_is_refused_when_set) {
  const std::string rtol = Refusal([] { Load({"integrator.name=euler", "integrator.rtol=1e-6"}); });
  BOOST_TEST(Has(rtol, "--set integrator.rtol=1e-6: integrator.rtol: has no effect: euler takes fixed steps of "
                       "integrator.step"),
             rtol);
  for (const char* key : {"integrator.atol=1e-9", "integrator.max_step=0.5"})
    BOOST_TEST(Has(Refusal([&] { Load({"integrator.name=rk4", key}); }), "has no effect: rk4 takes fixed steps"), key);
  const std::string step = Refusal([] { Load({"integrator.step=0.01"}); });  // dopri5, the file's choice
  BOOST_TEST(Has(step, "--set integrator.step=0.01: integrator.step: has no effect: dopri5 chooses its own steps"), step);
  const std::string quad = Refusal([] { Load({"integrator.quadrature_error_control=false"}); });
  BOOST_TEST(Has(quad, "integrator.quadrature_error_control: has no effect: dopri5 does not take it"), quad);
  const std::string ls = Refusal([] { Load({"integrator.linear_solver=klu"}); });
  BOOST_TEST(Has(ls, "integrator.linear_solver: has no effect: dopri5 solves no linear systems"), ls);
  // A whole section given by one --set counts for its keys.
  BOOST_TEST(Has(Refusal([] { Load({"integrator={name: euler, rtol: 1e-6}"}); }), "integrator.rtol: has no effect"));
}

BOOST_AUTO_TEST_CASE(options_the_backend_uses_are_accepted) {
  BOOST_CHECK_NO_THROW(Load({"integrator.name=euler", "integrator.step=0.01"}));
  BOOST_CHECK_NO_THROW(Load({"integrator.rtol=1e-6", "integrator.max_step=0.5"}));
  BOOST_CHECK_NO_THROW(Load({"integrator.name=cvode-bdf", "integrator.quadrature_error_control=false",
                             "integrator.linear_solver=klu"}));
}

BOOST_AUTO_TEST_CASE(the_files_template_keys_run_under_any_integrator_and_law) {
  // The paper's file sets rtol, atol and step, and the options of the proposed law: switching
  // backend or law by --set leaves them as a template, without a warning.
  const Scenario euler = Load({"integrator.name=euler"});
  const Scenario hu = Load({"law.name=hu"});
  for (const Scenario* s : {&euler, &hu})
    for (const auto& w : s->warnings) BOOST_TEST(!Has(w, "has no effect"), w);
  // ... but the file's keys are found (so a --set of the same key is refused).
  bool rtol = false;
  for (const auto& u : UnusedOptions(euler, YAML::LoadFile(kPaper))) rtol = rtol || u.key == "integrator.rtol";
  BOOST_TEST(rtol);
}

BOOST_AUTO_TEST_CASE(an_option_of_another_law_is_refused_when_set) {
  // law.phi is the proposed law's and Lv's leakage; Hu's law has none (it ran, ignoring it).
  const std::string e = Refusal([] { Load({"law.name=hu", "law.phi=2"}); });
  BOOST_TEST(Has(e, "--set law.phi=2: law.phi: has no effect: an option of another law: law hu takes"), e);
  BOOST_CHECK_NO_THROW(Load({"law.name=lv", "law.phi=2"}));
  BOOST_CHECK_NO_THROW(Load({"law.phi=2"}));
}

BOOST_AUTO_TEST_CASE(isolation_and_noise_options_without_their_feature_are_refused_when_set) {
  const std::string iso = Refusal([] { Load({"isolation.reading=stopped_broadcast"}); });
  BOOST_TEST(Has(iso, "isolation.reading: has no effect: isolation is off"), iso);
  BOOST_TEST(Has(Refusal([] { Load({"isolation.braking=coast"}); }), "isolation.braking: has no effect"));
  BOOST_CHECK_NO_THROW(Load({"isolation.enabled=true", "isolation.reading=stopped_broadcast"}));
  // threshold and dwell define the fault class with isolation off too: used.
  BOOST_CHECK_NO_THROW(Load({"isolation.threshold=2", "isolation.dwell=2"}));

  // Without a noisy signal noise_sigma is unused; the paper's robot 4 has noise.
  BOOST_CHECK_NO_THROW(Load({"faults.noise_sigma=0.2"}));
  const std::vector<std::string> quiet = {"faults.signals=[{robot: 1, component: vx, window: [30, 50], constant: 2}]",
                                          "faults.noise_sigma=0.2"};
  BOOST_TEST(Has(Refusal([&] { Load(quiet); }), "faults.noise_sigma: has no effect: no fault signal uses it"));
}

BOOST_AUTO_TEST_CASE(a_files_key_without_effect_outside_the_templates_is_a_warning) {
  // The same noise_sigma written in the file (not by a --set) runs, with a warning.
  Scenario s = Load({"faults.signals=[{robot: 1, component: vx, window: [30, 50], constant: 2}]"});
  YAML::Node root = YAML::LoadFile(kPaper);
  root["faults"]["signals"] = YAML::Load("[{robot: 1, component: vx, window: [30, 50], constant: 2}]");
  s.warnings.clear();
  CheckOptionUse(s, root, {});
  BOOST_TEST(s.warnings.size() == 1u);
  BOOST_TEST(Has(s.warnings.at(0), "faults.noise_sigma has no effect: no fault signal uses it"), s.warnings.at(0));
}

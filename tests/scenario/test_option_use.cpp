// Every option given is used or refused: a --set of a key the effective scenario does not use is
// an InputError naming it and why; the file's template keys (integrator, law) run as they did; its
// other keys without effect are warnings; a set shared by several runs (reproduce's --set, a
// sweep spec's set and axes) is refused only when no run uses it.
#define BOOST_TEST_MODULE option_use
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>
#include <vector>

#include "../common/expect_input_error.h"
#include "lib/scenario/option_use.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/yaml_reader.h"
#include "studies/paper/study.h"
#include "studies/sweep/spec.h"

using namespace concord;
using concord_test::Has;
using concord_test::Refusal;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
const std::string kQuiet = "faults.signals=[{robot: 1, component: vx, window: [30, 50], constant: 2}]";

Scenario Load(const std::vector<std::string>& sets) { return LoadScenario(kPaper, sets); }

fs::path Dir() {
  const fs::path d = fs::temp_directory_path() / ("concord_option_use_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A sweep spec over the paper scenario; the refusal of RefuseSetsNoPointUses, or "".
std::string SweepRefusal(const std::string& body) {
  const std::string spec = Write("spec.yaml", "base: " + kPaper + "\n" + body);
  return Refusal([&] {
    const SweepSpec s = LoadSweepSpec(spec);
    RefuseSetsNoPointUses(s, ExpandPoints(s), LoadYamlFile(s.base));
  });
}

}  // namespace

BOOST_AUTO_TEST_CASE(an_integrator_option_its_backend_ignores_is_refused_when_set) {
  const std::string rtol = Refusal([] { Load({"integrator.name=euler", "integrator.rtol=1e-6"}); });
  BOOST_TEST(Has(rtol, "--set integrator.rtol=1e-6: integrator.rtol: has no effect: euler takes fixed steps of "
                       "integrator.step: tolerances and a step bound do not apply; remove it, or choose what uses it"),
             rtol);
  for (const char* key : {"integrator.atol=1e-9", "integrator.max_step=0.5"})
    BOOST_TEST(Has(Refusal([&] { Load({"integrator.name=rk4", key}); }), "has no effect: rk4 takes fixed steps"), key);
  const std::string step = Refusal([] { Load({"integrator.step=0.01"}); });  // dopri5, the file's choice
  BOOST_TEST(Has(step, "--set integrator.step=0.01: integrator.step: has no effect: dopri5 chooses its own steps: "
                       "integrator.step is the step of the fixed-step methods (euler, rk4)"),
             step);
  const std::string quad = Refusal([] { Load({"integrator.quadrature_error_control=false"}); });
  BOOST_TEST(Has(quad, "integrator.quadrature_error_control: has no effect: dopri5 does not take it"), quad);
  const std::string ls = Refusal([] { Load({"integrator.linear_solver=klu"}); });
  BOOST_TEST(Has(ls, "integrator.linear_solver: has no effect: dopri5 solves no linear systems"), ls);
  BOOST_TEST(Has(Refusal([] { Load({"integrator.name=rk4", "integrator.linear_solver=dense"}); }),
                 "rk4 solves no linear systems"));
  // A whole section given by one --set counts for its keys.
  BOOST_TEST(Has(Refusal([] { Load({"integrator={name: euler, rtol: 1e-6}"}); }), "integrator.rtol: has no effect"));
}

BOOST_AUTO_TEST_CASE(options_the_backend_uses_are_accepted) {
  BOOST_CHECK_NO_THROW(Load({"integrator.name=euler", "integrator.step=0.01"}));
  BOOST_CHECK_NO_THROW(Load({"integrator.rtol=1e-6", "integrator.max_step=0.5"}));
  BOOST_CHECK_NO_THROW(Load({"integrator.name=cvode-bdf", "integrator.quadrature_error_control=false",
                             "integrator.linear_solver=klu"}));
  // The name set after the option counts as well as before it: the effective scenario decides.
  BOOST_CHECK_NO_THROW(Load({"integrator.step=0.01", "integrator.name=rk4"}));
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
  for (const auto& u : UnusedOptions(euler, YAML::LoadFile(kPaper))) rtol = rtol || (u.key == "integrator.rtol" && u.template_key);
  BOOST_TEST(rtol);
}

BOOST_AUTO_TEST_CASE(an_option_of_another_law_is_refused_when_set) {
  // law.phi is the proposed law's and Lv's leakage; Hu's law has none (it ran, ignoring it).
  const std::string e = Refusal([] { Load({"law.name=hu", "law.phi=2"}); });
  BOOST_TEST(Has(e, "--set law.phi=2: law.phi: has no effect: an option of another law: law hu takes c0, "
                    "hu_feedforward"),
             e);
  BOOST_TEST(Has(Refusal([] { Load({"law.name=lv", "law.sum_form=printed"}); }), "law.sum_form: has no effect"));
  BOOST_TEST(Has(Refusal([] { Load({"law.name=none", "law.r=2"}); }), "law none takes none of its own"));
  BOOST_CHECK_NO_THROW(Load({"law.name=lv", "law.phi=2"}));
  BOOST_CHECK_NO_THROW(Load({"law.phi=2"}));
  BOOST_CHECK_NO_THROW(Load({"law.name=hu", "law.gains_from=P"}));  // every law's key
}

BOOST_AUTO_TEST_CASE(isolation_and_noise_options_without_their_feature_are_refused_when_set) {
  const std::string iso = Refusal([] { Load({"isolation.reading=stopped_broadcast"}); });
  BOOST_TEST(Has(iso, "isolation.reading: has no effect: isolation is off (isolation.enabled: false)"), iso);
  BOOST_TEST(Has(Refusal([] { Load({"isolation.braking=coast"}); }), "isolation.braking: has no effect"));
  BOOST_CHECK_NO_THROW(Load({"isolation.enabled=true", "isolation.reading=stopped_broadcast"}));
  // threshold and dwell define the fault class with isolation off too: used.
  BOOST_CHECK_NO_THROW(Load({"isolation.threshold=2", "isolation.dwell=2"}));

  // Without a noisy signal noise_sigma is unused; the paper's robot 4 has noise; 0 says "none".
  BOOST_CHECK_NO_THROW(Load({"faults.noise_sigma=0.2"}));
  BOOST_CHECK_NO_THROW(Load({kQuiet, "faults.noise_sigma=0"}));
  const std::string noise = Refusal([] { Load({kQuiet, "faults.noise_sigma=0.2"}); });
  BOOST_TEST(Has(noise, "--set faults.noise_sigma=0.2: faults.noise_sigma: has no effect: no fault signal uses it"),
             noise);
}

BOOST_AUTO_TEST_CASE(a_files_key_without_effect_outside_the_templates_is_a_warning) {
  // The paper's noise_sigma written in a file whose signals have no noise: it runs, with a warning.
  YAML::Node root = YAML::LoadFile(kPaper);
  root["faults"]["signals"] = YAML::Load("[{robot: 1, component: vx, window: [30, 50], constant: 2}]");
  root["isolation"]["reading"] = "stopped_broadcast";
  root["gains"] = std::string(CONCORD_SOURCE_DIR) + "/data/paper/" + root["gains"].as<std::string>();
  YAML::Emitter out;
  out << root;
  const std::string file = Write("quiet.yaml", out.c_str());
  const Scenario s = LoadScenario(file);
  std::vector<std::string> unused;
  for (const auto& w : s.warnings)
    if (Has(w, "has no effect")) unused.push_back(w);
  BOOST_TEST_REQUIRE(unused.size() == 2u);
  BOOST_TEST(Has(unused[0], "isolation.reading has no effect: isolation is off"), unused[0]);
  BOOST_TEST(Has(unused[1], "faults.noise_sigma has no effect: no fault signal uses it"), unused[1]);
  // The same key given by a --set is refused.
  BOOST_TEST(Has(Refusal([&] { LoadScenario(file, {"faults.noise_sigma=0.3"}); }), "faults.noise_sigma: has no effect"));
}

BOOST_AUTO_TEST_CASE(a_shared_set_is_listed_not_refused_and_only_the_shared_ones) {
  LoadOptions o;
  o.shared_sets = 1;  // law.phi=2 is given for several runs, law.name=hu is this run's own
  const Scenario hu = LoadScenario(kPaper, {"law.phi=2", "law.name=hu"}, o);
  BOOST_TEST_REQUIRE(hu.unused_shared_sets.size() == 1u);
  BOOST_TEST(hu.unused_shared_sets[0].set == "law.phi=2");
  BOOST_TEST(hu.unused_shared_sets[0].key == "law.phi");
  BOOST_TEST(Has(hu.unused_shared_sets[0].why, "an option of another law: law hu takes"));
  // A run's own set (after the shared ones) is still refused.
  BOOST_TEST(Has(Refusal([&] { LoadScenario(kPaper, {"law.name=hu", "law.phi=2"}, o); }), "--set law.phi=2: law.phi"));
  const Scenario proposed = LoadScenario(kPaper, {"law.phi=2"}, o);
  BOOST_TEST(proposed.unused_shared_sets.empty());
  BOOST_TEST(!SetUnusedByEveryRun({"law.phi=2"}, {&hu, &proposed}).has_value());
  BOOST_TEST(SetUnusedByEveryRun({"law.phi=2"}, {&hu, &hu}).value().key == "law.phi");
}

BOOST_AUTO_TEST_CASE(reproduce_refuses_a_set_only_when_no_run_uses_it) {
  // docs/errors.md: reproduce-set-used-by-some-run
  // Used by some runs: Hu's option (table2's hu runs), the proposed law's r (not by hu, lv, none),
  // the reading (table3's isolation runs, not its run before isolation).
  BOOST_CHECK_NO_THROW(PlanStudy(StudyScope::kTable2, kPaper, {"law.hu_feedforward=0.5"}));
  BOOST_CHECK_NO_THROW(PlanStudy(StudyScope::kTable2, kPaper, {"law.r=2"}));
  BOOST_CHECK_NO_THROW(PlanStudy(StudyScope::kTable3, kPaper, {"isolation.braking=coast"}));
  // Used by none: table2's runs have isolation off; every run integrates with dopri5.
  const std::string iso = Refusal([] { PlanStudy(StudyScope::kTable2, kPaper, {"isolation.braking=coast"}); });
  BOOST_TEST(Has(iso, "--set isolation.braking=coast: isolation.braking: has no effect in any of the study's 8 runs "
                      "(run proposed-low: isolation is off"),
             iso);
  const std::string step = Refusal([] { PlanStudy(StudyScope::kTable3, kPaper, {"integrator.step=0.01"}); });
  BOOST_TEST(Has(step, "integrator.step: has no effect in any of the study's"), step);
  // table3 alone runs only the proposed law: Hu's option is used by none of its runs.
  BOOST_TEST(Has(Refusal([] { PlanStudy(StudyScope::kTable3, kPaper, {"law.hu_feedforward=0.5"}); }),
                 "law.hu_feedforward: has no effect in any of the study's"));
}

BOOST_AUTO_TEST_CASE(sweep_refuses_a_set_only_when_no_point_uses_it) {
  // set: law.phi reaches the proposed points (not Hu's): used.
  BOOST_TEST(SweepRefusal("laws: [proposed, hu]\nset: {law.phi: 2}\naxes:\n  - {key: law.c0, values: [1, 2]}\n") == "");
  const std::string set = SweepRefusal("laws: [hu, none]\nset: {law.phi: 2}\naxes:\n  - {key: law.c0, values: [1, 2]}\n");
  BOOST_TEST(Has(set, "spec.yaml:3:6: set.law.phi: 'law.phi' has no effect at any point of the sweep (point 0, law hu: "
                      "an option of another law"),
             set);
  const std::string axis = SweepRefusal("laws: [hu]\naxes:\n  - {key: law.phi, values: [1, 2]}\n");
  BOOST_TEST(Has(axis, "axes[1].key: 'law.phi' has no effect at any point of the sweep"), axis);
  // An axis that decides use (integrator.name) is expanded: the step is used by the rk4 points.
  BOOST_TEST(SweepRefusal("laws: [proposed]\nset: {integrator.step: 0.01}\naxes:\n"
                          "  - {key: integrator.name, values: [dopri5, rk4]}\n") == "");
  BOOST_TEST(Has(SweepRefusal("laws: [proposed]\nset: {integrator.step: 0.01}\naxes:\n"
                              "  - {key: integrator.name, values: [dopri5, cvode-bdf]}\n"),
                 "'integrator.step' has no effect at any point"));
}

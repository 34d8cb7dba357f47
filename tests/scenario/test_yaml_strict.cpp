// YAML read strictly in every file kind (issue 11): duplicate keys, empty values, alias
// expansion, cycles, second documents, schema versions. Each case names the file:line:column,
// the field and what was expected, with exit 2 and nothing written.
#define BOOST_TEST_MODULE yaml_strict
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "../common/concord_cli.h"
#include "../common/expect_input_error.h"
#include "lib/laws/options.h"
#include "lib/model/gains.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/yaml_reader.h"
#include "lib/scenario/yaml_strict.h"
#include "solvers/common/errors.h"
#include "studies/sweep/spec.h"

using namespace concord;
namespace fs = std::filesystem;

namespace {

const std::string kSource = CONCORD_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper/scenario.yaml";
const std::string kGains = kSource + "/data/paper/published_gains.yaml";

fs::path Dir() {
  static const fs::path d = [] {
    const fs::path p = concord_test::SuiteDir("yaml_strict");
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// The paper's scenario, its gains file named by absolute path.
std::string PaperText() {
  std::string t = concord_test::Slurp(kPaper);
  const std::string from = "gains: published_gains.yaml";
  t.replace(t.find(from), from.size(), "gains: " + kGains);
  return t;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  BOOST_REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string SpecText(const std::string& extra = "") {
  return "name: s\nbase: " + kPaper + "\nlaws: [proposed]\n" + extra +
         "axes:\n  - key: law.phi\n    values: [1, 2]\n";
}

using concord_test::Has;
using concord_test::Refusal;

// A billion laughs: nine levels of ten aliases each stand for 10^9 nodes in ten lines.
std::string Laughs(const std::string& indent = "") {
  std::string t = indent + "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 9; ++k) {
    const std::string a = "*l" + std::to_string(k - 1);
    t += fmt::format("{}l{}: &l{} [{}, {}, {}, {}, {}, {}, {}, {}, {}, {}]\n", indent, k, k, a, a, a, a, a, a, a,
                     a, a, a);
  }
  return t;
}

}  // namespace

BOOST_AUTO_TEST_CASE(duplicate_keys_are_refused_with_both_places) {
  const std::string f = Write("dup_top.yaml", PaperText() + "horizon: 3\n");
  const std::string e = Refusal([&] { LoadScenario(f); });
  BOOST_TEST(Has(e, f + ":54:1: horizon: the key 'horizon' is given twice"), e);
  BOOST_TEST(Has(e, "at line 5 column 1 and at line 54 column 1"), e);
  // nested, in a flow map
  const std::string g = Write("dup_nested.yaml", Replace(PaperText(), "  1: {mass: 0.2}", "  1: {mass: 0.2, mass: 3}"));
  const std::string e2 = Refusal([&] { LoadScenario(g); });
  BOOST_TEST(Has(e2, g + ":11:18: robots.1.mass: the key 'mass' is given twice"), e2);
}

BOOST_AUTO_TEST_CASE(duplicate_keys_are_refused_in_every_file_kind) {
  // gains
  std::string gains = concord_test::Slurp(kGains);
  gains = Replace(gains, "convention: paper\n", "convention: paper\nconvention: inverse\n");
  const std::string gf = Write("dup_gains.yaml", gains);
  BOOST_TEST(Has(Refusal([&] { LoadGains(gf); }), "convention: the key 'convention' is given twice"));
  // sweep spec
  const std::string sf = Write("dup_spec.yaml", SpecText("laws: [hu]\n"));
  BOOST_TEST(Has(Refusal([&] { LoadSweepSpec(sf); }), sf + ":4:1: laws: the key 'laws' is given twice"));
  // --set value
  YAML::Node root = YAML::Load("{}");
  YamlSource src;
  BOOST_TEST(Has(Refusal([&] { ApplyOverride(root, "law={r: 1, r: 2}", src); }), "law.r: the key 'r' is given twice"));
  // law options (the API's string)
  BOOST_TEST(Has(Refusal([] { LawOptions::Parse("name: proposed\nr: 1\nr: 2\n"); }), "law.r: the key 'r' is given twice"));
}

BOOST_AUTO_TEST_CASE(a_robot_id_has_one_spelling) {
  // "01" next to "1" would be the same robot; it is refused rather than merged.
  const std::string f = Write("id01.yaml", Replace(PaperText(), "  1: {mass: 0.2}", "  01: {mass: 0.2}"));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(f); }), "robots.01: expected a robot id 1..5 written without sign or leading zero"));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(kPaper, {"faults.robot_scale={2: 10, 02: 1}"}); }),
                 "faults.robot_scale.02: expected a robot id 1..5 written without sign or leading zero, found '02'"));
  const std::string g = Write("id01_gains.yaml", Replace(concord_test::Slurp(kGains), "  2:\n", "  +2:\n"));
  BOOST_TEST(Has(Refusal([&] { LoadGains(g); }), "robots.+2: robot ids are integers 1..N"));
}

BOOST_AUTO_TEST_CASE(an_empty_value_is_an_error_not_a_default) {
  const std::string f = Write("empty.yaml", Replace(PaperText(), "horizon: 100 ", "horizon:     "));
  const std::string e = Refusal([&] { LoadScenario(f); });
  BOOST_TEST(Has(e, f + ":5:1: horizon: empty value"), e);
  // nested, with a comment after the colon
  const std::string g = Write("empty_nested.yaml", Replace(PaperText(), "  r: 5 ", "  r:   "));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(g); }), g + ":20:3: law.r: empty value"));
  // a list item, a flow map value
  const std::string h = Write("empty_item.yaml", Replace(PaperText(), "  u: [1, 0]", "  u: [1, , 0]"));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(h); }), "leader.u[2]: empty list item"));
  const std::string k = Write("empty_flow.yaml", Replace(PaperText(), "  1: {mass: 0.2}", "  1: {mass: }"));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(k); }), k + ":11:7: robots.1.mass: empty value"));
  // --set KEY= with nothing
  BOOST_TEST(Has(Refusal([] { LoadScenario(kPaper, {"output.dt="}); }), "--set output.dt=: output.dt: empty value"));
  // every other kind
  const std::string gf = Write("empty_gains.yaml", Replace(concord_test::Slurp(kGains), "convention: paper", "convention:"));
  BOOST_TEST(Has(Refusal([&] { LoadGains(gf); }), gf + ":9:1: convention: empty value"));
  const std::string sf = Write("empty_spec.yaml", SpecText("seed:\n"));
  BOOST_TEST(Has(Refusal([&] { LoadSweepSpec(sf); }), sf + ":4:1: seed: empty value"));
  BOOST_TEST(Has(Refusal([] { LawOptions::Parse("name: proposed\nr:\n"); }), "law options:2:1: law.r: empty value"));
}

BOOST_AUTO_TEST_CASE(an_explicit_null_stays_allowed) {
  // --set KEY=null removes a key (README); `~` is the same null.
  BOOST_CHECK_NO_THROW(LoadScenario(kPaper, {"faults.robot_scale=null"}));
  BOOST_CHECK_NO_THROW(LoadScenario(kPaper, {"faults.robot_scale=~"}));
  BOOST_CHECK_NO_THROW(CheckYamlText("a: ~\nb: null\nc: [Null, NULL]\nd: {e: ~}\n", {"t", "", true}));
  // an anchored or tagged null: the mark is the anchor's
  BOOST_CHECK_NO_THROW(CheckYamlText("a: &q ~\nb: *q\nc: &r null\n", {"t", "", true}));
  BOOST_TEST(Has(Refusal([] { CheckYamlText("a: &q\nb: 1\n", {"t", "", true}); }), "t:1:1: a: empty value"));
}

BOOST_AUTO_TEST_CASE(alias_expansion_is_bounded_in_every_file_kind) {
  const std::string bound = "more than 8388608 nodes once its aliases are expanded";
  const std::string f = Write("laughs.yaml", PaperText() + Laughs());
  BOOST_TEST(Has(Refusal([&] { LoadScenario(f); }), bound));
  const std::string gf = Write("laughs_gains.yaml", concord_test::Slurp(kGains) + Laughs());
  BOOST_TEST(Has(Refusal([&] { LoadGains(gf); }), bound));
  const std::string sf = Write("laughs_spec.yaml", SpecText(Laughs()));
  BOOST_TEST(Has(Refusal([&] { LoadSweepSpec(sf); }), bound));
  YAML::Node root = YAML::Load("{}");
  YamlSource src;
  std::string flow = "{" + Laughs() + "}";
  for (auto& c : flow)
    if (c == '\n') c = ',';
  BOOST_TEST(Has(Refusal([&] { ApplyOverride(root, "law=" + flow, src); }), bound));
  BOOST_TEST(Has(Refusal([] { LawOptions::Parse("name: proposed\n" + Laughs()); }), bound));
}

BOOST_AUTO_TEST_CASE(the_bound_counts_every_expanded_node_exactly) {
  // [x, x] is 3 nodes; ten aliases of it in a list are 1 + 30; the map, its keys and values 1 + 2 + 3 + 31.
  const std::string text = "a: &a [x, x]\nb: [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n";
  BOOST_CHECK_NO_THROW(CheckYamlText(text, {"t", "", true, 37}));
  const std::string e = Refusal([&] { CheckYamlText(text, {"t", "", true, 36}); });
  BOOST_TEST(Has(e, "t:2:41: b[10]: the document stands for more than 36 nodes"), e);
  // the paper's gains file uses an alias (P_5 = P_4) and stays accepted
  BOOST_CHECK_NO_THROW(LoadGains(kGains));
}

BOOST_AUTO_TEST_CASE(cycles_second_documents_and_keys_that_are_not_text) {
  BOOST_TEST(Has(Refusal([] { CheckYamlText("a: &x [1, *x]\n", {"t", "", true}); }),
                 "t:1:11: a[2]: an alias inside its own anchor (a cycle)"));
  BOOST_TEST(Has(Refusal([] { CheckYamlText("a: &x {b: *x}\n", {"t", "", true}); }), "a.b: an alias inside its own anchor"));
  const std::string f = Write("two_docs.yaml", PaperText() + "---\nhorizon: 3\n");
  BOOST_TEST(Has(Refusal([&] { LoadScenario(f); }), f + ":54:1: a second YAML document"));
  BOOST_TEST(Has(Refusal([] { CheckYamlText("? [1, 2]\n: 3\n", {"t", "", true}); }), "a key must be text, found a list"));
  BOOST_TEST(Has(Refusal([] { CheckYamlText("a: &k [1]\n*k : 2\n", {"t", "", true}); }), "a key must be text"));
  BOOST_CHECK_NO_THROW(CheckYamlText("a: &k b\n*k : 2\n", {"t", "", true}));  // an alias of text is a key
  BOOST_TEST(Has(Refusal([] { CheckYamlText("a: &k b\n*k : 2\nb: 3\n", {"t", "", true}); }), "the key 'b' is given twice"));
}

BOOST_AUTO_TEST_CASE(unknown_schema_versions_are_refused_and_files_without_one_still_load) {
  // gains: the key existed but was never checked
  const std::string g2 = Write("gains_v2.yaml", Replace(concord_test::Slurp(kGains), "concord.gains/1", "concord.gains/2"));
  const std::string e = Refusal([&] { LoadGains(g2); });
  BOOST_TEST(Has(e, g2 + ":7:9: schema: unknown version '2' of concord.gains: this concord reads concord.gains/1"), e);
  const std::string gk = Write("gains_kind.yaml", Replace(concord_test::Slurp(kGains), "concord.gains/1", "concord.scenario/1"));
  BOOST_TEST(Has(Refusal([&] { LoadGains(gk); }), "schema: 'concord.scenario/1' is not a schema of this kind of file"));
  const std::string gn = Write("gains_none.yaml", Replace(concord_test::Slurp(kGains), "schema: concord.gains/1\n", ""));
  BOOST_CHECK_NO_THROW(LoadGains(gn));
  // scenario: optional, concord.scenario/1
  BOOST_CHECK_NO_THROW(LoadScenario(Write("scn_v1.yaml", "schema: concord.scenario/1\n" + PaperText())));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(Write("scn_v2.yaml", "schema: concord.scenario/2\n" + PaperText())); }),
                 "scn_v2.yaml:1:9: schema: unknown version '2' of concord.scenario"));
  BOOST_TEST(Has(Refusal([&] { LoadScenario(kPaper, {"schema=concord.scenario/01x"}); }), "unknown version '01x'"));
  // sweep spec: optional, concord.sweep_spec/1
  BOOST_CHECK_NO_THROW(LoadSweepSpec(Write("spec_v1.yaml", "schema: concord.sweep_spec/1\n" + SpecText())));
  BOOST_TEST(Has(Refusal([&] { LoadSweepSpec(Write("spec_v0.yaml", "schema: concord.sweep_spec/0\n" + SpecText())); }),
                 "schema: unknown version '0' of concord.sweep_spec"));
}

BOOST_AUTO_TEST_CASE(the_cli_exits_2_and_writes_nothing) {
  const std::string f = Write("cli_dup.yaml", PaperText() + "horizon: 3\n");
  const fs::path out = Dir() / "cli_out";
  fs::remove_all(out);
  concord_test::Run r = concord_test::Concord("yaml_strict", "simulate " + f + " --no-plots --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(Has(r.err, "the key 'horizon' is given twice"), r.err);
  BOOST_TEST(!fs::exists(out));
  const std::string s = Write("cli_laughs_spec.yaml", SpecText(Laughs()));
  r = concord_test::Concord("yaml_strict", "sweep " + s + " --no-plots --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(Has(r.err, "nodes once its aliases are expanded"), r.err);
  BOOST_TEST(!fs::exists(out));
  r = concord_test::Concord("yaml_strict", "simulate " + kPaper + " --no-plots --set horizon= --out " + out.string());
  BOOST_TEST(r.code == 2);
  BOOST_TEST(!fs::exists(out));
}

BOOST_AUTO_TEST_CASE(the_tree_walk_and_the_events_agree) {
  // A text without '&', '*' or '---' is checked on its loaded tree (faster); one with them on the
  // parser's events. The same texts through both give the same message.
  const std::vector<std::string> bad = {
      "a: 1\nb: 2\na: 3\n",          "a:\nb: 2\n",         "a: {b: 1, b: 2}\n",    "a: [1, , 2]\n",
      "a:\n  - 1\n  -\n  - 3\n",      "? [1]\n: 2\n",        "a: {b: {c: }}\n",      "{a}\n",
      "a: [{b: 1}, {b: 2, b: 3}]\n", "a:\n  # comment\nb: 1\n"};
  for (const auto& text : bad) {
    const std::string tree = Refusal([&] { LoadYamlText(text, {"t", "", true}); });
    const std::string events = Refusal([&] { CheckYamlText(text, {"t", "", true}); });
    BOOST_TEST(!tree.empty(), text);
    BOOST_TEST(tree == events, text);
    // the same text after an anchor takes the event path and is refused there too
    if (text[0] != '{' && text[0] != '?')
      BOOST_TEST(!Refusal([&] { LoadYamlText("z: &z 1\n" + text, {"t", "", true}); }).empty(), text);
  }
  const std::vector<std::string> good = {"a: ~\nb: [null, 1]\n", "a: {b: Null}\n", "", "# only a comment\n"};
  for (const auto& text : good) {
    BOOST_CHECK_NO_THROW(LoadYamlText(text, {"t", "", true}));
    BOOST_CHECK_NO_THROW(CheckYamlText(text, {"t", "", true}));
  }
  // the node count is the same on both paths
  const std::string text = "a: [x, x]\nb: [x, x, x]\n";  // 1 + 2 + 3 + 4: 10 nodes
  BOOST_CHECK_NO_THROW(LoadYamlText(text, {"t", "", true, 10}));
  BOOST_CHECK_NO_THROW(CheckYamlText(text, {"t", "", true, 10}));
  BOOST_TEST(!Refusal([&] { LoadYamlText(text, {"t", "", true, 9}); }).empty());
  BOOST_TEST(!Refusal([&] { CheckYamlText(text, {"t", "", true, 9}); }).empty());
}

// Found by the scenario harness' smoke: a byte that is not UTF-8 in a string reached the JSON
// writer (nlohmann throws type_error 316: exit 3). Every YAML text is now checked first.
BOOST_AUTO_TEST_CASE(a_text_that_is_not_utf8_is_refused_where_the_byte_is) {
  const std::string f =
      Write("latin1.yaml", Replace(PaperText(), "description: \"Heterogeneous", "description: \"H\xE9terogeneous"));
  const std::string e = Refusal([&] { LoadScenario(f); });
  BOOST_TEST(Has(e, f + ":4:16: byte 0xE9 is not UTF-8: expected a UTF-8 text"), e);
  // overlong forms, surrogates, code points beyond U+10FFFF and cut sequences are refused
  for (const std::string bad : {"\xC0\xAF", "\xED\xA0\x80", "\xF4\x90\x80\x80", "\xE2\x82", "\x82"}) {
    const std::string g = Write("bad_utf8.yaml", Replace(PaperText(), "name: paper", "name: p" + bad));
    BOOST_TEST(Has(Refusal([&] { LoadScenario(g); }), "is not UTF-8"), bad.size());
  }
  // what UTF-8 allows (two-, three- and four-byte forms) loads, in every file kind's reader
  const std::string ok = Write("utf8.yaml", Replace(PaperText(), "name: paper", "name: \"p \xCE\x93 \xE2\x82\xAC \xF0\x9F\x9A\x97\""));
  BOOST_TEST(LoadScenario(ok).name == "p \xCE\x93 \xE2\x82\xAC \xF0\x9F\x9A\x97");
  BOOST_TEST(Has(Refusal([&] { LoadScenario(kPaper, {"description=d\xFF"}); }), "description: byte 0xFF is not UTF-8"));
}

// docs/errors.md's error tables, row by row: every table headed
//   | id | command | cause | message | exit | test |
// is read here; a row whose test is `table` has a case in kCases below (a command line), which is
// run, and its exit code and message fragments are the table's own (so the table cannot drift
// from what concord prints); a row naming FILE::CASE must name a test that exists. A row without a
// case, a case without a row, or an id given twice fails the check.
#define BOOST_TEST_MODULE error_table
#include <boost/test/unit_test.hpp>

#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "../common/concord_cli.h"

namespace fs = std::filesystem;
using concord_test::kConcord;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::Slurp;

namespace {

const fs::path kErrors = fs::path(CONCORD_SOURCE_DIR) / "docs/errors.md";
const std::string kHeader = "| id | command | cause | message | exit | test |";

struct Row {
  std::string id, command, cause, message, test;
  int exit = -1;
  int line = 0;
};

// The cells of a markdown table row, `\|` kept as `|` inside a cell.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '\\' && k + 1 < line.size() && line[k + 1] == '|') {
      cell += '|';
      ++k;
    } else if (line[k] == '|') {
      const auto a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
      cell.clear();
    } else {
      cell += line[k];
    }
  }
  return cells;
}

std::string Unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '`' && s.back() == '`' ? s.substr(1, s.size() - 2) : s;
}

// Every row of every error table in docs/errors.md.
std::vector<Row> TableRows() {
  std::vector<Row> rows;
  std::stringstream in(Slurp(kErrors));
  bool inside = false;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line == kHeader) {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("|", 0) != 0) {
      inside = false;
      continue;
    }
    if (line.rfind("| ---", 0) == 0) continue;
    const auto c = Cells(line);
    BOOST_TEST_REQUIRE(c.size() == 6u, "docs/errors.md:" << number << ": a row of 6 cells: " << line);
    Row r{Unquote(c[0]), c[1], c[2], Unquote(c[3]), c[5], -1, number};
    r.exit = std::stoi(c[4]);
    rows.push_back(r);
  }
  return rows;
}

// A case: what to prepare in the case's folder ({dir}), then the arguments of concord. {paper} is
// the paper scenario, {out} the case's --out (must not be written when the row's exit is 2).
struct Case {
  std::string setup, args;
};

const std::map<std::string, Case> kCases = {
    {"cli-no-command", {"", ""}},
    {"cli-unknown-command", {"", "frobnicate"}},
    {"cli-unknown-option", {"", "simulate {paper} --out {out} --bogus"}},
    {"cli-missing-positional", {"", "simulate"}},
    {"cli-missing-out", {"", "simulate {paper}"}},
    {"scenario-not-found", {"", "simulate {dir}/nonexistent.yaml --out {out}"}},
    {"scenario-invalid-yaml", {"printf 'x: [1\\n' > {dir}/bad.yaml", "simulate {dir}/bad.yaml --out {out}"}},
    {"scenario-duplicate-key",
     {"printf 'horizon: 1\\nhorizon: 2\\n' > {dir}/dup.yaml", "simulate {dir}/dup.yaml --out {out}"}},
    {"set-unknown-key", {"", "simulate {paper} --out {out} --set nokey=1"}},
    {"set-near-key", {"", "simulate {paper} --out {out} --set law.q=1"}},
    {"set-no-value", {"", "simulate {paper} --out {out} --set horizon"}},
    {"set-out-of-range", {"", "simulate {paper} --out {out} --set law.r=-1"}},
    {"set-not-a-number", {"", "simulate {paper} --out {out} --set law.r=abc"}},
    {"mass-nonpositive", {"", "simulate {paper} --out {out} --set robots.2.mass=0"}},
    {"horizon-nonpositive", {"", "simulate {paper} --out {out} --set horizon=0"}},
    {"tolerance-nonpositive", {"", "simulate {paper} --out {out} --set integrator.rtol=0"}},
    {"step-nonpositive", {"", "simulate {paper} --out {out} --integrator euler --set integrator.step=-1"}},
    {"value-nan", {"", "simulate {paper} --out {out} --set law.r=.nan"}},
    {"topology-no-spanning-tree", {"", "simulate {paper} --out {out} --set 'topology={pinning: {1: 1}, edges: []}'"}},
    {"law-unknown", {"", "simulate {paper} --out {out} --law nolaw"}},
    {"integrator-unknown", {"", "simulate {paper} --out {out} --integrator rk5"}},
    {"isolation-signal-unknown", {"", "simulate {paper} --out {out} --set isolation.signal=x"}},
    {"gains-not-found", {"", "simulate {paper} --out {out} --gains {dir}/nonexistent_gains.yaml"}},
    {"verify-gains-not-found", {"", "verify {paper} --out {out} --gains {dir}/nonexistent_gains.yaml"}},
    {"gains-file-relative-missing", {"", "simulate {paper} --out {out} --set gains=resynthesise"}},
    {"verify-law-unknown", {"", "verify {paper} --out {out} --law nolaw"}},
    {"out-exists", {"mkdir {out}", "simulate {paper} --out {out} --set horizon=1 --no-plots"}},
    {"out-not-concord",
     {"mkdir {out} && echo x > {out}/file", "simulate {paper} --out {out} --force --set horizon=1 --no-plots"}},
    {"out-parent-is-a-file", {"echo x > {dir}/afile", "simulate {paper} --out {dir}/afile/sub --no-plots"}},
    {"sim-stopped-early", {"", "simulate {paper} --out {out} --set integrator.max_steps=50 --no-plots"}},
    {"synth-qmin-nonpositive", {"", "synth {paper} --out {out} --qmin 0"}},
    {"synth-form-unknown", {"", "synth {paper} --out {out} --form form9"}},
    {"synth-objective-unknown", {"", "synth {paper} --out {out} --objective best"}},
    {"synth-backend-unknown", {"", "synth {paper} --out {out} --backend gurobi"}},
    {"synth-robot-unknown", {"", "synth {paper} --out {out} --robots 9"}},
    {"synth-jobs-range", {"", "synth {paper} --out {out} --jobs 0"}},
    {"synth-algorithm-mma", {"", "synth {paper} --out {out} --backend nlopt --algorithm mma"}},
    {"synth-care-form8", {"", "synth {paper} --out {out} --backend care --form form8"}},
    {"synth-slsqp-min-cond", {"", "synth {paper} --out {out} --backend nlopt --algorithm slsqp --objective min-cond"}},
    {"synth-convention-unknown", {"", "synth {paper} --out {out} --gain-convention weird"}},
    {"verify-strict-fails", {"", "verify {paper} --out {out} --strict --set horizon=5"}},
    {"reproduce-what-unknown", {"", "reproduce table9 --out {out}"}},
    {"reproduce-scenario-not-found", {"", "reproduce table2 --no-plots --scenario {dir}/nonexistent.yaml --out {out}"}},
    {"reproduce-set-out-of-range", {"", "reproduce table2 --no-plots --set law.r=-1 --out {out}"}},
    {"sweep-spec-not-found", {"", "sweep {dir}/nonexistent.yaml --out {out}"}},
    {"sweep-spec-no-base", {"", "sweep {paper} --out {out}"}},
    {"sweep-axis-unknown-key",
     {"printf 'base: {paper}\\nlaws: [proposed]\\naxes:\\n  - {key: law.q, values: [1]}\\n' > {dir}/spec.yaml",
      "sweep {dir}/spec.yaml --out {out}"}},
    {"sweep-law-unknown",
     {"printf 'base: {paper}\\nlaws: [bogus]\\naxes:\\n  - {key: law.r, values: [1]}\\n' > {dir}/spec.yaml",
      "sweep {dir}/spec.yaml --out {out}"}},
    {"sweep-jobs-range",
     {"printf 'base: {paper}\\nlaws: [proposed]\\naxes:\\n  - {key: law.r, values: [1]}\\n' > {dir}/spec.yaml",
      "sweep {dir}/spec.yaml --out {out} --jobs 0"}},
    {"sweep-journal-without-resume",
     {"printf 'base: {paper}\\nlaws: [proposed]\\naxes:\\n  - {key: law.r, values: [1]}\\n' > {dir}/spec.yaml && "
      "mkdir {dir}/.out.sweep-partial && echo '{}' > {dir}/.out.sweep-partial/journal.jsonl",
      "sweep {dir}/spec.yaml --out {out}"}},
    {"sweep-journal-of-another-sweep",
     {"printf 'base: {paper}\\nlaws: [proposed]\\naxes:\\n  - {key: law.r, values: [1]}\\n' > {dir}/spec.yaml && "
      "mkdir {dir}/.out.sweep-partial && echo '{\"sweep\": \"another\"}' > {dir}/.out.sweep-partial/journal.jsonl",
      "sweep {dir}/spec.yaml --out {out} --resume"}},
    {"set-unused-tolerance", {"", "simulate {paper} --out {out} --integrator euler --rtol 1e-6"}},
    {"set-unused-step", {"", "simulate {paper} --out {out} --step 0.01"}},
    {"set-unused-quadrature", {"", "simulate {paper} --out {out} --set integrator.quadrature_error_control=false"}},
    {"set-unused-linear-solver", {"", "simulate {paper} --out {out} --set integrator.linear_solver=klu"}},
    {"set-unused-law-option", {"", "simulate {paper} --out {out} --law hu --set law.phi=2"}},
    {"set-unused-isolation", {"", "simulate {paper} --out {out} --set isolation.reading=stopped_broadcast"}},
    {"set-unused-noise",
     {"", "simulate {paper} --out {out} --set 'faults.signals=[{robot: 1, component: vx, window: [0, 1], constant: 2}]' "
          "--set faults.noise_sigma=0.2"}},
    {"file-key-unused-warning",
     {"", "simulate {paper} --out {out} --no-plots --set horizon=1 "
          "--set 'faults.signals=[{robot: 1, component: vx, window: [0, 1], constant: 2}]'"}},
    {"reproduce-set-unused-by-every-run",
     {"", "reproduce table2 --no-plots --set isolation.braking=coast --out {out}"}},
    {"sweep-set-unused-by-every-point",
     {"printf 'base: {paper}\\nlaws: [hu, none]\\nset: {law.phi: 2}\\naxes:\\n  - {key: horizon, values: [1]}\\n' > {dir}/spec.yaml",
      "sweep {dir}/spec.yaml --out {out}"}},
};

std::string Fill(std::string s, const fs::path& dir) {
  const std::pair<std::string, std::string> subs[] = {
      {"{paper}", kPaper}, {"{dir}", dir.string()}, {"{out}", (dir / "out").string()}};
  for (const auto& [key, value] : subs)
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
      s.replace(at, key.size(), value);
  return s;
}

// The fragments of a message between the `…` that stand for what varies.
std::vector<std::string> Fragments(const std::string& message) {
  std::vector<std::string> parts;
  const std::string ellipsis = "…";
  std::size_t from = 0;
  for (std::size_t at = message.find(ellipsis); ; at = message.find(ellipsis, from)) {
    const std::string part = message.substr(from, at == std::string::npos ? std::string::npos : at - from);
    if (!part.empty()) parts.push_back(part);
    if (at == std::string::npos) break;
    from = at + ellipsis.size();
  }
  return parts;
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_row_has_a_test_and_every_test_a_row) {
  const auto rows = TableRows();
  BOOST_TEST(rows.size() >= kCases.size());
  std::set<std::string> ids;
  const std::regex id_form("[a-z0-9]+(-[a-z0-9]+)*");
  for (const Row& r : rows) {
    BOOST_TEST(std::regex_match(r.id, id_form), "docs/errors.md:" << r.line << ": id '" << r.id << "'");
    BOOST_TEST(ids.insert(r.id).second, "docs/errors.md:" << r.line << ": id " << r.id << " given twice");
    BOOST_TEST((r.exit == 0 || r.exit == 1 || r.exit == 2 || r.exit == 3 || r.exit == 130 || r.exit == 143),
               "docs/errors.md:" << r.line << ": exit " << r.exit);
    if (r.test == "table") {
      BOOST_TEST(kCases.count(r.id) == 1u, "docs/errors.md:" << r.line << ": row " << r.id << " has no case in kCases");
      continue;
    }
    const auto sep = r.test.find("::");
    BOOST_TEST_REQUIRE(sep != std::string::npos, "docs/errors.md:" << r.line << ": test '" << r.test << "'");
    const fs::path file = fs::path(CONCORD_SOURCE_DIR) / r.test.substr(0, sep);
    const std::string name = r.test.substr(sep + 2), text = Slurp(file);
    BOOST_TEST(fs::exists(file), "docs/errors.md:" << r.line << ": " << file << " does not exist");
    BOOST_TEST(std::regex_search(text, std::regex("BOOST_[A-Z_]*TEST_CASE\\(" + name + "\\b")),
               "docs/errors.md:" << r.line << ": no test case " << name << " in " << file);
  }
  for (const auto& [id, c] : kCases) {
    bool table = false;
    for (const Row& r : rows) table = table || (r.id == id && r.test == "table");
    BOOST_TEST(table, "case " << id << " has no row (test: table) in docs/errors.md");
  }
}

BOOST_AUTO_TEST_CASE(every_table_row_prints_its_message_and_exit_code) {
  const fs::path root = concord_test::FreshSuiteDir("error_table");
  for (const Row& r : TableRows()) {
    const auto it = kCases.find(r.id);
    if (r.test != "table" || it == kCases.end()) continue;
    BOOST_TEST_CONTEXT("docs/errors.md:" << r.line << " " << r.id) {
      const fs::path dir = root / r.id;
      fs::create_directories(dir);
      if (!it->second.setup.empty())
        BOOST_TEST_REQUIRE(concord_test::Shell("error_table", "(" + Fill(it->second.setup, dir) + ")").code == 0);
      const bool existed = fs::exists(dir / "out");
      const Run run = concord_test::Shell("error_table", "cd " + dir.string() + " && " + kConcord + " " +
                                                             Fill(it->second.args, dir));
      BOOST_TEST(run.code == r.exit, "exit " << run.code << ", the table says " << r.exit << "; stderr: " << run.err);
      const std::string printed = run.err.empty() ? run.out : run.err;
      std::size_t at = 0;
      for (const std::string& part : Fragments(Fill(r.message, dir))) {
        const std::size_t found = printed.find(part, at);
        BOOST_TEST(found != std::string::npos, "'" << part << "' not printed (in order); printed: " << printed);
        if (found != std::string::npos) at = found + part.size();
      }
      if (r.exit == 2 && !existed) BOOST_TEST(!fs::exists(dir / "out"), "--out was written");
    }
  }
}

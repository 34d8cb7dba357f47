// Outputs are never lost or half-true: --force replaces only a folder whose marker is concord's
// own (by type and content, never by name), output paths are checked before any work, every
// command removes the temporary folders of dead runs and keeps a live run's, a full disk is exit 1
// with nothing half-written, a sweep whose points all failed still writes its outputs.
#define BOOST_TEST_MODULE output_safety
#include <boost/test/unit_test.hpp>

#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../common/child_process.h"
#include "../common/concord_cli.h"

namespace fs = std::filesystem;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::Slurp;

namespace {

const fs::path& Dir() {
  static const fs::path d = concord_test::FreshSuiteDir("output_safety");
  return d;
}

Run Concord(const std::string& args) { return concord_test::Concord("output_safety", args); }

const std::string kQuick = " --set horizon=1 --no-plots";

Run Simulate(const fs::path& out, const std::string& extra = "") {
  return Concord("simulate " + kPaper + " --out '" + out.string() + "'" + kQuick + extra);
}

// Nothing named after DIR beside it: no DIR, no temporary folder (a sweep's journal folder,
// .NAME.sweep-partial, is kept on purpose when journal_kept).
void ExpectNothingWritten(const fs::path& dir, bool journal_kept = false) {
  BOOST_TEST(!fs::exists(dir), dir << " was written");
  for (const auto& e : concord_test::EntriesStartingWith(dir.parent_path(), "." + dir.filename().string() + "."))
    BOOST_TEST((journal_kept && e.filename().string() == "." + dir.filename().string() + ".sweep-partial"),
               "a temporary folder of " << dir << " was left: " << e);
}

// A process id that is certainly not running: a child that has ended and been reaped.
pid_t DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int st = 0;
  waitpid(pid, &st, 0);
  return pid;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_marker_names_the_command_and_force_reads_it_by_type_and_content) {
  const fs::path out = Dir() / "marked";
  Run r = Simulate(out);
  BOOST_REQUIRE_MESSAGE(r.code == 0, r.err);
  const std::string marker = Slurp(out / ".concord-output");
  BOOST_TEST(marker.rfind("This folder was written by concord; --force may replace it.\nconcord.output/1 command=simulate version=", 0) == 0u,
             marker);
  BOOST_TEST(fs::is_regular_file(fs::symlink_status(out / ".concord-output")));
  BOOST_TEST(Simulate(out, " --force").code == 0);  // its own marker: replaced

  // A marker of the right name but not concord's: foreign content, a folder, a symbolic link to
  // a real marker. Each refused, exit 2, naming the folder and why; the folder untouched.
  struct Case {
    std::string name, why;
    std::function<void(const fs::path&)> make;
  };
  const fs::path real_marker = out / ".concord-output";
  const std::vector<Case> cases = {
      {"foreign_text", "is not concord's", [](const fs::path& d) { std::ofstream(d / ".concord-output") << "mine\n"; }},
      {"magic_then_more", "is not concord's",
       [&](const fs::path& d) { std::ofstream(d / ".concord-output") << Slurp(real_marker) << "extra\n"; }},
      {"a_folder", "not a regular file", [](const fs::path& d) { fs::create_directory(d / ".concord-output"); }},
      {"a_link", "not a regular file",
       [&](const fs::path& d) { fs::create_symlink(real_marker, d / ".concord-output"); }},
      {"no_marker", "no .concord-output", [](const fs::path&) {}},
  };
  for (const auto& c : cases) {
    const fs::path d = Dir() / ("force_" + c.name);
    fs::create_directories(d);
    std::ofstream(d / "thesis.tex") << "years of work";
    c.make(d);
    r = Simulate(d, " --force");
    BOOST_TEST(r.code == 2, c.name << ": " << r.err);
    BOOST_TEST(r.err.find(d.string()) != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find(c.why) != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find("not a concord output") != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(Slurp(d / "thesis.tex") == "years of work", c.name);
    BOOST_TEST(concord_test::EntriesStartingWith(Dir(), "." + d.filename().string() + ".").empty(), c.name);
  }
}

BOOST_AUTO_TEST_CASE(folders_of_older_versions_are_replaced_by_their_one_line_marker) {
  const fs::path d = Dir() / "older";
  fs::create_directories(d);
  std::ofstream(d / ".concord-output") << "This folder was written by concord; --force may replace it.\n";
  std::ofstream(d / "metrics.json") << "{}";
  const Run r = Simulate(d, " --force");
  BOOST_TEST(r.code == 0, r.err);
  BOOST_TEST(Slurp(d / ".concord-output").find("command=simulate") != std::string::npos);
  // The line without its newline, or with another sentence, is not that marker.
  const fs::path cut = Dir() / "older_cut";
  fs::create_directories(cut);
  std::ofstream(cut / ".concord-output") << "This folder was written by concord; --force may replace it.";
  std::ofstream(cut / "keep") << "k";
  BOOST_TEST(Simulate(cut, " --force").code == 2);
  BOOST_TEST(fs::exists(cut / "keep"));
}

BOOST_AUTO_TEST_CASE(output_paths_are_checked_before_any_work) {
  const fs::path base = Dir() / "paths";
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  fs::create_symlink(base / "nowhere", base / "dangling");
  fs::create_directories(base / "real");
  fs::create_directory_symlink(base / "real", base / "link_to_folder");
  fs::create_symlink(base / "nowhere", base / "dangling_parent");
  struct Case {
    fs::path out;
    std::string force, expect;
  };
  const std::vector<Case> cases = {
      {base / "dangling", "", "is a symbolic link"},
      {base / "dangling", " --force", "which does not exist"},
      {base / "link_to_folder", " --force", "is a symbolic link"},
      {base / "a_file", "", "exists and is not a folder"},
      {base / "a_file", " --force", "exists and is not a folder"},
      {base / "a_file" / "sub", "", "is not a folder"},
      {base / "a_file" / "sub" / "deeper", "", "is not a folder"},
      {base / "dangling_parent" / "sub", "", "is a symbolic link"},
  };
  for (const auto& c : cases) {
    const Run r = Simulate(c.out, c.force);
    BOOST_TEST(r.code == 2, c.out << c.force << ": " << r.err);
    BOOST_TEST(r.err.find(c.expect) != std::string::npos, c.out << ": " << r.err);
    BOOST_TEST(r.err.find("--out " + c.out.string()) != std::string::npos, r.err);
  }
  BOOST_TEST(!fs::exists(base / "nowhere"));
  BOOST_TEST(Slurp(base / "a_file") == "x");
  BOOST_TEST(fs::is_empty(base / "real"));
  // --out "": refused naming --out.
  const Run empty = Concord("simulate " + kPaper + " --out ''" + kQuick);
  BOOST_TEST(empty.code == 2, empty.err);
  BOOST_TEST(empty.err.find("--out") != std::string::npos, empty.err);
  // An unwritable parent (root writes everywhere, so only checked for other users).
  if (geteuid() != 0) {
    const fs::path ro = base / "read_only";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    const Run r = Simulate(ro / "out");
    BOOST_TEST(r.code == 2, r.err);
    BOOST_TEST(r.err.find("not writable") != std::string::npos, r.err);
    fs::permissions(ro, fs::perms::owner_all);
  } else {
    BOOST_TEST_MESSAGE("running as root: the unwritable-parent case is not checked");
  }
}

BOOST_AUTO_TEST_CASE(every_command_removes_dead_runs_temporaries_and_keeps_a_live_ones) {
  const fs::path base = Dir() / "temporaries";
  fs::create_directories(base);
  const std::string marker = "This folder was written by concord; --force may replace it.\n";
  auto make = [&](const std::string& name, bool with_marker) {
    fs::create_directories(base / name);
    if (with_marker) std::ofstream(base / name / ".concord-output") << marker;
    std::ofstream(base / name / "trajectory.csv") << "t\n";
    return base / name;
  };
  const std::string dead = std::to_string(DeadPid()), live = std::to_string(getpid());
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"simulate", "simulate " + kPaper + kQuick},
      {"verify", "verify " + kPaper + " --set horizon=1"},
      {"synth", "synth " + kPaper + " --robots 1"},
      {"reproduce", "reproduce table2 --no-plots --set horizon=1"},
  };
  for (const auto& [name, args] : commands) {
    const fs::path gone = make(".other_" + name + ".tmp-" + dead, true);
    const fs::path gone_empty = base / (".empty_" + name + ".tmp-" + dead);
    fs::create_directories(gone_empty);
    const fs::path aside = make(".older_" + name + ".old-" + dead, true);
    const fs::path kept_live = make(".running_" + name + ".tmp-" + live, true);
    const fs::path kept_foreign = make(".notours_" + name + ".tmp-" + dead, false);  // no marker: not ours
    const Run r = Concord(args + " --out '" + (base / name).string() + "'");
    BOOST_TEST(r.code == 0, name << ": " << r.err);
    BOOST_TEST(!fs::exists(gone), name);
    BOOST_TEST(!fs::exists(gone_empty), name);
    BOOST_TEST(!fs::exists(aside), name);
    BOOST_TEST(fs::exists(kept_live / "trajectory.csv"), name << ": a live run's folder was removed");
    BOOST_TEST(fs::exists(kept_foreign / "trajectory.csv"), name << ": a folder without concord's marker was removed");
  }
}

BOOST_AUTO_TEST_CASE(a_full_disk_is_exit_1_naming_the_file_and_nothing_is_half_written) {
  // RLIMIT_FSIZE of 1 MB against a trajectory.csv of about 16 MB: the write fails with EFBIG.
  const fs::path out = Dir() / "full";
  const pid_t pid = concord_test::StartConcord(
      {"simulate", kPaper, "--out", out.string(), "--no-plots", "--set", "horizon=200", "--set", "output.format=csv"},
      Dir() / "full.out", Dir() / "full.err", 1 << 20);
  const concord_test::Ended e = concord_test::WaitFor(pid);
  const std::string err = Slurp(Dir() / "full.err");
  BOOST_TEST(!e.signaled, "killed by signal " << e.code);
  BOOST_TEST(e.code == 1, err);
  BOOST_TEST(err.find("trajectory.csv") != std::string::npos, err);
  BOOST_TEST(err.find("File too large") != std::string::npos, err);
  BOOST_TEST(err.find("internal error") == std::string::npos, err);
  ExpectNothingWritten(out);
  // The same request without the limit succeeds: the limit, not the request, failed it.
  const Run whole = Concord("simulate " + kPaper + " --out " + (Dir() / "not_full").string() +
                            " --no-plots --set horizon=200 --set output.format=csv");
  BOOST_TEST(whole.code == 0, whole.err);
  BOOST_TEST(fs::file_size(Dir() / "not_full" / "trajectory.csv") > (2u << 20));
}

// Every writer on a full disk (RLIMIT_FSIZE, SIGXFSZ ignored; gnuplot inherits both): the HDF5
// trajectory, gnuplot's plots (which gnuplot cuts short and still exits 0), the sweep's outputs,
// reproduce's, verify's and synth's files. Each limit sits below the file that must fail; every
// case must end with exit 1 naming the file with the OS's reason, and nothing half-written.
BOOST_AUTO_TEST_CASE(every_writer_on_a_full_disk_is_exit_1_naming_the_file_and_nothing_is_half_written) {
  // docs/errors.md: io-full-disk
  // docs/errors.md: io-hdf5-full-disk
  // docs/errors.md: io-plot-cut
  const fs::path spec = Dir() / "full_sweep.yaml";
  std::ofstream(spec) << "base: " << kPaper
                      << "\nlaws: [proposed]\nset: {horizon: 2, faults.noise_sigma: 0}\naxes:\n"
                         "  - {key: law.r, values: [1, 2]}\n  - {key: law.phi, values: [0.5, 1]}\n"
                         "heatmaps:\n  - {x: law.r, y: law.phi, value: ise_sum}\n";
  struct Case {
    std::string name;
    std::vector<std::string> args;  // --out is added
    long limit;                     // bytes
    std::string file;               // a fragment of the file named
  };
  const std::vector<Case> cases = {
      {"hdf5", {"simulate", kPaper, "--no-plots", "--set", "horizon=200", "--set", "output.format=hdf5"}, 1 << 20,
       "trajectory.h5"},
      {"plots", {"simulate", kPaper, "--set", "horizon=20", "--set", "output.dt=1", "--set", "output.format=csv"},
       16 << 10, ".svg"},
      // The journal (about 17 KB) and results.jsonl (12 KB) fit, the heat map's SVG (27 KB) does not.
      {"sweep", {"sweep", spec.string(), "--quiet"}, 20 << 10, "heatmaps/heatmap1_ise_sum_law_r_law_phi.svg"},
      {"reproduce", {"reproduce", "table2", "--set", "horizon=2"}, 4 << 10, ""},
      {"verify", {"verify", kPaper, "--set", "horizon=5"}, 16 << 10, ""},
      {"synth", {"synth", kPaper, "--robots", "1"}, 1 << 10, ""},
  };
  for (const auto& c : cases) {
    const fs::path out = Dir() / ("full_" + c.name);
    std::vector<std::string> args = c.args;
    args.insert(args.begin() + 2, {"--out", out.string()});
    const pid_t pid = concord_test::StartConcord(args, Dir() / (c.name + ".out"), Dir() / (c.name + ".err"), c.limit);
    const concord_test::Ended e = concord_test::WaitFor(pid);
    const std::string err = Slurp(Dir() / (c.name + ".err"));
    BOOST_TEST(!e.signaled, c.name << ": killed by signal " << e.code);
    BOOST_TEST(e.code == 1, c.name << ": " << err);
    BOOST_TEST(err.find("concord: error: cannot write ") != std::string::npos, c.name << ": " << err);
    BOOST_TEST(err.find(c.file) != std::string::npos, c.name << ": " << err);
    BOOST_TEST(err.find("File too large") != std::string::npos, c.name << ": " << err);
    BOOST_TEST(err.find("internal error") == std::string::npos, c.name << ": " << err);
    ExpectNothingWritten(out, c.args[0] == "sweep");
    // The same request without the limit succeeds: the limit, not the request, failed it (a
    // sweep keeps its whole journal, so it resumes without running a point again).
    if (c.args[0] == "sweep") args.push_back("--resume");
    const pid_t again = concord_test::StartConcord(args, Dir() / (c.name + ".out"), Dir() / (c.name + ".err"));
    BOOST_TEST(concord_test::WaitFor(again).code == 0, c.name << ": " << Slurp(Dir() / (c.name + ".err")));
  }
}

// A sweep whose journal cannot be written (the file size limit reached after a few points):
// exit 1 naming the journal, no DIR and no temporary folder, the journal holding whole points
// only; a --resume without the limit then gives the bytes of an uninterrupted sweep.
BOOST_AUTO_TEST_CASE(a_sweep_journal_that_cannot_be_written_is_exit_1_and_resumes_to_the_same_bytes) {
  const fs::path spec = Dir() / "journal_full.yaml";
  std::ofstream(spec) << "base: " << kPaper
                      << "\nlaws: [proposed]\nset: {horizon: 2, faults.noise_sigma: 0}\naxes:\n"
                         "  - {key: law.r, values: [1, 2, 3, 4]}\n  - {key: law.phi, values: [0.5, 1, 2]}\n";
  const fs::path whole = Dir() / "journal_whole", cut = Dir() / "journal_cut";
  const Run full = Concord("sweep " + spec.string() + " --out " + whole.string() + " --no-plots --quiet");
  BOOST_REQUIRE_MESSAGE(full.code == 0, full.err);
  const std::uintmax_t results = fs::file_size(whole / "results.jsonl");  // about the journal's points
  const fs::path journal = Dir() / ".journal_cut.sweep-partial" / "journal.jsonl";
  const pid_t pid = concord_test::StartConcord({"sweep", spec.string(), "--out", cut.string(), "--no-plots"},
                                               Dir() / "journal_full.out", Dir() / "journal_full.err",
                                               static_cast<long>(results / 3));
  const concord_test::Ended e = concord_test::WaitFor(pid);
  const std::string err = Slurp(Dir() / "journal_full.err");
  BOOST_TEST(!e.signaled);
  BOOST_TEST(e.code == 1, err);
  BOOST_TEST(err.find("concord: error: cannot write " + journal.string() + ": File too large") != std::string::npos, err);
  ExpectNothingWritten(cut, true);
  const std::string kept = Slurp(journal);
  BOOST_REQUIRE(!kept.empty());
  BOOST_TEST(kept.back() == '\n', "the journal ends in a torn line");
  std::size_t lines = 0;
  std::istringstream in(kept);
  for (std::string l; std::getline(in, l); ++lines) BOOST_TEST(nlohmann::json::accept(l), l);
  BOOST_TEST(lines >= 2u, "not one point was journalled before the limit");
  BOOST_TEST(lines < 13u);
  const Run resumed = Concord("sweep " + spec.string() + " --out " + cut.string() + " --no-plots --resume");
  BOOST_REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
  BOOST_TEST(resumed.err.find(std::to_string(13 - lines) + " to run") != std::string::npos, resumed.err);
  BOOST_TEST(Slurp(cut / "results.csv") == Slurp(whole / "results.csv"));
  BOOST_TEST(Slurp(cut / "results.jsonl") == Slurp(whole / "results.jsonl"));
}

// Paths on the command line whose bytes are not UTF-8 (here a real folder named in Latin-1):
// concord writes them into JSON, which holds UTF-8 only, so each is refused before any work with
// exit 2 naming the argument and showing the byte (it used to reach nlohmann's dump: exit 3).
// Their absolute form (the working folder) and the path a link resolves to are checked too.
BOOST_AUTO_TEST_CASE(command_line_paths_that_are_not_utf8_are_refused_naming_the_argument) {
  // docs/errors.md: utf8-path
  const fs::path latin = Dir() / "caf\xe9";
  fs::create_directories(latin);
  const fs::path paper = fs::path(kPaper).parent_path();
  for (const char* f : {"scenario.yaml", "published_gains.yaml"}) fs::copy_file(paper / f, latin / f);
  std::ofstream(latin / "spec.yaml") << "base: scenario.yaml\nlaws: [proposed]\naxes:\n  - {key: law.r, values: [1]}\n";
  fs::create_directory_symlink(latin, Dir() / "to_latin");
  const std::string ok = (Dir() / "utf8_out").string();
  struct Case {
    std::string name, args, argument, fragment;
    fs::path out;
  };
  const std::vector<Case> cases = {
      {"scenario", "simulate '" + (latin / "scenario.yaml").string() + "' --out " + ok, "scenario", "caf\\xE9", ok},
      {"out", "simulate " + kPaper + " --out '" + (latin / "o").string() + "'", "--out", "caf\\xE9", latin / "o"},
      {"gains", "verify " + kPaper + " --gains '" + (latin / "published_gains.yaml").string() + "' --out " + ok,
       "--gains", "caf\\xE9", ok},
      {"spec", "sweep '" + (latin / "spec.yaml").string() + "' --out " + ok, "spec", "caf\\xE9", ok},
      {"reproduce", "reproduce table2 --scenario '" + (latin / "scenario.yaml").string() + "' --out " + ok,
       "--scenario", "caf\\xE9", ok},
      {"link", "synth " + kPaper + " --out " + (Dir() / "to_latin" / "o").string(), "--out",
       "the path it resolves to", latin / "o"},
  };
  for (const auto& c : cases) {
    const Run r = Concord(c.args);
    BOOST_TEST(r.code == 2, c.name << ": " << r.err);
    BOOST_TEST(r.err.find(c.argument + ": ") != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find(c.fragment) != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find("is not UTF-8 (byte 0xE9") != std::string::npos, c.name << ": " << r.err);
    BOOST_TEST(r.err.find("internal error") == std::string::npos, c.name << ": " << r.err);
    ExpectNothingWritten(c.out);
  }
  // From inside the folder a relative path is UTF-8, its absolute path is not.
  const Run here = concord_test::Shell("output_safety", "cd '" + latin.string() + "' && " + concord_test::kConcord +
                                                            " simulate scenario.yaml --out o" + kQuick);
  BOOST_TEST(here.code == 2, here.err);
  BOOST_TEST(here.err.find("its absolute path") != std::string::npos, here.err);
  ExpectNothingWritten(latin / "o");
}

BOOST_AUTO_TEST_CASE(a_sweep_whose_points_all_failed_still_writes_its_outputs) {
  const fs::path spec = Dir() / "all_failed.yaml";
  std::ofstream(spec) << "base: " << kPaper << R"(
laws: [proposed]
set: {horizon: 2, faults.noise_sigma: 0}
axes:
  - {key: law.phi, values: [oops, nope, nan]}
  - {key: law.r, values: [1, 2]}
)";
  const fs::path out = Dir() / "all_failed";
  const Run r = Concord("sweep " + spec.string() + " --out " + out.string());
  BOOST_TEST(r.code == 0, r.err);  // README: exit 0 when the outputs are written, whatever the statuses
  BOOST_TEST(r.out.find("6 points: 0 ok, 0 diverged, 6 failed") != std::string::npos, r.out);
  std::ifstream in(out / "results.jsonl");
  int lines = 0;
  for (std::string l; std::getline(in, l); ++lines) {
    const auto j = nlohmann::json::parse(l);
    BOOST_TEST(j["status"] == "failed", l);
    BOOST_TEST(j["reason"].get<std::string>().find("law.phi") != std::string::npos, l);
  }
  BOOST_TEST(lines == 6);
  BOOST_TEST(concord_test::ReadCsv(out / "results.csv").size() == 6u);
  for (const char* f : {"sweep.json", "summary.html", "timings.csv"}) BOOST_TEST(fs::exists(out / f), f);
  BOOST_TEST(!fs::exists(Dir() / ".all_failed.sweep-partial"));
}

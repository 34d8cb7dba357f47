// Faults during work: SIGINT and SIGTERM end a run cleanly (130, 143; a sweep keeps its journal,
// other commands leave neither DIR nor a temporary folder); SIGKILL at seeded moments of a sweep
// and of a simulate leaves no partial output visible, and resuming (sweep) or rerunning
// (simulate) gives the bytes of an uninterrupted run; a second sweep of a running journal is
// refused by its lock, which a SIGKILL never leaves stale. synth, verify and reproduce end the
// same way as simulate on SIGINT and SIGTERM. Moments are chosen by what the run has
// written (bytes of trajectory.csv, lines of the journal), never by the clock.
#define BOOST_TEST_MODULE interrupts
#include <boost/test/unit_test.hpp>

#include <fstream>
#include <functional>
#include <random>
#include <regex>

#include "../common/child_process.h"
#include "../common/concord_cli.h"

namespace fs = std::filesystem;
using concord_test::Ended;
using concord_test::kPaper;
using concord_test::Run;
using concord_test::Slurp;

namespace {

const fs::path& Dir() {
  static const fs::path d = concord_test::FreshSuiteDir("interrupts");
  return d;
}

Run Concord(const std::string& args) { return concord_test::Concord("interrupts", args); }

pid_t Start(const std::vector<std::string>& args, const std::string& log) {
  return concord_test::StartConcord(args, Dir() / (log + ".out"), Dir() / (log + ".err"));
}

// The temporary folder of a run (".NAME.tmp-PID") beside DIR.
fs::path TemporaryOf(const fs::path& dir, pid_t pid) {
  return dir.parent_path() / ("." + dir.filename().string() + ".tmp-" + std::to_string(pid));
}

std::vector<fs::path> LeftBeside(const fs::path& dir, const std::string& kind) {
  return concord_test::EntriesStartingWith(dir.parent_path(), "." + dir.filename().string() + "." + kind);
}

// Every file under dir, wall-clock times masked (they differ between any two runs).
std::map<std::string, std::string> Files(const fs::path& dir) {
  static const std::regex wall(R"("wall_time_s":\s*[-+0-9.eE]+)");
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = std::regex_replace(Slurp(e.path()), wall, "");
  return out;
}

// A simulate that runs for minutes unless stopped: forward Euler at 1e-5 s over 1000 s.
std::vector<std::string> LongSimulate(const fs::path& out) {
  return {"simulate", kPaper, "--out", out.string(), "--no-plots", "--integrator", "euler", "--step", "1e-5",
          "--set", "horizon=1000", "--set", "integrator.max_steps=1000000000"};
}

// 16 points of 10 s (a few seconds in all).
fs::path SweepSpec(const std::string& name, double horizon = 10) {
  const fs::path p = Dir() / (name + ".yaml");
  std::ofstream(p) << "base: " << kPaper << "\nlaws: [proposed]\nset: {horizon: " << horizon
                   << ", faults.noise_sigma: 0}\naxes:\n  - {key: law.r, range: {from: 1, to: 10, n: 4}}\n"
                      "  - {key: law.phi, values: [0.5, 1, 2, 4]}\n";
  return p;
}

fs::path JournalOf(const fs::path& dir) {
  return dir.parent_path() / ("." + dir.filename().string() + ".sweep-partial") / "journal.jsonl";
}

}  // namespace

BOOST_AUTO_TEST_CASE(sigint_and_sigterm_end_a_simulate_with_130_and_143_leaving_nothing) {
  for (const auto& [signal, code] : {std::pair{SIGINT, 130}, std::pair{SIGTERM, 143}}) {
    const fs::path out = Dir() / ("stopped_" + std::to_string(signal));
    const pid_t pid = Start(LongSimulate(out), "stopped");
    // Once the trajectory is being written, the run is inside the event driver.
    const bool running = concord_test::PollUntil(pid, [&] { return fs::exists(TemporaryOf(out, pid) / "trajectory.csv"); });
    BOOST_REQUIRE_MESSAGE(running, "simulate ended before it wrote its trajectory: " << Slurp(Dir() / "stopped.err"));
    kill(pid, signal);
    const Ended e = concord_test::WaitFor(pid);
    const std::string err = Slurp(Dir() / "stopped.err");
    BOOST_TEST(!e.signaled, "died of signal " << e.code << " instead of ending cleanly");
    BOOST_TEST(e.code == code, err);
    BOOST_TEST(err.find(signal == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM") != std::string::npos, err);
    BOOST_TEST(!fs::exists(out));
    BOOST_TEST(LeftBeside(out, "").empty(), "a temporary folder was left beside " << out);
  }
}

BOOST_AUTO_TEST_CASE(sigterm_ends_a_threaded_sweep_with_143_keeping_its_journal_for_resume) {
  const fs::path spec = SweepSpec("term");
  const fs::path whole = Dir() / "term_whole", cut = Dir() / "term_cut";
  const Run full = Concord("sweep " + spec.string() + " --out " + whole.string() + " --jobs 2 --quiet");
  BOOST_REQUIRE_MESSAGE(full.code == 0, full.err);
  const pid_t pid = Start({"sweep", spec.string(), "--out", cut.string(), "--jobs", "2"}, "term");
  // Two points journalled (the header and two lines): both threads are inside their next points.
  const bool running = concord_test::PollUntil(pid, [&] { return concord_test::CountLines(JournalOf(cut)) >= 3; });
  BOOST_REQUIRE_MESSAGE(running, "the sweep ended before it could be stopped");
  kill(pid, SIGTERM);
  const Ended e = concord_test::WaitFor(pid);
  BOOST_TEST(!e.signaled);
  BOOST_TEST(e.code == 143, Slurp(Dir() / "term.err"));
  BOOST_TEST(!fs::exists(cut));
  BOOST_TEST(LeftBeside(cut, "tmp-").empty());
  const std::size_t kept = concord_test::CountLines(JournalOf(cut)) - 1;
  BOOST_TEST(kept >= 2u);
  BOOST_TEST(kept < 16u);
  const Run resumed = Concord("sweep " + spec.string() + " --out " + cut.string() + " --resume --jobs 2");
  BOOST_REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
  BOOST_TEST(resumed.err.find(std::to_string(16 - kept) + " to run") != std::string::npos, resumed.err);
  BOOST_TEST(Slurp(cut / "results.csv") == Slurp(whole / "results.csv"));
  BOOST_TEST(Slurp(cut / "results.jsonl") == Slurp(whole / "results.jsonl"));
}

BOOST_AUTO_TEST_CASE(a_second_sweep_of_a_running_journal_is_refused_and_sigkill_leaves_no_stale_lock) {
  const fs::path spec = SweepSpec("locked", 60);
  const fs::path out = Dir() / "locked";
  const pid_t pid = Start({"sweep", spec.string(), "--out", out.string(), "--jobs", "1"}, "locked");
  const bool running = concord_test::PollUntil(pid, [&] { return concord_test::CountLines(JournalOf(out)) >= 1; });
  BOOST_REQUIRE_MESSAGE(running, "the sweep ended before its journal appeared: " << Slurp(Dir() / "locked.err"));
  for (const std::string flags : {" --resume", " --force", " --resume --force", ""}) {
    const Run r = Concord("sweep " + spec.string() + " --out " + out.string() + flags);
    BOOST_TEST(r.code == 2, flags << ": " << r.err);
    BOOST_TEST(r.err.find(JournalOf(out).string()) != std::string::npos, flags << ": " << r.err);
    BOOST_TEST(r.err.find("in use by a running concord sweep (process " + std::to_string(pid) + ")") !=
                   std::string::npos,
               flags << ": " << r.err);
  }
  BOOST_TEST(fs::exists(JournalOf(out)), "a refused sweep touched the running one's journal");
  kill(pid, SIGKILL);
  const Ended e = concord_test::WaitFor(pid);
  BOOST_TEST(e.signaled);
  // The kernel released the lock with the process: a resume takes it (and is stopped at once).
  const pid_t next = Start({"sweep", spec.string(), "--out", out.string(), "--resume"}, "locked2");
  const bool resumed = concord_test::PollUntil(next, [&] {
    return Slurp(Dir() / "locked2.err").find("sweep locked: 16 points") != std::string::npos;
  });
  BOOST_TEST(resumed, Slurp(Dir() / "locked2.err"));
  kill(next, SIGINT);
  BOOST_TEST(concord_test::WaitFor(next).code == 130, Slurp(Dir() / "locked2.err"));
}

BOOST_AUTO_TEST_CASE(simulate_killed_at_seeded_moments_then_rerun_gives_the_same_bytes) {
  const std::vector<std::string> extra = {"--no-plots", "--set", "horizon=200", "--set", "output.format=csv"};
  auto args = [&](const fs::path& out) {
    std::vector<std::string> a = {"simulate", kPaper, "--out", out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const fs::path whole = Dir() / "sim_whole";
  const pid_t w = Start(args(whole), "sim_whole");
  BOOST_REQUIRE(concord_test::WaitFor(w).code == 0);
  const auto expected = Files(whole);
  const std::uintmax_t size = fs::file_size(whole / "trajectory.csv");
  std::mt19937 rng(20261216);
  const fs::path out = Dir() / "sim_cut";
  int kills = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    // A moment: once the temporary trajectory holds this many bytes (0: as soon as it exists).
    const std::uintmax_t at = attempt == 0 ? 0 : std::uniform_int_distribution<std::uintmax_t>(1, size * 3 / 4)(rng);
    const pid_t pid = Start(args(out), "sim_cut");
    const fs::path traj = TemporaryOf(out, pid) / "trajectory.csv";
    const bool caught = concord_test::PollUntil(pid, [&] {
      std::error_code ec;
      const auto n = fs::file_size(traj, ec);
      return !ec && n >= at;
    });
    kill(pid, SIGKILL);
    const Ended e = concord_test::WaitFor(pid);
    if (!caught || !e.signaled) continue;  // it finished first: not a kill
    ++kills;
    BOOST_TEST_MESSAGE("killed at " << at << " of " << size << " bytes");
    BOOST_TEST(!fs::exists(out), "a killed simulate left " << out);
    BOOST_TEST(fs::exists(TemporaryOf(out, pid)), "the dead run's temporary folder is there until the next command");
  }
  BOOST_TEST(kills >= 3, "only " << kills << " of 4 runs were killed before they ended");
  const pid_t again = Start(args(out), "sim_again");
  BOOST_REQUIRE(concord_test::WaitFor(again).code == 0);
  BOOST_TEST(LeftBeside(out, "tmp-").empty(), "the dead runs' temporary folders were not removed");
  BOOST_TEST((Files(out) == expected), "the rerun's files differ from an uninterrupted run's");
}

BOOST_AUTO_TEST_CASE(a_sweep_killed_at_seeded_moments_then_resumed_gives_the_same_bytes) {
  const fs::path spec = SweepSpec("kills");
  const fs::path whole = Dir() / "kills_whole", cut = Dir() / "kills_cut";
  const Run full = Concord("sweep " + spec.string() + " --out " + whole.string() + " --jobs 2 --quiet");
  BOOST_REQUIRE_MESSAGE(full.code == 0, full.err);
  std::mt19937 rng(11);
  std::size_t journalled = 0;
  int kills = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    // A moment: once this many points are journalled (a few more than the last run kept).
    const std::size_t at = std::min<std::size_t>(journalled + std::uniform_int_distribution<int>(1, 4)(rng), 13);
    std::vector<std::string> a = {"sweep", spec.string(), "--out", cut.string(), "--jobs", "2"};
    if (attempt > 0) a.push_back("--resume");
    const pid_t pid = Start(a, "kills");
    const bool caught =
        concord_test::PollUntil(pid, [&] { return concord_test::CountLines(JournalOf(cut)) >= at + 1; });
    kill(pid, SIGKILL);
    const Ended e = concord_test::WaitFor(pid);
    BOOST_REQUIRE_MESSAGE(caught && e.signaled, "the sweep ended before " << at << " points: " << Slurp(Dir() / "kills.err"));
    ++kills;
    BOOST_TEST(!fs::exists(cut), "a killed sweep left " << cut);
    journalled = concord_test::CountLines(JournalOf(cut)) - 1;
    BOOST_TEST_MESSAGE("killed with " << journalled << " of 16 points journalled");
    BOOST_TEST(journalled >= at);
  }
  BOOST_TEST(kills == 3);
  const Run resumed = Concord("sweep " + spec.string() + " --out " + cut.string() + " --resume --jobs 2");
  BOOST_REQUIRE_MESSAGE(resumed.code == 0, resumed.err);
  BOOST_TEST(LeftBeside(cut, "tmp-").empty());
  BOOST_TEST(!fs::exists(JournalOf(cut).parent_path()));
  BOOST_TEST(Slurp(cut / "results.csv") == Slurp(whole / "results.csv"));
  BOOST_TEST(Slurp(cut / "results.jsonl") == Slurp(whole / "results.jsonl"));
}

// synth, verify and reproduce: stopped once their temporary folder is there (the work has begun;
// Commit checks the flag, so a signal before the end never publishes DIR), each ends with 130 or
// 143, saying so, and leaves neither DIR nor a temporary folder.
BOOST_AUTO_TEST_CASE(sigint_and_sigterm_end_synth_verify_and_reproduce_with_130_and_143_leaving_nothing) {
  // docs/errors.md: signal-synth-verify-reproduce
  using Args = std::function<std::vector<std::string>(const fs::path&)>;
  const std::vector<std::pair<std::string, Args>> commands = {
      {"synth", [](const fs::path& out) { return std::vector<std::string>{"synth", kPaper, "--out", out.string()}; }},
      {"verify",
       [](const fs::path& out) {
         return std::vector<std::string>{"verify", kPaper, "--out", out.string(), "--set", "integrator.name=euler",
                                         "--set", "integrator.step=1e-5", "--set", "horizon=1000", "--set",
                                         "integrator.max_steps=1000000000", "--set", "output.dt=0.1"};
       }},
      {"reproduce",
       [](const fs::path& out) {
         return std::vector<std::string>{"reproduce", "table2", "--out", out.string(), "--no-plots"};
       }},
  };
  for (const auto& [name, args] : commands) {
    for (const auto& [signal, code] : {std::pair{SIGINT, 130}, std::pair{SIGTERM, 143}}) {
      const std::string log = name + "_" + std::to_string(signal);
      const fs::path out = Dir() / log;
      const pid_t pid = Start(args(out), log);
      const bool running = concord_test::PollUntil(pid, [&] { return fs::exists(TemporaryOf(out, pid)); });
      BOOST_REQUIRE_MESSAGE(running, name << " ended before its temporary folder appeared: " << Slurp(Dir() / (log + ".err")));
      kill(pid, signal);
      const Ended e = concord_test::WaitFor(pid);
      const std::string err = Slurp(Dir() / (log + ".err"));
      BOOST_TEST(!e.signaled, name << " died of signal " << e.code << " instead of ending cleanly");
      BOOST_TEST(e.code == code, name << ": " << err);
      BOOST_TEST(err.find(signal == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM") != std::string::npos,
                 name << ": " << err);
      BOOST_TEST(!fs::exists(out), name << " left " << out);
      BOOST_TEST(LeftBeside(out, "").empty(), name << " left a temporary folder beside " << out);
    }
  }
}

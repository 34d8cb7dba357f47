// Scale: concord against the NumPy/SciPy peer (bench/peers/scipy_network.py) on generated
// networks, both sides run as a user runs them (whole process, wall time and peak resident
// memory from wait4), each at the loosest rtol of a ladder whose total ISE is within 1e-6
// relative of concord's rtol 1e-12 reference. Prints figures; asserts nothing about speed.
//
//   bench_scale [--sizes 1000,10000] [--topologies knearest,random,chain] [--no-peer]
//               [--horizon T] [--scenario FILE] [--set KEY=VALUE ...] [--keep DIR] [--plain]
//               [--reference RTOL]   (default 1e-12; a looser one only for a quick look)
//               [--integrator SPEC] [--reference-integrator SPEC] [--integrator-set KEY=VALUE ...]
//               [--rtols 1e-5,1e-6,...] [--all-rtols]
// SPEC is NAME[/LINEAR_SOLVER[/PRECONDITIONER]], e.g. cvode-bdf/spgmr/block-jacobi: concord's
// integrator for the ladder (--integrator) or for its reference (--reference-integrator); the
// default is the scenario's. --integrator-set passes a --set to the ladder's runs only (e.g.
// integrator.quadrature_error_control=false), where --set goes to the reference too. --all-rtols runs the whole ladder instead of stopping at the first
// rtol that meets the bar. The peer's side is the same whatever these say.
// --plain runs the scenario as written (e.g. data/paper/scenario.yaml --set faults.enabled=false):
// the check that both sides integrate the same closed loop.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench/peers/network_json.h"
#include "lib/scenario/scenario.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Options {
  std::vector<int> sizes = {1000, 10000};
  std::vector<std::string> topologies = {"knearest", "random", "chain"};
  bool peer = true;
  std::optional<double> horizon;
  std::string scenario = std::string(CONCORD_SOURCE_DIR) + "/data/scenarios/platoon.yaml";
  std::string concord = CONCORD_BINARY;
  std::string keep;
  std::vector<std::string> sets;  // --set KEY=VALUE, passed on to concord
  double reference = 1e-12;  // rtol of concord's reference run (atol = rtol / 100)
  bool plain = false;  // the scenario as written (no generator keys): one run, N from the file
  std::vector<std::string> integrator, reference_integrator;  // --set KEY=VALUE for concord
  std::vector<double> rtols = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  bool all_rtols = false;
};

// NAME[/LINEAR_SOLVER[/PRECONDITIONER]] as concord's --set options.
std::vector<std::string> IntegratorSets(const std::string& spec) {
  static const char* keys[] = {"integrator.name", "integrator.linear_solver", "integrator.preconditioner"};
  std::vector<std::string> sets;
  std::size_t from = 0;
  for (int k = 0; k < 3 && from <= spec.size(); ++k) {
    const std::size_t slash = spec.find('/', from);
    const std::string part = spec.substr(from, slash == std::string::npos ? std::string::npos : slash - from);
    if (!part.empty()) sets.push_back(std::string(keys[k]) + "=" + part);
    if (slash == std::string::npos) break;
    from = slash + 1;
  }
  return sets;
}

struct Process {
  int exit_code = -1;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system
  double peak_mib = 0.0;
  std::string stdout_text;
};

// Runs argv to completion, stdout to a file; peak RSS of the child from wait4.
Process Run(const std::vector<std::string>& argv, const fs::path& log) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* out = std::fopen(log.c_str(), "w");
    if (out) dup2(fileno(out), 1), dup2(fileno(out), 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Process p;
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  p.peak_mib = ru.ru_maxrss / 1024.0;
  p.cpu_s = ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  p.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  p.stdout_text = ss.str();
  return p;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Side {
  std::string who;
  double rtol = 0.0;
  Process proc;
  double integrate_s = 0.0, ise = NAN;
  long rhs = 0, steps = 0;
  long lin_iters = -1, prec_evals = -1, jac_evals = -1;  // concord's preconditioned runs only
  bool ok = false;
};

// Total ISE of v_x over the robots, from metrics.json or, above 100 robots, the per-robot CSV
// beside it (column "ise").
double TotalIse(const fs::path& out) {
  if (fs::exists(out / "metrics_robots.csv")) {
    std::ifstream in(out / "metrics_robots.csv");
    std::string line;
    std::getline(in, line);
    double total = 0.0;
    while (std::getline(in, line)) total += std::stod(line.substr(line.find(',') + 1));
    return total;
  }
  std::ifstream in(out / "metrics.json");
  const json m = json::parse(in);
  double total = 0.0;
  for (const auto& r : m.at("robots")) total += r.at("ise").get<double>();
  return total;
}

Side RunConcord(const Options& o, const std::vector<std::string>& sets, double rtol, const fs::path& dir,
                std::optional<double> atol = std::nullopt, const std::vector<std::string>& integrator = {}) {
  Side side;
  side.who = "concord", side.rtol = rtol;
  const fs::path out = dir / fmt::format("concord_{:.0e}", rtol);
  std::vector<std::string> argv = {o.concord, "simulate", o.scenario, "--out", out.string(), "--force", "--no-plots"};
  for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
  for (const auto& s : integrator) argv.insert(argv.end(), {"--set", s});
  argv.insert(argv.end(), {"--set", fmt::format("integrator.rtol={}", rtol)});
  if (atol) argv.insert(argv.end(), {"--set", fmt::format("integrator.atol={}", *atol)});
  side.proc = Run(argv, dir / "concord.log");
  if (side.proc.exit_code != 0) return side;
  std::ifstream in(out / "metrics.json");
  const json m = json::parse(in);
  const json& st = m.at("integrator").at("statistics");
  side.integrate_s = st.at("wall_time_s");
  side.rhs = st.at("rhs_evals");
  side.steps = st.at("steps");
  if (st.contains("linear_iterations")) {
    side.lin_iters = st.at("linear_iterations");
    side.prec_evals = st.at("preconditioner_evals");
    side.jac_evals = st.at("jac_evals");
  }
  side.ise = TotalIse(out);
  side.ok = m.at("integrator").at("status") == "ok";
  return side;
}

Side RunPeer(const fs::path& network, double rtol, const fs::path& dir) {
  Side side;
  side.who = "scipy", side.rtol = rtol;
  const std::string script = std::string(CONCORD_SOURCE_DIR) + "/bench/peers/scipy_network.py";
  side.proc = Run({"/usr/bin/python3", script, network.string(), "--rtol", fmt::format("{}", rtol), "--out",
                   (dir / "peer_trajectory.npy").string()},
                  dir / "peer.log");
  if (side.proc.exit_code != 0) return side;
  const std::string text = side.proc.stdout_text;
  const json r = json::parse(text.substr(text.rfind('{')));
  side.ok = r.at("status") == "ok";
  side.integrate_s = r.at("integrate_s");
  side.rhs = r.at("rhs_evals");
  side.ise = r.at("ise_total");
  return side;
}

void Print(const Side& s, int N, double ref) {
  const double err = std::abs(s.ise - ref) / std::abs(ref);
  const std::string krylov =
      s.lin_iters < 0 ? "" : fmt::format("  lin. iters {}, prec. setups {}, Jacobians {}", s.lin_iters, s.prec_evals, s.jac_evals);
  std::printf("  %-8s rtol %-7.0e %9.2f s %8.2f s %9.0f MiB %11ld %9s %10.1f ns  %.1e%s%s\n", s.who.c_str(), s.rtol,
              s.proc.wall_s, s.proc.cpu_s, s.proc.peak_mib, s.rhs, s.steps ? std::to_string(s.steps).c_str() : "-",
              s.rhs ? 1e9 * s.integrate_s / s.rhs / N : NAN, err, krylov.c_str(),
              s.ok ? "" : fmt::format("  (failed, exit {})", s.proc.exit_code).c_str());
  std::fflush(stdout);
}

// The loosest rtol of the ladder within 1e-6 of the reference (the last one tried otherwise).
// With all_rtols, every rtol is run and the loosest that meets the bar is returned.
template <class F>
Side Ladder(F run, int N, double ref, const std::vector<double>& rtols, bool all_rtols = false) {
  Side last, met;
  for (double rtol : rtols) {
    last = run(rtol);
    Print(last, N, ref);
    if (!last.ok) break;
    if (std::abs(last.ise - ref) <= 1e-6 * std::abs(ref)) {
      if (!met.ok) met = last;
      if (!all_rtols) break;
    }
  }
  return met.ok ? met : last;
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++k];
    };
    if (a == "--sizes") {
      o.sizes.clear();
      for (const auto& s : Split(next())) o.sizes.push_back(std::stoi(s));
    } else if (a == "--topologies") {
      o.topologies = Split(next());
    } else if (a == "--no-peer") {
      o.peer = false;
    } else if (a == "--horizon") {
      o.horizon = std::stod(next());
    } else if (a == "--scenario") {
      o.scenario = next();
    } else if (a == "--concord") {
      o.concord = next();
    } else if (a == "--reference") {
      o.reference = std::stod(next());
    } else if (a == "--set") {
      o.sets.push_back(next());
    } else if (a == "--integrator") {
      const auto sets = IntegratorSets(next());
      o.integrator.insert(o.integrator.begin(), sets.begin(), sets.end());
    } else if (a == "--integrator-set") {
      o.integrator.push_back(next());
    } else if (a == "--reference-integrator") {
      o.reference_integrator = IntegratorSets(next());
    } else if (a == "--rtols") {
      o.rtols.clear();
      for (const auto& s : Split(next())) o.rtols.push_back(std::stod(s));
    } else if (a == "--all-rtols") {
      o.all_rtols = true;
    } else if (a == "--plain") {
      o.plain = true;
      o.sizes = {0};
      o.topologies = {"as-written"};
    } else if (a == "--keep") {
      o.keep = next();
    } else {
      throw std::runtime_error("unknown option " + a);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = Parse(argc, argv);
  const fs::path root = o.keep.empty() ? fs::temp_directory_path() / fmt::format("bench_scale_{}", getpid())
                                       : fs::path(o.keep);
  fs::create_directories(root);
  auto spec = [](const std::vector<std::string>& sets) {
    std::string text;
    for (const auto& s : sets) text += (text.empty() ? "" : ", ") + s;
    return text.empty() ? std::string("the scenario's integrator") : text;
  };
  std::printf("bench_scale: %s, the proposed law, concord: %s (reference: %s), scipy: DOP853, the scenario's atol, "
              "output.dt 0.1, every robot's trajectory written, faults off\n",
              o.scenario.c_str(), spec(o.integrator).c_str(), spec(o.reference_integrator).c_str());
  std::map<std::string, std::vector<std::pair<int, double>>> per_step;  // topology -> (N, s per step)
  for (const auto& topo : o.topologies) {
    for (int N : o.sizes) {
      // No faults: the peer integrates the fault-free loop.
      std::vector<std::string> sets = {"faults.enabled=false", "output.dt=0.1"};
      // The whole topology section: the chain takes no k, the others the k = 3 of the issue.
      const std::string k = topo == "chain" || topo == "ring" ? "" : ", k: 3";
      if (!o.plain) sets.insert(sets.end(), {fmt::format("agents.n={}", N), "topology={generator: " + topo + k + "}"});
      if (o.horizon) sets.push_back(fmt::format("horizon={}", *o.horizon));
      sets.insert(sets.end(), o.sets.begin(), o.sets.end());
      if (o.plain) N = concord::LoadScenario(o.scenario, sets).followers();
      const fs::path dir = root / fmt::format("{}_{}", topo, N);
      fs::create_directories(dir);
      std::printf("\n%s, N = %d\n", topo.c_str(), N);
      const Side ref = RunConcord(o, sets, o.reference, dir, o.reference / 100, o.reference_integrator);
      std::printf("  reference: concord rtol %.0e atol %.0e, %.1f s, ISE %.10g%s\n", o.reference, o.reference / 100,
                  ref.proc.wall_s, ref.ise, ref.ok ? "" : " (failed)");
      if (!ref.ok) {
        std::printf("%s\n", ref.proc.stdout_text.c_str());
        continue;
      }
      std::printf("  %-8s %-12s %11s %10s %13s %11s %9s %13s  %s\n", "side", "tolerance", "wall", "CPU", "peak RSS",
                  "RHS evals", "steps", "per RHS/robot", "rel. ISE error");
      const Side c = Ladder([&](double rtol) { return RunConcord(o, sets, rtol, dir, std::nullopt, o.integrator); }, N,
                            ref.ise, o.rtols, o.all_rtols);
      if (c.steps > 0) per_step[topo].push_back({N, c.integrate_s / c.steps});
      if (!o.peer) continue;
      // The same network, expanded, for the peer: gains as concord used them.
      std::vector<std::string> load_sets = sets;
      const fs::path gains = dir / fmt::format("concord_{:.0e}", o.reference) / "gains.yaml";
      const concord::Scenario s =
          concord::LoadScenario(o.scenario, load_sets, fs::exists(gains) ? gains.string() : "");
      concord::bench::WriteNetworkJson(s, (dir / "network.json").string());
      const Side p = Ladder([&](double rtol) { return RunPeer(dir / "network.json", rtol, dir); }, N, ref.ise,
                            {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10});
      if (c.ok && p.ok)
        std::printf("  concord is %.1fx faster (whole process) with %.2fx the peer's peak memory\n",
                    p.proc.wall_s / c.proc.wall_s, c.proc.peak_mib / p.proc.peak_mib);
    }
  }
  std::printf("\nLog-log slope of concord's integration time per step against N:\n");
  for (const auto& [topo, pts] : per_step) {
    if (pts.size() < 2) continue;
    const auto& [n1, t1] = pts.front();
    const auto& [n2, t2] = pts.back();
    std::printf("  %-9s N %d -> %d: %.2f\n", topo.c_str(), n1, n2, std::log(t2 / t1) / std::log(double(n2) / n1));
  }
  if (o.keep.empty()) fs::remove_all(root);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_scale: %s\n", e.what());
  return 2;
}

// concord: parse options, call one Run function per subcommand, map errors to exit codes. The
// names the help offers (laws, integrators, forms, objectives, backends) come from the registries.
#include <csignal>
#include <functional>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "lib/laws/registry.h"
#include "solvers/common/blas_threads.h"
#include "solvers/common/errors.h"
#include "solvers/common/interrupt.h"
#include "solvers/common/names.h"
#include "solvers/ode/integrator.h"
#include "studies/commands/commands.h"
#include "studies/common/interrupt.h"
#include "studies/common/output_dir.h"
#include "synthesis/enums.h"
#include "synthesis/request.h"

namespace {

// Paths on the command line: UTF-8 in every form concord writes them (docs/errors.md, utf8-*).
const CLI::Validator kUtf8Path(
    [](std::string& path) { return concord::WhyNotUtf8Path(path); }, "", "utf8-path");


std::string Alternatives(const std::vector<std::string>& names) { return concord::JoinNames(names, " | "); }

constexpr const char* kOutHelp = "Output folder (must not exist, unless --force)";

// Every command refuses a request whose estimated peak memory is above the limit (exit 2).
void AddMaxMemory(CLI::App* c, std::string& max_memory) {
  c->add_option("--max-memory", max_memory,
                "Memory limit for the request's estimated peak: SIZE (e.g. 512M, 4G) or none (default: half of the "
                "available memory)");
}

// simulate, verify, reproduce and sweep refuse a request whose estimated output is above the free
// space of --out's filesystem (exit 2).
void AddMaxDisk(CLI::App* c, std::string& max_disk) {
  c->add_option("--max-disk", max_disk,
                "Disk limit for the request's estimated output: SIZE (e.g. 512M, 4G) or none (default: the free "
                "space of --out's filesystem)");
}

// A subcommand and what runs it once the command line is parsed.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// The named flags are kept as text and become --set assignments, applied after the explicit ones,
// so the scenario's validation (numbers, NaN, ranges) applies to them exactly as to the file.
struct SimulationFlags {
  std::string law, integrator, rtol, atol, step;
  void Add(CLI::App* app, std::vector<std::string>& sets) {
    app->add_option("--set", sets, "Override a scenario key: KEY=VALUE (repeatable), e.g. law.r=5");
    app->add_option("--law", law, "Control law: " + Alternatives(concord::LawNames()) + " (= --set law.name=...)");
    app->add_option("--integrator", integrator,
                    Alternatives(concord::ode::IntegratorNames()) + " (= --set integrator.name=...)");
    app->add_option("--rtol", rtol, "Relative tolerance (= --set integrator.rtol=...)");
    app->add_option("--atol", atol, "Absolute tolerance (= --set integrator.atol=...)");
    app->add_option("--step", step, "Step of the fixed-step methods, s (= --set integrator.step=...)");
  }
  void AppendTo(std::vector<std::string>& sets) const {
    const std::pair<const char*, const std::string*> named[] = {
        {"law.name", &law}, {"integrator.name", &integrator}, {"integrator.rtol", &rtol},
        {"integrator.atol", &atol}, {"integrator.step", &step}};
    for (const auto& [key, value] : named)
      if (!value->empty()) sets.push_back(std::string(key) + "=" + *value);
  }
};

Command AddSimulate(CLI::App& app) {
  auto o = std::make_shared<concord::SimulateOptions>();
  auto flags = std::make_shared<SimulationFlags>();
  auto no_plots = std::make_shared<bool>(false);
  auto* c = app.add_subcommand("simulate", "Simulate a scenario's closed loop");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required()->check(kUtf8Path);
  c->add_option("--out", o->out, kOutHelp)->required()->check(kUtf8Path);
  c->add_option("--gains", o->gains, "Gains file replacing the scenario's")->check(kUtf8Path);
  c->add_flag("--force", o->force, "Replace an existing output folder");
  AddMaxMemory(c, o->max_memory);
  AddMaxDisk(c, o->max_disk);
  c->add_flag("--no-plots", *no_plots, "Skip the SVG plots");
  flags->Add(c, o->sets);
  return {c, [=] {
            flags->AppendTo(o->sets);
            o->plots = !*no_plots;
            return concord::RunSimulate(*o);
          }};
}

Command AddReproduce(CLI::App& app) {
  auto o = std::make_shared<concord::ReproduceOptions>();
  auto no_plots = std::make_shared<bool>(false);
  auto* c = app.add_subcommand("reproduce", "Reproduce the paper's tables, figures and claims beside the paper");
  c->add_option("what", o->what, "table2 | table3 | figures | all (default: all)")
      ->check(CLI::IsMember({"table2", "table3", "figures", "all"}));
  c->add_option("--out", o->out, kOutHelp)->required()->check(kUtf8Path);
  c->add_option("--scenario", o->scenario, "Base scenario (default: data/paper/scenario.yaml)")->check(kUtf8Path);
  c->add_option("--set", o->sets, "Override a scenario key in every run: KEY=VALUE");
  c->add_flag("--force", o->force, "Replace an existing output folder");
  AddMaxMemory(c, o->max_memory);
  AddMaxDisk(c, o->max_disk);
  c->add_flag("--no-plots", *no_plots, "Skip the SVG plots");
  return {c, [=] {
            o->plots = !*no_plots;
            return concord::RunReproduce(*o);
          }};
}

Command AddSynth(CLI::App& app) {
  namespace syn = concord::synthesis;
  auto o = std::make_shared<concord::SynthCommandOptions>();
  auto* c = app.add_subcommand("synth", "Synthesise P_i, K_i, Gamma_i per robot by optimisation, certified");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required()->check(kUtf8Path);
  c->add_option("--out", o->out, kOutHelp)->required()->check(kUtf8Path);
  c->add_option("--form", o->form, "form8 (A P + P A^T - 2 B B^T < -Q) | proof (A^T P + P A - 2 P B B^T P < -Q)");
  c->add_option("--objective", o->objective, Alternatives(syn::ObjectiveNames()));
  c->add_option("--qmin", o->qmin, "Required lambda_min(Q) (Q = qmin I); the floor for max-rate");
  c->add_option("--epsilon", o->epsilon, "Margin of the strict inequalities");
  c->add_flag("--normalise", o->normalise, "max-qmin with lambda_max(P) <= 1");
  auto backends = syn::BackendFamilies();
  backends.push_back("all");
  c->add_option("--backend", o->backend, Alternatives(backends));
  c->add_option("--algorithm", o->algorithm, "nlopt algorithm: " + Alternatives(syn::NloptAlgorithms()));
  c->add_option("--gain-convention", o->gain_convention, "paper (K = -B^T P) | inverse (K = -B^T P^-1)");
  c->add_option("--robots", o->robots, "Robots to synthesise (default: all), e.g. --robots 1,2")->delimiter(',');
  c->add_option("--jobs", o->jobs, "Threads for the per-robot solves (Ipopt's stay one at a time); same outputs for any")
      ->check(CLI::Range(1, 256));
  c->add_option("--set", o->sets, "Override a scenario key: KEY=VALUE");
  c->add_flag("--force", o->force, "Replace an existing output folder");
  c->add_option("--export-sdpa", o->export_sdpa,
                "Also write each robot's SDP (as --backend sdpa poses it) to DIR/robot_ID_FORM_OBJECTIVE.dat-s, "
                "SDPA's sparse format")
      ->check(kUtf8Path);
  AddMaxMemory(c, o->max_memory);
  return {c, [=] { return concord::RunSynth(*o); }};
}

Command AddVerify(CLI::App& app) {
  auto o = std::make_shared<concord::VerifyOptions>();
  auto law = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "verify", "Check the conditions of Theorem 1 for given gains (static, and V-dot along a simulation)");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required()->check(kUtf8Path);
  c->add_option("--out", o->out, kOutHelp)->required()->check(kUtf8Path);
  c->add_option("--gains", o->gains, "Gains file replacing the scenario's")->check(kUtf8Path);
  c->add_option("--law", *law, "Control law (= --set law.name=...)");
  c->add_option("--set", o->sets, "Override a scenario key: KEY=VALUE");
  c->add_flag("--strict", o->strict, "Exit 1 when a condition fails");
  c->add_flag("--force", o->force, "Replace an existing output folder");
  AddMaxMemory(c, o->max_memory);
  AddMaxDisk(c, o->max_disk);
  return {c, [=] {
            if (!law->empty()) o->sets.push_back("law.name=" + *law);
            return concord::RunVerify(*o);
          }};
}

Command AddSweep(CLI::App& app) {
  auto o = std::make_shared<concord::SweepOptions>();
  auto no_plots = std::make_shared<bool>(false);
  auto* c = app.add_subcommand(
      "sweep", "Run every point of a sweep spec (threads, MPI ranks under mpirun), resumable; results.csv, heat maps");
  c->add_option("spec", o->spec, "Sweep spec YAML file")->required()->check(kUtf8Path);
  c->add_option("--out", o->out, kOutHelp)->required()->check(kUtf8Path);
  c->add_option("--jobs,-j", o->jobs, "Points in parallel threads (per MPI rank)");
  c->add_flag("--resume", o->resume, "Continue the interrupted sweep of --out (its journal beside it)");
  c->add_flag("--force", o->force, "Replace an existing output folder; without --resume, discard an interrupted sweep");
  AddMaxMemory(c, o->max_memory);
  AddMaxDisk(c, o->max_disk);
  c->add_flag("--no-plots", *no_plots, "Skip the SVG heat maps");
  c->add_flag("--quiet", o->quiet, "No progress and no summary line");
  return {c, [=] {
            o->plots = !*no_plots;
            return concord::RunSweep(*o);
          }};
}

}  // namespace

int main(int argc, char** argv) {
  concord::UseOneBlasThreadUnlessSet();  // before any BLAS call (solvers/common/blas_threads.h)
  CLI::App app{"concord: distributed adaptive consensus with fault compensation for heterogeneous "
               "robot platoons"};
  app.require_subcommand(0, 1);
  bool version = false, list = false;
  app.add_flag("--version", version, "Print concord's version and its solvers' versions");
  app.add_flag("--list", list, "Print every registered law, integrator, synthesis backend, topology and check");
  const std::vector<Command> commands = {AddSimulate(app), AddReproduce(app), AddSynth(app), AddVerify(app),
                                         AddSweep(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  concord::InstallInterruptHandlers();
  try {
    if (version) {
      std::cout << concord::VersionText();
      return 0;
    }
    if (list) return concord::RunList(std::cout);
    for (const auto& c : commands)
      if (*c.app) return c.run();
    std::cout << app.help();
    return 2;
  } catch (const concord::Interrupted& e) {  // the stack unwound: no DIR, no temporary folder
    std::cerr << "concord: stopped by " << (e.signal() == SIGINT ? "SIGINT" : "SIGTERM")
              << ": no output was written (a sweep keeps its journal: --resume continues it)\n";
    return e.exit_code();
  } catch (const std::exception& e) {  // IoError 1, InputError 2, anything else 3 (ExitCode)
    const int code = concord::ExitCode(e);
    std::cerr << (code == 3 ? "concord: internal error: " : "concord: error: ") << e.what() << "\n";
    return code;
  }
}

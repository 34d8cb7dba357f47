// concord: parse options, call one Run function per subcommand, map errors to exit codes.
#include <iostream>

#include <CLI/CLI.hpp>

#include "solvers/common/errors.h"
#include "studies/commands/commands.h"

namespace {

// The named flags are kept as text and become --set assignments, so the scenario's validation
// (numbers, NaN, ranges) applies to them exactly as to the file.
void AddSimulationFlags(CLI::App* app, std::vector<std::string>& sets, std::string& law,
                        std::string& integrator, std::string& rtol, std::string& atol, std::string& step) {
  app->add_option("--set", sets, "Override a scenario key: KEY=VALUE (repeatable), e.g. law.r=5");
  app->add_option("--law", law, "Control law: proposed | lv | hu | none (= --set law.name=...)");
  app->add_option("--integrator", integrator,
                  "cvode-bdf | cvode-adams | dopri5 | euler | rk4 (= --set integrator.name=...)");
  app->add_option("--rtol", rtol, "Relative tolerance (= --set integrator.rtol=...)");
  app->add_option("--atol", atol, "Absolute tolerance (= --set integrator.atol=...)");
  app->add_option("--step", step, "Step of the fixed-step methods, s (= --set integrator.step=...)");
}

// Named flags are --set assignments, applied after the explicit --set ones.
void AppendFlagSets(std::vector<std::string>& sets, const std::string& law, const std::string& integrator,
                    const std::string& rtol, const std::string& atol, const std::string& step) {
  if (!law.empty()) sets.push_back("law.name=" + law);
  if (!integrator.empty()) sets.push_back("integrator.name=" + integrator);
  if (!rtol.empty()) sets.push_back("integrator.rtol=" + rtol);
  if (!atol.empty()) sets.push_back("integrator.atol=" + atol);
  if (!step.empty()) sets.push_back("integrator.step=" + step);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"concord: distributed adaptive consensus with fault compensation for heterogeneous "
               "robot platoons"};
  app.require_subcommand(0, 1);
  bool version = false;
  app.add_flag("--version", version, "Print concord's version and its solvers' versions");

  concord::SimulateOptions sim;
  std::string sim_law, sim_integrator;
  std::string sim_rtol, sim_atol, sim_step;
  bool sim_no_plots = false;
  auto* simulate = app.add_subcommand("simulate", "Simulate a scenario's closed loop");
  simulate->add_option("scenario", sim.scenario, "Scenario YAML file")->required();
  simulate->add_option("--out", sim.out, "Output folder (must not exist, unless --force)")->required();
  simulate->add_option("--gains", sim.gains, "Gains file replacing the scenario's");
  simulate->add_flag("--force", sim.force, "Replace an existing output folder");
  simulate->add_flag("--no-plots", sim_no_plots, "Skip the SVG plots");
  AddSimulationFlags(simulate, sim.sets, sim_law, sim_integrator, sim_rtol, sim_atol, sim_step);

  concord::ReproduceOptions rep;
  bool rep_no_plots = false;
  auto* reproduce = app.add_subcommand("reproduce", "Reproduce the paper's tables, figures and claims beside the paper");
  reproduce->add_option("what", rep.what, "table2 | table3 | figures | all (default: all)")
      ->check(CLI::IsMember({"table2", "table3", "figures", "all"}));
  reproduce->add_option("--out", rep.out, "Output folder (must not exist, unless --force)")->required();
  reproduce->add_option("--scenario", rep.scenario, "Base scenario (default: data/paper/scenario.yaml)");
  reproduce->add_option("--set", rep.sets, "Override a scenario key in every run: KEY=VALUE");
  reproduce->add_flag("--force", rep.force, "Replace an existing output folder");
  reproduce->add_flag("--no-plots", rep_no_plots, "Skip the SVG plots");

  concord::SynthCommandOptions syn;
  auto* synth = app.add_subcommand("synth", "Synthesise P_i, K_i, Gamma_i per robot by optimisation, certified");
  synth->add_option("scenario", syn.scenario, "Scenario YAML file")->required();
  synth->add_option("--out", syn.out, "Output folder (must not exist, unless --force)")->required();
  synth->add_option("--form", syn.form, "form8 (A P + P A^T - 2 B B^T < -Q) | proof (A^T P + P A - 2 P B B^T P < -Q)");
  synth->add_option("--objective", syn.objective, "feasible | max-qmin | max-rate | min-trace | min-cond");
  synth->add_option("--qmin", syn.qmin, "Required lambda_min(Q) (Q = qmin I); the floor for max-rate");
  synth->add_option("--epsilon", syn.epsilon, "Margin of the strict inequalities");
  synth->add_flag("--normalise", syn.normalise, "max-qmin with lambda_max(P) <= 1");
  synth->add_option("--backend", syn.backend, "ipopt | nlopt | care | all");
  synth->add_option("--algorithm", syn.algorithm, "nlopt algorithm: slsqp | mma | cobyla");
  synth->add_option("--gain-convention", syn.gain_convention, "paper (K = -B^T P) | inverse (K = -B^T P^-1)");
  synth->add_option("--robots", syn.robots, "Robots to synthesise (default: all), e.g. --robots 1,2")->delimiter(',');
  synth->add_option("--set", syn.sets, "Override a scenario key: KEY=VALUE");
  synth->add_flag("--force", syn.force, "Replace an existing output folder");

  concord::VerifyOptions ver;
  std::string ver_law;
  auto* verify = app.add_subcommand("verify", "Check the conditions of Theorem 1 for given gains (static, and V-dot along a simulation)");
  verify->add_option("scenario", ver.scenario, "Scenario YAML file")->required();
  verify->add_option("--out", ver.out, "Output folder (must not exist, unless --force)")->required();
  verify->add_option("--gains", ver.gains, "Gains file replacing the scenario's");
  verify->add_option("--law", ver_law, "Control law (= --set law.name=...)");
  verify->add_option("--set", ver.sets, "Override a scenario key: KEY=VALUE");
  verify->add_flag("--strict", ver.strict, "Exit 1 when a condition fails");
  verify->add_flag("--force", ver.force, "Replace an existing output folder");

  concord::SweepOptions swp;
  bool swp_no_plots = false;
  auto* sweep = app.add_subcommand(
      "sweep", "Run every point of a sweep spec (threads, MPI ranks under mpirun), resumable; results.csv, heat maps");
  sweep->add_option("spec", swp.spec, "Sweep spec YAML file")->required();
  sweep->add_option("--out", swp.out, "Output folder (must not exist, unless --force)")->required();
  sweep->add_option("--jobs,-j", swp.jobs, "Points in parallel threads (per MPI rank)");
  sweep->add_flag("--resume", swp.resume, "Continue the interrupted sweep of --out (its journal beside it)");
  sweep->add_flag("--force", swp.force, "Replace an existing output folder; without --resume, discard an interrupted sweep");
  sweep->add_flag("--no-plots", swp_no_plots, "Skip the SVG heat maps");
  sweep->add_flag("--quiet", swp.quiet, "No progress and no summary line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (version) {
      std::cout << concord::VersionText();
      return 0;
    }
    if (*simulate) {
      AppendFlagSets(sim.sets, sim_law, sim_integrator, sim_rtol, sim_atol, sim_step);
      sim.plots = !sim_no_plots;
      return concord::RunSimulate(sim);
    }
    if (*synth) return concord::RunSynth(syn);
    if (*verify) {
      if (!ver_law.empty()) ver.sets.push_back("law.name=" + ver_law);
      return concord::RunVerify(ver);
    }
    if (*reproduce) {
      rep.plots = !rep_no_plots;
      return concord::RunReproduce(rep);
    }
    if (*sweep) {
      swp.plots = !swp_no_plots;
      return concord::RunSweep(swp);
    }
    std::cout << app.help();
    return 2;
  } catch (const std::exception& e) {
    const int code = concord::ExitCode(e);
    std::cerr << (code == 2 ? "concord: error: " : "concord: internal error: ") << e.what() << "\n";
    return code;
  }
}

// concord: parse options, call one Run function per subcommand, map errors to exit codes.
#include <iostream>

#include <CLI/CLI.hpp>

#include "lib/errors.h"
#include "studies/commands.h"

namespace {

void AddSimulationFlags(CLI::App* app, std::vector<std::string>& sets, std::string& law,
                        std::string& integrator, double& rtol, double& atol, double& step) {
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
                    double rtol, double atol, double step) {
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  };
  if (!law.empty()) sets.push_back("law.name=" + law);
  if (!integrator.empty()) sets.push_back("integrator.name=" + integrator);
  if (rtol == rtol) sets.push_back("integrator.rtol=" + num(rtol));
  if (atol == atol) sets.push_back("integrator.atol=" + num(atol));
  if (step == step) sets.push_back("integrator.step=" + num(step));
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
  double sim_rtol = NAN, sim_atol = NAN, sim_step = NAN;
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
  auto* reproduce = app.add_subcommand("reproduce", "Reproduce the paper's tables beside the paper");
  reproduce->add_option("what", rep.what, "table2")->check(CLI::IsMember({"table2"}));
  reproduce->add_option("--out", rep.out, "Output folder (must not exist, unless --force)")->required();
  reproduce->add_option("--scenario", rep.scenario, "Base scenario (default: data/paper/scenario.yaml)");
  reproduce->add_option("--set", rep.sets, "Override a scenario key in every run: KEY=VALUE");
  reproduce->add_flag("--force", rep.force, "Replace an existing output folder");
  reproduce->add_flag("--no-plots", rep_no_plots, "Skip the SVG plots");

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
    if (*reproduce) {
      rep.plots = !rep_no_plots;
      return concord::RunReproduce(rep);
    }
    std::cout << app.help();
    return 2;
  } catch (const concord::InputError& e) {
    std::cerr << "concord: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "concord: internal error: " << e.what() << "\n";
    return 3;
  }
}

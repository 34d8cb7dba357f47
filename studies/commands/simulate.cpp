#include <iostream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/network/simulation.h"
#include "solvers/versions.h"
#include "studies/commands/commands.h"
#include "studies/common/common.h"
#include "studies/common/load_scenario.h"
#include "studies/common/output_dir.h"
#include "studies/common/progress.h"
#include "studies/common/resources.h"
#include "studies/common/warnings.h"
#include "studies/report/plots.h"
#include "studies/common/simulate_outputs.h"

namespace concord {

std::string VersionText() {
  const SolverVersions v = GetSolverVersions();
  return fmt::format("concord {}\nSUNDIALS {}\nIpopt {}\nNLopt {}\nEigen {}\n", ConcordVersion(),
                     v.sundials, v.ipopt, v.nlopt, v.eigen);
}

namespace {

void PrintMetrics(const Scenario& s, const SimulationResult& r) {
  std::cout << fmt::format("simulate: law {}, integrator {}: {} at t = {} ({} steps, {} RHS evaluations, {:.3f} s)\n",
                           s.law.name, s.integrator.name, ode::ToString(r.integration.status), r.integration.t_reached,
                           r.integration.stats.steps, r.integration.stats.rhs_evals, r.integration.stats.wall_time_s);
  std::cout << fmt::format("{:>6} {:>14} {:>14} {:>14} {:>12}\n", "robot", "ISE", "IAE", "energy", "peak |u|");
  for (const auto& m : r.robots)
    std::cout << fmt::format("{:>6} {:>14.6g} {:>14.6g} {:>14.6g} {:>12.6g}\n", m.id, m.ise, m.iae, m.energy, m.peak_u);
}

// Withdrawals and planned edits change who follows whom: say so beside the numbers.
void PrintEvents(const EventLog& ev) {
  if (ev.options.enabled)
    std::cout << (ev.armed_at ? fmt::format("isolation: armed at t = {:.4f} s (every follower in the band from {:.4f} s)\n",
                                            *ev.armed_at, ev.converged_at.value_or(0.0))
                              : std::string("isolation: never armed (the followers never were all inside the band for the dwell)\n"));
  for (const auto& iso : ev.isolations) {
    std::string lost;
    for (int j : iso.unreachable) lost += (lost.empty() ? "" : ", ") + std::to_string(j);
    std::cout << fmt::format("isolation: robot {} withdrew at t = {:.6f} s (signal {:.4g} >= threshold {:.4g}){}\n",
                             iso.robot, iso.t, iso.signal, iso.threshold,
                             iso.spanning_tree ? "" : "; the leader no longer reaches robots " + lost);
  }
  for (const auto& e : ev.edits) {
    std::string applied;
    for (const auto& a : e.applied) applied += (applied.empty() ? "" : ", ") + a;
    std::cout << fmt::format("topology edit at t = {}: {}{}\n", e.t, applied.empty() ? "nothing applied" : applied,
                             e.spanning_tree ? "" : " (spanning tree lost)");
  }
}

}  // namespace

int RunSimulate(const SimulateOptions& o) {
  // Validate everything the user gave before any output exists.
  // The memory the request implies is checked before the gains are designed (the first work).
  const MemoryLimit limit = UseMaxMemory(o.max_memory);
  Scenario s = LoadScenario(o.scenario, o.sets, LoadOptions{o.gains, false});
  CheckMemory("simulate", EstimateSimulateCommand(s), limit);
  // The trajectory is streamed (the memory limit cannot stop it): bound the bytes written too.
  CheckDisk("simulate", EstimateSimulateOutput(s, o.plots), ParseMaxDisk(o.max_disk, o.out), s);
  SynthesiseScenarioGains(s);
  if (o.plots && !GnuplotAvailable())
    throw InputError("--plots", "", "gnuplot is not installed (scripts/setup.sh installs gnuplot-nox); pass --no-plots to skip plots");
  OutputDir out(o.out, o.force, "simulate");
  PrintWarnings(s.warnings);
  // The trajectory file is written while the run integrates; the rest once it is done.
  StreamedOutputs files(out.path(), s, o.plots);
  SimulationOptions options = files.Options();
  RunProgress progress("simulate", s.horizon);
  options.sinks.push_back(&progress);
  const SimulationResult r = Simulate(s, options);
  progress.Finish();
  files.Finish(r);
  out.Commit();
  if (!o.quiet) {
    PrintMetrics(s, r);
    PrintEvents(r.events);
    std::cout << "outputs: " << out.final_path().string() << "\n";
  }
  if (!r.ok()) {
    std::cerr << "concord: simulation stopped early: " << r.integration.message << "\n";
    return 1;
  }
  return 0;
}

}  // namespace concord

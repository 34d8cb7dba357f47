// Work-precision of the integrators on the paper scenario (proposed law, 100 s), noise off and
// on: wall time (median of repeats), RHS evaluations and the error in ISE against CVODE BDF at
// rtol 1e-12. Prints figures; asserts nothing about speed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/scenario/scenario.h"
#include "lib/network/simulation.h"

using namespace concord;

namespace {

struct Point {
  std::string integrator, setting;
  double wall = 0.0, error = 0.0;
  long rhs = 0, steps = 0;
  bool ok = true;
};

double IseError(const SimulationResult& r, const SimulationResult& ref) {
  double e = 0.0;
  for (std::size_t i = 0; i < r.robots.size(); ++i)
    e = std::max(e, std::abs(r.robots[i].ise - ref.robots[i].ise) / std::abs(ref.robots[i].ise));
  return e;
}

Point Measure(const std::string& scenario, std::vector<std::string> sets, const SimulationResult& ref,
              int repeats, const std::string& integrator, const std::string& setting) {
  sets.push_back("integrator.name=" + integrator);
  const Scenario s = LoadScenario(scenario, sets);
  std::vector<double> walls;
  Point p{integrator, setting};
  for (int k = 0; k < repeats; ++k) {
    const SimulationResult r = Simulate(s);
    walls.push_back(r.integration.stats.wall_time_s);
    p.rhs = r.integration.stats.rhs_evals;
    p.steps = r.integration.stats.steps;
    p.ok = r.ok();
    p.error = r.ok() ? IseError(r, ref) : NAN;
  }
  std::sort(walls.begin(), walls.end());
  p.wall = walls[walls.size() / 2];
  std::printf("  %-12s %-14s %10.3f s %12ld %10ld   %.2e%s\n", integrator.c_str(), setting.c_str(), p.wall,
              p.rhs, p.steps, p.error, p.ok ? "" : "  (failed)");
  std::fflush(stdout);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const int repeats = quick ? 1 : 3;
  const std::string scenario = std::string(CONCORD_SOURCE_DIR) + "/data/paper/scenario.yaml";
  for (const bool noise : {false, true}) {
    std::vector<std::string> base;
    if (!noise) base.push_back("faults.noise_sigma=0");
    std::printf("\nPaper scenario, proposed law, 100 s, noise %s%s\n", noise ? "on" : "off",
                noise ? " (a discontinuity every 0.001 s in 40..80 s)" : "");
    std::vector<std::string> rs = base;
    rs.insert(rs.end(), {"integrator.rtol=1e-12", "integrator.atol=1e-14"});
    const SimulationResult ref = Simulate(LoadScenario(scenario, rs));
    std::printf("  reference: cvode-bdf rtol 1e-12, %.1f s, status %s\n", ref.integration.stats.wall_time_s,
                ode::ToString(ref.integration.status).c_str());
    std::printf("  %-12s %-14s %12s %12s %10s   %s\n", "integrator", "setting", "wall", "RHS evals", "steps",
                "max rel. ISE error");
    std::vector<Point> points;
    for (const std::string name : {"cvode-bdf", "cvode-adams", "dopri5"})
      for (double rtol : quick ? std::vector<double>{1e-6, 1e-9} : std::vector<double>{1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
        std::vector<std::string> sets = base;
        sets.push_back(fmt::format("integrator.rtol={}", rtol));
        sets.push_back(fmt::format("integrator.atol={}", rtol * 1e-2));
        points.push_back(Measure(scenario, sets, ref, repeats, name, fmt::format("rtol {:.0e}", rtol)));
      }
    for (const std::string name : {"rk4", "euler"})
      for (double h : name == std::string("rk4") ? std::vector<double>{4e-3, 2e-3, 1e-3, 5e-4}
                                                 : (quick ? std::vector<double>{1e-3, 1e-4}
                                                          : std::vector<double>{1e-3, 3e-4, 1e-4, 3e-5})) {
        // rk4's steps stay aligned to the noise grid (0.001 s is a multiple of each step).
        std::vector<std::string> sets = base;
        sets.push_back(fmt::format("integrator.step={}", h));
        points.push_back(Measure(scenario, sets, ref, repeats, name, fmt::format("step {:.0e}", h)));
      }
    // The cheapest run of each integrator with an ISE error of 1e-6 or better.
    std::printf("  at a max relative ISE error <= 1e-6:\n");
    double cvode = NAN;
    for (const std::string name : {"cvode-bdf", "cvode-adams", "dopri5", "rk4", "euler"}) {
      double best = INFINITY;
      for (const auto& p : points)
        if (p.integrator == name && p.ok && p.error <= 1e-6) best = std::min(best, p.wall);
      if (name == std::string("cvode-bdf")) cvode = best;
      if (std::isfinite(best)) {
        std::printf("    %-12s %10.3f s (measured)\n", name.c_str(), best);
      } else if (name == std::string("euler")) {
        // First order: error ~ C h. Extrapolate from the smallest measured step.
        const Point* last = nullptr;
        for (const auto& p : points)
          if (p.integrator == name && p.ok) last = &p;
        if (last) {
          const double factor = last->error / 1e-6;
          std::printf("    %-12s %10.3g s (extrapolated: error %.2e at the smallest step, first order: "
                      "%.3gx more steps needed)\n", name.c_str(), last->wall * factor, last->error, factor);
          if (std::isfinite(cvode))
            std::printf("    cvode-bdf is %.3gx faster than euler at this accuracy\n", last->wall * factor / cvode);
        }
      } else {
        std::printf("    %-12s not reached in the settings measured\n", name.c_str());
      }
    }
  }
  return 0;
}

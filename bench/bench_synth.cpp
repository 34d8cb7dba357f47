// Synthesis timings: per robot, backend, form and objective on the paper's five robots (median of
// several runs), and 1,000 random heterogeneous double-integrator robots with Ipopt (proof
// min-trace and form8 feasible), on one core. Prints figures and whether each goal is met; asserts
// nothing. `--quick`: 3 runs per case and 100 random robots.
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lib/model/agent.h"
#include "synthesis/synthesis.h"

namespace {

using concord::synthesis::AgentResult;
using concord::synthesis::SynthOptions;
using Clock = std::chrono::steady_clock;

constexpr double kGoalPerRobotS = 0.020;  // Ipopt, one 4x4 robot
constexpr double kGoalThousandS = 20.0;   // Ipopt, 1,000 robots

// A request each form can meet (form8 admits lambda_min(Q) < 2 / (1 + m^2) only).
SynthOptions Case(const std::string& backend, const std::string& form, const std::string& c, double m) {
  SynthOptions o;
  o.backend = backend;
  o.form = concord::synthesis::ParseForm(form);
  o.objective = concord::synthesis::ParseObjective(c.substr(0, c.find('/')));
  o.normalise = c.find("/normalised") != std::string::npos;
  o.qmin = form == "form8" ? 0.5 * 2.0 / (1.0 + m * m) : 1.0;
  return o;
}

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  for (int k = 1; k < argc; ++k) quick |= std::strcmp(argv[k], "--quick") == 0;
  // One core: pin the process (Ipopt's solves are sequential anyway).
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(0, &set);
  const bool pinned = sched_setaffinity(0, sizeof(set), &set) == 0;
  const int runs = quick ? 3 : 7;
  const int randoms = quick ? 100 : 1000;
  std::cout << fmt::format("bench_synth: {} runs per case (median), pinned to one core: {}\n\n", runs,
                           pinned ? "yes" : "no (sched_setaffinity failed)");

  const std::vector<double> masses = {0.2, 10.0, 2.0, 0.5, 0.5};
  const std::vector<std::string> cases = {"feasible", "max-qmin", "max-qmin/normalised", "max-rate", "min-trace",
                                          "min-cond"};
  double worst_ipopt = 0.0;
  std::string worst_ipopt_case;
  std::cout << fmt::format("{:<6} {:<20} {:<5} {:<6} {:<13} {:<10} {:>16} {:>12}\n", "form", "objective", "robot",
                           "mass", "backend", "status", "objective", "median ms");
  for (const std::string form : {"form8", "proof"})
    for (const auto& c : cases)
      for (std::size_t k = 0; k < masses.size(); ++k)
        for (const std::string b : {"ipopt", "nlopt/slsqp", "nlopt/cobyla", "care"}) {
          const SynthOptions o = Case(b, form, c, masses[k]);
          if (!concord::synthesis::Supports(b, o.form, o.objective)) continue;
          const concord::Agent ag = concord::DoubleIntegratorAgent(static_cast<int>(k) + 1, masses[k]);
          std::vector<double> t;
          AgentResult r;
          for (int i = 0; i < runs; ++i) {
            const auto t0 = Clock::now();
            r = concord::synthesis::SynthesizeAgent(ag.id, ag.A, ag.B, o);
            t.push_back(Seconds(t0));
          }
          const double med = Median(t);
          // Analytic answers (unbounded) take no solve; they are not the solver's time.
          if (b == "ipopt" && r.status != concord::synthesis::Status::kUnbounded && med > worst_ipopt) {
            worst_ipopt = med;
            worst_ipopt_case = fmt::format("{} {} robot {}", form, c, ag.id);
          }
          std::cout << fmt::format("{:<6} {:<20} {:<5} {:<6g} {:<13} {:<10} {:>16.10g} {:>12.3f}\n", form, c, ag.id,
                                   masses[k], b, r.status, r.objective, 1e3 * med);
        }
  std::cout << fmt::format("\nIpopt, paper robots: slowest median {:.2f} ms ({}); goal <= {:.0f} ms per robot: {}\n\n",
                           1e3 * worst_ipopt, worst_ipopt_case, 1e3 * kGoalPerRobotS,
                           worst_ipopt <= kGoalPerRobotS ? "met" : "NOT met");

  // Random heterogeneous robots, masses log-uniform in [0.1, 10], fixed seed.
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> u(std::log(0.1), std::log(10.0));
  std::vector<double> random_masses(randoms);
  for (auto& m : random_masses) m = std::exp(u(rng));
  for (const auto& [form, objective] : std::vector<std::pair<std::string, std::string>>{{"proof", "min-trace"},
                                                                                          {"form8", "feasible"}}) {
    int certified = 0;
    double slowest = 0.0;
    const auto t0 = Clock::now();
    for (int k = 0; k < randoms; ++k) {
      const concord::Agent ag = concord::DoubleIntegratorAgent(k + 1, random_masses[k]);
      const auto t1 = Clock::now();
      const AgentResult r = concord::synthesis::SynthesizeAgent(ag.id, ag.A, ag.B,
                                                                Case("ipopt", form, objective, random_masses[k]));
      slowest = std::max(slowest, Seconds(t1));
      certified += concord::synthesis::Usable(r);
    }
    const double total = Seconds(t0);
    const double per = total / randoms;
    std::cout << fmt::format(
        "Ipopt {} {}, {} random robots: total {:.3f} s, {:.2f} ms per robot (slowest {:.2f} ms), {} certified\n", form,
        objective, randoms, total, 1e3 * per, 1e3 * slowest, certified);
    std::cout << fmt::format("  goal <= {:.0f} ms per robot: {}; goal <= {:.0f} s for 1,000 robots: {}{}\n",
                             1e3 * kGoalPerRobotS, per <= kGoalPerRobotS ? "met" : "NOT met", kGoalThousandS,
                             per * 1000 <= kGoalThousandS ? "met" : "NOT met",
                             randoms == 1000 ? "" : " (extrapolated from the per-robot time)");
  }
  return 0;
}

// The sdpa backend's time per robot (issue 12's goal: at most 2 ms per 4x4 robot SDP): every SDP
// objective of both forms on the paper's five robots (median of several runs) and on 1,000 random
// heterogeneous double-integrator robots (masses log-uniform in [0.1, 10], fixed seed), one
// thread. The time is SynthesizeAgent's whole solve (posing, SDPA, certificate). Prints figures;
// asserts nothing. `--quick`: 3 runs per case and 100 random robots.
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

constexpr double kGoalPerRobotS = 0.002;

SynthOptions Case(const std::string& form, const std::string& c, double m) {
  SynthOptions o;
  o.backend = "sdpa";
  o.form = concord::synthesis::ParseForm(form);
  o.objective = concord::synthesis::ParseObjective(c.substr(0, c.find('/')));
  o.normalise = c.find("/normalised") != std::string::npos;
  o.qmin = form == "form8" ? 0.5 * 2.0 / (1.0 + m * m) : 1.0;
  return o;
}

double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The SDP requests: form (8) every objective, the proof form's three SDPs.
const std::vector<std::pair<std::string, std::string>> kSdps = {
    {"form8", "feasible"},  {"form8", "min-trace"}, {"form8", "max-qmin"},         {"form8", "max-qmin/normalised"},
    {"form8", "max-rate"},  {"form8", "min-cond"},  {"proof", "feasible"},         {"proof", "min-trace"},
    {"proof", "max-qmin/normalised"}};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int runs = quick ? 3 : 9, randoms = quick ? 100 : 1000;
  const std::vector<double> masses = {0.2, 10.0, 2.0, 0.5, 0.5};
  fmt::print("sdpa on the paper's robots (median of {} runs, ms per robot; goal {:g} ms)\n", runs, 1e3 * kGoalPerRobotS);
  fmt::print("{:<6} {:<20} {:>6} {:<10} {:>14} {:>6} {:>9}\n", "form", "objective", "mass", "status", "objective",
             "iter", "ms");
  for (const auto& [form, c] : kSdps)
    for (double m : masses) {
      const concord::Agent ag = concord::DoubleIntegratorAgent(1, m);
      std::vector<double> t;
      AgentResult r;
      for (int k = 0; k < runs; ++k) {
        const auto t0 = Clock::now();
        r = concord::synthesis::SynthesizeAgent(1, ag.A, ag.B, Case(form, c, m));
        t.push_back(Seconds(t0));
      }
      std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
      fmt::print("{:<6} {:<20} {:>6g} {:<10} {:>14.9g} {:>6} {:>9.3f}\n", form, c, m, r.status, r.objective, r.iterations,
                 1e3 * t[t.size() / 2]);
    }
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(std::log(0.1), std::log(10.0));
  std::vector<double> random_masses(randoms);
  for (auto& m : random_masses) m = std::exp(u(rng));
  fmt::print("\nsdpa on {} random robots (ms per robot)\n", randoms);
  for (const auto& [form, c] : kSdps) {
    double total = 0, slowest = 0;
    int optimal = 0;
    for (int k = 0; k < randoms; ++k) {
      const concord::Agent ag = concord::DoubleIntegratorAgent(k + 1, random_masses[k]);
      const auto t0 = Clock::now();
      const AgentResult r = concord::synthesis::SynthesizeAgent(ag.id, ag.A, ag.B, Case(form, c, random_masses[k]));
      const double s = Seconds(t0);
      total += s;
      slowest = std::max(slowest, s);
      optimal += r.status == concord::synthesis::Status::kOptimal || r.status == concord::synthesis::Status::kFeasible;
    }
    fmt::print("{:<6} {:<20} mean {:.3f} ms, slowest {:.3f} ms, {} of {} optimal or feasible{}\n", form, c,
               1e3 * total / randoms, 1e3 * slowest, optimal, randoms,
               total / randoms <= kGoalPerRobotS ? "" : "  (above the 2 ms goal)");
  }
  return 0;
}

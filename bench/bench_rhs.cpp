// Cost of the closed loop's right-hand side and Jacobian at scale (issue 10): platoons of N
// followers built in code (tests/common/generated_platoon.h: 4-state agents, seeded masses in
// [0.2, 10], CARE gains, the proposed law at its defaults) on the k = 3 nearest-predecessor graph
// and on a spanning tree plus 3 seeded in-neighbours. Prints, per N: ns per robot of one
// right-hand side (Rhs), of Rhs plus the metric quadratures, of one analytic Jacobian, and the
// time per step of short integrations (dopri5; cvode-bdf with KLU and with SPGMR, at most 60 steps), then the
// log-log slopes from N = 1,000 to N = 10,000. Times are this thread's CPU time (the machine is
// shared). Prints figures; asserts nothing about speed.
//
//   bench_rhs [--quick] [--n N] [--dopri5-only]
//     --quick: fewer repeats, no cvode-bdf runs; --n: that N only (for a profiler), no slopes;
//     --dopri5-only: only the dopri5 rows, over 600 steps (for a profiler of the step)
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lib/laws/registry.h"
#include "lib/network/network.h"
#include "solvers/ode/integrator.h"
#include "tests/common/generated_platoon.h"

using namespace concord;
namespace {

// This thread's CPU time: on a shared machine wall time counts the other processes' turns too.
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Best of `batches` timings of `reps` calls of f(k), in ns per call.
template <class F>
double NsPerCall(long reps, int batches, F&& f) {
  double best = 1e300;
  long k = 0;
  for (int b = 0; b < batches; ++b) {
    const double t0 = CpuSeconds();
    for (long r = 0; r < reps; ++r) f(k++);
    best = std::min(best, (CpuSeconds() - t0) * 1e9 / static_cast<double>(reps));
  }
  return best;
}

struct Figures {
  int N = 0;
  double rhs = 0, rhs_q = 0, jac = 0;              // ns per robot
  double step_dopri = 0, step_klu = 0, step_spgmr = 0;  // s per step
  long steps_dopri = 0, steps_klu = 0, steps_spgmr = 0;
  long evals_dopri = 0;  // f evaluations of the dopri5 run
};

struct Flags {
  bool quick = false;
  bool dopri5_only = false;
  int only = 0;
};

// Wall time per step of an integration over [0, horizon].
double PerStep(PlatoonSystem& sys, const std::vector<double>& y0, const std::string& name,
               const std::string& ls, double horizon, long& steps, long max_steps = 60,
               long* evals = nullptr) {
  ode::IntegratorOptions o;
  o.name = name;
  o.linear_solver = ls;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  o.output_dt = 0.1;
  // A bounded number of steps: KLU's factorisation on the random graph fills in badly, and the
  // per-step time is what is wanted.
  o.max_steps = max_steps;
  const auto integrator = ode::MakeIntegrator(o);
  const double t0 = CpuSeconds();
  const auto r = integrator->Integrate(sys, 0.0, horizon, y0, [](double, const double*, const double*) {});
  const double cpu = CpuSeconds() - t0;
  steps = r.stats.steps;
  if (evals) *evals = r.stats.rhs_evals;
  if (!r.ok() && r.status != ode::IntegratorStatus::kTooMuchWork)
    std::printf("    (%s %s stopped: %s)\n", name.c_str(), ls.c_str(), r.message.c_str());
  return steps > 0 ? cpu / static_cast<double>(steps) : NAN;
}

Figures Measure(int N, testing::GeneratedGraph kind, const Flags& flags) {
  const bool quick = flags.quick || flags.dopri5_only;
  Figures f;
  f.N = N;
  const Platoon p = testing::GeneratePlatoon(N, kind);
  auto law = MakeLaw(LawOptions{}, 4, 2);
  PlatoonSystem sys(p, *law);
  std::vector<double> y = sys.InitialState();
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += 0.1 * std::sin(1.7 * static_cast<double>(k) + 0.3);
  std::vector<double> ydot(sys.StateSize()), q(sys.QuadratureSize());
  sys.BeginSegment(0.0, 100.0);
  // Each call at a new t, so the network's cache of the controls never answers.
  const long reps = std::max<long>(quick ? 5 : 20, (quick ? 4'000'000L : 20'000'000L) / (10L * N));
  const int batches = quick ? 2 : 5;
  if (!flags.dopri5_only) {
    f.rhs = NsPerCall(reps, batches, [&](long k) { sys.Rhs(1.0 + 1e-9 * k, y.data(), ydot.data()); }) / N;
    f.rhs_q = NsPerCall(reps, batches, [&](long k) {
                const double t = 2.0 + 1e-9 * k;
                sys.Rhs(t, y.data(), ydot.data());
                sys.QuadratureRhs(t, y.data(), q.data());
              }) / N;
    if (sys.HasJacobian()) {
      std::vector<int> colptr, rowind;
      sys.JacobianPattern(colptr, rowind);
      std::vector<double> values(rowind.size());
      f.jac = NsPerCall(std::max<long>(3, reps / 4), batches,
                        [&](long k) { sys.Jacobian(3.0 + 1e-9 * k, y.data(), values.data()); }) / N;
    }
  }
  const std::vector<double> y0 = sys.InitialState();
  const double horizon = flags.dopri5_only ? 100.0 : N >= 10000 ? 2.0 : 5.0;
  f.step_dopri = PerStep(sys, y0, "dopri5", "dense", horizon, f.steps_dopri,
                         flags.dopri5_only ? 600 : 60, &f.evals_dopri);
  if (!quick && N > 5) {
    // KLU's LU of the random graph fills in (139 ms per step at N = 1,000): not run at 10,000.
    if (kind == testing::GeneratedGraph::kNearest || N <= 1000)
      f.step_klu = PerStep(sys, y0, "cvode-bdf", "klu", horizon, f.steps_klu);
    f.step_spgmr = PerStep(sys, y0, "cvode-bdf", "spgmr", horizon, f.steps_spgmr);
  }
  // The dopri5 step per f evaluation and robot, beside Rhs+q: what the step adds to its
  // evaluations.
  const double per_eval = f.evals_dopri > 0 ? f.step_dopri * f.steps_dopri / f.evals_dopri * 1e9 / N : NAN;
  std::printf("  %6d %10.1f %12.1f %12.1f   %10.2f %8ld %10.1f   %10.2f %6ld   %10.2f %6ld\n", N, f.rhs,
              f.rhs_q, f.jac, f.step_dopri * 1e6, f.steps_dopri, per_eval, f.step_klu * 1e6, f.steps_klu,
              f.step_spgmr * 1e6, f.steps_spgmr);
  std::fflush(stdout);
  return f;
}

double Slope(double n0, double t0, double n1, double t1) { return std::log(t1 / t0) / std::log(n1 / n0); }

}  // namespace

int main(int argc, char** argv) {
  Flags flags;
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "--quick") flags.quick = true;
    if (std::string(argv[a]) == "--dopri5-only") flags.dopri5_only = true;
    if (std::string(argv[a]) == "--n" && a + 1 < argc) flags.only = std::stoi(argv[++a]);
  }
  const bool quick = flags.quick;
  for (const auto kind : {testing::GeneratedGraph::kNearest, testing::GeneratedGraph::kRandom}) {
    std::printf("\n%s, proposed law, 4-state agents\n", kind == testing::GeneratedGraph::kNearest
                                                              ? "k = 3 nearest predecessors"
                                                              : "random: spanning tree + 3 in-neighbours");
    std::printf("  %6s %10s %12s %12s   %10s %8s %10s   %10s %6s   %10s %6s\n", "N", "Rhs ns/rb", "Rhs+q ns/rb",
                "Jac ns/rb", "dopri5 us/step", "steps", "ns/f/rb", "klu us/st", "steps", "spgmr us/st",
                "steps");
    std::vector<Figures> all;
    if (flags.only > 0) {
      Measure(flags.only, kind, flags);
      continue;
    }
    for (int N : {5, 1000, 10000}) all.push_back(Measure(N, kind, flags));
    const Figures& a = all[1];
    const Figures& b = all[2];
    std::printf("  log-log slope N = 1,000 -> 10,000: Rhs %.3f, Rhs+q %.3f, Jacobian %.3f, dopri5 per step %.3f",
                Slope(a.N, a.rhs * a.N, b.N, b.rhs * b.N), Slope(a.N, a.rhs_q * a.N, b.N, b.rhs_q * b.N),
                Slope(a.N, a.jac * a.N, b.N, b.jac * b.N), Slope(a.N, a.step_dopri, b.N, b.step_dopri));
    if (!quick)
      std::printf(", klu per step %.3f, spgmr per step %.3f", Slope(a.N, a.step_klu, b.N, b.step_klu),
                  Slope(a.N, a.step_spgmr, b.N, b.step_spgmr));
    std::printf("\n");
  }
  return 0;
}

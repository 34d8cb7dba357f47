// Points per second of concord sweep on the paper scenario (proposed law, 100 s), noise off and
// on, with 1 and 2 threads; the projected time of a 1,000-point noise-off sweep on 2 cores (goal:
// under 60 s) and what the noise costs. Prints figures, asserts nothing. --quick: fewer points.
#include <time.h>
#include <unistd.h>

#include <cstdlib>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "studies/sweep/point.h"
#include "studies/sweep/spec.h"
#include "lib/scenario/yaml_reader.h"
#include "lib/scenario/scenario.h"

namespace fs = std::filesystem;
using namespace concord;

namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Figure {
  double points_per_s = 0.0;
  double cpu_per_point = 0.0;  // CPU seconds of the process per point (all threads)
  double restarts = 0.0, steps = 0.0, rhs = 0.0;  // per point
  int ok = 0, n = 0;
};

// n points of a law.r axis (distinct points, one static-condition solve shared by all).
Figure Measure(bool noise, int jobs, int n) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("concord_bench_sweep_{}", getpid());
  fs::create_directories(dir);
  const fs::path file = dir / "spec.yaml";
  std::ofstream(file) << "base: " << CONCORD_SOURCE_DIR << "/data/paper/scenario.yaml\nlaws: [proposed]\n"
                      << (noise ? "" : "set: {faults.noise_sigma: 0}\n")
                      << fmt::format("axes:\n  - {{key: law.r, range: {{from: 4, to: 6, n: {}}}}}\n", n);
  const SweepSpec spec = LoadSweepSpec(file.string());
  const auto points = ExpandPoints(spec);
  SweepContext ctx;
  ctx.spec = &spec;
  ctx.base_root = LoadYamlFile(spec.base);
  ctx.followers = ParseScenario(ctx.base_root, spec.base, spec.sets).followers();
  RunSweepPoint(ctx, points.front());  // warm-up: the static conditions (Ipopt) are computed once
  std::vector<SweepPointResult> results(points.size());
  std::atomic<std::size_t> next{0};
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = CpuSeconds();
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t)
    pool.emplace_back([&] {
      for (std::size_t k; (k = next.fetch_add(1)) < points.size();) results[k] = RunSweepPoint(ctx, points[k]);
    });
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Figure f;
  f.n = n;
  f.points_per_s = n / wall;
  f.cpu_per_point = (CpuSeconds() - c0) / n;
  for (const auto& r : results) {
    f.ok += r.status == PointStatus::kOk;
    const auto j = nlohmann::json::parse(r.json);
    if (j.contains("integrator")) {
      f.restarts += j["integrator"]["restarts"].get<double>() / n;
      f.steps += j["integrator"]["steps"].get<double>() / n;
      f.rhs += j["integrator"]["rhs_evals"].get<double>() / n;
    }
  }
  fs::remove_all(dir);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int n_off = quick ? 6 : 40, n_on = quick ? 2 : 6;
  std::cout << fmt::format("bench_sweep: paper scenario, proposed law, 100 s, dopri5 rtol 1e-8; each point: "
                           "simulate + V, V-dot, bound (20) + cached static conditions{}\n",
                           quick ? " (--quick)" : "");
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::cout << fmt::format("machine: {} hardware threads, load average {:.2f} before the run (other work shares "
                           "the cores: wall-time figures include it)\n",
                           std::thread::hardware_concurrency(), load[0]);
  std::cout << fmt::format("{:<10} {:>5} {:>7} {:>12} {:>12} {:>12} {:>10} {:>12}\n", "noise", "jobs", "points",
                           "points/s", "wall s/pt", "cpu s/pt", "restarts", "steps");
  Figure off2;
  Figure on1;
  for (const bool noise : {false, true}) {
    for (const int jobs : {1, 2}) {
      const Figure f = Measure(noise, jobs, noise ? n_on : n_off);
      std::cout << fmt::format("{:<10} {:>5} {:>7} {:>12.3f} {:>12.4f} {:>12.4f} {:>10.0f} {:>12.0f}{}\n",
                               noise ? "on" : "off", jobs, f.n, f.points_per_s, 1.0 / f.points_per_s,
                               f.cpu_per_point, f.restarts, f.steps,
                               f.ok == f.n ? "" : fmt::format("  ({} of {} ok)", f.ok, f.n));
      if (!noise && jobs == 2) off2 = f;
      if (noise && jobs == 1) on1 = f;
    }
  }
  const double projected = 1000.0 / off2.points_per_s;
  const double idle = 1000.0 * off2.cpu_per_point / 2.0;
  std::cout << fmt::format("\nprojected 1,000-point noise-off sweep with --jobs 2: {:.1f} s at the measured wall rate "
                           "(goal < 60 s: {}); {:.1f} s on 2 idle cores (1,000 x CPU time per point / 2: {})\n",
                           projected, projected < 60.0 ? "met" : "not met", idle, idle < 60.0 ? "met" : "not met");
  std::cout << fmt::format("noise on costs {:.1f}x the CPU time of noise off per point.\n",
                           on1.cpu_per_point / off2.cpu_per_point);
  std::cout << fmt::format(
      "noise on: the white noise on f_4 is held over each sample period T = 1 ms and is a new value at every\n"
      "sample, so each sample time is a discontinuity where the integrator stops and restarts: 100,000 samples\n"
      "over 100 s, {:.0f} restarts a point measured here (inside the 40 s noise window of f_4), each restart a\n"
      "fresh first step, hence {:.0f} steps a point against {:.0f} with noise off.\n",
      on1.restarts, on1.steps, off2.steps);
  return 0;
}

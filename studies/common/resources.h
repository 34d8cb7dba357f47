// Memory bounded before work starts (issue 11; docs/errors.md "Memory"): each command estimates
// the peak its request implies from the sizes alone (robots, states, edges, grid samples, linear
// solver, sweep points x jobs), and refuses one above the limit with exit 2 naming the estimate,
// the limit and --max-memory. Bytes are doubles: a product of counts never wraps; it can only
// grow towards +inf, which is above every limit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "lib/scenario/scenario.h"

namespace concord {

struct MemoryItem {
  std::string what;
  double bytes = 0.0;
};

struct MemoryEstimate {
  std::vector<MemoryItem> items;  // the parts, in the order added
  double bytes() const;           // their sum (the estimated peak)
  void Add(std::string what, double bytes);
  void Add(const MemoryEstimate& other, const std::string& prefix = "");  // every item of other
  // "1.2 GiB (trajectory in memory 1.1 GiB, ...)": the total and its largest parts.
  std::string Describe() const;
};

// What a command's run holds: the scenario's tables and its integrator always; the trajectory
// either in memory (reproduce, verify, the C++ API) or streamed to the output file (simulate).
enum class TrajectoryHeld { kInMemory, kStreamed, kNotKept };  // kNotKept: a sink reads it (sweep)

// The process itself (code, libraries, the solvers' static tables): measured, docs/errors.md.
constexpr double kProcessBaseBytes = 24.0 * (1 << 20);

// samples of the output grid over the horizon (floor(horizon / dt) + 2), as a double: never wraps.
double GridSamples(double horizon, double dt);

// One simulation of s: its state, quadratures, integrator workspace and linear solver, its tables
// per robot and per edge, and the trajectory (samples of every state, input and quadrature when
// in memory; the writer's buffers when streamed). The process base not included.
MemoryEstimate EstimateSimulation(const Scenario& s, TrajectoryHeld held);

// Commands' peaks, the process base included.
MemoryEstimate EstimateSimulateCommand(const Scenario& s);
MemoryEstimate EstimateVerifyCommand(const Scenario& s);
// synth over robots (all when empty) with jobs threads.
MemoryEstimate EstimateSynthCommand(const Scenario& s, std::size_t robots, int jobs);
// A sweep of points over the base scenario (its heaviest point given), jobs threads, analysis
// every analysis_dt seconds (0: the output grid).
MemoryEstimate EstimateSweepCommand(const Scenario& heaviest, std::uint64_t points, int jobs, double analysis_dt);

// A memory limit in bytes (+inf: none) and where it comes from, for the refusal.
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  // "--max-memory 4G" or "half of the available memory (MemAvailable ...)"
};

// The memory this process can still take: MemAvailable of /proc/meminfo, or the cgroup's limit
// less its usage when lower (v2 memory.max/memory.current, v1 memory.limit_in_bytes/usage);
// +inf when nothing can be read.
double AvailableMemoryBytes();

// --max-memory: "" is the default (half of AvailableMemoryBytes()); SIZE is a number of bytes
// with an optional suffix K, M, G, T (powers of 1024, an optional trailing B or iB); "none" is no
// limit. InputError at --max-memory otherwise.
MemoryLimit ParseMaxMemory(const std::string& text);

// ParseMaxMemory, also handed to the scenario loader (lib/scenario/limits.h) so that what loading
// allocates (generated robots, edges) is checked against the same limit. Call before loading.
MemoryLimit UseMaxMemory(const std::string& text);

// InputError ("--max-memory") when the estimate is above the limit, naming both, the largest
// parts of the estimate and how to override it.
void CheckMemory(const std::string& command, const MemoryEstimate& estimate, const MemoryLimit& limit);

// Disk bounded before work starts (issue 11; docs/errors.md "Disk"): the bytes a request writes,
// estimated from above in the same doubles (a product of counts grows towards +inf, never wraps),
// refused when above the free space of the output folder's filesystem or --max-disk.

// The longest number the writers print: fmt's shortest round-trip form of a double at its
// longest ("-1.2345678901234567e-308"), one separator after it counted apart.
constexpr double kLongestNumberBytes = 24.0;

// What simulate writes into DIR: trajectory.csv or trajectory.h5 (rows of the output grid kept by
// output.decimate, columns of the robots kept by output.robots), the plots when plots (their
// .dat, .svg, .gp) and the summary files (metrics.json, scenario.resolved.yaml, gains).
MemoryEstimate EstimateSimulateOutput(const Scenario& s, bool plots);

// Plots drawn by gnuplot from at most points rows of values each (their .dat, .gp and .svg): the
// plots' fixed part and every value's number and SVG coordinates. inlined: a page holds the SVGs
// again (verify's report.html, reproduce's index.html).
double PlotFilesBytes(double plots, double points, double values, bool inlined);

// The rows a curve of verify's report and of reproduce's figures keeps of samples: every
// ceil(samples / 2000)-th (their stride), at most 2000.
double CurvePoints(double samples);

// What verify writes into DIR: series.csv (every output sample), the plots of V, V-dot, (20),
// |xi_i| and each adaptive gain (report.html inlines them), report.json and the rows of the checks.
MemoryEstimate EstimateVerifyOutput(const Scenario& s);

// A disk limit in bytes (+inf: none) and where it comes from, for the refusal.
struct DiskLimit {
  double bytes = 0.0;
  std::string source;  // "--max-disk 4G" or "the free space of /tmp's filesystem"
};

// f_bavail * f_frsize (statvfs) of the filesystem of out's nearest existing parent (out itself when
// it exists); +inf when it cannot be read.
double FreeDiskBytes(const std::filesystem::path& out);

// --max-disk: "" is the default (the free space of --out's filesystem, FreeDiskBytes(out)); SIZE
// and none as --max-memory. InputError at --max-disk otherwise.
DiskLimit ParseMaxDisk(const std::string& text, const std::filesystem::path& out);

// InputError ("--max-disk") when the estimate is above the limit, naming both, the largest parts
// of the estimate, output.dt, output.decimate and the horizon, and how to override it.
void CheckDisk(const std::string& command, const MemoryEstimate& estimate, const DiskLimit& limit, const Scenario& s);

// "1.5 GiB", "312 MiB", "12 KiB", "900 B".
std::string BytesText(double bytes);

}  // namespace concord

#include "studies/common/resources.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <sys/statvfs.h>

#include <fmt/format.h>

#include "lib/laws/registry.h"
#include "lib/network/network.h"
#include "lib/scenario/limits.h"
#include "lib/theorem1/r_lg.h"
#include "solvers/common/errors.h"
#include "studies/common/trajectory_writer.h"

namespace concord {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDouble = sizeof(double);

// Per robot, what the run keeps whatever its size: the agent's matrices, gains, law and fault
// tables, metrics and the per-robot rows of the outputs (Eigen's heap blocks and std::string
// included). Calibrated against peak RSS (docs/errors.md, "Memory"), rounded up.
constexpr double kPerRobotBytes = 16.0 * 1024;
// Per follower-follower edge: the graph's lists, the network's structure, the law's kernel.
constexpr double kPerEdgeBytes = 96.0;
// Per output sample of verify beyond the trajectory: V, V-dot and the terms of (20) (series,
// series.csv as text, the report's plots).
constexpr double kVerifyPerSampleBytes = 1024.0;
// Per robot of verify's report: its static checks (JSON and HTML rows).
constexpr double kVerifyPerRobotBytes = 24.0 * 1024;
// Per robot of synth: the design, its certificate and the rows of synth.json and gains.yaml.
constexpr double kSynthPerRobotBytes = 4.0 * 1024;
// Per solve in flight: an NLP's workspace (Ipopt with MUMPS, NLopt) for these small problems.
constexpr double kSolveWorkspaceBytes = 2.0 * (1 << 20);
// Per sweep point: its --set strings, its row of results.csv/jsonl and journal entry.
constexpr double kSweepPerPointBytes = 2048.0;

struct Sizes {
  double N = 0, n = 0, m = 0, na = 0, edges = 0;
  double states() const { return n * (N + 1) + na * N; }
  double quadratures() const { return static_cast<double>(kMetricCount) * N; }
  double inputs() const { return m * N; }
};

Sizes SizesOf(const Scenario& s) {
  Sizes z;
  z.N = static_cast<double>(s.robots.size());
  z.n = static_cast<double>(s.leader.n());
  z.m = static_cast<double>(s.leader.m());
  z.na = static_cast<double>(MakeLaw(s.law, s.leader.n(), s.leader.m())->AdaptiveStates().size());
  z.edges = static_cast<double>(s.graph.EdgeCount());
  return z;
}

// Vectors of the state (and quadratures) an integrator keeps: stages, error and dense output.
double WorkVectors(const std::string& integrator) {
  if (integrator == "euler" || integrator == "rk4") return 8;
  if (integrator == "dopri5") return 16;
  return 32;  // CVODES: the Nordsieck history (order 5 or 12), its own copies, quadratures
}

void AddLinearSolver(const Scenario& s, const Sizes& z, MemoryEstimate& e) {
  if (s.integrator.name != "cvode-bdf") return;
  const double S = z.states(), block = z.n + z.na;
  const std::string& ls = s.integrator.linear_solver;
  if (ls == "dense") {
    e.Add("dense Jacobian and its LU (cvode-bdf, linear_solver dense)", 2 * S * S * kDouble);
  } else if (ls == "klu") {
    // The Jacobian's pattern: a block per robot and per edge; KLU's factors with fill-in.
    const double nnz = (z.N + 1) * block * block + z.edges * block * z.n;
    e.Add("sparse Jacobian and KLU factors (linear_solver klu)", 6 * nnz * (kDouble + sizeof(int)));
  } else {
    e.Add("Krylov vectors (linear_solver " + ls + ")", 12 * S * kDouble);
    if (s.integrator.preconditioner == ode::Preconditioner::kBlockJacobi)
      e.Add("block-Jacobi preconditioner", 2 * (z.N + 1) * block * block * kDouble);
  }
}

double TrajectoryRowValues(const Sizes& z) { return 1 + z.states() + z.inputs() + z.quadratures(); }

}  // namespace

double MemoryEstimate::bytes() const {
  double sum = 0;
  for (const auto& i : items) sum += i.bytes;
  return sum;
}

void MemoryEstimate::Add(std::string what, double bytes) { items.push_back({std::move(what), bytes}); }

void MemoryEstimate::Add(const MemoryEstimate& other, const std::string& prefix) {
  for (const auto& i : other.items) items.push_back({prefix + i.what, i.bytes});
}

std::string MemoryEstimate::Describe() const {
  std::vector<MemoryItem> sorted = items;
  std::stable_sort(sorted.begin(), sorted.end(), [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
  std::string parts;
  for (std::size_t k = 0; k < sorted.size() && k < 3; ++k)
    parts += (k ? ", " : "") + sorted[k].what + " " + BytesText(sorted[k].bytes);
  return BytesText(bytes()) + " (" + parts + ")";
}

std::string BytesText(double bytes) {
  if (!std::isfinite(bytes)) return "more than 1.8e308 B";
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int k = 0;
  while (bytes >= 1024 && k < 6) {
    bytes /= 1024;
    ++k;
  }
  if (k == 6 && bytes >= 1024) return fmt::format("{:.3g} EiB", bytes);
  return k == 0 ? fmt::format("{:.0f} B", bytes) : fmt::format("{:.3g} {}", bytes, units[k]);
}

double GridSamples(double horizon, double dt) {
  if (!(dt > 0) || !std::isfinite(horizon)) return kInf;
  return std::floor(horizon / dt) + 2;
}

MemoryEstimate EstimateSimulation(const Scenario& s, TrajectoryHeld held) {
  const Sizes z = SizesOf(s);
  MemoryEstimate e;
  e.Add("per-robot tables", z.N * kPerRobotBytes);
  e.Add("edges", z.edges * kPerEdgeBytes);
  e.Add("integrator workspace (" + s.integrator.name + ")",
        WorkVectors(s.integrator.name) * (z.states() + z.quadratures()) * kDouble);
  AddLinearSolver(s, z, e);
  const double row = TrajectoryRowValues(z);
  if (held == TrajectoryHeld::kInMemory) {
    e.Add(fmt::format("trajectory in memory ({:.4g} samples x {:.4g} values)", GridSamples(s.horizon, s.integrator.output_dt), row),
          GridSamples(s.horizon, s.integrator.output_dt) * row * kDouble);
  } else if (held == TrajectoryHeld::kStreamed) {
    // The HDF5 writer's blocks (at least 16 rows) and chunk cache, or one CSV row as text.
    e.Add("trajectory writer buffers", 2 * std::max<double>(1 << 20, 16 * row * kDouble) + 32 * row);
  }
  return e;
}

MemoryEstimate EstimateSimulateCommand(const Scenario& s) {
  MemoryEstimate e;
  e.Add("process", kProcessBaseBytes);
  e.Add(EstimateSimulation(s, TrajectoryHeld::kStreamed));
  return e;
}

MemoryEstimate EstimateVerifyCommand(const Scenario& s) {
  const Sizes z = SizesOf(s);
  MemoryEstimate e;
  e.Add("process", kProcessBaseBytes);
  e.Add(EstimateSimulation(s, TrajectoryHeld::kInMemory));
  e.Add("V, V-dot and (20) per sample", GridSamples(s.horizon, s.integrator.output_dt) * kVerifyPerSampleBytes);
  e.Add("static checks per robot", z.N * kVerifyPerRobotBytes);
  if (z.N <= kDenseReadingsUpTo) e.Add("dense readings of L + G and I (x) P", 8 * (z.N * z.n) * (z.N * z.n) * kDouble);
  return e;
}

MemoryEstimate EstimateSynthCommand(const Scenario& s, std::size_t robots, int jobs) {
  const double N = static_cast<double>(robots ? robots : s.robots.size());
  MemoryEstimate e;
  e.Add("process", kProcessBaseBytes);
  e.Add("per-robot tables", static_cast<double>(s.robots.size()) * kPerRobotBytes);
  e.Add("designs and certificates per robot", N * kSynthPerRobotBytes);
  e.Add(fmt::format("solver workspaces ({} jobs)", jobs), std::max(1, jobs) * kSolveWorkspaceBytes);
  return e;
}

MemoryEstimate EstimateSweepCommand(const Scenario& heaviest, std::uint64_t points, int jobs, double analysis_dt) {
  const Sizes z = SizesOf(heaviest);
  const double dt = std::max(analysis_dt, heaviest.integrator.output_dt);
  MemoryEstimate point = EstimateSimulation(heaviest, TrajectoryHeld::kNotKept);
  point.Add("analysis samples", GridSamples(heaviest.horizon, dt) * TrajectoryRowValues(z) * kDouble);
  point.Add("static checks per robot", z.N * kVerifyPerRobotBytes);
  MemoryEstimate e;
  e.Add("process", kProcessBaseBytes);
  e.Add(fmt::format("the point list and results ({} points)", points), static_cast<double>(points) * kSweepPerPointBytes);
  for (const auto& i : point.items)
    e.Add(fmt::format("{} x {} jobs", i.what, std::max(1, jobs)), i.bytes * std::max(1, jobs));
  return e;
}

namespace {

// A number from a /proc or /sys file's first token; nullopt-like NaN when absent or "max".
double ReadNumber(const std::string& path) {
  std::ifstream f(path);
  std::string token;
  if (!(f >> token) || token.empty() || !std::isdigit(static_cast<unsigned char>(token[0]))) return NAN;
  try {
    return std::stod(token);
  } catch (...) {
    return NAN;
  }
}

double MemAvailable() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = NAN;
  std::string unit;
  while (f >> key) {
    if (key == "MemAvailable:") {
      f >> kb >> unit;
      return kb * 1024;
    }
    std::getline(f, unit);
  }
  return kInf;
}

// The cgroup's headroom: its limit less its usage (v2 then v1); +inf when unlimited or unknown.
double CgroupHeadroom() {
  const std::pair<const char*, const char*> files[] = {
      {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"},
      {"/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"}};
  for (const auto& [max, current] : files) {
    const double limit = ReadNumber(max), used = ReadNumber(current);
    // v1 writes "unlimited" as a number near 2^63.
    if (std::isfinite(limit) && limit < 4e18) return std::max(0.0, limit - (std::isfinite(used) ? used : 0.0));
  }
  return kInf;
}

}  // namespace

double AvailableMemoryBytes() { return std::min(MemAvailable(), CgroupHeadroom()); }

namespace {

// SIZE | none for option (--max-memory, --max-disk): bytes with an optional K, M, G, T (powers of
// 1024, an optional trailing B or iB); +inf for none. InputError at option otherwise.
double ParseSize(const std::string& option, const std::string& text) {
  std::string t;
  for (char c : text) t += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (t == "NONE") return kInf;
  const auto refuse = [&] {
    return InputError(option, "",
                      "'" + text + "' is not a size: expected bytes with an optional K, M, G or T (e.g. 512M, 4G), or none");
  };
  std::size_t used = 0;
  double value = NAN;
  if (t.empty() || (!std::isdigit(static_cast<unsigned char>(t[0])) && t[0] != '.')) throw refuse();
  try {
    value = std::stod(t, &used);
  } catch (...) {
    throw refuse();
  }
  std::string suffix = t.substr(used);
  if (suffix.size() > 1 && suffix.back() == 'B') suffix.pop_back();
  if (suffix.size() > 1 && suffix.back() == 'I') suffix.pop_back();
  const std::string units = "KMGT";
  double scale = 1;
  if (suffix == "B" || suffix.empty()) scale = 1;
  else if (suffix.size() == 1 && units.find(suffix[0]) != std::string::npos)
    scale = std::pow(1024.0, 1 + static_cast<double>(units.find(suffix[0])));
  else throw refuse();
  if (!std::isfinite(value) || value <= 0) throw refuse();
  return value * scale;
}

}  // namespace

MemoryLimit ParseMaxMemory(const std::string& text) {
  if (text.empty()) {
    const double available = AvailableMemoryBytes();
    return {available / 2, fmt::format("half of the available memory ({})", BytesText(available))};
  }
  return {ParseSize("--max-memory", text), "--max-memory " + text};
}

MemoryLimit UseMaxMemory(const std::string& text) {
  MemoryLimit limit = ParseMaxMemory(text);
  SetLoadMemoryLimit({limit.bytes, limit.source});
  return limit;
}

namespace {

// A bound of each summary file's bytes per robot (metrics.json's rows, metrics_robots.csv,
// scenario.resolved.yaml's robots and gains, the designed gains) and of the fixed part: the
// paper's five robots write 13 KiB in all.
constexpr double kSummaryBytes = 64.0 * 1024;
constexpr double kSummaryPerRobotBytes = 4.0 * 1024;
// A plot: its .gp and the SVG's frame, axes and legend; per plotted value a number in the .dat
// and a coordinate pair ("1234.56,789.01 ") in the SVG.
constexpr double kPlotFixedBytes = 64.0 * 1024;
constexpr double kSvgPerValueBytes = 40;
constexpr double kPlotPerValueBytes = kLongestNumberBytes + 1 + kSvgPerValueBytes;
// HDF5: superblock, object headers, attributes; per chunk its B-tree entry (generous).
constexpr double kHdf5FixedBytes = 64.0 * 1024;
constexpr double kHdf5PerChunkBytes = 256.0;

// The trajectory's columns as the writer records them (t, the leader, the robots kept).
TrajectoryColumns ColumnsFor(const Scenario& s, const Sizes& z) {
  TrajectoryColumns c;
  c.n = static_cast<int>(z.n);
  c.m = static_cast<int>(z.m);
  c.na = static_cast<int>(z.na);
  c.robots = s.output.robots;
  if (c.robots.empty())
    for (const auto& [id, agent] : s.robots) c.robots.push_back(id);
  return c;
}

void AddTrajectoryFile(const Scenario& s, const Sizes& z, MemoryEstimate& e) {
  const TrajectoryColumns c = ColumnsFor(s, z);
  const double R = static_cast<double>(c.robots.size());
  const double cols = 1 + z.n + R * (z.n + z.m + z.na);
  // Rows: of the grid's samples (an upper bound), every decimate-th from the first.
  const double rows = std::floor((GridSamples(s.horizon, s.integrator.output_dt) - 1) / static_cast<double>(s.output.decimate)) + 1;
  const std::string shape = fmt::format("{:.4g} rows x {:.4g} columns", rows, cols);
  if (ChosenFormat(s, c) == TrajectoryFormat::kHdf5) {
    // /t, /x, /u in blocks of block rows (the writer's), each block filling whole chunks.
    const double nx = z.n + R * (z.n + z.na), nu = R * z.m;
    const double block = std::clamp(std::floor((1 << 20) / (8 * std::max({nx, nu, 1.0}))), 16.0, 1024.0);
    const double blocks = std::ceil(rows / block);
    const double chunks = blocks * (1 + std::ceil(nx / 8192) + std::ceil(nu / 8192));
    e.Add("trajectory.h5 (" + shape + ")", blocks * block * cols * kDouble + chunks * kHdf5PerChunkBytes + kHdf5FixedBytes);
    e.Add("trajectory.h5's scenario", kSummaryBytes + z.N * kSummaryPerRobotBytes);
  } else {
    // Each value, its comma or newline; the header's names ("r12345678_beta,") bounded by 64.
    e.Add("trajectory.csv (" + shape + ")", rows * cols * (kLongestNumberBytes + 1) + cols * 64);
  }
}

// The plots as PlotRecorder keeps them: every stride-th grid point, at most kValues values.
void AddPlots(const Scenario& s, const Sizes& z, MemoryEstimate& e) {
  const double R = static_cast<double>(ColumnsFor(s, z).robots.size());
  const double points = GridSamples(s.horizon, s.integrator.output_dt);
  const double per_point = 2 * (R + 1) + R * (1 + z.na);
  constexpr double kPlotValues = 4e6;  // PlotRecorder::kValues
  const double stride = std::max(1.0, std::ceil(points * per_point / kPlotValues));
  // points / stride <= kValues / per_point once strided (written so that inf points give inf).
  const double kept = stride == 1 ? points : std::floor(kPlotValues / per_point) + 1;
  const double plots = 3 + z.na;
  e.Add(fmt::format("plots ({:.4g} points each)", kept),
        plots * kPlotFixedBytes + kept * (per_point + plots) * kPlotPerValueBytes);
}

// Verify's report: a curve per robot up to this many, else five summary curves (DynamicRecorder).
constexpr double kVerifyCurvePerRobotUpTo = 50;
// Per check: its row of report.json and of report.html (detail and reading texts included).
constexpr double kVerifyPerCheckBytes = 2048.0;
// Checks per robot at most (the static checks per robot and the dynamic ones per robot).
constexpr double kVerifyChecksPerRobot = 16;

}  // namespace

double PlotFilesBytes(double plots, double points, double values, bool inlined) {
  const double files = plots * kPlotFixedBytes + points * (values + plots) * kPlotPerValueBytes;
  // The SVGs alone: their frames and each value's coordinates.
  const double svg = plots * kPlotFixedBytes + points * (values + plots) * kSvgPerValueBytes;
  return inlined ? files + svg : files;
}

double CurvePoints(double samples) {
  if (!std::isfinite(samples)) return 2000;
  return std::ceil(samples / std::max(1.0, std::ceil(samples / 2000)));
}

MemoryEstimate EstimateVerifyOutput(const Scenario& s) {
  const Sizes z = SizesOf(s);
  const double samples = GridSamples(s.horizon, s.integrator.output_dt);
  MemoryEstimate e;
  e.Add(fmt::format("series.csv ({:.4g} rows)", samples), samples * 11 * (kLongestNumberBytes + 1) + 256);
  const double curves = z.N <= kVerifyCurvePerRobotUpTo ? z.N : 5;
  const double points = CurvePoints(samples);
  e.Add("report plots, inlined in report.html",
        PlotFilesBytes(4 + z.na, points, 1 + 1 + 6 + curves * (1 + z.na), /*inlined=*/true));
  e.Add("report.json and report.html's checks",
        kSummaryBytes + (z.N + 1) * kVerifyChecksPerRobot * kVerifyPerCheckBytes + z.N * kSummaryPerRobotBytes);
  return e;
}

MemoryEstimate EstimateSimulateOutput(const Scenario& s, bool plots) {
  const Sizes z = SizesOf(s);
  MemoryEstimate e;
  AddTrajectoryFile(s, z, e);
  if (plots) AddPlots(s, z, e);
  e.Add("metrics, resolved scenario and gains", kSummaryBytes + z.N * kSummaryPerRobotBytes);
  return e;
}

double FreeDiskBytes(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(out, ec);
  if (ec) return kInf;
  while (!p.empty() && !std::filesystem::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  struct statvfs v {};
  if (p.empty() || statvfs(p.c_str(), &v) != 0) return kInf;
  return static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
}

namespace {

// The folder whose filesystem FreeDiskBytes reads, for the message.
std::string ExistingParent(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(out, ec);
  while (!p.empty() && !std::filesystem::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  return p.string();
}

}  // namespace

DiskLimit ParseMaxDisk(const std::string& text, const std::filesystem::path& out) {
  if (text.empty())
    return {FreeDiskBytes(out), "the free space of " + ExistingParent(out) + "'s filesystem"};
  return {ParseSize("--max-disk", text), "--max-disk " + text};
}

void CheckDisk(const std::string& command, const MemoryEstimate& estimate, const DiskLimit& limit, const Scenario& s) {
  if (estimate.bytes() <= limit.bytes || std::isinf(limit.bytes)) return;  // none takes even +inf
  const double gib = std::ceil(estimate.bytes() / (1 << 30));
  throw InputError("--max-disk", "",
                   fmt::format("{}: this request writes an estimated {} (output.dt = {}, output.decimate = {}, "
                               "horizon = {} s); the limit is {} ({}). {}Raise output.dt or output.decimate, keep "
                               "fewer robots (output.robots), shorten the horizon, or set the limit with --max-disk "
                               "SIZE (e.g. --max-disk {}) or --max-disk none",
                               command, estimate.Describe(), s.integrator.output_dt, s.output.decimate, s.horizon,
                               BytesText(limit.bytes), limit.source,
                               command == "sweep" ? "Run fewer points (axes' values, replicates), or: " : "",
                               std::isfinite(gib) ? fmt::format("{:.0f}G", gib) : std::string("none")));
}

void CheckMemory(const std::string& command, const MemoryEstimate& estimate, const MemoryLimit& limit) {
  if (estimate.bytes() <= limit.bytes) return;
  throw InputError("--max-memory", "",
                   fmt::format("{}: this request needs an estimated {} of memory; the limit is {} ({}). Make the "
                               "request smaller, or raise the limit with --max-memory SIZE (e.g. --max-memory {}) or "
                               "--max-memory none",
                               command, estimate.Describe(), BytesText(limit.bytes), limit.source,
                               fmt::format("{:.0f}G", std::ceil(estimate.bytes() / (1 << 30)))));
}

}  // namespace concord

// A sweep specification (YAML): a base scenario, the laws, axes over any scenario key, the gains
// policy and overrides for every point; and its expansion into points, each a list of --set
// assignments on the base scenario. README.md, "Sweeps", documents the format.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "studies/common/warnings.h"

namespace concord {

class Archive;

// One axis: a list of values, a range (linear or log, n points, ends included), or bounds that
// the spec's samples (random or Latin hypercube) draw from.
enum class AxisKind { kValues, kRange, kSampled };  // values | range | sampled
enum class AxisScale { kLinear, kLog };                // linear | log
enum class SampleMethod { kLhs, kRandom };             // lhs | random
enum class GainsPolicy { kFixed, kResynthesise };      // fixed | resynthesise
// Where each robot's metrics go: results.csv columns (ise_<i>, ...), or one CSV per point under
// robots/ with aggregate columns in results.csv; auto: columns up to 100 followers (as metrics.json).
enum class PerRobotLayout { kAuto, kColumns, kFiles };  // auto | columns | files
const char* ToString(AxisKind k);
const char* ToString(AxisScale s);
const char* ToString(SampleMethod m);
const char* ToString(GainsPolicy g);
const char* ToString(PerRobotLayout l);

struct SweepAxis {
  std::string key;                  // a scenario key, e.g. law.r, faults.robot_scale.2, topology
  AxisKind kind = AxisKind::kValues;
  std::vector<std::string> values;  // kind values: as written (YAML scalars)
  double from = 0.0, to = 0.0;      // range; sampled: the bounds
  int n = 0;                        // range: number of points
  AxisScale scale = AxisScale::kLinear;
  bool numeric = true;              // every value a number (heat maps need numbers)
};

struct SweepSamples {
  SampleMethod method = SampleMethod::kLhs;
  int n = 0;                   // number of samples (0: no sampled axes)
  void Serialize(Archive& a);
};

struct SweepSynthesis {
  std::string form = "proof";
  std::string objective = "min-trace";
  double qmin = 1.0;
  double epsilon = 1e-6;
  bool normalise = false;
  std::string backend = "ipopt";  // ipopt | nlopt | care
  std::string gain_convention = "paper";
  void Serialize(Archive& a);
};

struct SweepHeatmap {
  std::string x, y;                 // axis keys
  std::string value = "margin_min";  // a results.csv column
  std::string boundary;             // a column whose level set is drawn ("" : none)
  double level = 0.0;               // the level of that column where the condition stops holding
  std::string law;                  // which law's points ("": the first law)
  void Serialize(Archive& a);
};

struct SweepSpec {
  std::string file;             // the spec's path
  std::string name;
  std::string description;
  std::string base;             // the base scenario (absolute; relative to the spec in the file)
  std::vector<std::string> laws;
  std::vector<std::string> sets;  // KEY=VALUE applied to every point, before the axes
  std::vector<SweepAxis> axes;    // in spec order; grid axes first vary slowest
  SweepSamples samples;
  std::uint64_t seed = 1;
  GainsPolicy gains = GainsPolicy::kFixed;
  SweepSynthesis synthesis;
  double divergence_threshold = 1e8;  // |state| above it: diverged
  // Grid of the Lyapunov analysis (V-dot, the margin of (20)): every k-th output sample, k the
  // nearest integer to analysis_dt / output.dt (the bound's spectral norms per sample are the
  // cost: README, "What each point records"); 0: the full output grid.
  double analysis_dt = 0.1;
  std::vector<SweepHeatmap> heatmaps;
  PerRobotLayout per_robot = PerRobotLayout::kAuto;
  YAML::Node yaml;  // as read (written back into sweep.json)
};

struct SweepPoint {
  int index = 0;
  std::string law;
  std::vector<std::string> values;  // per axis, the value as applied (text)
  std::vector<std::string> sets;    // every --set of this point: spec sets, law, axes
};

// Reads and validates a spec; InputError (file:line, field, what) for anything wrong, including
// an axis key the scenario schema does not know and a base scenario that does not load.
SweepSpec LoadSweepSpec(const std::string& path);

// Every point, in index order: laws vary slowest, then the grid axes in spec order (the last
// fastest), then the samples. A sampled value depends only on the seed, the axis and the sample
// index (counter-based), and for lhs on the number of samples.
std::vector<SweepPoint> ExpandPoints(const SweepSpec& spec);

// A set of the spec (set:, an axis key) that no point uses (an option of a law the sweep does
// not run, a tolerance of a fixed-step backend, ...): InputError at its line. One point of each
// kind is loaded (alike in what decides use: lib/scenario/option_use.h), not every point. Returns
// those points' warnings, each named by its index (studies/common/warnings.h).
std::vector<NamedRun> RefuseSetsNoPointUses(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                            const YAML::Node& base_root);

// Uniform [0, 1) from a counter: a function of (seed, stream, index) only.
double CounterUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index);

// "{:.17g}": every double written so that it reads back to the same bits.
std::string ExactNumber(double v);

}  // namespace concord

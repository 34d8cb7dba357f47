#include "studies/sweep/spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <memory>
#include <numeric>
#include <utility>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/laws/registry.h"
#include "lib/scenario/scenario.h"
#include "lib/scenario/schema.h"
#include "lib/scenario/limits.h"
#include "lib/scenario/option_use.h"
#include "lib/scenario/yaml_reader.h"
#include "synthesis/request.h"
#include "synthesis/synthesis.h"

namespace concord {

namespace fs = std::filesystem;

namespace {

std::string MarkString(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return file;
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A YAML value as the text of a --set assignment (flow style for lists and maps).
std::string FlowText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool IsNumber(const std::string& s, double* out = nullptr) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  if (out) *out = v;
  return true;
}

// Ends exactly as written; log ranges geometric.
std::vector<double> RangeValues(double from, double to, int n, AxisScale scale) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) {
    const double f = n == 1 ? 0.0 : static_cast<double>(k) / (n - 1);
    v[k] = scale == AxisScale::kLog ? std::exp(std::log(from) + f * (std::log(to) - std::log(from))) : from + f * (to - from);
  }
  v.front() = from;
  if (n > 1) v.back() = to;
  return v;
}

AxisScale ScaleOf(YamlReader& r) {
  return r.Choice("scale", "linear", {"linear", "log"}) == "log" ? AxisScale::kLog : AxisScale::kLinear;
}

SweepAxis ReadAxis(YamlReader a, bool& any_sampled) {
  SweepAxis ax;
  ax.key = a.String("key", "");
  if (ax.key.empty()) a.Fail("key", "required: the scenario key this axis sets, e.g. law.r");
  if (ax.key.find('=') != std::string::npos || ax.key.front() == '.' || ax.key.back() == '.')
    a.Fail("key", fmt::format("'{}' is not a dotted scenario key", ax.key));
  const int given = a.Has("values") + a.Has("range") + a.Has("bounds");
  if (given != 1) a.Fail("key", fmt::format("axis '{}' needs exactly one of values (a list), range "
                                             "{{from, to, n, scale}} or bounds [lo, hi] (sampled)", ax.key));
  if (a.Has("values")) {
    const YAML::Node v = a.Node("values");
    if (!v.IsSequence() || v.size() == 0) a.Fail("values", "expected a non-empty list of values");
    for (const auto& e : v) {
      ax.values.push_back(FlowText(e));
      ax.numeric = ax.numeric && e.IsScalar() && IsNumber(e.Scalar());
    }
  } else if (a.Has("range")) {
    ax.kind = AxisKind::kRange;
    YamlReader r = a.Map("range");
    ax.from = r.Number("from");
    ax.to = r.Number("to");
    const long n = r.Integer("n", 0);
    if (n < 1 || n > 100000) r.Fail("n", fmt::format("expected a number of points 1..100000, found {}", n));
    ax.n = static_cast<int>(n);
    ax.scale = ScaleOf(r);
    if (ax.scale == AxisScale::kLog && !(ax.from > 0 && ax.to > 0))
      r.Fail("from", fmt::format("a log range needs from > 0 and to > 0, found {} and {}", ax.from, ax.to));
    r.Finish();
    for (double v : RangeValues(ax.from, ax.to, ax.n, ax.scale)) ax.values.push_back(ExactNumber(v));
  } else {
    ax.kind = AxisKind::kSampled;
    any_sampled = true;
    const Eigen::VectorXd b = a.Vector("bounds", 2);
    ax.from = b(0);
    ax.to = b(1);
    if (!(ax.from < ax.to)) a.Fail("bounds", fmt::format("expected [lo, hi] with lo < hi, found [{}, {}]", ax.from, ax.to));
    ax.scale = ScaleOf(a);
    if (ax.scale == AxisScale::kLog && !(ax.from > 0)) a.Fail("bounds", "log sampling needs lo > 0");
  }
  a.Finish();
  return ax;
}

}  // namespace

const char* ToString(AxisKind k) {
  return k == AxisKind::kValues ? "values" : k == AxisKind::kRange ? "range" : "sampled";
}
const char* ToString(AxisScale s) { return s == AxisScale::kLog ? "log" : "linear"; }
const char* ToString(SampleMethod m) { return m == SampleMethod::kLhs ? "lhs" : "random"; }
const char* ToString(GainsPolicy g) { return g == GainsPolicy::kFixed ? "fixed" : "resynthesise"; }
const char* ToString(PerRobotLayout l) {
  return l == PerRobotLayout::kAuto ? "auto" : l == PerRobotLayout::kColumns ? "columns" : "files";
}

std::string ExactNumber(double v) { return fmt::format("{:.17g}", v); }

double CounterUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index) {
  const std::uint64_t h = SplitMix(SplitMix(SplitMix(seed) ^ stream) ^ index);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

void SweepSamples::Serialize(Archive& a) {
  a.Enum("method", method, {{SampleMethod::kLhs, "lhs"}, {SampleMethod::kRandom, "random"}});
  a.Integer("n", n, [](double v) {
    return v >= 0 && v <= 1000000 ? std::string() : fmt::format("expected a number of samples 0..1000000, found {}", v);
  });
}

void SweepSynthesis::Serialize(Archive& a) {
  a.Choice("form", form, {"proof", "form8"});
  a.Choice("objective", objective, synthesis::ObjectiveNames());
  a.Number("qmin", qmin, Positive());
  a.Number("epsilon", epsilon, Positive());
  a.Bool("normalise", normalise);
  a.Choice("backend", backend, synthesis::BackendFamilies());
  a.Choice("gain_convention", gain_convention, {"paper", "inverse"});
  if (a.reading() && !synthesis::Supports(synthesis::BackendName(backend, "slsqp"), synthesis::ParseForm(form),
                                          synthesis::ParseObjective(objective)))
    a.Fail("backend", fmt::format("the {} backend cannot solve objective {} of form {}", backend, objective, form));
}

void SweepHeatmap::Serialize(Archive& a) {
  a.Text("x", x);
  a.Text("y", y);
  a.Text("value", value);
  a.Text("boundary", boundary);
  a.Number("level", level);
  a.Text("law", law);
}

namespace {

// name, description and the base scenario (absolute; relative to the spec in the file).
void ReadHeader(YamlReader& top, SweepSpec& spec) {
  spec.name = top.String("name", fs::path(spec.file).stem().string());
  spec.description = top.String("description", "");
  const std::string base = top.String("base", "");
  if (base.empty()) top.Fail("base", "required: the base scenario (a path relative to the spec)");
  fs::path bp(base);
  if (bp.is_relative()) bp = fs::absolute(fs::path(spec.file)).parent_path() / bp;
  spec.base = bp.lexically_normal().string();
  if (!fs::exists(spec.base)) top.Fail("base", fmt::format("no such scenario file: {} (relative to the spec)", spec.base));
  if (IsSpecialFile(spec.base)) top.Fail("base", spec.base + " " + kSpecialFile);
}

void ReadLaws(YamlReader& top, SweepSpec& spec) {
  if (!top.Has("laws")) return;
  const YAML::Node l = top.Node("laws");
  std::vector<std::string> names;
  if (l.IsScalar()) names.push_back(l.Scalar());
  else if (l.IsSequence()) for (const auto& e : l) names.push_back(e.IsScalar() ? e.Scalar() : FlowText(e));
  else top.Fail("laws", "expected a law or a list of laws");
  for (const auto& n : names) {
    if (!Laws().Find(n)) {
      const std::string near = NearestName(n, LawNames());
      top.Fail("laws", fmt::format("unknown law '{}'; expected one of {}{}", n, JoinNames(LawNames()),
                                   near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    spec.laws.push_back(n);
  }
  if (spec.laws.empty()) top.Fail("laws", "expected at least one law");
}

// Overrides for every point: {dotted.key: value}. Nested maps are merged key by key ({faults:
// {noise_sigma: 0}} is faults.noise_sigma=0), never replacing the base's whole map; lists and
// scalars are set as written.
void ReadSets(YamlReader& top, SweepSpec& spec) {
  YamlReader set = top.Map("set");
  std::function<void(const std::string&, const YAML::Node&)> flatten = [&](const std::string& key, const YAML::Node& v) {
    if (v.IsMap() && v.size() > 0) {
      for (const auto& kv : v) flatten(key + "." + kv.first.Scalar(), kv.second);
    } else {
      spec.sets.push_back(key + "=" + FlowText(v));
    }
  };
  for (const auto& k : set.Keys()) flatten(k, set.Node(k));
}

// A list whose entries must be maps: the entry's own message for one that is not.
void RequireMaps(const YAML::Node& list, const std::string& file, const std::string& key, const std::string& expected) {
  for (std::size_t k = 0; k < list.size(); ++k)
    if (!list[k].IsMap())
      throw InputError(MarkString(file, list[k].Mark()), fmt::format("{}[{}]", key, k + 1), "expected " + expected);
}

bool ReadAxes(YamlReader& top, SweepSpec& spec, std::shared_ptr<const YamlSource> src) {
  bool any_sampled = false;
  const YAML::Node axes = top.Node("axes");
  if (!axes.IsDefined() || axes.IsNull()) return false;
  if (!axes.IsSequence()) top.Fail("axes", "expected a list of axes, each {key, values | range | bounds}");
  RequireMaps(axes, spec.file, "axes", "{key, values | range | bounds}");
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::string field = fmt::format("axes[{}]", k + 1);
    spec.axes.push_back(ReadAxis(YamlReader(axes[k], src, field), any_sampled));
    for (std::size_t j = 0; j + 1 < spec.axes.size(); ++j)
      if (spec.axes[j].key == spec.axes.back().key)
        throw InputError(MarkString(spec.file, axes[k].Mark()), field + ".key",
                         fmt::format("'{}' is swept twice", spec.axes.back().key));
  }
  return any_sampled;
}

void ReadSamples(YamlReadArchive& a, SweepSpec& spec, bool any_sampled) {
  bool missing = false;
  a.Section("samples", [&](Archive& s) {
    spec.samples.Serialize(s);
    missing = any_sampled && spec.samples.n == 0;
    if (!missing && !any_sampled && spec.samples.n > 0)
      s.Fail("n", "samples are drawn for axes with bounds: no axis has bounds");
  });
  if (missing) a.Fail("samples", "an axis has bounds (sampled): give samples: {method: lhs|random, n: N}");
}

// A heat map is over two different numeric axes of the spec, for one of its laws.
void CheckHeatmap(Archive& h, const SweepSpec& spec, const SweepHeatmap& m) {
  for (const std::string which : {"x", "y"}) {
    const std::string& key = which == "x" ? m.x : m.y;
    auto it = std::find_if(spec.axes.begin(), spec.axes.end(), [&](const SweepAxis& a) { return a.key == key; });
    if (it == spec.axes.end()) h.Fail(which, fmt::format("'{}' is not one of the spec's axes", key));
    if (!it->numeric) h.Fail(which, fmt::format("axis '{}' has values that are not numbers; a heat map needs numbers", key));
  }
  if (m.x == m.y) h.Fail("y", "x and y must be two different axes");
  if (!m.law.empty() && !spec.laws.empty() && std::find(spec.laws.begin(), spec.laws.end(), m.law) == spec.laws.end())
    h.Fail("law", fmt::format("'{}' is not one of the spec's laws", m.law));
}

void ReadHeatmaps(YamlReadArchive& a, SweepSpec& spec) {
  if (!a.Has("heatmaps")) return;
  const YAML::Node hm = a.reader()->Node("heatmaps");
  if (!hm.IsSequence()) a.Fail("heatmaps", "expected a list of {x, y, value, boundary, level}");
  RequireMaps(hm, spec.file, "heatmaps", "{x, y, value, boundary, level}");
  std::size_t count = 0;
  a.List(
      "heatmaps", count,
      [&](Archive& h, std::size_t k) {
        spec.heatmaps.resize(count);
        spec.heatmaps[k].Serialize(h);
        CheckHeatmap(h, spec, spec.heatmaps[k]);
      },
      Style::kFlow, "{x, y, value, boundary, level}");
}

// The points the spec implies, multiplied without wrapping around: each has an int index and is
// a SweepPoint held in memory with at least one std::string per --set it carries, so more than
// INT_MAX of them, or more than the machine's memory holds, can never run.
void CheckPointCount(const SweepSpec& spec) {
  std::uint64_t points = std::max<std::uint64_t>(1, spec.laws.size());
  bool sampled = false;
  for (const auto& ax : spec.axes) {
    if (ax.kind == AxisKind::kSampled) sampled = true;
    else points = SaturatingProduct({points, ax.values.size()});
  }
  if (sampled) points = SaturatingProduct({points, static_cast<std::uint64_t>(spec.samples.n)});
  const std::uint64_t per_point = sizeof(SweepPoint) + (spec.sets.size() + 1 + 2 * spec.axes.size()) * sizeof(std::string);
  // A spec without axes is one point per law: the const lookup then gives an invalid node,
  // whose Mark() throws yaml-cpp's InvalidNode (it escaped as exit 3).
  const YAML::Node axes = std::as_const(spec.yaml)["axes"];
  const std::string where = axes.IsDefined() ? MarkString(spec.file, axes.Mark()) : spec.file;
  const std::string count = points == UINT64_MAX ? "more than 1.8e19" : std::to_string(points);
  const int max = std::numeric_limits<int>::max();
  if (points > static_cast<std::uint64_t>(max))
    throw InputError(where, "axes", fmt::format("the spec has {} points (laws x axis values x samples); at most {} "
                                                "(a point's index is an int)", count, max));
  const std::uint64_t bytes = SaturatingProduct({points, per_point}), memory = PhysicalMemoryBytes();
  if (bytes > memory)
    throw InputError(where, "axes", fmt::format("the spec's {} points need at least {} bytes to list; this machine "
                                                "has {} bytes of memory", count, bytes, memory));
}

// The base with the spec's overrides must load; each axis key must be a scenario key (its first
// value applied). A bad value at some point is that point's failure, not the spec's.
void CheckAgainstBase(SweepSpec& spec) {
  const YAML::Node root = LoadYamlFile(spec.base);
  LoadOptions shared;  // a set no point uses is refused over the points (RefuseSetsNoPointUses)
  shared.shared_sets = kAllSetsShared;
  try {
    ParseScenario(root, spec.base, spec.sets, shared);
  } catch (const InputError& e) {
    throw InputError(MarkString(spec.file, spec.yaml["set"].IsDefined() ? spec.yaml["set"].Mark() : spec.yaml["base"].Mark()),
                     "set", fmt::format("the base scenario with the spec's overrides does not load: {}", e.what()));
  }
  for (std::size_t k = 0; k < spec.axes.size(); ++k) {
    const SweepAxis& ax = spec.axes[k];
    std::vector<std::string> sets = spec.sets;
    sets.push_back(ax.key + "=" + (ax.kind == AxisKind::kSampled ? ExactNumber(ax.from) : ax.values.front()));
    try {
      ParseScenario(root, spec.base, sets, shared);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find("unknown key") != std::string::npos || what.find("expected a map") != std::string::npos)
        throw InputError(MarkString(spec.file, spec.yaml["axes"][k]["key"].Mark()), fmt::format("axes[{}].key", k + 1),
                         fmt::format("'{}' is not a scenario key: {}", ax.key, what));
    }
  }
  if (spec.laws.empty()) spec.laws.push_back(ParseScenario(root, spec.base, spec.sets, shared).law.name);
}

}  // namespace

SweepSpec LoadSweepSpec(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  spec.yaml = LoadYamlFile(path);
  if (!spec.yaml.IsMap()) throw InputError(path, "", "expected a sweep spec: a map with base, laws, axes, ...");
  auto src = std::make_shared<YamlSource>();
  src->file = path;
  YamlReadArchive a(YamlReader(spec.yaml, src, ""));
  YamlReader& top = *a.reader();
  ReadSchemaVersion(top, "concord.sweep_spec", 1);
  ReadHeader(top, spec);
  ReadLaws(top, spec);
  ReadSets(top, spec);
  a.Unsigned("seed", spec.seed);
  a.Enum("gains", spec.gains, {{GainsPolicy::kFixed, "fixed"}, {GainsPolicy::kResynthesise, "resynthesise"}});
  a.Section("synthesis", spec.synthesis);
  a.Number("divergence_threshold", spec.divergence_threshold, Positive());
  a.Number("analysis_dt", spec.analysis_dt, [](double v) {
    return v >= 0 ? std::string() : fmt::format("expected a time >= 0 (0: the output grid), found {}", v);
  });
  a.Enum("per_robot", spec.per_robot,
         {{PerRobotLayout::kAuto, "auto"}, {PerRobotLayout::kColumns, "columns"}, {PerRobotLayout::kFiles, "files"}});
  const bool any_sampled = ReadAxes(top, spec, src);
  ReadSamples(a, spec, any_sampled);
  ReadHeatmaps(a, spec);
  a.Finish();
  CheckPointCount(spec);
  CheckAgainstBase(spec);
  return spec;
}

std::vector<SweepPoint> ExpandPoints(const SweepSpec& spec) {
  std::vector<int> grid, sampled;
  for (std::size_t k = 0; k < spec.axes.size(); ++k) (spec.axes[k].kind == AxisKind::kSampled ? sampled : grid).push_back(static_cast<int>(k));
  std::size_t grid_size = 1;
  for (int k : grid) grid_size *= spec.axes[k].values.size();
  const std::size_t nsamples = sampled.empty() ? 1 : static_cast<std::size_t>(spec.samples.n);
  // Latin hypercube: per axis a permutation of the strata, from the seed and the axis only.
  std::vector<std::vector<std::size_t>> perm(spec.axes.size());
  if (spec.samples.method == SampleMethod::kLhs) {
    for (int k : sampled) {
      auto& p = perm[k];
      p.resize(nsamples);
      std::iota(p.begin(), p.end(), 0);
      for (std::size_t i = nsamples; i > 1; --i) {  // Fisher-Yates with counter-based draws
        const std::size_t j = static_cast<std::size_t>(CounterUniform(spec.seed, 2 * k + 1, i) * static_cast<double>(i));
        std::swap(p[i - 1], p[std::min(j, i - 1)]);
      }
    }
  }
  std::vector<SweepPoint> points;
  int index = 0;
  for (const auto& law : spec.laws) {
    for (std::size_t g = 0; g < grid_size; ++g) {
      for (std::size_t s = 0; s < nsamples; ++s) {
        SweepPoint p;
        p.index = index++;
        p.law = law;
        p.sets = spec.sets;
        p.sets.push_back("law.name=" + law);
        p.values.resize(spec.axes.size());
        std::size_t rest = g;
        for (auto it = grid.rbegin(); it != grid.rend(); ++it) {
          const auto& vals = spec.axes[*it].values;
          p.values[*it] = vals[rest % vals.size()];
          rest /= vals.size();
        }
        for (int k : sampled) {
          const SweepAxis& ax = spec.axes[k];
          const double u = CounterUniform(spec.seed, 2 * k, s);
          const double f = spec.samples.method == SampleMethod::kLhs ? (static_cast<double>(perm[k][s]) + u) / static_cast<double>(nsamples) : u;
          const double v = ax.scale == AxisScale::kLog ? std::exp(std::log(ax.from) + f * (std::log(ax.to) - std::log(ax.from)))
                                             : ax.from + f * (ax.to - ax.from);
          p.values[k] = ExactNumber(v);
        }
        for (std::size_t k = 0; k < spec.axes.size(); ++k) p.sets.push_back(spec.axes[k].key + "=" + p.values[k]);
        points.push_back(std::move(p));
      }
    }
  }
  return points;
}

namespace {

std::string SetKey(const std::string& set) { return set.substr(0, set.find('=')); }

// What decides which of a point's sets are used: the values of the keys that decide use, the
// other keys without their values (lib/scenario/option_use.h). Points alike here use alike.
std::string UseSignature(const SweepPoint& p) {
  std::string sig;
  for (const auto& set : p.sets) sig += (DecidesOptionUse(SetKey(set)) ? set : SetKey(set)) + "\n";
  return sig;
}

}  // namespace

std::vector<NamedRun> RefuseSetsNoPointUses(const SweepSpec& spec, const std::vector<SweepPoint>& points,
                                            const YAML::Node& base_root) {
  LoadOptions shared;
  shared.shared_sets = kAllSetsShared;
  // The keys each kind of point does not use, from its first point that loads (one that does not
  // is that point's failure, later).
  std::set<std::string> loaded;
  std::vector<std::pair<const SweepPoint*, std::map<std::string, std::string>>> unused;  // key -> why
  std::vector<NamedRun> kinds;
  for (const auto& p : points) {
    const std::string sig = UseSignature(p);
    if (loaded.count(sig)) continue;
    try {
      const Scenario s = ParseScenario(base_root, spec.base, p.sets, shared);
      auto& keys = unused.emplace_back(&p, std::map<std::string, std::string>{}).second;
      for (const UnusedSet& u : s.unused_shared_sets) keys.emplace(SetKey(u.set), u.why);
      kinds.emplace_back(std::to_string(p.index), s);
      loaded.insert(sig);
    } catch (const InputError&) {
    }
  }
  if (unused.empty()) return kinds;
  auto refuse = [&](const std::string& key, const std::string& where, const std::string& field) {
    for (const auto& [p, keys] : unused)
      if (!keys.count(key)) return;
    const auto& [p, keys] = unused.front();
    throw InputError(where, field,
                     fmt::format("'{}' has no effect at any point of the sweep (point {}, law {}: {}); remove it, "
                                 "or choose what uses it",
                                 key, p->index, p->law, keys.at(key)));
  };
  const YAML::Node& yaml = spec.yaml;
  for (const auto& set : spec.sets)
    refuse(SetKey(set), MarkString(spec.file, std::as_const(yaml)["set"].Mark()), "set." + SetKey(set));
  for (std::size_t k = 0; k < spec.axes.size(); ++k)
    refuse(spec.axes[k].key, MarkString(spec.file, std::as_const(yaml)["axes"][k]["key"].Mark()),
           fmt::format("axes[{}].key", k + 1));
  return kinds;
}

}  // namespace concord

// The generated-network sections of a scenario (docs/generated.md): agents, the generator form of
// topology, faults.placement and gains.synthesise. The resolved YAML writes each generator's
// specification back, never its expansion (10,000 robots stay one agents section).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "lib/model/topologies.h"
#include "lib/scenario/limits.h"
#include "lib/scenario/sections.h"
#include "solvers/common/errors.h"

namespace concord {

namespace {

constexpr long kMaxFollowers = 10'000'000;

// key: a positive number (every draw equal) or {distribution: uniform | loguniform, min, max}.
void SerializeDistribution(Archive& a, const std::string& key, Distribution& d) {
  const bool scalar = a.reading() ? !a.Has(key) || a.reader()->Node(key).IsScalar() : d.min == d.max;
  if (scalar) {
    double v = d.min;
    a.Number(key, v, Positive());
    d.min = d.max = v;
    return;
  }
  a.Section(
      key,
      [&](Archive& s) {
        s.Enum("distribution", d.kind,
               {{Distribution::Kind::kUniform, "uniform"}, {Distribution::Kind::kLogUniform, "loguniform"}});
        for (const char* bound : {"min", "max"})
          if (s.reading() && !s.Has(bound)) s.Fail(bound, "required: the distribution's min and max (> 0)");
        s.Number("min", d.min, Positive());
        s.Number("max", d.max, Positive());
        if (s.reading() && d.min > d.max)
          s.Fail("max", fmt::format("expected min <= max, found min {} and max {}", d.min, d.max));
      },
      Style::kFlow);
}

std::vector<std::string> GeneratorNames() {
  std::vector<std::string> names;
  for (const auto& t : Topologies().Entries())
    if (t.generate) names.push_back(t.name);
  return names;
}

// The edges a generator with k draws, counted by its registry entry before any is drawn. The
// network's compressed rows index edges with an int, and each edge holds at least an int and a
// double.
void CheckGeneratedEdges(Archive& a, const TopologyGenerator& g, int followers) {
  const auto& count = Topologies().Get(g.generator).edges;
  if (!count) return;
  const std::uint64_t edges = count(static_cast<std::uint64_t>(followers), static_cast<std::uint64_t>(std::max(g.k, 0)));
  const std::uint64_t max = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  const std::uint64_t bytes = SaturatingProduct({edges, sizeof(int) + sizeof(double)}),
                      memory = static_cast<std::uint64_t>(std::min<double>(static_cast<double>(PhysicalMemoryBytes()),
                                                                           GetLoadMemoryLimit().bytes));
  if (edges > max)
    a.Fail("k", fmt::format("k = {} gives {} edges over {} robots; the network indexes at most {} (an int)", g.k, edges,
                            followers, max));
  if (bytes > memory)
    a.Fail("k", fmt::format("k = {} gives {} edges over {} robots, at least {} bytes; the memory limit is {} (the machine's, or --max-memory)", g.k, edges,
                            followers, bytes, memory));
}

// A lower bound of what every command takes per robot (loading alone: about 0.6 KiB, a run about
// 16 KiB; docs/errors.md "Memory"), checked before the robots are built, so that 10^7 robots are
// refused here instead of allocating until std::bad_alloc.
constexpr double kLoadBytesPerRobot = 4096;

// The memory the robots' tables need, against the request's limit and the machine.
void CheckRobotTablesFit(YamlReader& g, long n) {
  const LoadMemoryLimit limit = GetLoadMemoryLimit();
  const double physical = static_cast<double>(PhysicalMemoryBytes()), bytes = static_cast<double>(n) * kLoadBytesPerRobot;
  const bool by_limit = limit.bytes < physical;
  if (bytes > std::min(limit.bytes, physical))
    g.Fail("n", fmt::format("{} robots need at least {:.3g} bytes ({:.0f} each, a lower bound for every command); the limit is {:.3g} bytes ({})",
                            n, bytes, kLoadBytesPerRobot, by_limit ? limit.bytes : physical,
                            by_limit ? limit.source + "; --max-memory overrides it" : "this machine's physical memory"));
}

}  // namespace

int GeneratedFollowers(YamlReader& top) {
  if (!top.Node("agents").IsMap()) top.Fail("agents", "expected a map {generator, n, seed, mass}");
  YamlReader g = top.Map("agents");
  if (!g.Has("n")) g.Fail("n", "required: the number of robots n >= 1");
  const long n = g.Integer("n", 0);
  if (n < 1 || n > kMaxFollowers)
    g.Fail("n", fmt::format("expected a number of robots 1..{}, found {}", kMaxFollowers, n));
  CheckRobotTablesFit(g, n);
  return static_cast<int>(n);
}

void SerializeAgentsGenerator(Archive& a, AgentsGenerator& g) {
  a.Choice("generator", g.generator, {"double_integrator"});
  a.Integer("n", g.n, [](double v) {
    return v >= 1 && v <= kMaxFollowers ? std::string() : fmt::format("expected a number of robots 1..{}", kMaxFollowers);
  });
  a.Unsigned("seed", g.seed);
  if (a.reading() && !a.Has("mass"))
    a.Fail("mass", "required: every robot's mass, or {distribution: uniform | loguniform, min, max}");
  SerializeDistribution(a, "mass", g.mass);
  if (a.reading() && (a.states() != 4 || a.inputs() != 2))
    a.Fail("generator", fmt::format("double_integrator robots have 4 states and 2 inputs; the leader has {} and {}",
                                    a.states(), a.inputs()));
}

void SerializeTopologyGenerator(Archive& a, TopologyGenerator& g) {
  const std::vector<std::string> names = GeneratorNames();
  a.Choice("generator", g.generator, names);
  const TopologyPlugin& p = Topologies().Get(g.generator);
  if (p.takes_k) {
    if (a.reading() && !a.Has("k")) g.k = p.default_k;
    if (g.k > 0 || a.reading()) a.Integer("k", g.k, IntegerAtLeast(1, "expected an integer k >= 1"));
    if (a.reading()) CheckGeneratedEdges(a, g, a.followers());
  } else if (a.reading() && a.Has("k")) {
    std::vector<std::string> with_k;
    for (const auto& t : Topologies().Entries())
      if (t.generate && t.takes_k) with_k.push_back(t.name);
    a.Fail("k", fmt::format("the {} generator takes no k (these do: {})", g.generator, JoinNames(with_k)));
  }
  a.Unsigned("seed", g.seed);
  SerializeDistribution(a, "weights", g.weights);
}

Graph BuildGeneratedTopology(const TopologyGenerator& g, int followers) {
  Graph graph = Topologies().Get(g.generator).generate(followers, TopologyParams{g.k, g.seed});
  // The weights' draws use their own stream of the seed, apart from the random generator's.
  if (g.weights.min != 1.0 || g.weights.max != 1.0) DrawWeights(graph, g.seed ^ 0x5745494748545321ull, g.weights);
  return graph;
}

void SerializePlacement(Archive& a, FaultPlacement& p) {
  const int N = a.followers();
  if (a.reading() && a.Has("robots") == a.Has("count"))
    a.Fail(a.Has("robots") ? "count" : "robots",
           a.Has("robots") ? "give either robots: [i, ...] or count: K (drawn from seed), not both"
                           : "required: robots: [i, ...], or count: K robots drawn from seed");
  if (a.reading() ? a.Has("robots") : p.count == 0) {
    Eigen::VectorXd ids(static_cast<int>(p.robots.size()));
    for (int k = 0; k < ids.size(); ++k) ids(k) = p.robots[k];
    a.Vector("robots", ids, -1);
    if (a.reading()) {
      std::set<int> chosen;
      for (int k = 0; k < ids.size(); ++k) {
        if (ids(k) != std::floor(ids(k)) || ids(k) < 1 || ids(k) > N || chosen.count(static_cast<int>(ids(k))))
          a.Fail("robots", fmt::format("expected distinct robot ids 1..{}, found {}", N, NumberText(ids(k))));
        chosen.insert(static_cast<int>(ids(k)));
      }
      if (chosen.empty()) a.Fail("robots", "expected at least one robot id");
      p.robots.assign(chosen.begin(), chosen.end());
    }
  } else {
    a.Integer("count", p.count, [N](double v) {
      return v >= 1 && v <= N ? std::string() : fmt::format("expected a count 1..{} (the number of robots)", N);
    });
    a.Unsigned("seed", p.seed);
    if (a.reading()) p.robots = ChooseRobots(N, p.count, p.seed);
  }
  if (a.reading() && !a.Has("type")) a.Fail("type", "required: constant, ramp or noisy (the paper's fault types)");
  a.Enum("type", p.type, {{FaultType::kConstant, "constant"}, {FaultType::kRamp, "ramp"}, {FaultType::kNoisy, "noisy"}});
  if (a.reading() && a.states() < 4) a.Fail("type", "placed faults act on vx and vy: robots of at least 4 states");
  if (a.reading() && !a.Has("window")) a.Fail("window", "required: [t_on, t_off] (t_off may be .inf: permanent)");
  SerializeWindow(a, p.t_on, p.t_off);
  if (a.reading() && !a.Has("magnitude")) p.magnitude = DefaultFaultMagnitude(p.type);
  a.Number("magnitude", p.magnitude);
  if (p.type == FaultType::kRamp) a.Number("slope", p.slope);
  else if (a.reading() && a.Has("slope")) a.Fail("slope", "only a ramp has a slope");
}

std::vector<FaultSpec> PlacedSignals(const FaultPlacement& p, int k, int states) {
  CONCORD_THROW_UNLESS(states >= 4, "placed faults need vx and vy");
  std::vector<FaultSpec> out;
  out.reserve(2 * p.robots.size());
  for (int robot : p.robots) {
    for (const auto& [component, index, sign] : {std::tuple{"vx", 2, 1.0}, std::tuple{"vy", 3, -1.0}}) {
      FaultSpec f;
      f.robot = robot;
      f.component = component;
      f.component_index = index;
      f.t_on = p.t_on;
      f.t_off = p.t_off;
      f.placement = k;
      if (p.type == FaultType::kRamp) f.ramp = std::make_pair(sign * p.slope, -sign * p.magnitude);
      else f.constant = sign * p.magnitude;
      f.noise = p.type == FaultType::kNoisy;
      out.push_back(f);
    }
  }
  return out;
}

void SerializeGainsSynthesis(Archive& a, GainsSynthesis& g) {
  if (a.reading()) g.where = a.Where("form");  // the section, when form is not given
  a.Text("form", g.form);
  a.Text("objective", g.objective);
  a.Number("qmin", g.qmin);
  a.Number("epsilon", g.epsilon);
  a.Text("backend", g.backend);
  a.Text("algorithm", g.algorithm);
  if (!a.reading()) return;
  for (const char* key : {"form", "objective", "qmin", "epsilon", "backend", "algorithm"})
    g.where_by_key[key] = a.Where(key);
}

const char* ToString(FaultType t) {
  switch (t) {
    case FaultType::kRamp: return "ramp";
    case FaultType::kNoisy: return "noisy";
    default: return "constant";
  }
}

double DefaultFaultMagnitude(FaultType t) {
  switch (t) {
    case FaultType::kRamp: return 3.0;   // 2b, b = 1.5: v = 0.1 t - 3 (f_x2)
    case FaultType::kNoisy: return 1.5;  // d (f_x4 = d + omega)
    default: return 2.0;                 // a (f_x1 = a)
  }
}

}  // namespace concord

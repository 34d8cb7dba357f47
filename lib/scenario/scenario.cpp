#include "lib/scenario/scenario.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "solvers/common/errors.h"
#include "lib/scenario/yaml_reader.h"

namespace concord {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int RobotId(YamlReader& parent, const std::string& key, int followers) {
  int id = 0;
  try {
    std::size_t used = 0;
    id = std::stoi(key, &used);
    if (used != key.size()) id = 0;
  } catch (const std::exception&) {
    id = 0;
  }
  if (id < 1 || (followers > 0 && id > followers))
    parent.Fail(key, followers > 0 ? fmt::format("expected a robot id 1..{}", followers)
                                   : std::string("expected a robot id 1, 2, ..."));
  return id;
}

// A scalar for every robot, or {all: v, <id>: v, ...}.
PerRobot ReadPerRobot(YamlReader& r, const std::string& key, PerRobot fallback, int followers,
                      bool positive) {
  if (!r.Has(key)) return fallback;
  const YAML::Node n = r.Node(key);
  PerRobot p = fallback;
  auto check = [&](double v, const std::string& field_key, YamlReader& where) {
    if (positive && !(v > 0.0)) where.Fail(field_key, fmt::format("expected a positive number, found {}", v));
  };
  if (n.IsScalar()) {
    p.all = r.Number(key);
    p.by_robot.clear();
    check(p.all, key, r);
    return p;
  }
  YamlReader m = r.Map(key);
  p.by_robot.clear();
  for (const auto& k : m.Keys()) {
    if (k == "all") {
      p.all = m.Number("all");
      check(p.all, "all", m);
    } else {
      const int id = RobotId(m, k, followers);
      p.by_robot[id] = m.Number(k);
      check(p.by_robot[id], k, m);
    }
  }
  return p;
}

int ComponentIndex(YamlReader& r, const std::string& key, const std::string& value, int n) {
  static const std::vector<std::string> names = {"px", "py", "vx", "vy"};
  for (int k = 0; k < 4 && k < n; ++k)
    if (names[k] == value) return k;
  try {
    std::size_t used = 0;
    const int k = std::stoi(value, &used);
    if (used == value.size() && k >= 0 && k < n) return k;
  } catch (const std::exception&) {
  }
  r.Fail(key, fmt::format("'{}' is not a state component: expected px, py, vx, vy or an index 0..{}",
                          value, n - 1));
}

void ReadAgentDynamics(YamlReader& r, Agent& a, int n, int m, bool is_leader) {
  const bool has_mass = r.Has("mass");
  const bool has_ab = r.Has("A") || r.Has("B");
  if (has_mass && has_ab) r.Fail("mass", "give either mass or the matrices A and B, not both");
  if (has_ab) {
    a.A = r.Matrix("A", n, n);
    a.B = r.Matrix("B", n, m);
    a.mass = 0.0;
  } else {
    const double mass = r.Positive("mass", is_leader ? 0.1 : 1.0);
    if (!has_mass && !is_leader) r.Fail("mass", "required: the robot's mass (or its A and B)");
    const Agent d = DoubleIntegratorAgent(a.id, mass);
    a.mass = mass;
    a.A = d.A;
    a.B = d.B;
    if (a.A.rows() != n || a.B.cols() != m)
      r.Fail("mass", fmt::format("a mass gives the paper's 4-state, 2-input robot; this scenario has "
                                 "{} states and {} inputs", n, m));
  }
}

Graph ReadTopology(YamlReader& top, int N, std::string& name, std::vector<std::string>& warnings) {
  std::vector<std::string> names = TopologyNames();
  names.insert(names.begin(), {"chain", "ring", "random"});
  std::uint64_t seed = 1;
  if (!top.Has("topology")) {
    name = "chain";
  } else if (top.Node("topology").IsScalar() && top.Node("topology").Scalar().rfind("random:", 0) == 0) {
    // random:SEED, a seeded random graph with a spanning tree rooted at the leader
    name = top.Node("topology").Scalar();
    const std::string digits = name.substr(7);
    if (digits.empty() || digits.size() > 19 || digits.find_first_not_of("0123456789") != std::string::npos)
      top.Fail("topology", fmt::format("'{}': expected random or random:SEED with SEED an integer >= 0", name));
    seed = std::stoull(digits);
  } else if (top.Node("topology").IsScalar()) {
    name = top.Choice("topology", "chain", names);
  } else {
    name = "inline";
  }
  Graph g;
  if (name == "chain") {
    g = ChainTopology(N);  // leader -> 1 -> 2 -> ... -> N, for any N
  } else if (name == "ring") {
    g = RingTopology(N);  // the chain closed: 1 also hears N
  } else if (name == "random" || name.rfind("random:", 0) == 0) {
    g = RandomTopology(N, seed);
  } else if (name != "inline") {
    g = NamedTopology(name);
    if (g.size() != N)
      top.Fail("topology", fmt::format("'{}' is a graph of {} followers; the scenario has {}", name,
                                       g.size(), N));
  } else {
    YamlReader t = top.Map("topology");
    g = Graph(N);
    YamlReader pin = t.Map("pinning");
    for (const auto& k : pin.Keys()) {
      const int i = RobotId(pin, k, N);
      const double v = pin.Number(k);
      if (v < 0) pin.Fail(k, fmt::format("pinning gains are >= 0, found {}", v));
      g.SetPinning(i, v);
    }
    pin.Finish();
    const YAML::Node edges = t.Node("edges");
    if (edges.IsDefined() && !edges.IsNull()) {
      if (!edges.IsSequence()) t.Fail("edges", "expected a list of [i, j] or [i, j, weight] (i hears j)");
      for (std::size_t k = 0; k < edges.size(); ++k) {
        const std::string field = fmt::format("topology.edges[{}]", k + 1);
        const std::string where = t.Where("edges");
        const YAML::Node e = edges[k];
        if (!e.IsSequence() || (e.size() != 2 && e.size() != 3))
          throw InputError(where, field, "expected [i, j] or [i, j, weight]: robot i hears robot j");
        const double i = AsNumber(e[0], where, field), j = AsNumber(e[1], where, field);
        const double w = e.size() == 3 ? AsNumber(e[2], where, field) : 1.0;
        if (i != std::floor(i) || j != std::floor(j) || i < 1 || j < 1 || i > N || j > N)
          throw InputError(where, field, fmt::format("robot ids are 1..{} (the leader is 'pinning')", N));
        if (i == j) throw InputError(where, field, "a robot cannot hear itself");
        if (!(w > 0)) throw InputError(where, field, fmt::format("weights are > 0, found {}", w));
        g.SetEdge(static_cast<int>(i), static_cast<int>(j), w);
      }
    }
    const bool allow = t.Bool("allow_no_spanning_tree", false);
    t.Finish();
    if (!g.HasSpanningTreeFromLeader()) {
      std::string lost;
      for (int i : g.UnreachableFromLeader()) lost += (lost.empty() ? "" : ", ") + std::to_string(i);
      const std::string msg = fmt::format(
          "no directed spanning tree rooted at the leader (Assumption 1): robots {} cannot be "
          "reached", lost);
      if (!allow) top.Fail("topology", msg + "; set topology.allow_no_spanning_tree: true to run anyway");
      warnings.push_back("topology: " + msg);
    }
  }
  return g;
}

FaultSpec ReadFaultSignal(const YAML::Node& node, std::shared_ptr<const YamlSource> src,
                          std::size_t k, int N, int n) {
  YamlReader r(node, src, fmt::format("faults.signals[{}]", k + 1));
  FaultSpec f;
  f.robot = static_cast<int>(r.Integer("robot", 0));
  if (f.robot < 1 || f.robot > N) r.Fail("robot", fmt::format("expected a robot id 1..{}", N));
  f.component = r.String("component", "vx");
  f.component_index = ComponentIndex(r, "component", f.component, n);
  if (!r.Has("window")) r.Fail("window", "required: [t_on, t_off] (t_off may be .inf: permanent)");
  const YAML::Node wn = r.Node("window");
  if (!wn.IsSequence() || wn.size() != 2) r.Fail("window", "expected [t_on, t_off]");
  f.t_on = AsNumber(wn[0], r.Where("window"), r.Field("window") + "[1]");
  try {
    f.t_off = wn[1].as<double>();
  } catch (const YAML::Exception&) {
    r.Fail("window", "t_off is not a number (use .inf for a permanent fault)");
  }
  if (std::isnan(f.t_off) || f.t_off == -kInf || f.t_off < f.t_on)
    r.Fail("window", fmt::format("expected t_on <= t_off, found [{}, {}]", f.t_on, f.t_off));
  if (r.Has("constant")) f.constant = r.Number("constant");
  if (r.Has("ramp")) {
    const Eigen::VectorXd ab = r.Vector("ramp", 2);
    f.ramp = std::make_pair(ab(0), ab(1));
  }
  if (r.Has("noise")) {
    const YAML::Node nn = r.Node("noise");
    if (nn.IsScalar()) {
      f.noise = r.Bool("noise", false);
    } else {
      YamlReader nr = r.Map("noise");
      f.noise = true;
      if (nr.Has("sigma")) {
        f.noise_sigma = nr.Number("sigma");
        if (*f.noise_sigma < 0) nr.Fail("sigma", "a standard deviation is >= 0");
      }
      f.noise_mean = nr.Number("mean", 0.0);
      if (nr.Has("stream")) {
        const long s = nr.Integer("stream", 0);
        if (s < 0) nr.Fail("stream", "expected an integer >= 0");
        f.stream = static_cast<std::uint64_t>(s);
      }
      nr.Finish();
    }
  }
  r.Finish();  // an unknown key first: it may be a misspelt term
  if (!f.constant && !f.ramp && !f.noise)
    r.Fail("constant", "a signal needs at least one term: constant, ramp [a, b] or noise");
  return f;
}

std::vector<TopologyEdit> ReadTopologyEdits(YamlReader& top, int N, double horizon) {
  std::vector<TopologyEdit> edits;
  if (!top.Has("topology_edits")) return edits;
  const YAML::Node list = top.Node("topology_edits");
  if (list.IsNull()) return edits;
  if (!list.IsSequence())
    top.Fail("topology_edits", "expected a list of {t, add: [[i, j], ...], remove: [[i, j], ...]}");
  for (std::size_t k = 0; k < list.size(); ++k) {
    YamlReader r(list[k], top.source(), fmt::format("topology_edits[{}]", k + 1));
    if (!list[k].IsMap()) top.Fail("topology_edits", fmt::format("entry {} is not a map {{t, add, remove}}", k + 1));
    TopologyEdit e;
    if (!r.Has("t")) r.Fail("t", "required: the time of the edit, s");
    e.t = r.Number("t");
    if (!(e.t > 0.0 && e.t < horizon))
      r.Fail("t", fmt::format("expected a time inside the horizon, 0 < t < {}, found {}", horizon, e.t));
    auto edges = [&](const std::string& key, bool weighted) {
      std::vector<TopologyEdit::Edge> out;
      if (!r.Has(key)) return out;
      const YAML::Node n = r.Node(key);
      if (n.IsNull()) return out;
      const std::string what = weighted ? "[i, j] or [i, j, weight]" : "[i, j]";
      if (!n.IsSequence()) r.Fail(key, "expected a list of " + what + " (robot i receives robot j; j = 0: the leader)");
      for (std::size_t q = 0; q < n.size(); ++q) {
        const std::string field = fmt::format("{}[{}]", r.Field(key), q + 1);
        const std::string where = r.Where(key);
        const YAML::Node en = n[q];
        if (!en.IsSequence() || en.size() < 2 || en.size() > (weighted ? 3u : 2u))
          throw InputError(where, field, "expected " + what + ": robot i receives robot j (j = 0: the leader)");
        const double i = AsNumber(en[0], where, field), j = AsNumber(en[1], where, field);
        const double w = en.size() == 3 ? AsNumber(en[2], where, field) : 1.0;
        if (i != std::floor(i) || i < 1 || i > N)
          throw InputError(where, field, fmt::format("robot {} does not exist: receivers are 1..{}", i, N));
        if (j != std::floor(j) || j < 0 || j > N)
          throw InputError(where, field, fmt::format("robot {} does not exist: senders are 0 (the leader)..{}", j, N));
        if (i == j) throw InputError(where, field, "a robot cannot hear itself");
        if (!(w > 0) || !std::isfinite(w)) throw InputError(where, field, fmt::format("weights are > 0, found {}", w));
        out.push_back({static_cast<int>(i), static_cast<int>(j), w});
      }
      return out;
    };
    e.remove = edges("remove", false);
    e.add = edges("add", true);
    r.Finish();
    if (e.add.empty() && e.remove.empty()) r.Fail("add", "an edit needs at least one edge to add or remove");
    edits.push_back(std::move(e));
  }
  std::stable_sort(edits.begin(), edits.end(), [](const TopologyEdit& a, const TopologyEdit& b) { return a.t < b.t; });
  return edits;
}

YAML::Node PerRobotYaml(const PerRobot& p) {
  if (p.by_robot.empty()) return YAML::Node(p.all);
  YAML::Node n(YAML::NodeType::Map);
  n["all"] = p.all;
  for (const auto& [i, v] : p.by_robot) n[std::to_string(i)] = v;
  return n;
}

YAML::Node VectorYaml(const Eigen::VectorXd& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int k = 0; k < v.size(); ++k) n.push_back(v(k));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node MatrixYaml(const Eigen::MatrixXd& M) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < M.rows(); ++i) n.push_back(VectorYaml(M.row(i).transpose()));
  return n;
}

}  // namespace

namespace {

// Applies the overrides to root in place (YAML::Clone would lose the line numbers).
Scenario ParseInPlace(YAML::Node root, const std::string& file,
                      const std::vector<std::string>& overrides, const std::string& gains_override) {
  auto src = std::make_shared<YamlSource>();
  src->file = file;
  for (const auto& o : overrides) ApplyOverride(root, o, *src);
  if (!root.IsDefined() || root.IsNull())
    throw InputError(file, "", "the scenario is empty: expected a map with horizon, robots, law, ...");
  YamlReader top(root, src, "");
  Scenario s;
  s.file = file;
  s.overrides = overrides;
  s.horizon = top.Positive("horizon", 100.0);

  // Followers first: their ids fix N for every per-robot key.
  if (!top.Has("robots")) top.Fail("robots", "required: a map of robot id -> {mass: ...}");
  YamlReader robots = top.Map("robots");
  const auto ids = robots.Keys();
  if (ids.empty()) top.Fail("robots", "at least one follower is required");
  const int N = static_cast<int>(ids.size());
  for (const auto& k : ids) RobotId(robots, k, N);

  // Leader: fixes n and m.
  YamlReader leader = top.Map("leader");
  s.leader.id = 0;
  int n = 4, m = 2;
  if (leader.Has("A") || leader.Has("B")) {
    const Eigen::MatrixXd A = leader.Matrix("A", -1, -1);
    if (A.rows() != A.cols()) leader.Fail("A", "expected a square matrix");
    n = static_cast<int>(A.rows());
    m = static_cast<int>(leader.Matrix("B", n, -1).cols());
  }
  ReadAgentDynamics(leader, s.leader, n, m, true);
  s.leader_u = leader.Has("u") ? leader.Vector("u", m) : Eigen::VectorXd::Unit(m, 0);
  s.leader.x0 = leader.Has("x0") ? leader.Vector("x0", n) : Eigen::VectorXd::Zero(n);
  s.leader.offset = Eigen::VectorXd::Zero(n);
  leader.Finish();

  // Which state components are p_x and v_x (metrics, plots): the paper's [px, py, vx, vy] by default.
  YamlReader layout = top.Map("state");
  const long px = layout.Integer("px_index", 0), vx = layout.Integer("vx_index", 2);
  if (px < 0 || px >= n) layout.Fail("px_index", fmt::format("expected an index 0..{} of the {} states", n - 1, n));
  if (vx < 0 || vx >= n || vx == px)
    layout.Fail("vx_index", fmt::format("expected an index 0..{} of the {} states, other than px_index", n - 1, n));
  layout.Finish();
  s.leader.px_index = static_cast<int>(px);
  s.leader.vx_index = static_cast<int>(vx);

  for (int i = 1; i <= N; ++i) {
    YamlReader r = robots.Map(std::to_string(i));
    Agent a;
    a.id = i;
    a.px_index = s.leader.px_index;
    a.vx_index = s.leader.vx_index;
    ReadAgentDynamics(r, a, n, m, false);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d(0) = -20.0 * i;  // robot i stands 20 m behind robot i - 1
    a.offset = r.Has("offset") ? r.Vector("offset", n) : d;
    a.x0 = r.Has("x0") ? r.Vector("x0", n) : a.offset;  // at rest, in formation
    r.Finish();
    if (ControllabilityRank(a.A, a.B) < n)
      s.warnings.push_back(fmt::format("robot {}: (A, B) is not controllable (Assumption 2)", i));
    s.robots[i] = a;
  }
  robots.Finish();

  s.graph = ReadTopology(top, N, s.topology, s.warnings);

  YamlReader law = top.Map("law");
  s.law.name = law.Choice("name", "proposed", LawNames());
  s.law.r = ReadPerRobot(law, "r", 5.0, N, true);
  s.law.phi = ReadPerRobot(law, "phi", 1.0, N, false);
  for (const auto& [i, a] : s.robots)
    if (s.law.phi.at(i) < 0) law.Fail("phi", fmt::format("phi_{} = {}: the leakage rate is >= 0", i, s.law.phi.at(i)));
  const double c0_default = s.law.name == "proposed" ? 2.0 : 1.0;  // Section IV; lv, hu: not given
  s.law.c0 = ReadPerRobot(law, "c0", c0_default, N, false);
  s.law.beta0 = ReadPerRobot(law, "beta0", 1.0, N, false);
  for (const auto& [i, a] : s.robots)
    if (s.law.c0->at(i) < 1 || s.law.beta0.at(i) < 1)
      s.warnings.push_back(fmt::format("law: robot {} starts with c0 = {}, beta0 = {}; the paper asks c_i(0), beta_i(0) >= 1",
                                       i, s.law.c0->at(i), s.law.beta0.at(i)));
  s.law.sum_form = law.Choice("sum_form", "eta", {"eta", "printed"});
  s.law.w_source = law.Choice("w_source", "xi", {"xi", "eta"});
  s.law.leakage = law.Choice("leakage", "quadratic", {"quadratic", "linear"});
  s.law.hu_feedforward = law.Number("hu_feedforward", 1.0);
  s.law.gains_from = law.Choice("gains_from", "P", {"P", "file"});
  law.Finish();

  namespace fs = std::filesystem;
  if (!gains_override.empty()) {
    s.gains_file = gains_override;
    top.Has("gains");
  } else {
    const std::string g = top.String("gains", "");
    if (g.empty()) top.Fail("gains", "required: a gains file (e.g. data/paper/published_gains.yaml)");
    const fs::path base = file.empty() ? fs::current_path() : fs::path(file).parent_path();
    const fs::path gp = fs::path(g).is_absolute() ? fs::path(g) : base / g;
    s.gains_file = fs::absolute(gp).lexically_normal().string();
  }
  if (!std::filesystem::exists(s.gains_file)) {
    if (!gains_override.empty()) throw InputError("--gains " + gains_override, "", "no such file");
    top.Fail("gains", "no such file: " + s.gains_file + " (relative paths are relative to the scenario file)");
  }
  s.gains = LoadGains(s.gains_file);
  CompleteGains(s.gains, s.robots, s.law.gains_from);

  YamlReader faults = top.Map("faults");
  s.faults.enabled = faults.Bool("enabled", true);
  s.faults.scale = faults.Number("scale", 1.0);
  if (s.faults.scale < 0) faults.Fail("scale", "expected a number >= 0");
  YamlReader rs = faults.Map("robot_scale");
  for (const auto& k : rs.Keys()) {
    const int i = RobotId(rs, k, N);
    const double v = rs.Number(k);
    if (v < 0) rs.Fail(k, "expected a number >= 0");
    s.faults.robot_scale[i] = v;
  }
  rs.Finish();
  s.faults.noise_sigma = faults.Number("noise_sigma", 0.1);
  if (s.faults.noise_sigma < 0) faults.Fail("noise_sigma", "a standard deviation is >= 0");
  s.faults.seed = faults.Unsigned("seed", 1);
  s.faults.sample_period = faults.Positive("sample_period", 1e-3);
  const YAML::Node sigs = faults.Node("signals");
  if (sigs.IsDefined() && !sigs.IsNull()) {
    if (!sigs.IsSequence()) faults.Fail("signals", "expected a list of fault signals");
    for (std::size_t k = 0; k < sigs.size(); ++k)
      s.faults.signals.push_back(ReadFaultSignal(sigs[k], src, k, N, n));
  }
  for (std::size_t k = 0; k < s.faults.signals.size(); ++k) {
    const FaultSpec& f = s.faults.signals[k];
    if (!f.noise) continue;
    const double span = std::min(f.t_off, s.horizon) - std::max(f.t_on, 0.0);
    const double samples = span / s.faults.sample_period;
    if (samples > 1e8)
      faults.Fail("sample_period", fmt::format("noise of faults.signals[{}] would be sampled {:.3g} times over the "
                                               "horizon (a restart each); at most 1e8", k + 1, samples));
  }
  faults.Finish();

  YamlReader lyap = top.Map("lyapunov");
  s.lyapunov.gamma1 = ReadPerRobot(lyap, "gamma1", 1.0, N, true);
  s.lyapunov.gamma2 = ReadPerRobot(lyap, "gamma2", 1.0, N, true);
  lyap.Finish();

  YamlReader integ = top.Map("integrator");
  s.integrator.name = integ.Choice("name", "dopri5", ode::IntegratorNames());
  s.integrator.rtol = integ.Positive("rtol", 1e-8);
  s.integrator.atol = integ.Positive("atol", 1e-10);
  s.integrator.step = integ.Positive("step", 1e-3);
  s.integrator.max_steps = integ.Integer("max_steps", 5'000'000);
  if (s.integrator.max_steps < 1) integ.Fail("max_steps", "expected an integer >= 1");
  s.integrator.linear_solver = integ.Choice("linear_solver", "dense", {"dense", "klu", "spgmr"});
  s.integrator.quadrature_error_control = integ.Bool("quadrature_error_control", true);
  s.integrator.max_step = integ.Number("max_step", 0.0);
  if (s.integrator.max_step < 0) integ.Fail("max_step", "expected a number >= 0 (0: no limit)");
  if (s.integrator.step > s.horizon) integ.Fail("step", "the step is longer than the horizon");
  if (s.integrator.linear_solver != "dense" && s.integrator.name != "cvode-bdf")
    s.warnings.push_back("integrator.linear_solver=" + s.integrator.linear_solver + " applies to cvode-bdf only; " +
                         s.integrator.name + " ignores it");
  integ.Finish();

  YamlReader out = top.Map("output");
  s.integrator.output_dt = out.Positive("dt", 0.01);
  if (s.integrator.output_dt > s.horizon)
    out.Fail("dt", fmt::format("the output step {} is longer than the horizon {}", s.integrator.output_dt, s.horizon));
  out.Finish();

  YamlReader met = top.Map("metrics");
  s.metrics.band = met.Positive("band", 0.01);
  met.Finish();

  YamlReader iso = top.Map("isolation");
  s.isolation.enabled = iso.Bool("enabled", false);
  s.isolation.signal = iso.Choice("signal", "vx", {"vx", "u"});
  s.isolation.threshold = ReadPerRobot(iso, "threshold", DefaultIsolationThreshold(s.isolation.signal), N, true);
  s.isolation.reading = iso.Choice("reading", "cut", {"cut", "stopped_broadcast"});
  s.isolation.braking = iso.Choice("braking", "instant", {"instant", "coast"});
  s.isolation.dwell = iso.Number("dwell", 1.0);
  if (!(s.isolation.dwell >= 0.0) || !std::isfinite(s.isolation.dwell))
    iso.Fail("dwell", fmt::format("expected a finite time >= 0, s, found {}", s.isolation.dwell));
  iso.Finish();
  s.topology_edits = ReadTopologyEdits(top, N, s.horizon);

  top.String("name", "");
  top.String("description", "");
  top.Finish();
  return s;
}

}  // namespace

double DefaultIsolationThreshold(const std::string& signal) {
  // No paper value (docs/isolation.md): 1.5 m/s is 1.5 times the leader's cruise speed, above
  // every |v_xi| of the paper's low-severity run after convergence (at most 1.38) and below the
  // high-severity peaks (1.86 to 1.90); 50 for ||u_i|| lies above robots 3-5 (at most 30 at high
  // severity) and robot 2 at low severity (27.5), below robot 2 at high severity (282).
  return signal == "u" ? 50.0 : 1.5;
}

Scenario ParseScenario(const YAML::Node& root, const std::string& file,
                       const std::vector<std::string>& overrides, const std::string& gains_override) {
  return ParseInPlace(overrides.empty() ? root : YAML::Clone(root), file, overrides, gains_override);
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& gains_override) {
  return ParseInPlace(LoadYamlFile(path), path, overrides, gains_override);
}

FaultModel BuildFaults(const Scenario& s) {
  std::vector<FaultSignal> signals;
  if (s.faults.enabled) {
    for (const auto& f : s.faults.signals) {
      FaultSignal sig;
      sig.robot = f.robot;
      sig.component = f.component_index;
      sig.t_on = f.t_on;
      sig.t_off = f.t_off;
      auto it = s.faults.robot_scale.find(f.robot);
      sig.severity = s.faults.scale * (it == s.faults.robot_scale.end() ? 1.0 : it->second);
      if (f.constant) {
        FaultTerm t;
        t.kind = FaultTerm::Kind::kConstant;
        t.b = *f.constant;
        sig.terms.push_back(t);
      }
      if (f.ramp) {
        FaultTerm t;
        t.kind = FaultTerm::Kind::kRamp;
        t.a = f.ramp->first;
        t.b = f.ramp->second;
        sig.terms.push_back(t);
      }
      // A zero noise term has no value and no discontinuities: leave it out.
      const double sigma = f.noise_sigma.value_or(s.faults.noise_sigma);
      if (f.noise && (sigma > 0.0 || f.noise_mean != 0.0)) {
        FaultTerm t;
        t.kind = FaultTerm::Kind::kNoise;
        t.sigma = sigma;
        t.mean = f.noise_mean;
        // Default: an independent stream per robot and component.
        t.stream = f.stream.value_or(1000u * static_cast<std::uint64_t>(f.robot) + f.component_index);
        sig.terms.push_back(t);
      }
      if (!sig.terms.empty()) signals.push_back(std::move(sig));
    }
  }
  return FaultModel(std::move(signals), s.faults.seed, s.faults.sample_period);
}

Platoon BuildPlatoon(const Scenario& s) {
  Platoon p;
  p.leader = s.leader;
  p.leader_u = s.leader_u;
  for (const auto& [id, a] : s.robots) p.followers.push_back(a);
  p.graph = s.graph;
  p.gains = s.gains;
  p.faults = BuildFaults(s);
  return p;
}

YAML::Node ToYaml(const Scenario& s) {
  YAML::Node n(YAML::NodeType::Map);
  n["horizon"] = s.horizon;
  YAML::Node leader(YAML::NodeType::Map);
  if (s.leader.mass > 0) {
    leader["mass"] = s.leader.mass;
  } else {
    leader["A"] = MatrixYaml(s.leader.A);
    leader["B"] = MatrixYaml(s.leader.B);
  }
  leader["u"] = VectorYaml(s.leader_u);
  leader["x0"] = VectorYaml(s.leader.x0);
  n["leader"] = leader;
  YAML::Node layout(YAML::NodeType::Map);
  layout["px_index"] = s.leader.px_index;
  layout["vx_index"] = s.leader.vx_index;
  n["state"] = layout;
  YAML::Node robots(YAML::NodeType::Map);
  for (const auto& [id, a] : s.robots) {
    YAML::Node r(YAML::NodeType::Map);
    if (a.mass > 0) {
      r["mass"] = a.mass;
    } else {
      r["A"] = MatrixYaml(a.A);
      r["B"] = MatrixYaml(a.B);
    }
    r["x0"] = VectorYaml(a.x0);
    r["offset"] = VectorYaml(a.offset);
    robots[std::to_string(id)] = r;
  }
  n["robots"] = robots;
  if (s.topology != "inline") {
    n["topology"] = s.topology;
  } else {
    YAML::Node t(YAML::NodeType::Map);
    YAML::Node pin(YAML::NodeType::Map);
    YAML::Node edges(YAML::NodeType::Sequence);
    for (int i = 1; i <= s.graph.size(); ++i) {
      if (s.graph.g(i) > 0) pin[std::to_string(i)] = s.graph.g(i);
      for (const auto& nb : s.graph.InNeighbours(i)) {
        YAML::Node e(YAML::NodeType::Sequence);
        e.push_back(i);
        e.push_back(nb.j);
        e.push_back(nb.w);
        e.SetStyle(YAML::EmitterStyle::Flow);
        edges.push_back(e);
      }
    }
    t["pinning"] = pin;
    t["edges"] = edges;
    if (!s.graph.HasSpanningTreeFromLeader()) t["allow_no_spanning_tree"] = true;
    n["topology"] = t;
  }
  n["gains"] = std::filesystem::absolute(s.gains_file).lexically_normal().string();  // loads from anywhere
  YAML::Node law(YAML::NodeType::Map);
  law["name"] = s.law.name;
  law["r"] = PerRobotYaml(s.law.r);
  law["phi"] = PerRobotYaml(s.law.phi);
  law["c0"] = PerRobotYaml(s.law.c0.value_or(PerRobot(1.0)));
  law["beta0"] = PerRobotYaml(s.law.beta0);
  law["sum_form"] = s.law.sum_form;
  law["w_source"] = s.law.w_source;
  law["leakage"] = s.law.leakage;
  law["hu_feedforward"] = s.law.hu_feedforward;
  law["gains_from"] = s.law.gains_from;
  n["law"] = law;
  YAML::Node f(YAML::NodeType::Map);
  f["enabled"] = s.faults.enabled;
  f["scale"] = s.faults.scale;
  YAML::Node rs(YAML::NodeType::Map);
  for (const auto& [i, v] : s.faults.robot_scale) rs[std::to_string(i)] = v;
  f["robot_scale"] = rs;
  f["noise_sigma"] = s.faults.noise_sigma;
  f["seed"] = s.faults.seed;
  f["sample_period"] = s.faults.sample_period;
  YAML::Node sigs(YAML::NodeType::Sequence);
  for (const auto& fs : s.faults.signals) {
    YAML::Node g(YAML::NodeType::Map);
    g["robot"] = fs.robot;
    g["component"] = fs.component;
    YAML::Node w(YAML::NodeType::Sequence);
    w.push_back(fs.t_on);
    if (std::isinf(fs.t_off)) w.push_back(".inf"); else w.push_back(fs.t_off);
    w.SetStyle(YAML::EmitterStyle::Flow);
    g["window"] = w;
    if (fs.constant) g["constant"] = *fs.constant;
    if (fs.ramp) g["ramp"] = VectorYaml(Eigen::Vector2d(fs.ramp->first, fs.ramp->second));
    if (fs.noise) {
      YAML::Node nz(YAML::NodeType::Map);
      nz["sigma"] = fs.noise_sigma.value_or(s.faults.noise_sigma);
      nz["mean"] = fs.noise_mean;
      nz["stream"] = fs.stream.value_or(1000u * static_cast<std::uint64_t>(fs.robot) + fs.component_index);
      g["noise"] = nz;
    }
    g.SetStyle(YAML::EmitterStyle::Flow);
    sigs.push_back(g);
  }
  f["signals"] = sigs;
  n["faults"] = f;
  YAML::Node ly(YAML::NodeType::Map);
  ly["gamma1"] = PerRobotYaml(s.lyapunov.gamma1);
  ly["gamma2"] = PerRobotYaml(s.lyapunov.gamma2);
  n["lyapunov"] = ly;
  YAML::Node in(YAML::NodeType::Map);
  in["name"] = s.integrator.name;
  in["rtol"] = s.integrator.rtol;
  in["atol"] = s.integrator.atol;
  in["step"] = s.integrator.step;
  in["max_steps"] = s.integrator.max_steps;
  in["linear_solver"] = s.integrator.linear_solver;
  in["quadrature_error_control"] = s.integrator.quadrature_error_control;
  in["max_step"] = s.integrator.max_step;
  n["integrator"] = in;
  YAML::Node out(YAML::NodeType::Map);
  out["dt"] = s.integrator.output_dt;
  n["output"] = out;
  YAML::Node met(YAML::NodeType::Map);
  met["band"] = s.metrics.band;
  n["metrics"] = met;
  YAML::Node iso(YAML::NodeType::Map);
  iso["enabled"] = s.isolation.enabled;
  iso["signal"] = s.isolation.signal;
  iso["threshold"] = PerRobotYaml(s.isolation.threshold);
  iso["reading"] = s.isolation.reading;
  iso["braking"] = s.isolation.braking;
  iso["dwell"] = s.isolation.dwell;
  n["isolation"] = iso;
  YAML::Node edits(YAML::NodeType::Sequence);
  for (const auto& e : s.topology_edits) {
    YAML::Node en(YAML::NodeType::Map);
    en["t"] = e.t;
    auto list = [](const std::vector<TopologyEdit::Edge>& v, bool weighted) {
      YAML::Node l(YAML::NodeType::Sequence);
      for (const auto& x : v) {
        YAML::Node p(YAML::NodeType::Sequence);
        p.push_back(x.i);
        p.push_back(x.j);
        if (weighted) p.push_back(x.w);
        p.SetStyle(YAML::EmitterStyle::Flow);
        l.push_back(p);
      }
      return l;
    };
    en["remove"] = list(e.remove, false);
    en["add"] = list(e.add, true);
    edits.push_back(en);
  }
  n["topology_edits"] = edits;
  return n;
}

std::string ToYamlString(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << ToYaml(s);
  return std::string(e.c_str()) + "\n";
}

}  // namespace concord

#include "studies/sweep/columns.h"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace concord {

namespace {

// Which part of the outcome a field reads: absent, its cell is empty and its JSON entry missing.
enum class Part { kPoint, kSimulation, kStatics, kLyapunov };
// kPerAxis: one column per axis (named by its key); kPerRobot: one column per robot (name_<i>),
// one entry per robot object of metrics.robots in results.jsonl.
enum class Repeat { kOnce, kPerAxis, kPerRobot };

struct View {
  const PointOutcome& o;
  const SweepSpec& spec;
  std::size_t axis = 0;                // kPerAxis
  const RobotMetrics* robot = nullptr;  // kPerRobot
  const SweepPoint& point() const { return *o.point; }
  const PointOutcome::Simulation& sim() const { return *o.simulation; }
  const PointOutcome::Statics& statics() const { return *o.statics; }
  const PointOutcome::Lyapunov& lyapunov() const { return *o.lyapunov; }
};

struct Field {
  Repeat repeat = Repeat::kOnce;
  Part part = Part::kPoint;
  std::string name;        // the results.csv column (kPerRobot: the stem); empty: results.jsonl only
  std::string definition;  // of the column, for sweep.json
  std::string json;        // "object/key" in the record (kPerAxis: the object; kPerRobot: the key in
                           // each robot's object); empty: results.csv only
  std::function<std::string(const View&)> cell;
  std::function<nlohmann::json(const View&)> value;
  bool files_only = false;  // an aggregate over robots, recorded when the per-robot metrics are in files
};

constexpr const char* kRobotsPath = "metrics/robots";

std::string Num(double v) { return ExactNumber(v); }
std::string Flag(bool b) { return b ? "1" : "0"; }
nlohmann::json JNum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
std::string NumIfFinite(double v) { return std::isfinite(v) ? Num(v) : ""; }
std::string NumIf(const std::optional<double>& v) { return v ? Num(*v) : ""; }
nlohmann::json JNumIf(const std::optional<double>& v) { return v ? JNum(*v) : nlohmann::json(nullptr); }

// A --set value as JSON (numbers stay numbers).
nlohmann::json ValueJson(const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (!v.empty() && end == v.c_str() + v.size() && std::isfinite(d)) return d;
  return v;
}

// A number in both files: {:.17g} in results.csv, null in results.jsonl when not finite.
Field Number(Part part, std::string name, std::string definition, std::string json, std::function<double(const View&)> get,
             Repeat repeat = Repeat::kOnce) {
  return {repeat, part, std::move(name), std::move(definition), std::move(json),
          [get](const View& v) { return Num(get(v)); }, [get](const View& v) { return JNum(get(v)); }};
}

double Sum(const View& v, double RobotMetrics::*m) {
  double s = 0;
  for (const auto& r : v.sim().robots) s += r.*m;
  return s;
}

// A phase the run does not reach (it stopped before the phase starts) is "uncovered", not "did not
// converge" (an empty cell, null in results.jsonl).
constexpr const char* kUncovered = "uncovered";

std::string ConvergenceCell(const RobotMetrics& m, bool first) {
  if (m.convergence.empty()) return "";
  const auto& c = first ? m.convergence.front() : m.convergence.back();
  if (!c.covered) return kUncovered;
  return c.time ? Num(*c.time) : "";
}

nlohmann::json ConvergenceJson(const PhaseConvergence& c) {
  if (!c.covered) return kUncovered;
  return c.time ? JNum(*c.time) : nlohmann::json(nullptr);
}

std::vector<Field> PointFields() {
  return {
      {Repeat::kOnce, Part::kPoint, "index", "point index (the order of results.csv)", "index",
       [](const View& v) { return std::to_string(v.point().index); }, [](const View& v) { return nlohmann::json(v.point().index); }},
      {Repeat::kOnce, Part::kPoint, "law", "control law of the point", "law", [](const View& v) { return v.point().law; },
       [](const View& v) { return nlohmann::json(v.point().law); }},
      {Repeat::kPerAxis, Part::kPoint, "<axis key>", "the value the axis set at this point (as applied with --set)",
       "params", [](const View& v) { return v.point().values[v.axis]; },
       [](const View& v) { return ValueJson(v.point().values[v.axis]); }},
      {Repeat::kOnce, Part::kPoint, "", "", "sets", nullptr, [](const View& v) { return nlohmann::json(v.point().sets); }},
      {Repeat::kOnce, Part::kPoint, "status", "ok | diverged | failed", "status", [](const View& v) { return ToString(v.o.status); },
       [](const View& v) { return nlohmann::json(ToString(v.o.status)); }},
      {Repeat::kOnce, Part::kPoint, "diverged_time",
       "diverged: time of the blow-up (|state| > divergence_threshold, non-finite) or of the integrator's failure, s",
       "diverged_time", [](const View& v) { return v.o.status == PointStatus::kDiverged ? Num(v.o.diverged_time) : ""; },
       [](const View& v) { return v.o.status == PointStatus::kDiverged ? JNum(v.o.diverged_time) : nlohmann::json(nullptr); }},
      {Repeat::kOnce, Part::kPoint, "reason", "diverged, failed: why", "reason", [](const View& v) { return v.o.reason; },
       [](const View& v) { return nlohmann::json(v.o.reason); }},
  };
}

std::vector<Field> SimulationFields() {
  const Part p = Part::kSimulation;
  return {
      Number(p, "t_reached", "time the integration reached, s", "integrator/t_reached",
             [](const View& v) { return v.sim().integration.t_reached; }),
      {Repeat::kOnce, p, "steps", "accepted integrator steps", "integrator/steps",
       [](const View& v) { return std::to_string(v.sim().integration.stats.steps); },
       [](const View& v) { return nlohmann::json(v.sim().integration.stats.steps); }},
      {Repeat::kOnce, p, "", "", "integrator/status", nullptr,
       [](const View& v) { return nlohmann::json(ode::ToString(v.sim().integration.status)); }},
      {Repeat::kOnce, p, "", "", "integrator/rhs_evals", nullptr,
       [](const View& v) { return nlohmann::json(v.sim().integration.stats.rhs_evals); }},
      {Repeat::kOnce, p, "", "", "integrator/restarts", nullptr,
       [](const View& v) { return nlohmann::json(v.sim().integration.stats.restarts); }},
      Number(p, "ise_sum", "sum over robots of the ISE of v_xi - v_x0", "metrics/ise_sum",
             [](const View& v) { return Sum(v, &RobotMetrics::ise); }),
      Number(p, "iae_sum", "sum over robots of the IAE of v_xi - v_x0", "metrics/iae_sum",
             [](const View& v) { return Sum(v, &RobotMetrics::iae); }),
      Number(p, "energy_sum", "sum over robots of the integral of ||u_i||^2", "metrics/energy_sum",
             [](const View& v) { return Sum(v, &RobotMetrics::energy); }),
      Number(p, "peak_u_max", "largest peak ||u_i|| over robots", "metrics/peak_u_max", [](const View& v) {
        double peak = 0;
        for (const auto& r : v.sim().robots) peak = std::max(peak, r.peak_u);
        return peak;
      }),
  };
}

std::vector<Field> LyapunovFields() {
  const Part p = Part::kLyapunov;
  return {
      Number(p, "margin_min", "minimum over the output grid of the margin of (20) (positive: (20) certifies V-dot <= 0)",
             "lyapunov/margin_min", [](const View& v) { return v.lyapunov().summary.margin_min; }),
      Number(p, "margin_min_t", "time of margin_min, s", "lyapunov/margin_min_t",
             [](const View& v) { return v.lyapunov().summary.margin_min_t; }),
      Number(p, "margin_positive_fraction", "fraction of output times where the margin of (20) is positive",
             "lyapunov/margin_positive_fraction",
             [](const View& v) {
               return static_cast<double>(v.lyapunov().summary.margin_positive) / v.lyapunov().bound_samples;
             }),
      Number(p, "vdot_nonpositive_fraction", "fraction of output times where V-dot <= 0 (V of (9), exact V-dot)",
             "lyapunov/vdot_nonpositive_fraction",
             [](const View& v) {
               return static_cast<double>(v.lyapunov().summary.vdot_nonpositive) / v.lyapunov().vdot_samples;
             }),
      Number(p, "vdot_max", "largest V-dot over the output grid", "lyapunov/vdot_max",
             [](const View& v) { return v.lyapunov().summary.vdot_max; }),
      Number(p, "step14_inside_fraction", "fraction of output times where step (14)'s norm is inside (0, 1)",
             "lyapunov/step14_inside_fraction",
             [](const View& v) {
               return static_cast<double>(v.lyapunov().summary.step14_inside) / v.lyapunov().bound_samples;
             }),
      {Repeat::kOnce, p, "c_gt_gamma1_margin", "min over robots and time of c_i - gamma_i1 (empty: the law has no c)",
       "lyapunov/c_gt_gamma1_margin", [](const View& v) { return NumIfFinite(v.lyapunov().c_gt_gamma1_min); },
       [](const View& v) { return JNum(v.lyapunov().c_gt_gamma1_min); }},
      {Repeat::kOnce, p, "gains_bounded", "1 when every adaptive gain settles over the last 10 % of the run",
       "lyapunov/gains_bounded", [](const View& v) { return Flag(v.lyapunov().gains_bounded); },
       [](const View& v) { return nlohmann::json(v.lyapunov().gains_bounded); }},
      Number(p, "xi_ultimate_bound", "max |xi| after the last fault window", "lyapunov/xi_ultimate_bound",
             [](const View& v) { return v.lyapunov().xi_ultimate_bound; }),
  };
}

std::vector<Field> StaticFields() {
  const Part p = Part::kStatics;
  return {
      {Repeat::kOnce, p, "static_holds", "1 when every static condition of verify holds", "static/holds",
       [](const View& v) { return Flag(v.statics().failing == 0); },
       [](const View& v) { return nlohmann::json(v.statics().failing == 0); }},
      // results.csv counts them; results.jsonl lists them (with robot files: counts per id)
      {Repeat::kOnce, p, "static_failing", "number of static checks that do not hold", "static/failing",
       [](const View& v) { return std::to_string(v.statics().failing); },
       [](const View& v) {
         return v.statics().failing_counts ? *v.statics().failing_counts : nlohmann::json(v.statics().failing_labels);
       }},
      {Repeat::kOnce, p, "r_LG_eig_margin", "r min Re lambda(L + G) - 1 (r(L + G) >= I, eigenvalue reading)",
       "static/r_LG_eig_margin", [](const View& v) { return NumIf(v.statics().r_lg_eig_margin); },
       [](const View& v) { return JNumIf(v.statics().r_lg_eig_margin); }},
      {Repeat::kOnce, p, "r_LG_sym_margin", "r lambda_min(sym(L + G)) - 1 (symmetric-part reading)",
       "static/r_LG_sym_margin", [](const View& v) { return NumIf(v.statics().r_lg_sym_margin); },
       [](const View& v) { return JNumIf(v.statics().r_lg_sym_margin); }},
      Number(p, "lmi_proof_min", "min over robots of the largest lambda_min(Q) the P_i admit, proof form",
             "static/lmi_proof_min", [](const View& v) { return v.statics().lmi_proof_min; }),
      Number(p, "lmi_form8_min", "min over robots of the largest lambda_min(Q) the P_i admit, form (8)",
             "static/lmi_form8_min", [](const View& v) { return v.statics().lmi_form8_min; }),
      {Repeat::kOnce, p, "spanning_tree", "1 when the graph has a spanning tree rooted at the leader", "",
       [](const View& v) { return v.statics().spanning_tree ? Flag(*v.statics().spanning_tree) : ""; }, nullptr},
  };
}

std::vector<Field> RobotFields() {
  const Part p = Part::kSimulation;
  const Repeat r = Repeat::kPerRobot;
  auto metric = [&](std::string name, std::string definition, std::string json, double RobotMetrics::*m) {
    return Number(p, std::move(name), std::move(definition), std::move(json), [m](const View& v) { return v.robot->*m; }, r);
  };
  return {
      {r, p, "", "", "id", nullptr, [](const View& v) { return nlohmann::json(v.robot->id); }},
      metric("ise", "ISE of v_xi - v_x0", "ise", &RobotMetrics::ise),
      metric("iae", "IAE of v_xi - v_x0", "iae", &RobotMetrics::iae),
      metric("ise_position", "ISE of p_xi - p_x0 - d_xi", "ise_position", &RobotMetrics::ise_p),
      metric("iae_position", "IAE of p_xi - p_x0 - d_xi", "iae_position", &RobotMetrics::iae_p),
      metric("energy", "integral of ||u_i||^2", "control_energy", &RobotMetrics::energy),
      metric("peak_u", "max ||u_i|| over accepted steps", "peak_u", &RobotMetrics::peak_u),
      {r, p, "convergence_first",
       "convergence time of the first phase (from t = 0), s; empty: not converged; uncovered: the run ends before "
       "the phase starts", "",
       [](const View& v) { return ConvergenceCell(*v.robot, true); }, nullptr},
      {r, p, "convergence_last",
       "convergence time of the last phase (after the last fault window), s; empty: not converged; uncovered: the "
       "run ends before the phase starts", "",
       [](const View& v) { return ConvergenceCell(*v.robot, false); }, nullptr},
      // every phase's convergence time (results.csv has the first and the last)
      {r, p, "", "", "convergence", nullptr,
       [](const View& v) {
         nlohmann::json conv = nlohmann::json::array();
         for (const auto& c : v.robot->convergence) conv.push_back(ConvergenceJson(c));
         return conv;
       }},
  };
}

// The robot that maximises m (the first on a tie), or nullptr without robots.
const RobotMetrics* Worst(const View& v, double RobotMetrics::*m) {
  const RobotMetrics* worst = nullptr;
  for (const auto& r : v.sim().robots)
    if (!worst || r.*m > worst->*m) worst = &r;
  return worst;
}

bool ConvergedLast(const RobotMetrics& m) { return !m.convergence.empty() && m.convergence.back().time.has_value(); }
bool UncoveredLast(const RobotMetrics& m) { return !m.convergence.empty() && !m.convergence.back().covered; }

// With robot files: the per-robot table's summaries, in results.csv and results.jsonl.
std::vector<Field> RobotAggregateFields() {
  const Part p = Part::kSimulation;
  auto max_of = [&](std::string name, std::string definition, double RobotMetrics::*m) {
    Field f = Number(p, name, std::move(definition), "metrics/" + name, [m](const View& v) {
      const RobotMetrics* w = Worst(v, m);
      return w ? w->*m : NAN;
    });
    f.files_only = true;
    return f;
  };
  auto robot_of = [&](std::string name, std::string definition, double RobotMetrics::*m) {
    Field f{Repeat::kOnce, p, name, std::move(definition), "metrics/" + name,
            [m](const View& v) { const RobotMetrics* w = Worst(v, m); return w ? std::to_string(w->id) : std::string(); },
            [m](const View& v) { const RobotMetrics* w = Worst(v, m); return w ? nlohmann::json(w->id) : nlohmann::json(nullptr); }};
    f.files_only = true;
    return f;
  };
  // NaN: some robot did not converge in a phase the run covers; nullopt: none did, but some
  // robot's last phase starts after the run's end (uncovered).
  auto last_max = [](const View& v) -> std::optional<double> {
    double t = 0;
    bool uncovered = false;
    for (const auto& r : v.sim().robots) {
      if (UncoveredLast(r)) {
        uncovered = true;
        continue;
      }
      if (!ConvergedLast(r)) return NAN;
      t = std::max(t, *r.convergence.back().time);
    }
    return uncovered ? std::nullopt : std::optional<double>(t);
  };
  auto not_converged = [](const View& v) {
    long n = 0;
    for (const auto& r : v.sim().robots) n += !ConvergedLast(r) && !UncoveredLast(r);
    return n;
  };
  std::vector<Field> f = {
      max_of("ise_max", "largest ISE of v_xi - v_x0 over robots", &RobotMetrics::ise),
      robot_of("ise_max_robot", "the robot of ise_max (the first on a tie)", &RobotMetrics::ise),
      max_of("iae_max", "largest IAE of v_xi - v_x0 over robots", &RobotMetrics::iae),
      max_of("energy_max", "largest integral of ||u_i||^2 over robots", &RobotMetrics::energy),
      robot_of("peak_u_max_robot", "the robot of peak_u_max (the first on a tie)", &RobotMetrics::peak_u),
      {Repeat::kOnce, p, "convergence_last_max",
       "latest convergence time of the last phase over robots, s; empty: some robot did not converge; uncovered: "
       "none did not, but some robot's last phase starts after the run's end",
       "metrics/convergence_last_max",
       [last_max](const View& v) { const auto t = last_max(v); return t ? NumIfFinite(*t) : std::string(kUncovered); },
       [last_max](const View& v) { const auto t = last_max(v); return t ? JNum(*t) : nlohmann::json(kUncovered); }},
      {Repeat::kOnce, p, "not_converged",
       "number of robots not converged in the last phase (a phase the run does not reach is not counted)",
       "metrics/not_converged",
       [not_converged](const View& v) { return std::to_string(not_converged(v)); },
       [not_converged](const View& v) { return nlohmann::json(not_converged(v)); }},
      {Repeat::kOnce, p, "robots_csv", "the point's per-robot metrics: robots/point_<index>.csv, relative to results.csv",
       "metrics/robots_csv", [](const View& v) { return SweepRobotsCsvName(v.point().index); },
       [](const View& v) { return nlohmann::json(SweepRobotsCsvName(v.point().index)); }},
  };
  for (auto& x : f) x.files_only = true;
  return f;
}

// The table, in results.csv order (the per-robot fields last: their columns repeat robot by robot;
// with robot files the aggregates take their place).
const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = [] {
    std::vector<Field> all;
    for (auto part : {PointFields(), SimulationFields(), LyapunovFields(), StaticFields(), RobotFields(),
                      RobotAggregateFields()})
      all.insert(all.end(), part.begin(), part.end());
    return all;
  }();
  return fields;
}

bool Present(const PointOutcome& o, Part part) {
  switch (part) {
    case Part::kPoint: return true;
    case Part::kSimulation: return o.simulation.has_value();
    case Part::kStatics: return o.statics.has_value();
    case Part::kLyapunov: return o.lyapunov.has_value();
  }
  return false;
}

const RobotMetrics* RobotOf(const PointOutcome& o, int id) {
  if (!o.simulation) return nullptr;
  for (const auto& m : o.simulation->robots)
    if (m.id == id) return &m;
  return nullptr;
}

// record["a"]["b"] = value for path "a/b".
void Set(nlohmann::json& record, const std::string& path, nlohmann::json value) {
  nlohmann::json* at = &record;
  std::size_t from = 0;
  for (std::size_t slash; (slash = path.find('/', from)) != std::string::npos; from = slash + 1)
    at = &(*at)[path.substr(from, slash - from)];
  (*at)[path.substr(from)] = std::move(value);
}

}  // namespace

bool RobotFiles(const SweepSpec& spec, int followers) {
  return spec.per_robot == PerRobotLayout::kFiles ||
         (spec.per_robot == PerRobotLayout::kAuto && followers > kRobotColumnsUpTo);
}

std::string SweepRobotsCsvName(int index) { return fmt::format("robots/point_{}.csv", index); }

namespace {

// The fields recorded once per point in this layout (per-robot fields apart).
bool Once(const Field& f, bool robot_files) { return f.repeat != Repeat::kPerRobot && (!f.files_only || robot_files); }

}  // namespace

std::vector<std::string> SweepColumns(const SweepSpec& spec, int followers) {
  const bool files = RobotFiles(spec, followers);
  std::vector<std::string> c;
  for (const Field& f : Fields()) {
    if (f.name.empty() || !Once(f, files)) continue;
    if (f.repeat == Repeat::kPerAxis) {
      for (const auto& a : spec.axes) c.push_back(a.key);
    } else {
      c.push_back(f.name);
    }
  }
  for (int i = 1; !files && i <= followers; ++i)
    for (const Field& f : Fields())
      if (!f.name.empty() && f.repeat == Repeat::kPerRobot) c.push_back(fmt::format("{}_{}", f.name, i));
  return c;
}

nlohmann::json SweepColumnDefinitions(bool robot_files) {
  nlohmann::json d = nlohmann::json::object();
  for (const Field& f : Fields()) {
    if (f.name.empty() || (f.files_only && !robot_files)) continue;
    if (f.repeat == Repeat::kPerRobot) {
      if (robot_files) d[f.name] = f.definition + " (robots/point_<index>.csv, one row per robot)";
      else d[f.name + "_<i>"] = f.definition + " (robot i)";
    } else {
      d[f.name] = f.definition;
    }
  }
  return d;
}

std::vector<std::string> SweepCells(const SweepSpec& spec, int followers, const PointOutcome& o) {
  const bool files = RobotFiles(spec, followers);
  std::vector<std::string> cells;
  for (const Field& f : Fields()) {
    if (f.name.empty() || !Once(f, files)) continue;
    const bool present = Present(o, f.part);
    if (f.repeat == Repeat::kPerAxis) {
      for (std::size_t k = 0; k < spec.axes.size(); ++k) cells.push_back(present ? f.cell({o, spec, k}) : "");
    } else {
      cells.push_back(present ? f.cell({o, spec}) : "");
    }
  }
  for (int i = 1; !files && i <= followers; ++i) {
    const RobotMetrics* m = RobotOf(o, i);
    for (const Field& f : Fields())
      if (!f.name.empty() && f.repeat == Repeat::kPerRobot) cells.push_back(m ? f.cell({o, spec, 0, m}) : "");
  }
  return cells;
}

nlohmann::json SweepRecord(const SweepSpec& spec, const PointOutcome& o, bool robot_files) {
  nlohmann::json rec = nlohmann::json::object();
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t k = 0; !robot_files && o.simulation && k < o.simulation->robots.size(); ++k)
    robots.push_back(nlohmann::json::object());
  for (const Field& f : Fields()) {
    if (f.json.empty() || !Present(o, f.part) || (f.files_only && !robot_files)) continue;
    if (f.repeat == Repeat::kPerAxis) {
      nlohmann::json values = nlohmann::json::object();
      for (std::size_t k = 0; k < spec.axes.size(); ++k) values[spec.axes[k].key] = f.value({o, spec, k});
      Set(rec, f.json, std::move(values));
    } else if (f.repeat == Repeat::kPerRobot) {
      for (std::size_t k = 0; k < robots.size(); ++k) robots[k][f.json] = f.value({o, spec, 0, &o.simulation->robots[k]});
    } else {
      Set(rec, f.json, f.value({o, spec}));
    }
  }
  if (o.simulation && !robot_files) Set(rec, kRobotsPath, std::move(robots));
  return rec;
}

std::string SweepRobotsCsv(const PointOutcome& o) {
  if (!o.simulation) return "";
  static const SweepSpec kNoAxes;
  std::string csv = "id";
  for (const Field& f : Fields())
    if (!f.name.empty() && f.repeat == Repeat::kPerRobot) {
      csv += ',';
      csv += f.name;
    }
  csv += "\n";
  for (const auto& m : o.simulation->robots) {
    csv += std::to_string(m.id);
    for (const Field& f : Fields())
      if (!f.name.empty() && f.repeat == Repeat::kPerRobot) {
        csv += ',';
        csv += f.cell({o, kNoAxes, 0, &m});
      }
    csv += "\n";
  }
  return csv;
}

}  // namespace concord

#include "lib/scenario/schema.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "lib/scenario/limits.h"
#include "solvers/common/errors.h"

namespace concord {

Check Positive() {
  return [](double v) { return v > 0.0 ? std::string() : fmt::format("expected a positive number, found {}", v); };
}

Check AtLeast(double lo, std::string what) {
  return [lo, what](double v) { return v >= lo ? std::string() : what; };
}

Check IntegerAtLeast(long lo, std::string what) { return AtLeast(static_cast<double>(lo), std::move(what)); }

std::string NumberText(double v) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Node(v);
  return e.c_str();
}

void Archive::Integer(const std::string& key, int& v, const Check& check) {
  long w = v;
  Integer(key, w, [&check](double x) {
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      return fmt::format("expected an integer in {}..{}, found {}", std::numeric_limits<int>::min(),
                         std::numeric_limits<int>::max(), x);
    return check ? check(x) : std::string();
  });
  v = static_cast<int>(w);
}

void Archive::Section(const std::string& key, const std::function<void(Archive&)>& fn, Style style) {
  if (!Enter(key, style)) return;
  fn(*this);
  Leave();
}

void Archive::Fail(const std::string& key, const std::string& what) const {
  throw InternalError("cannot write '" + key + "': " + what);
}

// ---- reading ----------------------------------------------------------------------------------

// A robot id key: 1..followers (any id >= 1 when followers is 0).
int RobotId(YamlReader& parent, const std::string& key, int followers) {
  const int id = ParseRobotId(key);
  if (id < 1 || (followers > 0 && id > followers))
    parent.Fail(key, (followers > 0 ? fmt::format("expected a robot id 1..{}", followers)
                                    : std::string("expected a robot id 1, 2, ...")) +
                         (key.find_first_not_of("+0123456789") == std::string::npos && !key.empty()
                              ? fmt::format(" written without sign or leading zero, found '{}'", key)
                              : std::string()));
  return id;
}

YamlReadArchive::YamlReadArchive(YamlReader reader) { stack_.push_back(std::move(reader)); }

bool YamlReadArchive::Has(const std::string& key) { return top().Has(key); }

void YamlReadArchive::Fail(const std::string& key, const std::string& what) const { top().Fail(key, what); }

void YamlReadArchive::Apply(const Check& check, const std::string& key, double v) const {
  if (!check) return;
  const std::string what = check(v);
  if (!what.empty()) Fail(key, what);
}

// Physical values (lib/scenario/limits.h) also keep to the magnitudes the closed loop can
// multiply; times, tolerances and steps have their own derived limits.
Check YamlReadArchive::Bounded(const std::string& key, const Check& check) const {
  if (!IsMagnitudeField(Field(key))) return check;
  return [check](double v) {
    std::string what = check ? check(v) : std::string();
    return what.empty() ? MagnitudeProblem(v) : what;
  };
}

void YamlReadArchive::BoundEntries(const std::string& key, const double* v, Eigen::Index size, Eigen::Index cols) const {
  if (!IsMagnitudeField(Field(key))) return;
  for (Eigen::Index k = 0; k < size; ++k) {
    const std::string what = MagnitudeProblem(v[k]);
    if (what.empty()) continue;
    // Eigen stores columns first: entry k is row k % rows, column k / rows.
    const Eigen::Index rows = cols > 0 ? size / cols : size;
    Fail(key, cols > 0 ? fmt::format("entry ({}, {}): {}", k % rows + 1, k / rows + 1, what)
                       : fmt::format("entry {}: {}", k + 1, what));
  }
}

void YamlReadArchive::Number(const std::string& key, double& v, const Check& check) {
  if (!top().Has(key)) return;
  v = top().Number(key);
  Apply(Bounded(key, check), key, v);
}

void YamlReadArchive::Integer(const std::string& key, long& v, const Check& check) {
  if (!top().Has(key)) return;
  v = top().Integer(key, v);
  Apply(check, key, static_cast<double>(v));
}

void YamlReadArchive::Unsigned(const std::string& key, std::uint64_t& v) { v = top().Unsigned(key, v); }

void YamlReadArchive::Bool(const std::string& key, bool& v) { v = top().Bool(key, v); }

void YamlReadArchive::Text(const std::string& key, std::string& v) { v = top().String(key, v); }

void YamlReadArchive::Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) {
  v = top().Choice(key, v, allowed);
}

void YamlReadArchive::Robots(const std::string& key, PerRobot& p, const Check& unbounded) {
  const Check check = Bounded(key, unbounded);
  YamlReader& r = top();
  if (!r.Has(key)) return;
  if (r.Node(key).IsScalar()) {
    p.all = r.Number(key);
    p.by_robot.clear();
    Apply(check, key, p.all);
    return;
  }
  YamlReader m = r.Map(key);
  p.by_robot.clear();
  auto checked = [&](const std::string& k, double v) {
    if (check) {
      const std::string what = check(v);
      if (!what.empty()) m.Fail(k, what);
    }
    return v;
  };
  for (const auto& k : m.Keys()) {
    if (k == "all") {
      p.all = checked(k, m.Number("all"));
    } else {
      const int id = RobotId(m, k, followers());
      p.by_robot[id] = checked(k, m.Number(k));
    }
  }
}

void YamlReadArchive::IdMap(const std::string& key, std::map<int, double>& v, const Check& unbounded) {
  const Check check = Bounded(key, unbounded);
  YamlReader m = top().Map(key);
  for (const auto& k : m.Keys()) {
    const int id = RobotId(m, k, followers());
    const double x = m.Number(k);
    if (check) {
      const std::string what = check(x);
      if (!what.empty()) m.Fail(k, what);
    }
    v[id] = x;
  }
  m.Finish();
}

void YamlReadArchive::Vector(const std::string& key, Eigen::VectorXd& v, int size) {
  if (!top().Has(key)) return;
  v = top().Vector(key, size);
  BoundEntries(key, v.data(), v.size(), 0);
}

void YamlReadArchive::Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) {
  if (!top().Has(key)) return;
  v = top().Matrix(key, rows, cols);
  BoundEntries(key, v.data(), v.size(), v.cols());
}

void YamlReadArchive::Edges(const std::string& key, std::vector<EdgeSpec>& out, const EdgeRules& rules) {
  if (!top().Has(key)) return;
  const YAML::Node n = top().Node(key);
  if (n.IsNull()) return;
  const int N = followers();
  const std::string what = rules.weighted ? "[i, j] or [i, j, weight]" : "[i, j]";
  // Inline graphs say "hears"; planned edits, where the leader may send, say "receives".
  const std::string meaning =
      rules.leader_sender ? "robot i receives robot j (j = 0: the leader)" : "robot i hears robot j";
  if (!n.IsSequence())
    Fail(key, rules.leader_sender ? "expected a list of " + what + " (" + meaning + ")"
                                  : "expected a list of " + what + " (i hears j)");
  const std::string where = Where(key);
  for (std::size_t q = 0; q < n.size(); ++q) {
    const std::string field = fmt::format("{}[{}]", Field(key), q + 1);
    const YAML::Node e = n[q];
    if (!e.IsSequence() || e.size() < 2 || e.size() > (rules.weighted ? 3u : 2u))
      throw InputError(where, field, "expected " + what + ": " + meaning);
    const double i = AsNumber(e[0], where, field), j = AsNumber(e[1], where, field);
    const double w = e.size() == 3 ? AsNumber(e[2], where, field) : 1.0;
    if (rules.leader_sender) {
      if (i != std::floor(i) || i < 1 || i > N)
        throw InputError(where, field, fmt::format("robot {} does not exist: receivers are 1..{}", i, N));
      if (j != std::floor(j) || j < 0 || j > N)
        throw InputError(where, field, fmt::format("robot {} does not exist: senders are 0 (the leader)..{}", j, N));
    } else if (i != std::floor(i) || j != std::floor(j) || i < 1 || j < 1 || i > N || j > N) {
      throw InputError(where, field, fmt::format("robot ids are 1..{} (the leader is 'pinning')", N));
    }
    if (i == j) throw InputError(where, field, "a robot cannot hear itself");
    if (!(w > 0) || !std::isfinite(w)) throw InputError(where, field, fmt::format("weights are > 0, found {}", w));
    out.push_back({static_cast<int>(i), static_cast<int>(j), w});
  }
}

void YamlReadArchive::List(const std::string& key, std::size_t& count,
                           const std::function<void(Archive&, std::size_t)>& fn, Style,
                           const std::string& expected) {
  if (!top().Has(key)) return;
  const YAML::Node list = top().Node(key);
  if (!list.IsSequence()) Fail(key, "expected a list of " + expected);
  count = list.size();
  const std::string field = Field(key);
  for (std::size_t k = 0; k < list.size(); ++k) {
    stack_.emplace_back(list[k], top().source(), fmt::format("{}[{}]", field, k + 1));
    fn(*this, k);
    stack_.back().Finish();
    stack_.pop_back();
  }
}

bool YamlReadArchive::Enter(const std::string& key, Style) {
  stack_.push_back(top().Map(key));
  return true;
}

void YamlReadArchive::Leave() {
  stack_.back().Finish();
  stack_.pop_back();
}

// ---- writing YAML -----------------------------------------------------------------------------

namespace {

YAML::Node FlowVector(const Eigen::VectorXd& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int k = 0; k < v.size(); ++k) n.push_back(v(k));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

YamlWriteArchive::YamlWriteArchive() { stack_.emplace_back(YAML::NodeType::Map); }

void YamlWriteArchive::Number(const std::string& key, double& v, const Check&) { top()[key] = v; }
void YamlWriteArchive::Integer(const std::string& key, long& v, const Check&) { top()[key] = v; }
void YamlWriteArchive::Unsigned(const std::string& key, std::uint64_t& v) { top()[key] = v; }
void YamlWriteArchive::Bool(const std::string& key, bool& v) { top()[key] = v; }
void YamlWriteArchive::Text(const std::string& key, std::string& v) { top()[key] = v; }
void YamlWriteArchive::Choice(const std::string& key, std::string& v, const std::vector<std::string>&) {
  top()[key] = v;
}

void YamlWriteArchive::Robots(const std::string& key, PerRobot& p, const Check&) {
  if (p.by_robot.empty()) {
    top()[key] = p.all;
    return;
  }
  YAML::Node n(YAML::NodeType::Map);
  n["all"] = p.all;
  for (const auto& [i, v] : p.by_robot) n[std::to_string(i)] = v;
  top()[key] = n;
}

void YamlWriteArchive::IdMap(const std::string& key, std::map<int, double>& v, const Check&) {
  YAML::Node n(YAML::NodeType::Map);
  for (const auto& [i, x] : v) n[std::to_string(i)] = x;
  top()[key] = n;
}

void YamlWriteArchive::Vector(const std::string& key, Eigen::VectorXd& v, int) { top()[key] = FlowVector(v); }

void YamlWriteArchive::Matrix(const std::string& key, Eigen::MatrixXd& M, int, int) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < M.rows(); ++i) n.push_back(FlowVector(M.row(i).transpose()));
  top()[key] = n;
}

void YamlWriteArchive::Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& e : edges) {
    YAML::Node p(YAML::NodeType::Sequence);
    p.push_back(e.i);
    p.push_back(e.j);
    if (rules.weighted) p.push_back(e.w);
    p.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(p);
  }
  top()[key] = list;
}

void YamlWriteArchive::List(const std::string& key, std::size_t& count,
                            const std::function<void(Archive&, std::size_t)>& fn, Style item_style,
                            const std::string&) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (std::size_t k = 0; k < count; ++k) {
    stack_.emplace_back(YAML::NodeType::Map);
    fn(*this, k);
    YAML::Node item = stack_.back();
    stack_.pop_back();
    if (item_style == Style::kFlow) item.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(item);
  }
  top()[key] = list;
}

bool YamlWriteArchive::Enter(const std::string& key, Style style) {
  stack_.emplace_back(YAML::NodeType::Map);
  if (style == Style::kFlow) stack_.back().SetStyle(YAML::EmitterStyle::Flow);
  keys_.push_back(key);
  return true;
}

void YamlWriteArchive::Leave() {
  YAML::Node n = stack_.back();
  stack_.pop_back();
  top()[keys_.back()] = n;
  keys_.pop_back();
}

// ---- writing JSON -----------------------------------------------------------------------------

namespace {

nlohmann::json JsonNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::floor(v) == v && std::fabs(v) < 1e17) return static_cast<long long>(v);
  return v;
}

nlohmann::json JsonVector(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int k = 0; k < v.size(); ++k) a.push_back(JsonNumber(v(k)));
  return a;
}

}  // namespace

JsonWriteArchive::JsonWriteArchive() { stack_.emplace_back(nlohmann::json::object()); }

void JsonWriteArchive::Number(const std::string& key, double& v, const Check&) { top()[key] = JsonNumber(v); }
void JsonWriteArchive::Integer(const std::string& key, long& v, const Check&) { top()[key] = v; }
void JsonWriteArchive::Unsigned(const std::string& key, std::uint64_t& v) { top()[key] = v; }
void JsonWriteArchive::Bool(const std::string& key, bool& v) { top()[key] = v; }
void JsonWriteArchive::Text(const std::string& key, std::string& v) { top()[key] = v; }
void JsonWriteArchive::Choice(const std::string& key, std::string& v, const std::vector<std::string>&) {
  top()[key] = v;
}

void JsonWriteArchive::Robots(const std::string& key, PerRobot& p, const Check&) {
  if (p.by_robot.empty()) {
    top()[key] = JsonNumber(p.all);
    return;
  }
  nlohmann::json o = {{"all", JsonNumber(p.all)}};
  for (const auto& [i, v] : p.by_robot) o[std::to_string(i)] = JsonNumber(v);
  top()[key] = o;
}

void JsonWriteArchive::IdMap(const std::string& key, std::map<int, double>& v, const Check&) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [i, x] : v) o[std::to_string(i)] = JsonNumber(x);
  top()[key] = o;
}

void JsonWriteArchive::Vector(const std::string& key, Eigen::VectorXd& v, int) { top()[key] = JsonVector(v); }

void JsonWriteArchive::Matrix(const std::string& key, Eigen::MatrixXd& M, int, int) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) a.push_back(JsonVector(M.row(i).transpose()));
  top()[key] = a;
}

void JsonWriteArchive::Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : edges) {
    nlohmann::json p = {e.i, e.j};
    if (rules.weighted) p.push_back(JsonNumber(e.w));
    list.push_back(p);
  }
  top()[key] = list;
}

void JsonWriteArchive::List(const std::string& key, std::size_t& count,
                            const std::function<void(Archive&, std::size_t)>& fn, Style, const std::string&) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < count; ++k) {
    stack_.emplace_back(nlohmann::json::object());
    fn(*this, k);
    list.push_back(std::move(stack_.back()));
    stack_.pop_back();
  }
  top()[key] = std::move(list);
}

bool JsonWriteArchive::Enter(const std::string& key, Style) {
  stack_.emplace_back(nlohmann::json::object());
  keys_.push_back(key);
  return true;
}

void JsonWriteArchive::Leave() {
  nlohmann::json o = std::move(stack_.back());
  stack_.pop_back();
  top()[keys_.back()] = std::move(o);
  keys_.pop_back();
}

// ---- listing keys -----------------------------------------------------------------------------

void KeyListArchive::Add(const std::string& key, std::string type, std::string value) {
  std::string name;
  for (const auto& p : path_) name += p + ".";
  name += key;
  for (const auto& k : keys_)
    if (k.name == name) return;  // a key several laws share is listed once
  keys_.push_back({name, std::move(type), std::move(value)});
}

namespace {

std::string RobotsText(const PerRobot& p) {
  std::string s = NumberText(p.all);
  for (const auto& [i, v] : p.by_robot) s += fmt::format(", {}: {}", i, NumberText(v));
  return s;
}

}  // namespace

void KeyListArchive::Number(const std::string& key, double& v, const Check&) { Add(key, "number", NumberText(v)); }
void KeyListArchive::Integer(const std::string& key, long& v, const Check&) {
  Add(key, "integer", std::to_string(v));
}
void KeyListArchive::Unsigned(const std::string& key, std::uint64_t& v) { Add(key, "integer", std::to_string(v)); }
void KeyListArchive::Bool(const std::string& key, bool& v) { Add(key, "true|false", v ? "true" : "false"); }
void KeyListArchive::Text(const std::string& key, std::string& v) { Add(key, "text", v); }
void KeyListArchive::Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) {
  Add(key, JoinNames(allowed, "|"), v);
}
void KeyListArchive::Robots(const std::string& key, PerRobot& v, const Check&) {
  Add(key, "number, or per robot {all: v, <i>: v}", RobotsText(v));
}
void KeyListArchive::IdMap(const std::string& key, std::map<int, double>& v, const Check&) {
  Add(key, "per robot {<i>: v}", v.empty() ? "{}" : "");
}
void KeyListArchive::Vector(const std::string& key, Eigen::VectorXd& v, int size) {
  Add(key, size >= 0 ? fmt::format("{} numbers", size) : "list of numbers", "");
}
void KeyListArchive::Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) {
  Add(key, "matrix", "");
}
void KeyListArchive::Edges(const std::string& key, std::vector<EdgeSpec>&, const EdgeRules& rules) {
  Add(key, rules.weighted ? "list of [i, j] or [i, j, w]" : "list of [i, j]", "[]");
}
void KeyListArchive::List(const std::string& key, std::size_t&, const std::function<void(Archive&, std::size_t)>&,
                          Style, const std::string& expected) {
  Add(key, "list of " + expected, "[]");
}

bool KeyListArchive::Enter(const std::string& key, Style) {
  path_.push_back(key);
  return true;
}

void KeyListArchive::Leave() { path_.pop_back(); }

}  // namespace concord

#include "lib/laws/registry.h"

#include <sstream>

#include <fmt/format.h>

#include "lib/scenario/schema.h"
#include "lib/scenario/yaml_strict.h"

namespace concord {

// One line per built-in law; each file defines its plug-in function.
LawPlugin ProposedLawPlugin();
LawPlugin LvLawPlugin();
LawPlugin HuLawPlugin();
LawPlugin NoAdaptationLawPlugin();

void RegisterBuiltinLaws(Registry<LawPlugin>& laws) {
  for (auto plugin : {ProposedLawPlugin, LvLawPlugin, HuLawPlugin, NoAdaptationLawPlugin}) laws.Add(plugin());
}

Registry<LawPlugin>& Laws() {
  static Registry<LawPlugin>& registry = *[] {
    auto* r = new Registry<LawPlugin>("law");  // never destroyed: plug-ins outlive static teardown
    RegisterBuiltinLaws(*r);
    return r;
  }();
  return registry;
}

std::vector<std::string> LawNames() { return Laws().Names(); }

std::unique_ptr<ControlLaw> MakeLaw(const LawOptions& options, int n, int m) {
  return Laws().Get(options.name, "", "law.name").make(options, n, m);
}

// ---- LawOptions -------------------------------------------------------------------------------

LawOptions::LawOptions(const LawOptions& o) : name(o.name), gains_from(o.gains_from) {
  for (const auto& [law, set] : o.sets_) sets_.emplace_back(law, set->Clone());
}

LawOptions& LawOptions::operator=(const LawOptions& o) {
  if (this != &o) {
    LawOptions copy(o);
    *this = std::move(copy);
  }
  return *this;
}

LawOptionSet& LawOptions::Set(const std::string& law) {
  for (auto& [name_, set] : sets_)
    if (name_ == law) return *set;
  sets_.emplace_back(law, Laws().Get(law, "", "law.name").defaults->Clone());
  return *sets_.back().second;
}

namespace {

// Finds one per-robot value by key.
class FindRobots final : public VisitArchive {
 public:
  explicit FindRobots(std::string key) : key_(std::move(key)) {}
  void Robots(const std::string& key, PerRobot& v, const Check&) override {
    if (key == key_ && !found_) {
      value_ = v;
      found_ = true;
    }
  }
  bool found() const { return found_; }
  const PerRobot& value() const { return value_; }

 private:
  std::string key_;
  PerRobot value_;
  bool found_ = false;
};

}  // namespace

PerRobot LawOptions::Robots(const std::string& key) const {
  std::vector<std::string> order{name};
  for (const auto& law : Laws().Names())
    if (law != name) order.push_back(law);
  for (const auto& law : order) {
    if (!Laws().Find(law)) continue;
    FindRobots find(key);
    Set(law).Serialize(find);
    if (find.found()) return find.value();
  }
  ThrowInternal("law option lookup", __FILE__, __LINE__, "no registered law declares a per-robot '" + key + "'");
}

LawOptions LawOptions::Parse(const std::string& yaml, int followers) {
  auto source = std::make_shared<YamlSource>();
  source->file = "law options";
  YAML::Node node;
  try {
    node = LoadYamlText(yaml, {source->file, "law", true});
  } catch (const YAML::ParserException& e) {
    throw InputError(fmt::format("{}:{}:{}", source->file, e.mark.line + 1, e.mark.column + 1), "law",
                     "invalid YAML: " + e.msg);
  }
  YamlReadArchive a(YamlReader(node, source, "law"));
  a.set_followers(followers);
  LawOptions o;
  o.Serialize(a);
  a.Finish();
  return o;
}

void LawOptions::Serialize(Archive& a) {
  const std::vector<std::string> laws = Laws().Names();
  a.Choice("name", name, laws);
  for (const auto& law : laws) Set(law).Serialize(a);
  // Keys several laws share sit where the first declares them; the selected law's value wins.
  if (!a.reading()) Set(name).Serialize(a);
  a.Choice("gains_from", gains_from, {"P", "file"});
}

// ---- shared by the laws ---------------------------------------------------------------------

void WarnC0BelowOne(const PerRobot& c0, int followers, std::vector<std::string>& warnings) {
  for (int i = 1; i <= followers; ++i)
    if (c0.at(i) < 1)
      warnings.push_back("law: robot " + std::to_string(i) + " starts with c0 = " + ToString(PerRobot(c0.at(i))) +
                         "; the paper asks c_i(0) >= 1");
}

std::vector<std::string> ControlLaw::AdaptiveNames() const {
  std::vector<std::string> out;
  for (const auto& a : AdaptiveStates()) out.push_back(a.name);
  return out;
}

int ControlLaw::AdaptiveIndex(AdaptiveRole role) const {
  const auto states = AdaptiveStates();
  for (std::size_t k = 0; k < states.size(); ++k)
    if (states[k].role == role) return static_cast<int>(k);
  return -1;
}

void LawJacobian::Resize(int n, int m, int na, int neighbours) {
  for (auto* M : {&du_dx, &du_dxi, &du_deta}) M->resize(m, n);
  du_dz.resize(m, na);
  for (auto* M : {&dzdot_dx, &dzdot_dxi, &dzdot_deta}) M->resize(na, n);
  dzdot_dz.resize(na, na);
  dzdot_drel.assign(neighbours, Eigen::MatrixXd(na, n));
  SetZero();
}

void LawJacobian::SetZero() {
  for (auto* M : {&du_dx, &du_dxi, &du_deta, &du_dz, &dzdot_dx, &dzdot_dxi, &dzdot_deta, &dzdot_dz})
    M->setZero();
  for (auto& M : dzdot_drel) M.setZero();
}

Eigen::MatrixXd Structure(const Eigen::MatrixXd& M) { return (M.array() != 0.0).cast<double>(); }

std::string ToString(const PerRobot& p) {
  std::ostringstream s;
  s.precision(17);
  s << p.all;
  if (!p.by_robot.empty()) {
    s << " (";
    bool first = true;
    for (const auto& [i, v] : p.by_robot) {
      s << (first ? "" : ", ") << "robot " << i << ": " << v;
      first = false;
    }
    s << ")";
  }
  return s.str();
}

}  // namespace concord

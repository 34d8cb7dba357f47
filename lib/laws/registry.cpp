#include "lib/laws/law.h"

#include <functional>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace concord {

namespace {

using Factory = std::function<std::unique_ptr<ControlLaw>(const LawOptions&, int, int)>;

const std::vector<std::pair<std::string, Factory>>& Registry() {
  static const std::vector<std::pair<std::string, Factory>> registry = {
      {"proposed", MakeProposedLaw},
      {"lv", MakeLvLaw},
      {"hu", MakeHuLaw},
      {"none", MakeNoAdaptationLaw},
  };
  return registry;
}

}  // namespace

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

const std::vector<std::string>& LawNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [name, f] : Registry()) v.push_back(name);
    return v;
  }();
  return names;
}

std::unique_ptr<ControlLaw> MakeLaw(const LawOptions& options, int n, int m) {
  for (const auto& [name, factory] : Registry())
    if (name == options.name) return factory(options, n, m);
  std::string list;
  for (const auto& name : LawNames()) list += (list.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown law '" + options.name + "'; expected one of " + list);
}

}  // namespace concord

#include "lib/laws.h"

#include <functional>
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

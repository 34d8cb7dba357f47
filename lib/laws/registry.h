// The law registry: name -> factory, with the law's options (a struct with Serialize) and a
// one-line summary. Built-in laws are registered by RegisterBuiltinLaws, called when Laws() is
// first used; a program adds its own with Laws().Add(MakeLawPlugin<...>(...)) before loading a
// scenario that names it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lib/laws/law.h"
#include "lib/laws/options.h"
#include "solvers/common/registry.h"

namespace concord {

struct LawPlugin {
  std::string name;
  std::string summary;
  std::shared_ptr<const LawOptionSet> defaults;  // the law's options at their defaults
  std::function<std::unique_ptr<ControlLaw>(const LawOptions&, int n, int m)> make;
  // Warnings about option values that run but are unusual (e.g. c_i(0) < 1), per scenario.
  std::function<void(const LawOptions&, int followers, std::vector<std::string>&)> warn;
};

Registry<LawPlugin>& Laws();
void RegisterBuiltinLaws(Registry<LawPlugin>& laws);

// A plug-in for Law, constructed as Law(const Options& own, const LawOptions& all, int n, int m),
// whose law.* keys are Options' Serialize.
template <class Law, class Options>
LawPlugin MakeLawPlugin(std::string name, std::string summary) {
  LawPlugin p;
  p.name = name;
  p.summary = std::move(summary);
  p.defaults = std::make_shared<LawOptionsOf<Options>>();
  p.make = [name](const LawOptions& all, int n, int m) -> std::unique_ptr<ControlLaw> {
    return std::make_unique<Law>(all.Of<Options>(name), all, n, m);
  };
  return p;
}

// For LawPlugin::warn: robots whose c_i(0) is below 1 (the paper asks c_i(0) >= 1).
void WarnC0BelowOne(const PerRobot& c0, int followers, std::vector<std::string>& warnings);

// The selected law (options.name), or InputError naming the registered ones.
std::unique_ptr<ControlLaw> MakeLaw(const LawOptions& options, int n, int m);
std::vector<std::string> LawNames();

}  // namespace concord

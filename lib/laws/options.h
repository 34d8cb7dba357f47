// law.* scenario keys: the law's name, how K and Gamma come from the gains file, and the options
// of every registered law, each declared by the law's own file (a struct with Serialize). All of
// them are read from the one law section, so a scenario runs under any law (a sweep over laws);
// a key that no registered law declares is an unknown key.
#pragma once

#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "lib/model/per_robot.h"
#include "solvers/common/errors.h"

namespace concord {

class Archive;

// Type erasure for one law's options struct (T has Serialize(Archive&) and default members).
class LawOptionSet {
 public:
  virtual ~LawOptionSet() = default;
  virtual void Serialize(Archive& a) = 0;
  virtual std::unique_ptr<LawOptionSet> Clone() const = 0;
  virtual const std::type_info& type() const = 0;
};

template <class T>
class LawOptionsOf final : public LawOptionSet {
 public:
  LawOptionsOf() = default;
  explicit LawOptionsOf(T v) : value(std::move(v)) {}
  void Serialize(Archive& a) override { value.Serialize(a); }
  std::unique_ptr<LawOptionSet> Clone() const override { return std::make_unique<LawOptionsOf<T>>(value); }
  const std::type_info& type() const override { return typeid(T); }
  T value;
};

class LawOptions {
 public:
  std::string name = "proposed";
  std::string gains_from = "P";  // P: K, Gamma computed from P | file: as written in the gains file

  LawOptions() = default;
  LawOptions(const LawOptions& o);
  LawOptions& operator=(const LawOptions& o);
  LawOptions(LawOptions&&) = default;
  LawOptions& operator=(LawOptions&&) = default;

  // Law `law`'s options (its defaults until the scenario sets them). InternalError when that
  // law's options are not a T.
  template <class T>
  T& Of(const std::string& law) {
    LawOptionSet& s = Set(law);
    CONCORD_THROW_UNLESS(s.type() == typeid(T), "law '" + law + "': options of another type asked for");
    return static_cast<LawOptionsOf<T>&>(s).value;
  }
  template <class T>
  const T& Of(const std::string& law) const {
    const LawOptionSet& s = Set(law);
    CONCORD_THROW_UNLESS(s.type() == typeid(T), "law '" + law + "': options of another type asked for");
    return static_cast<const LawOptionsOf<T>&>(s).value;
  }

  // A per-robot option by key, for analyses that read a law's parameters without its type (e.g.
  // the r and phi of Theorem 1): the selected law's value when it declares key, else the first
  // registered law's that does. InternalError when no law declares key as a per-robot number.
  PerRobot Robots(const std::string& key) const;

  // A law section written as YAML text, e.g. "{name: lv, phi: 0.4}", read and checked as a
  // scenario's is (followers: the robot ids per-robot keys may name; 0: any). InputError.
  static LawOptions Parse(const std::string& yaml, int followers = 0);

  // The law section: name, then every registered law's options (keys shared by several laws are
  // written once, where the first declares them, with the selected law's value), then gains_from.
  void Serialize(Archive& a);

 private:
  LawOptionSet& Set(const std::string& law);
  LawOptionSet& Set(const std::string& law) const { return const_cast<LawOptions*>(this)->Set(law); }
  // Created from the law's registered defaults on first use (logically const).
  mutable std::vector<std::pair<std::string, std::unique_ptr<LawOptionSet>>> sets_;
};

}  // namespace concord

// One description per section of a file, written once. A section is a struct with
//   void Serialize(Archive& a) { a.Number("band", band, Positive()); ... }
// and that single list of name-value pairs (Drake's Serialize, simulator_config.h) drives
// reading YAML (file:line:column messages, unknown keys with the nearest known one suggested,
// range checks), writing the resolved YAML and writing the JSON embedded in outputs, and lists
// the keys for messages and `concord --list`. Defaults are the struct's member initialisers;
// nothing else holds a second list of them.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "lib/model/per_robot.h"
#include "lib/scenario/yaml_reader.h"

namespace concord {

// A check on a number: "" when the value is acceptable, else what was expected.
using Check = std::function<std::string(double)>;
Check Positive();                          // > 0: "expected a positive number, found v"
Check AtLeast(double lo, std::string what);  // v >= lo, else what (e.g. "expected a number >= 0")
Check IntegerAtLeast(long lo, std::string what);

// An edge [i, j] or [i, j, w]: robot i receives robot j (j = 0: the leader, where allowed).
struct EdgeSpec {
  int i = 0, j = 0;
  double w = 1.0;
};
struct EdgeRules {
  bool leader_sender = false;  // j = 0 allowed (planned edits); else j >= 1 (inline graphs)
  bool weighted = true;        // [i, j, w] allowed (and written with its weight)
};

// How a writer lays a value out (YAML flow style; the JSON is the same either way).
enum class Style { kBlock, kFlow };

class Archive {
 public:
  virtual ~Archive() = default;
  virtual bool reading() const { return false; }
  // Whether the input gives key (writers: true).
  virtual bool Has(const std::string& key) { return true; }
  // Context for per-robot keys: the number of followers (0 when not known).
  int followers() const { return followers_; }
  void set_followers(int n) { followers_ = n; }
  // Context for vectors and matrices: the agents' state and input sizes (0 when not known).
  int states() const { return states_; }
  int inputs() const { return inputs_; }
  void set_shape(int states, int inputs) {
    states_ = states;
    inputs_ = inputs;
  }

  virtual void Number(const std::string& key, double& v, const Check& check = {}) = 0;
  virtual void Integer(const std::string& key, long& v, const Check& check = {}) = 0;
  virtual void Integer(const std::string& key, int& v, const Check& check = {});
  virtual void Unsigned(const std::string& key, std::uint64_t& v) = 0;
  virtual void Bool(const std::string& key, bool& v) = 0;
  virtual void Text(const std::string& key, std::string& v) = 0;
  virtual void Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) = 0;
  // A scalar for every robot, or {all: v, <id>: v}; check applies to every value.
  virtual void Robots(const std::string& key, PerRobot& v, const Check& check = {}) = 0;
  // {<id>: v} over robot ids 1..followers().
  virtual void IdMap(const std::string& key, std::map<int, double>& v, const Check& check = {}) = 0;
  virtual void Vector(const std::string& key, Eigen::VectorXd& v, int size) = 0;  // size < 0: any
  // A list of rows; each row in flow style.
  virtual void Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) = 0;
  // A list of edges over robot ids 1..followers(), each in flow style.
  virtual void Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) = 0;

  // A named enum value: the names are what the file holds; the first name of v's value is written.
  template <class E>
  void Enum(const std::string& key, E& v, std::initializer_list<std::pair<E, const char*>> names) {
    std::vector<std::string> allowed;
    std::string text;
    for (const auto& [e, n] : names) {
      allowed.push_back(n);
      if (e == v && text.empty()) text = n;
    }
    Choice(key, text, allowed);
    for (const auto& [e, n] : names)
      if (text == n) v = e;
  }

  // A nested map described by fn(archive). Reading a key the input lacks gives fn an empty
  // map, so the defaults stand; unknown keys inside are refused when it ends.
  void Section(const std::string& key, const std::function<void(Archive&)>& fn, Style style = Style::kBlock);
  template <class T>
  void Section(const std::string& key, T& t, Style style = Style::kBlock) {
    Section(key, [&](Archive& a) { t.Serialize(a); }, style);
  }
  // A list whose items are maps described by fn(archive, k); reading: resize(count) is called
  // first. field(k) names item k in messages, e.g. "faults.signals[3]".
  // expected: what the list holds, for the message when it is not a list.
  virtual void List(const std::string& key, std::size_t& count,
                    const std::function<void(Archive&, std::size_t)>& fn, Style item_style,
                    const std::string& expected) = 0;

  // Where key is, and its dotted name, for messages (reading); "" when writing.
  virtual std::string Where(const std::string& key) const { return ""; }
  virtual std::string Field(const std::string& key) const { return key; }
  // An InputError at key (reading); an InternalError when writing (a value that cannot be written).
  [[noreturn]] virtual void Fail(const std::string& key, const std::string& what) const;
  // The reader beneath, for the few values the schema cannot describe (reading only).
  virtual YamlReader* reader() { return nullptr; }

 protected:
  virtual bool Enter(const std::string& key, Style style) = 0;
  virtual void Leave() = 0;

 private:
  int followers_ = 0, states_ = 0, inputs_ = 0;
};

// Reads a section from a YamlReader (unknown keys refused as each map ends).
class YamlReadArchive final : public Archive {
 public:
  explicit YamlReadArchive(YamlReader reader);
  bool reading() const override { return true; }
  bool Has(const std::string& key) override;
  void Number(const std::string& key, double& v, const Check& check = {}) override;
  using Archive::Integer;
  void Integer(const std::string& key, long& v, const Check& check = {}) override;
  void Unsigned(const std::string& key, std::uint64_t& v) override;
  void Bool(const std::string& key, bool& v) override;
  void Text(const std::string& key, std::string& v) override;
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) override;
  void Robots(const std::string& key, PerRobot& v, const Check& check = {}) override;
  void IdMap(const std::string& key, std::map<int, double>& v, const Check& check = {}) override;
  void Vector(const std::string& key, Eigen::VectorXd& v, int size) override;
  void Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) override;
  void Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) override;
  void List(const std::string& key, std::size_t& count, const std::function<void(Archive&, std::size_t)>& fn,
            Style item_style, const std::string& expected) override;
  std::string Where(const std::string& key) const override { return top().Where(key); }
  std::string Field(const std::string& key) const override { return top().Field(key); }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const override;
  YamlReader* reader() override { return &stack_.back(); }
  // Refuses the first unknown key of the outermost map.
  void Finish() const { stack_.front().Finish(); }

 protected:
  bool Enter(const std::string& key, Style style) override;
  void Leave() override;

 private:
  const YamlReader& top() const { return stack_.back(); }
  YamlReader& top() { return stack_.back(); }
  void Apply(const Check& check, const std::string& key, double v) const;
  Check Bounded(const std::string& key, const Check& check) const;
  void BoundEntries(const std::string& key, const double* v, Eigen::Index size, Eigen::Index cols) const;
  std::deque<YamlReader> stack_;  // a deque: reader() stays valid while sections come and go
};

// Writes the resolved YAML: the same keys, in the order Serialize visits them.
class YamlWriteArchive final : public Archive {
 public:
  YamlWriteArchive();
  const YAML::Node& node() const { return stack_.front(); }
  void Number(const std::string& key, double& v, const Check& check = {}) override;
  using Archive::Integer;
  void Integer(const std::string& key, long& v, const Check& check = {}) override;
  void Unsigned(const std::string& key, std::uint64_t& v) override;
  void Bool(const std::string& key, bool& v) override;
  void Text(const std::string& key, std::string& v) override;
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) override;
  void Robots(const std::string& key, PerRobot& v, const Check& check = {}) override;
  void IdMap(const std::string& key, std::map<int, double>& v, const Check& check = {}) override;
  void Vector(const std::string& key, Eigen::VectorXd& v, int size) override;
  void Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) override;
  void Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) override;
  void List(const std::string& key, std::size_t& count, const std::function<void(Archive&, std::size_t)>& fn,
            Style item_style, const std::string& expected) override;

 protected:
  bool Enter(const std::string& key, Style style) override;
  void Leave() override;

 private:
  YAML::Node& top() { return stack_.back(); }
  std::vector<YAML::Node> stack_;
  std::vector<std::string> keys_;
};

// Writes the JSON embedded in outputs: numbers, booleans and text as themselves; an integral
// number below 1e17 as an integer (as the resolved YAML writes it); non-finite numbers as YAML's
// ".inf", "-.inf", ".nan".
class JsonWriteArchive final : public Archive {
 public:
  JsonWriteArchive();
  const nlohmann::json& json() const { return stack_.front(); }
  void Number(const std::string& key, double& v, const Check& check = {}) override;
  using Archive::Integer;
  void Integer(const std::string& key, long& v, const Check& check = {}) override;
  void Unsigned(const std::string& key, std::uint64_t& v) override;
  void Bool(const std::string& key, bool& v) override;
  void Text(const std::string& key, std::string& v) override;
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) override;
  void Robots(const std::string& key, PerRobot& v, const Check& check = {}) override;
  void IdMap(const std::string& key, std::map<int, double>& v, const Check& check = {}) override;
  void Vector(const std::string& key, Eigen::VectorXd& v, int size) override;
  void Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) override;
  void Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) override;
  void List(const std::string& key, std::size_t& count, const std::function<void(Archive&, std::size_t)>& fn,
            Style item_style, const std::string& expected) override;

 protected:
  bool Enter(const std::string& key, Style style) override;
  void Leave() override;

 private:
  nlohmann::json& top() { return stack_.back(); }
  std::vector<nlohmann::json> stack_;
  std::vector<std::string> keys_;
};

// The keys a description visits, with a short type, for messages and listings.
class KeyListArchive final : public Archive {
 public:
  struct Key {
    std::string name;  // dotted from the section the archive started in
    std::string type;  // number, integer, bool, text, one of a|b, per robot, ...
    std::string value;  // the default, as text
  };
  const std::vector<Key>& keys() const { return keys_; }
  void Number(const std::string& key, double& v, const Check& check = {}) override;
  using Archive::Integer;
  void Integer(const std::string& key, long& v, const Check& check = {}) override;
  void Unsigned(const std::string& key, std::uint64_t& v) override;
  void Bool(const std::string& key, bool& v) override;
  void Text(const std::string& key, std::string& v) override;
  void Choice(const std::string& key, std::string& v, const std::vector<std::string>& allowed) override;
  void Robots(const std::string& key, PerRobot& v, const Check& check = {}) override;
  void IdMap(const std::string& key, std::map<int, double>& v, const Check& check = {}) override;
  void Vector(const std::string& key, Eigen::VectorXd& v, int size) override;
  void Matrix(const std::string& key, Eigen::MatrixXd& v, int rows, int cols) override;
  void Edges(const std::string& key, std::vector<EdgeSpec>& edges, const EdgeRules& rules) override;
  void List(const std::string& key, std::size_t& count, const std::function<void(Archive&, std::size_t)>& fn,
            Style item_style, const std::string& expected) override;

 protected:
  bool Enter(const std::string& key, Style style) override;
  void Leave() override;

 private:
  void Add(const std::string& key, std::string type, std::string value);
  std::vector<std::string> path_;
  std::vector<Key> keys_;
};

// Visits keys without reading or writing them: override what you need (e.g. to find one value).
class VisitArchive : public Archive {
 public:
  void Number(const std::string&, double&, const Check& = {}) override {}
  using Archive::Integer;
  void Integer(const std::string&, long&, const Check& = {}) override {}
  void Unsigned(const std::string&, std::uint64_t&) override {}
  void Bool(const std::string&, bool&) override {}
  void Text(const std::string&, std::string&) override {}
  void Choice(const std::string&, std::string&, const std::vector<std::string>&) override {}
  void Robots(const std::string&, PerRobot&, const Check& = {}) override {}
  void IdMap(const std::string&, std::map<int, double>&, const Check& = {}) override {}
  void Vector(const std::string&, Eigen::VectorXd&, int) override {}
  void Matrix(const std::string&, Eigen::MatrixXd&, int, int) override {}
  void Edges(const std::string&, std::vector<EdgeSpec>&, const EdgeRules&) override {}
  void List(const std::string&, std::size_t&, const std::function<void(Archive&, std::size_t)>&, Style,
            const std::string&) override {}

 protected:
  bool Enter(const std::string&, Style) override { return false; }
  void Leave() override {}
};

// A key naming a robot: its id 1..followers (any id >= 1 when followers is 0), else InputError.
int RobotId(YamlReader& parent, const std::string& key, int followers);

// Text of a number as the resolved YAML writes it (17 significant digits, shortest form).
std::string NumberText(double v);

}  // namespace concord

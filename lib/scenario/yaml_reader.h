// Reading YAML so that every mistake is named: where (file:line:column, or the --set that wrote
// it), the dotted field, and what was expected. Keys a reader never asked about are unknown.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "solvers/common/names.h"

namespace concord {

struct YamlSource {
  std::string file;
  std::set<std::string> overridden;  // dotted keys written by --set
};

// Parses a file; InputError for a missing/unreadable file or invalid YAML (with line and column).
YAML::Node LoadYamlFile(const std::string& path);

// Applies "a.b.c=VALUE" (VALUE parsed as YAML) to root, creating maps on the way; a scalar met on
// the way to a per-robot key becomes {all: scalar}.
void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource& source);


class YamlReader {
 public:
  YamlReader(YAML::Node node, std::shared_ptr<const YamlSource> source, std::string path);

  bool Has(const std::string& key);
  YAML::Node Node(const std::string& key);
  YamlReader Map(const std::string& key);  // missing: an empty map

  double Number(const std::string& key);
  double Number(const std::string& key, double fallback);
  double Positive(const std::string& key, double fallback);  // > 0 and finite
  long Integer(const std::string& key, long fallback);
  std::uint64_t Unsigned(const std::string& key, std::uint64_t fallback);  // every 64-bit value exact
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  std::string Choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  Eigen::MatrixXd Matrix(const std::string& key, int rows, int cols);  // rows/cols < 0: any
  Eigen::VectorXd Vector(const std::string& key, int size);             // size < 0: any

  // Throws for the first key never asked about, suggesting the nearest known one.
  void Finish() const;

  std::vector<std::string> Keys() const;  // keys present, in file order
  std::string Field(const std::string& key) const;
  std::string Where(const std::string& key) const;  // file:line:col or --set
  const YAML::Node& node() const { return node_; }
  std::shared_ptr<const YamlSource> source() const { return source_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  // Const lookup: a non-const operator[] would add the key to the user's map. yaml-cpp finds a
  // key by a linear search, so a large map (robots, gains of 10,000 robots) is indexed once.
  YAML::Node At(const std::string& key) const;
  YAML::Node node_;
  mutable std::shared_ptr<const std::unordered_map<std::string, YAML::Node>> index_;
  std::shared_ptr<const YamlSource> source_;
  std::string path_;
  std::set<std::string> known_;
};

// The optional top-level `schema: KIND/VERSION` of a file (KIND e.g. "concord.gains"; the kinds
// are listed in docs/errors.md). A file without it is read as version `newest`, as before the key
// was checked; another kind, or a version other than 1..newest, is refused. Returns the version.
int ReadSchemaVersion(YamlReader& top, const std::string& kind, int newest);

// A key naming a robot: its id when the key is one written in decimal without sign or leading
// zero ("1", "12"), else 0. One spelling per id, so two keys that differ are two robots and the
// duplicate-key check of the YAML covers robot ids too ("01" next to "1" is refused, not merged).
int ParseRobotId(const std::string& key);

// Conversions of a single node; field and where are used in messages.
double AsNumber(const YAML::Node& n, const std::string& where, const std::string& field);
Eigen::MatrixXd AsMatrix(const YAML::Node& n, const std::string& where, const std::string& field,
                         int rows, int cols);

}  // namespace concord

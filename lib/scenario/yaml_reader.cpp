#include "lib/scenario/yaml_reader.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "lib/scenario/limits.h"
#include "lib/scenario/yaml_strict.h"
#include "solvers/common/errors.h"

namespace concord {

namespace {

std::string MarkString(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return file;
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

std::string Describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a map";
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "", "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "", "is a folder, expected a YAML file");
  if (IsSpecialFile(path)) throw InputError(path, "", kSpecialFile);
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot be read (permissions?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  try {
    return LoadYamlText(text, {path, "", true});
  } catch (const YAML::ParserException& e) {
    throw InputError(MarkString(path, e.mark), "", "invalid YAML: " + e.msg);
  }
}

void ApplyOverride(YAML::Node& root, const std::string& assignment, YamlSource& source) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment, "", "expected KEY=VALUE, e.g. law.r=5");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError("--set " + assignment, key, "empty value: write one after '=' (null removes the key)");
  YAML::Node value;
  try {
    value = LoadYamlText(text, {"--set " + assignment, key, false});
  } catch (const YAML::ParserException& e) {
    throw InputError("--set " + assignment, key, "the value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw InputError("--set " + assignment, key, "empty part in the dotted key");
    parts.push_back(p);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  // yaml-cpp nodes are handles: operator= writes through them, reset() rebinds them.
  std::vector<YAML::Node> chain{root};
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node parent = chain.back();
    YAML::Node child = parent[parts[k]];
    if (child.IsDefined() && child.IsScalar()) {
      // A scalar that applies to every robot, now refined per robot.
      YAML::Node m(YAML::NodeType::Map);
      m["all"] = YAML::Clone(child);
      parent[parts[k]] = m;
      child.reset(parent[parts[k]]);  // rebind: operator= would copy into the old node
    } else if (!child.IsDefined() || child.IsNull()) {
      parent[parts[k]] = YAML::Node(YAML::NodeType::Map);
      child.reset(parent[parts[k]]);  // rebind: operator= would copy into the old node
    } else if (!child.IsMap()) {
      throw InputError("--set " + assignment, key,
                       fmt::format("'{}' is {}, not a map", parts[k], Describe(child)));
    }
    chain.push_back(child);
  }
  chain.back()[parts.back()] = value;
  source.overridden.insert(key);
}

YamlReader::YamlReader(YAML::Node node, std::shared_ptr<const YamlSource> source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    const std::string where = MarkString(source_->file, node_.Mark());
    throw InputError(where, path_.empty() ? "(top level)" : path_,
                     "expected a map of keys, found " + Describe(node_));
  }
}

std::string YamlReader::Field(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlReader::Where(const std::string& key) const {
  const std::string field = Field(key);
  for (const auto& o : source_->overridden) {
    if (field == o || field.rfind(o + ".", 0) == 0 || field.rfind(o + "[", 0) == 0 || o.rfind(field + ".", 0) == 0)
      return "--set " + o;
  }
  YAML::Node n = node_.IsMap() ? At(key) : YAML::Node();
  if (n.IsDefined()) return MarkString(source_->file, n.Mark());
  return MarkString(source_->file, node_.Mark());
}

void YamlReader::Fail(const std::string& key, const std::string& what) const {
  throw InputError(Where(key), Field(key), what);
}

bool YamlReader::Has(const std::string& key) {
  known_.insert(key);
  return node_.IsMap() && At(key).IsDefined() && !At(key).IsNull();
}

YAML::Node YamlReader::At(const std::string& key) const {
  constexpr std::size_t kIndexFrom = 32;  // below, the linear search is as fast
  if (!index_ && node_.IsMap() && node_.size() >= kIndexFrom) {
    auto index = std::make_shared<std::unordered_map<std::string, YAML::Node>>();
    bool scalar_keys = true;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) scalar_keys = false;
      else index->emplace(kv.first.Scalar(), kv.second);  // the first of duplicates, as yaml-cpp
    }
    if (scalar_keys) index_ = std::move(index);
  }
  if (!index_) return std::as_const(node_)[key];
  const auto it = index_->find(key);
  if (it != index_->end()) return it->second;
  static const YAML::Node kEmpty(YAML::NodeType::Map);
  return kEmpty[key];  // the undefined node a miss gives, without the search
}

YAML::Node YamlReader::Node(const std::string& key) {
  known_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  return At(key);
}

YamlReader YamlReader::Map(const std::string& key) {
  const YAML::Node n = Node(key);
  // A missing key is an empty map (never assign to the lookup: yaml-cpp throws on that).
  if (!n.IsDefined() || n.IsNull()) return YamlReader(YAML::Node(YAML::NodeType::Map), source_, Field(key));
  if (!n.IsMap()) Fail(key, "expected a map of keys, found " + Describe(n));
  return YamlReader(n, source_, Field(key));
}

int ParseRobotId(const std::string& key) {
  if (key.empty() || key.size() > 9 || key[0] == '0' || key.find_first_not_of("0123456789") != std::string::npos)
    return 0;  // 9 digits stay below INT_MAX
  return std::stoi(key);
}

int ReadSchemaVersion(YamlReader& top, const std::string& kind, int newest) {
  if (!top.Has("schema")) return newest;
  const std::string text = top.String("schema", "");
  std::string versions = kind + "/1";
  for (int v = 2; v <= newest; ++v) versions += ", " + kind + "/" + std::to_string(v);
  const std::string expected =
      fmt::format("this concord reads {} (or a file without schema:)", versions);
  const auto slash = text.rfind('/');
  if (slash == std::string::npos || text.substr(0, slash) != kind)
    top.Fail("schema", fmt::format("'{}' is not a schema of this kind of file: {}", text, expected));
  const std::string digits = text.substr(slash + 1);
  int version = 0;
  if (!digits.empty() && digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos)
    version = std::stoi(digits);
  if (version < 1 || version > newest)
    top.Fail("schema", fmt::format("unknown version '{}' of {}: {}", digits, kind, expected));
  return version;
}

double AsNumber(const YAML::Node& n, const std::string& where, const std::string& field) {
  if (!n.IsScalar()) throw InputError(where, field, "expected a number, found " + Describe(n));
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where, field, "expected a number, found " + Describe(n));
  }
  if (!std::isfinite(v)) throw InputError(where, field, "expected a finite number, found " + Describe(n));
  return v;
}

double YamlReader::Number(const std::string& key) {
  if (!Has(key)) Fail(key, "required number is missing");
  return AsNumber(At(key), Where(key), Field(key));
}

double YamlReader::Number(const std::string& key, double fallback) {
  if (!Has(key)) return fallback;
  return AsNumber(At(key), Where(key), Field(key));
}

double YamlReader::Positive(const std::string& key, double fallback) {
  const double v = Number(key, fallback);
  if (!(v > 0.0)) Fail(key, fmt::format("expected a positive number, found {}", v));
  return v;
}

namespace {

// The integer a decimal text [-]D[.D][e[+]E] names, as digits ("1.5e3" -> "1500"); "" when it
// is not of that form or not an integer.
std::string DecimalInteger(const std::string& text) {
  std::size_t k = 0;
  std::string sign, digits;
  if (k < text.size() && (text[k] == '-' || text[k] == '+')) sign = text[k++] == '-' ? "-" : "";
  long point = -1;
  for (; k < text.size() && (std::isdigit(static_cast<unsigned char>(text[k])) || text[k] == '.'); ++k) {
    if (text[k] == '.') {
      if (point >= 0) return "";
      point = static_cast<long>(digits.size());
    } else {
      digits += text[k];
    }
  }
  long exponent = 0;
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
    const auto [end, ec] = std::from_chars(text.data() + k + 1 + (k + 1 < text.size() && text[k + 1] == '+'),
                                           text.data() + text.size(), exponent);
    if (ec != std::errc() || end != text.data() + text.size() || exponent > 400 || exponent < -400) return "";
  } else if (k != text.size()) {
    return "";
  }
  if (digits.empty()) return "";
  const long fraction = point < 0 ? 0 : static_cast<long>(digits.size()) - point;
  const long shift = exponent - fraction;  // digits x 10^shift
  if (shift >= 0) {
    digits.append(static_cast<std::size_t>(shift), '0');
  } else {
    const std::size_t cut = static_cast<std::size_t>(-shift);
    if (cut > digits.size() || digits.find_first_not_of('0', digits.size() - cut) != std::string::npos) return "";
    digits.resize(digits.size() - cut);
  }
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
  return digits == "0" ? digits : sign + digits;
}

}  // namespace

long YamlReader::Integer(const std::string& key, long fallback) {
  const auto range = [&](const std::string& found) {
    Fail(key, fmt::format("expected an integer in {}..{}, found {}", std::numeric_limits<long>::min(),
                          std::numeric_limits<long>::max(), found));
  };
  // Written with its digits: read exactly (through a double, 2^53 + 1 became 2^53).
  if (Has(key) && At(key).IsScalar()) {
    const std::string text = At(key).Scalar();
    const std::size_t digits = text.find_first_not_of("0123456789", text[0] == '-' || text[0] == '+' ? 1 : 0);
    if (!text.empty() && digits == std::string::npos && text.find_first_of("0123456789") != std::string::npos) {
      long v = 0;
      const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size()) range(text);
      return v;
    }
  }
  const double v = Number(key, static_cast<double>(fallback));
  if (std::floor(v) != v) Fail(key, fmt::format("expected an integer, found {}", v));
  // The conversion of a double outside long's range is undefined (it gave LONG_MIN).
  constexpr double kLongEnd = 9223372036854775808.0;  // 2^63
  if (!(v >= -kLongEnd && v < kLongEnd)) range(fmt::format("{}", v));
  // Above 2^53 a number in a double's form ("9.007199254740993e15") may name an integer the
  // double rounded: kept only when the double is exactly what the text says.
  constexpr double kExact = 9007199254740992.0;  // 2^53
  if (std::fabs(v) > kExact && DecimalInteger(At(key).Scalar()) != fmt::format("{:.0f}", v))
    Fail(key, fmt::format("{} is above 2^53 = 9007199254740992, where '{}' is not exactly a double; expected "
                          "the integer written with its digits", v, At(key).Scalar()));
  return static_cast<long>(v);
}

std::uint64_t YamlReader::Unsigned(const std::string& key, std::uint64_t fallback) {
  if (!Has(key)) return fallback;
  const YAML::Node n = At(key);
  const std::string text = n.IsScalar() ? n.Scalar() : std::string();
  std::size_t used = 0;
  std::uint64_t v = 0;
  try {
    if (text.empty() || text[0] == '-' || text[0] == '+') throw std::invalid_argument(text);
    v = std::stoull(text, &used, 10);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    Fail(key, "expected an integer 0.." + std::to_string(UINT64_MAX) + ", found " + Describe(n));
  return v;
}

bool YamlReader::Bool(const std::string& key, bool fallback) {
  if (!Has(key)) return fallback;
  try {
    return At(key).as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, found " + Describe(At(key)));
  }
}

std::string YamlReader::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) return fallback;
  if (!At(key).IsScalar()) Fail(key, "expected a text value, found " + Describe(At(key)));
  return At(key).Scalar();
}

std::string YamlReader::Choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  const std::string v = String(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const std::string near = NearestName(v, allowed);
  Fail(key, fmt::format("'{}' is not one of {}{}", v, list,
                        near.empty() ? "" : "; did you mean '" + near + "'?"));
}

Eigen::MatrixXd AsMatrix(const YAML::Node& n, const std::string& where, const std::string& field,
                         int rows, int cols) {
  if (!n.IsSequence() || n.size() == 0)
    throw InputError(where, field, "expected a matrix as a list of rows, found " + Describe(n));
  const int r = static_cast<int>(n.size());
  int c = -1;
  for (int i = 0; i < r; ++i) {
    if (!n[i].IsSequence())
      throw InputError(where, field, fmt::format("row {} is {}, expected a list of numbers", i + 1, Describe(n[i])));
    const int ci = static_cast<int>(n[i].size());
    if (c >= 0 && ci != c)
      throw InputError(where, field, fmt::format("row {} has {} entries, row 1 has {}", i + 1, ci, c));
    c = ci;
  }
  if ((rows >= 0 && r != rows) || (cols >= 0 && c != cols))
    throw InputError(where, field,
                     rows >= 0 && cols >= 0 ? fmt::format("expected a {}x{} matrix, found {}x{}", rows, cols, r, c)
                     : rows >= 0            ? fmt::format("expected {} rows, found a {}x{} matrix", rows, r, c)
                                            : fmt::format("expected {} columns, found a {}x{} matrix", cols, r, c));
  Eigen::MatrixXd M(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j)
      M(i, j) = AsNumber(n[i][j], where, fmt::format("{}[{}][{}]", field, i + 1, j + 1));
  return M;
}

Eigen::MatrixXd YamlReader::Matrix(const std::string& key, int rows, int cols) {
  if (!Has(key)) Fail(key, "required matrix is missing");
  return AsMatrix(At(key), Where(key), Field(key), rows, cols);
}

Eigen::VectorXd YamlReader::Vector(const std::string& key, int size) {
  if (!Has(key)) Fail(key, "required vector is missing");
  const YAML::Node n = At(key);
  if (!n.IsSequence()) Fail(key, "expected a list of numbers, found " + Describe(n));
  if (size >= 0 && static_cast<int>(n.size()) != size)
    Fail(key, fmt::format("expected {} numbers, found {}", size, n.size()));
  Eigen::VectorXd v(n.size());
  for (std::size_t i = 0; i < n.size(); ++i)
    v(i) = AsNumber(n[i], Where(key), fmt::format("{}[{}]", Field(key), i + 1));
  return v;
}

std::vector<std::string> YamlReader::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& kv : node_) keys.push_back(kv.first.Scalar());
  return keys;
}

void YamlReader::Finish() const {
  std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& k : Keys()) {
    if (known_.count(k)) continue;
    const std::string near = NearestName(k, known);
    std::string what = "unknown key";
    if (!near.empty()) what += "; did you mean '" + Field(near) + "'?";
    else {
      std::string list;
      for (const auto& a : known) list += (list.empty() ? "" : ", ") + a;
      what += "; expected one of: " + list;
    }
    std::string where = Where(k);
    for (const auto& kv : node_)  // point at the key, not its value
      if (kv.first.Scalar() == k && where.rfind("--set", 0) != 0) where = MarkString(source_->file, kv.first.Mark());
    throw InputError(where, Field(k), what);
  }
}

}  // namespace concord

#include "solvers/common/errors.h"

#include <cstring>
#include <filesystem>
#include <utility>

namespace concord {

namespace {

// "<source>: <field>: <what_is_wrong>", leaving out empty parts and their separators.
std::string Compose(const std::string& source, const std::string& field, const std::string& what) {
  std::string out;
  // "--set law.r" already names the field.
  const std::string none;
  const std::string& f = source == "--set " + field ? none : field;
  for (const std::string* part : {&source, &f, &what}) {
    if (part->empty()) continue;
    if (!out.empty()) out += ": ";
    out += *part;
  }
  return out;
}

std::string Size(long rows, long cols) {
  auto one = [](long v) { return v < 0 ? std::string("any") : std::to_string(v); };
  return one(rows) + " x " + one(cols);
}

}  // namespace

InputError::InputError(std::string source, std::string field, std::string what_is_wrong)
    : std::runtime_error(Compose(source, field, what_is_wrong)),
      source_(std::move(source)),
      field_(std::move(field)) {}

DimensionError::DimensionError(std::string source, std::string field, const std::string& matrix,
                               long rows, long cols, long expected_rows, long expected_cols)
    : InputError(std::move(source), std::move(field),
                 matrix + " is " + Size(rows, cols) + ", expected " +
                     Size(expected_rows, expected_cols)),
      matrix_(matrix),
      rows_(rows),
      cols_(cols),
      expected_rows_(expected_rows),
      expected_cols_(expected_cols) {}

DimensionError::DimensionError(std::string source, std::string field, const std::string& matrix,
                               long rows, long cols, const std::string& expected)
    : InputError(std::move(source), std::move(field),
                 matrix + " is " + Size(rows, cols) + ", expected " + expected),
      matrix_(matrix),
      rows_(rows),
      cols_(cols),
      expected_rows_(-1),
      expected_cols_(-1) {}

IoError::IoError(const std::string& action, std::string path, std::string reason)
    : std::runtime_error(action + " " + path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}

IoError IoError::FromErrno(const std::string& action, std::string path, int err) {
  return IoError(action, std::move(path), std::strerror(err));
}

void ThrowInternal(const char* condition, const char* file, int line, const std::string& detail) {
  throw InternalError(std::string(condition) + " failed at " + file + ":" +
                      std::to_string(line) + (detail.empty() ? "" : ": " + detail));
}

int ExitCode(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return 2;
  if (dynamic_cast<const IoError*>(&e) != nullptr) return 1;
  if (dynamic_cast<const std::filesystem::filesystem_error*>(&e) != nullptr) return 1;
  return 3;
}

}  // namespace concord

// concord's error types, one per kind of mistake (python-control's ControlArgument and
// ControlDimension, Drake's DRAKE_THROW_UNLESS). The exit code of each kind is decided in one
// place: ExitCode below.
#pragma once

#include <stdexcept>
#include <string>

namespace concord {

// What the user wrote, where, and what was expected.
class InputError : public std::runtime_error {
 public:
  // source: a file (with ":line:column" where known) or "--set KEY"; field: a dotted key.
  InputError(std::string source, std::string field, std::string what_is_wrong);
  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  std::string field_;
};

// A matrix or vector of the wrong size: names it and its expected size.
class DimensionError : public InputError {
 public:
  DimensionError(std::string source, std::string field, const std::string& matrix, long rows,
                 long cols, long expected_rows, long expected_cols);
};

// An invariant of concord's own broken: a bug, never the user's input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] void ThrowInternal(const char* condition, const char* file, int line,
                                const std::string& detail = "");

// Exit codes (README, "Commands"): 2 for InputError (DimensionError included), 3 for every other
// exception (InternalError, and anything unexpected).
int ExitCode(const std::exception& e);

}  // namespace concord

// Throws InternalError naming the condition and where, when it does not hold.
#define CONCORD_THROW_UNLESS(condition, ...)                                              \
  do {                                                                                    \
    if (!(condition)) ::concord::ThrowInternal(#condition, __FILE__, __LINE__, ##__VA_ARGS__); \
  } while (0)

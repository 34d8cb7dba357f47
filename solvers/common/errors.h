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

// A matrix or vector of the wrong size: names it and its expected size ("P is 3 x 4, expected
// 4 x 4"; an expected size of -1 reads "any"). A vector is a matrix of one column.
class DimensionError : public InputError {
 public:
  DimensionError(std::string source, std::string field, const std::string& matrix, long rows,
                 long cols, long expected_rows, long expected_cols);
  // An expectation that is not one size: "A is 3 x 2, expected a square matrix".
  DimensionError(std::string source, std::string field, const std::string& matrix, long rows,
                 long cols, const std::string& expected);
  const std::string& matrix() const { return matrix_; }
  long rows() const { return rows_; }
  long cols() const { return cols_; }
  long expected_rows() const { return expected_rows_; }  // -1: any (or not one size)
  long expected_cols() const { return expected_cols_; }

 private:
  std::string matrix_;
  long rows_, cols_, expected_rows_, expected_cols_;
};

// An invariant of concord's own broken: a bug, never the user's input.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// The operating system refused a read or write concord needed while it worked: a full disk, a
// file size limit (EFBIG), a vanished or unwritable folder, a rename that failed. Neither the
// input's fault nor a bug (exit 1). The message is "ACTION PATH: REASON", the reason the OS's own
// (strerror) or, where there is none, what was seen ("gnuplot's SVG ends before </svg>").
class IoError : public std::runtime_error {
 public:
  IoError(const std::string& action, std::string path, std::string reason);
  // reason = strerror(err): IoError::FromErrno("cannot write", file, errno).
  static IoError FromErrno(const std::string& action, std::string path, int err);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

[[noreturn]] void ThrowInternal(const char* condition, const char* file, int line,
                                const std::string& detail = "");

// Exit codes (README, "Commands"): 1 for IoError (and std::filesystem::filesystem_error, the OS
// refusing a std::filesystem call, which names its path and reason), 2 for InputError
// (DimensionError included), 3 for every other exception (InternalError, and anything unexpected).
int ExitCode(const std::exception& e);

}  // namespace concord

// Throws InternalError naming the condition and where, when it does not hold.
#define CONCORD_THROW_UNLESS(condition, ...)                                              \
  do {                                                                                    \
    if (!(condition)) ::concord::ThrowInternal(#condition, __FILE__, __LINE__, ##__VA_ARGS__); \
  } while (0)

// User errors: what the user wrote, where, and what was expected. Internal invariants are asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace concord {

class InputError : public std::runtime_error {
 public:
  // source: a file (with ":line:column" where known) or "--set"; field: a dotted scenario key.
  InputError(std::string source, std::string field, std::string what_is_wrong);
  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  std::string field_;
};

}  // namespace concord

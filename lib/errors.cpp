#include "lib/errors.h"

#include <utility>

namespace concord {

namespace {

// "<source>: <field>: <what_is_wrong>", leaving out empty parts and their separators.
std::string Compose(const std::string& source, const std::string& field, const std::string& what) {
  std::string out;
  for (const std::string* part : {&source, &field, &what}) {
    if (part->empty()) continue;
    if (!out.empty()) out += ": ";
    out += *part;
  }
  return out;
}

}  // namespace

InputError::InputError(std::string source, std::string field, std::string what_is_wrong)
    : std::runtime_error(Compose(source, field, what_is_wrong)),
      source_(std::move(source)),
      field_(std::move(field)) {}

}  // namespace concord

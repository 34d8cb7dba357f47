#include "lib/scenario/errors.h"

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

}  // namespace

InputError::InputError(std::string source, std::string field, std::string what_is_wrong)
    : std::runtime_error(Compose(source, field, what_is_wrong)),
      source_(std::move(source)),
      field_(std::move(field)) {}

}  // namespace concord

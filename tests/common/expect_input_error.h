// Expect f to throw concord's InputError whose message holds every fragment; or read its message.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <boost/test/unit_test.hpp>

#include "solvers/common/errors.h"

namespace concord_test {

inline void ExpectInputError(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
  } catch (const concord::InputError& e) {
    const std::string w = e.what();
    for (const auto& frag : fragments)
      BOOST_TEST(w.find(frag) != std::string::npos, "message '" << w << "' lacks '" << frag << "'");
    return;
  }
  BOOST_FAIL("no InputError");
}

// The InputError's message, or "" when f does not throw one.
inline std::string Refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const concord::InputError& e) {
    return e.what();
  }
  return "";
}

inline bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace concord_test

// Names in messages: the nearest of a list (for "did you mean"), and lists joined for "expected one of".
#pragma once

#include <string>
#include <vector>

namespace concord {

// Levenshtein-nearest of candidates, or "" when nothing is close.
std::string NearestName(const std::string& word, const std::vector<std::string>& candidates);

// "a, b, c"
std::string JoinNames(const std::vector<std::string>& names, const std::string& separator = ", ");

// "'x' is not one of a, b, c; did you mean 'b'?" (without the suggestion when nothing is close).
std::string NotOneOf(const std::string& word, const std::vector<std::string>& allowed);

}  // namespace concord

// Well-formed UTF-8 (RFC 3629): the one check behind every refusal of other bytes (YAML texts,
// command-line paths), since concord writes those strings into JSON, which holds UTF-8 only.
#pragma once

#include <cstddef>
#include <string>

namespace concord {

// The length of the well-formed UTF-8 sequence at text[at] (no overlong forms, no surrogates,
// nothing above U+10FFFF), 0 when there is none.
std::size_t Utf8Length(const std::string& text, std::size_t at);
// The offset of the first byte that starts no well-formed sequence; npos when text is UTF-8.
std::size_t FirstNonUtf8(const std::string& text);

}  // namespace concord

// Reading YAML strictly (issue 11): yaml-cpp keeps one of two equal keys without a word, turns
// `key:` with nothing after it into null (which every reader takes as "use the default"), reads
// only the first of several documents, builds a cycle from an alias inside its own anchor, and
// lets a few lines of nested aliases stand for a billion nodes. CheckYamlText walks the parser's
// events before any node is built — an alias is one event, never its expansion — and refuses
// each of these with the place, the dotted field and what was expected.
#pragma once

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

namespace concord {

// The most nodes a document may stand for once its aliases are expanded. Every kind of file is
// bounded the same way; the figure is derived in docs/errors.md ("YAML read strictly"): yaml-cpp
// spends about 1 KiB per expanded node to load and clone one (an override or a sweep point clones
// the tree), so 2^23 nodes stay below 9 GB, and the largest legal files concord knows (a
// 10,000-robot scenario and its gains file, docs/performance.md) hold about a tenth of it.
constexpr std::uint64_t kMaxYamlNodes = std::uint64_t{1} << 23;

struct YamlTextSource {
  std::string source;  // the file, or "--set KEY=VALUE"
  std::string field;   // the dotted key the text is the value of ("" for a file)
  bool marks = true;   // whether source gets ":line:column" (a file) or not (--set)
  std::uint64_t max_nodes = kMaxYamlNodes;
};

// InputError (exit 2) for the first of: a second document; a key that is not text; a key given
// twice in one map (both places named); an empty value or list item (an explicit null, `~`,
// stays allowed: --set KEY=null removes a key); an alias inside its own anchor; an expansion
// beyond max_nodes. Invalid YAML throws yaml-cpp's ParserException, as YAML::Load would.
void CheckYamlText(const std::string& text, const YamlTextSource& where);

// YAML::Load with those checks. A text without '&', '*' or a document marker holds no alias and
// one document, so its tree is walked once loaded (cheap beside the parse); any other text is
// checked on the parser's events first (a second parse: about 1 s for the 6.8 MB gains file of
// 10,000 robots). Both give the same messages.
YAML::Node LoadYamlText(const std::string& text, const YamlTextSource& where);

}  // namespace concord

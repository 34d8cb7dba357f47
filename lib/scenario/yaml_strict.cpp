#include "lib/scenario/yaml_strict.h"

#include <sstream>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "solvers/common/errors.h"
#include "solvers/common/utf8.h"

namespace concord {

namespace {

// `~`, `null`, `Null` or `NULL` at the mark: a null the text wrote. An empty value's mark is the
// next token's.
bool ExplicitNull(const std::string& text, const YAML::Mark& mark) {
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text.size()) return false;
  std::size_t at = static_cast<std::size_t>(mark.pos);
  while (at < text.size() && (text[at] == '&' || text[at] == '!')) {  // an anchored node's mark is its anchor's
    at = text.find_first_of(" \t\r\n", at);
    if (at == std::string::npos) return false;
    at = text.find_first_not_of(" \t", at);
    if (at == std::string::npos) return false;
  }
  const std::string rest = text.substr(at, 5);
  auto word = [&](const char* w, std::size_t n) {
    if (rest.compare(0, n, w) != 0) return false;
    return rest.size() == n || std::string(" \t\r\n,]}#").find(rest[n]) != std::string::npos;
  };
  return word("~", 1) || word("null", 4) || word("Null", 4) || word("NULL", 4);
}

[[noreturn]] void FailAt(const YamlTextSource& where, const YAML::Mark& mark, const std::string& field,
                         const std::string& what) {
  std::string source = where.source;
  if (where.marks && !mark.is_null()) source = fmt::format("{}:{}:{}", source, mark.line + 1, mark.column + 1);
  throw InputError(source, field, what);
}

const char* const kEmptyValue =
    "empty value (the key has nothing after it): write its value, or remove the key for the default";
const char* const kEmptyItem = "empty list item ('-' with nothing after it)";

std::string Twice(const std::string& key, const YAML::Mark& first, const YAML::Mark& second) {
  return fmt::format("the key '{}' is given twice in this map, at line {} column {} and at line {} column {}; "
                     "expected each key once", key, first.line + 1, first.column + 1, second.line + 1, second.column + 1);
}

std::string TooMany(std::uint64_t max_nodes) {
  return fmt::format("the document stands for more than {} nodes once its aliases are expanded; expected at most {} "
                     "(the bound for every file concord reads, docs/errors.md)",
                     max_nodes, max_nodes);
}

// One open collection: its field, where the next child goes, the keys it holds so far.
struct Frame {
  bool map = false;
  YAML::anchor_t anchor = YAML::NullAnchor;
  std::uint64_t first = 0;  // the node count before it opened (its expansion is the difference)
  std::string field;
  std::size_t items = 0;  // a list's items so far
  bool want_key = true;   // a map: the next node is a key
  std::string key;
  YAML::Mark key_mark;
  std::unordered_map<std::string, YAML::Mark> keys;
};

struct Anchored {
  bool open = true;
  std::uint64_t nodes = 0;
  bool scalar = false;
  std::string value;
};

class StrictHandler final : public YAML::EventHandler {
 public:
  StrictHandler(const std::string& text, const YamlTextSource& where) : text_(text), where_(where) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      Fail(mark, "", "a second YAML document ('---'): a file holds one document");
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const bool empty = !Explicit(mark);
    if (Frame* f = Top(); f && f->map && f->want_key) Fail(mark, f->field, "a key with no text");
    if (empty && !stack_.empty()) {
      Frame& f = stack_.back();
      if (f.map)
        Fail(f.key_mark, Child(f), kEmptyValue);
      Fail(mark, Child(f), kEmptyItem);
    }
    Node(mark, 1);
    Close(anchor, 1, true, "");
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end()) Fail(mark, Field(), "an alias to an unknown anchor");
    if (it->second.open) Fail(mark, Field(), "an alias inside its own anchor (a cycle); expected an alias after its anchor's node ends");
    if (Frame* f = Top(); f && f->map && f->want_key) {
      if (!it->second.scalar) Fail(mark, f->field, "a key must be text; this alias stands for a list or a map");
      Key(mark, it->second.value);
      Count(mark, 1);
      return;
    }
    Node(mark, it->second.nodes);
  }

  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Open(anchor);
    if (Frame* f = Top(); f && f->map && f->want_key) {
      Key(mark, value);
      Count(mark, 1);
    } else {
      Node(mark, 1);
    }
    Close(anchor, 1, true, value);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Start(mark, anchor, false);
  }
  void OnSequenceEnd() override { End(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Start(mark, anchor, true);
  }
  void OnMapEnd() override { End(); }

 private:
  Frame* Top() { return stack_.empty() ? nullptr : &stack_.back(); }

  bool Explicit(const YAML::Mark& mark) const { return ExplicitNull(text_, mark); }

  // The dotted field of the child the top frame receives next.
  static std::string Child(const Frame& f) {
    if (f.map) return f.field.empty() ? f.key : f.field + "." + f.key;
    return fmt::format("{}[{}]", f.field, f.items + 1);
  }
  std::string Field() const { return stack_.empty() ? where_.field : Child(stack_.back()); }

  void Key(const YAML::Mark& mark, const std::string& key) {
    Frame& f = stack_.back();
    f.key = key;
    f.key_mark = mark;
    f.want_key = false;
    const auto [it, fresh] = f.keys.emplace(key, mark);
    if (!fresh) Fail(mark, Child(f), Twice(key, it->second, mark));
  }

  // A value (or list item) of `nodes` expanded nodes arrives at the top frame.
  void Node(const YAML::Mark& mark, std::uint64_t nodes) {
    Count(mark, nodes);
    if (Frame* f = Top()) {
      if (f->map) f->want_key = true;
      else ++f->items;
    }
  }

  void Count(const YAML::Mark& mark, std::uint64_t nodes) {
    total_ += nodes;  // nodes <= max_nodes and total_ <= max_nodes: no wrap-around
    if (total_ > where_.max_nodes) Fail(mark, Field(), TooMany(where_.max_nodes));
  }

  void Open(YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchors_[anchor] = Anchored{};
  }
  void Close(YAML::anchor_t anchor, std::uint64_t nodes, bool scalar, const std::string& value) {
    if (anchor == YAML::NullAnchor) return;
    anchors_[anchor] = Anchored{false, nodes, scalar, value};
  }

  void Start(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    Open(anchor);
    std::string field;
    if (Frame* f = Top()) {
      if (f->map && f->want_key) Fail(mark, f->field, map ? "a key must be text, found a map" : "a key must be text, found a list");
      field = Child(*f);
    } else {
      field = where_.field;
    }
    Count(mark, 1);
    Frame fr;
    fr.map = map;
    fr.anchor = anchor;
    fr.first = total_ - 1;
    fr.field = std::move(field);
    stack_.push_back(std::move(fr));
  }

  void End() {
    const Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (Frame* p = Top()) {
      if (p->map) p->want_key = true;
      else ++p->items;
    }
    Close(f.anchor, total_ - f.first, false, "");
  }

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& field, const std::string& what) const {
    FailAt(where_, mark, field, what);
  }

  const std::string& text_;
  const YamlTextSource& where_;
  std::vector<Frame> stack_;
  std::unordered_map<YAML::anchor_t, Anchored> anchors_;
  std::uint64_t total_ = 0;
  int documents_ = 0;
};

// The same checks on a tree yaml-cpp built from a text without anchors, aliases or document
// markers: no node is shared, so a walk in document order sees what the events would, in the
// same order, with the same messages, at a fraction of a second parse.
class TreeChecker {
 public:
  TreeChecker(const std::string& text, const YamlTextSource& where) : text_(text), where_(where) {}

  void Walk(const YAML::Node& n, const std::string& field) {
    Count(n.Mark(), field);
    if (n.IsMap()) {
      std::unordered_map<std::string, YAML::Mark> keys;
      for (const auto& kv : n) {
        const YAML::Node& key = kv.first;
        if (key.IsNull()) FailAt(where_, key.Mark(), field, "a key with no text");
        if (!key.IsScalar())
          FailAt(where_, key.Mark(), field, key.IsMap() ? "a key must be text, found a map" : "a key must be text, found a list");
        // The child's field is only spelt out for a message or a collection (most nodes are scalars).
        auto child = [&] { return field.empty() ? key.Scalar() : field + "." + key.Scalar(); };
        const auto [it, fresh] = keys.emplace(key.Scalar(), key.Mark());
        if (!fresh) FailAt(where_, key.Mark(), child(), Twice(key.Scalar(), it->second, key.Mark()));
        Count(key.Mark(), field);
        Visit(kv.second, key.Mark(), child, kEmptyValue);
      }
    } else if (n.IsSequence()) {
      std::size_t k = 0;
      for (const auto& item : n) {
        ++k;
        Visit(item, item.Mark(), [&] { return fmt::format("{}[{}]", field, k); }, kEmptyItem);
      }
    }
  }

 private:
  // A child: an empty one is refused at `at` (a value at its key), a scalar counted, a collection walked.
  template <class Field>
  void Visit(const YAML::Node& n, const YAML::Mark& at, const Field& field, const char* empty) {
    if (n.IsNull() && !ExplicitNull(text_, n.Mark())) FailAt(where_, at, field(), empty);
    if (n.IsMap() || n.IsSequence()) Walk(n, field());
    else if (++total_ > where_.max_nodes) FailAt(where_, n.Mark(), field(), TooMany(where_.max_nodes));
  }

  void Count(const YAML::Mark& mark, const std::string& field) {
    if (++total_ > where_.max_nodes) FailAt(where_, mark, field, TooMany(where_.max_nodes));
  }

  const std::string& text_;
  const YamlTextSource& where_;
  std::uint64_t total_ = 0;
};

// Whether the text may hold what only the events can check safely: an anchor or alias (a walk
// of the tree would expand it), or a document marker (YAML::Load reads the first document only).
bool NeedsEvents(const std::string& text) {
  if (text.find_first_of("&*") != std::string::npos) return true;
  for (std::size_t at = 0; at < text.size(); at = text.find('\n', at) + 1) {
    if (text.compare(at, 3, "---") == 0 || text.compare(at, 3, "...") == 0) return true;
    if (text.find('\n', at) == std::string::npos) break;
  }
  return false;
}

// YAML texts are Unicode; concord reads them as UTF-8 and writes their strings into JSON, which
// must be UTF-8 too: any other byte sequence (Latin-1, a binary file) is refused where it is.
void CheckUtf8(const std::string& text, const YamlTextSource& where) {
  int line = 0, column = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t n = Utf8Length(text, at);
    if (n == 0) {
      YAML::Mark mark;
      mark.line = line;
      mark.column = column;
      FailAt(where, mark, where.field,
             fmt::format("byte 0x{:02X} is not UTF-8: expected a UTF-8 text (convert the file, e.g. with iconv)",
                         static_cast<unsigned char>(text[at])));
    }
    if (text[at] == '\n') line++, column = 0;
    else column++;
    at += n;
  }
}

}  // namespace

YAML::Node LoadYamlText(const std::string& text, const YamlTextSource& where) {
  CheckUtf8(text, where);
  if (NeedsEvents(text)) {
    CheckYamlText(text, where);
    return YAML::Load(text);
  }
  YAML::Node root = YAML::Load(text);
  TreeChecker(text, where).Walk(root, where.field);
  return root;
}

void CheckYamlText(const std::string& text, const YamlTextSource& where) {
  CheckUtf8(text, where);
  std::istringstream in(text);
  YAML::Parser parser(in);
  StrictHandler handler(text, where);
  while (parser.HandleNextDocument(handler)) {
  }
}

}  // namespace concord

#pragma once
// Strict YAML reading with source positions.
//
// yaml::Node is a view of one node of a parsed yaml::Document (yaml_document.h) together with
// its dotted key path ("test.motor.resistance"), so that every error a loader raises names the
// file, line, column and key. Loaders call CheckKeys() on every map so that a misspelt key is
// an error, not a silently ignored default.

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/error.h"
#include "emaphm/core/yaml_document.h"

namespace emaphm::yaml {

class Node {
 public:
  /// An absent node (IsNull(), no position).
  Node() = default;
  /// The root of `doc` (for a document edited before it is read, e.g. by --set overrides).
  explicit Node(Document doc);

  /// Parses a YAML file. Throws InputError (with line and column) on I/O or syntax errors.
  static Node LoadFile(const std::string& path);
  /// Parses YAML text; `name` is used as the file name in messages.
  static Node LoadString(const std::string& text, const std::string& name = "<string>");

  /// Where the node starts; for a node without a position (one an edit created) where its key
  /// starts; for neither, the file alone.
  [[nodiscard]] SourceMark mark() const;
  /// Dotted key path from the document root ("" for the root; sequence items as "[3]").
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& file() const;
  /// The whole document this node belongs to (an empty one for an absent node).
  [[nodiscard]] const Document& document() const;

  [[nodiscard]] bool IsMap() const { return Is(Document::Kind::kMap); }
  [[nodiscard]] bool IsSequence() const { return Is(Document::Kind::kSequence); }
  [[nodiscard]] bool IsScalar() const { return Is(Document::Kind::kScalar); }
  [[nodiscard]] bool IsNull() const { return !doc_ || Is(Document::Kind::kNull); }
  /// Items of a sequence or entries of a map; 0 otherwise.
  [[nodiscard]] std::size_t size() const;

  /// True if this is a map holding `key`.
  [[nodiscard]] bool Has(std::string_view key) const;
  /// Required child; throws "missing required field" at this map's position.
  [[nodiscard]] Node Child(std::string_view key) const;
  [[nodiscard]] std::optional<Node> Optional(std::string_view key) const;

  /// Converts a scalar. Supported: double, float, int, int64_t, uint64_t, bool, std::string.
  /// Throws InputError ("expected a number", ...) at this node.
  template <typename T>
  [[nodiscard]] T As() const;

  template <typename T>
  [[nodiscard]] T Get(std::string_view key, T default_value) const {
    auto child = Optional(key);
    return child ? child->As<T>() : default_value;
  }
  template <typename T>
  [[nodiscard]] T Require(std::string_view key) const {
    return Child(key).As<T>();
  }
  /// Required number > 0.
  [[nodiscard]] double RequirePositive(std::string_view key) const;
  /// Required number in [lo, hi].
  [[nodiscard]] double RequireInRange(std::string_view key, double lo, double hi) const;
  /// Sequence of numbers.
  [[nodiscard]] std::vector<double> AsDoubleVector() const;
  /// A scalar naming a value of a NamedEnum (core/enum_names.h). Throws "unknown value 'x'
  /// (expected one of: a, b); did you mean 'y'?" at this node.
  template <NamedEnum E>
  [[nodiscard]] E AsEnum() const {
    const std::string s = As<std::string>();
    if (const auto v = ParseEnumName<E>(s)) return *v;
    std::vector<std::string> names;
    for (const auto& entry : EnumNames(E{})) names.emplace_back(entry.name);
    throw UnknownValueError(s, names);
  }

  /// Throws "unknown key 'x' (did you mean 'y'?)" at the first key of this map that is not in
  /// `allowed`. Also throws if this node is not a map.
  void CheckKeys(std::initializer_list<std::string_view> allowed) const;
  void CheckKeys(const std::vector<std::string>& allowed) const;
  void CheckKeys(const std::vector<std::string_view>& allowed) const;
  /// Throws "expected a map" etc. unless the node has that shape.
  void ExpectMap() const;
  void ExpectSequence() const;

  /// Items of a sequence (throws unless a sequence).
  [[nodiscard]] std::vector<Node> Items() const;
  /// Entries of a map in file order (throws unless a map).
  [[nodiscard]] std::vector<std::pair<std::string, Node>> Entries() const;

  /// An InputError positioned at this node, keyed by its path.
  [[nodiscard]] InputError Error(const std::string& message) const;
  /// Error(...) for a scalar `value` that is not one of `names`, with a did-you-mean.
  [[nodiscard]] InputError UnknownValueError(const std::string& value,
                                             const std::vector<std::string>& names) const;

 private:
  Node(std::shared_ptr<const Document> doc, int32_t index, std::string path, int32_t key);
  [[nodiscard]] bool Is(Document::Kind k) const { return doc_ && doc_->kind(index_) == k; }
  [[nodiscard]] std::string ChildPath(std::string_view key) const;
  [[nodiscard]] Node EntryValue(int32_t entry) const;
  [[nodiscard]] std::string_view EntryKey(int32_t entry) const;
  [[nodiscard]] SourceMark MarkOf(int32_t node) const;
  void CheckKeysIn(const std::string_view* allowed, std::size_t count) const;

  std::shared_ptr<const Document> doc_;
  int32_t index_ = 0;
  int32_t key_ = Document::kNone;  // the key node that introduced this node, if any
  std::string path_;
};

/// The closest candidate by edit distance, or "" if none is reasonably close.
[[nodiscard]] std::string ClosestMatch(std::string_view word,
                                       const std::vector<std::string>& candidates);

}  // namespace emaphm::yaml

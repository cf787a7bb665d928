#pragma once
// A parsed YAML document as a flat tree with a source position on every node.
//
// Nodes are integer indices into one array; a sequence's items and a map's (key, value) pairs
// are contiguous ranges of a second array, and scalar text lives in one arena, so a 3.5 MB file
// of 380,000 nodes loads in a few allocations. An alias is the index of its anchored node (a
// shared node, not a copy). Reading goes through yaml::Node (yaml.h); the few edits that
// command-line overrides (`--set a.b=value`) need are here: Import, Entry and Assign.
//
// Scalars keep their text; a plain `~`, `null`, `Null`, `NULL` or an empty value is a null
// node. Booleans and numbers are not resolved here: yaml::Node::As<T>() converts the text, so
// `yes`/`on`, `1.0e-4` and `.inf` mean what they always meant to the loaders.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/error.h"

namespace emaphm::yaml {

/// A YAML syntax error. what() is "file:line:column: YAML syntax error: <problem>".
class SyntaxError : public InputError {
 public:
  SyntaxError(SourceMark mark, std::string problem);
  /// The parser's description of the problem, without position or prefix.
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

class Document {
 public:
  enum class Kind : uint8_t { kNull, kScalar, kSequence, kMap };
  static constexpr int32_t kNone = -1;

  /// An empty document: a null root without a position.
  Document();

  /// Parses the first document of `text` (YAML 1.1, libyaml). `file` names the source in
  /// marks. Throws SyntaxError at the problem's line and column.
  [[nodiscard]] static Document Parse(std::string_view text, std::string file);
  /// Reads and parses a file; throws InputError "cannot open file" or SyntaxError.
  [[nodiscard]] static Document LoadFile(const std::string& path);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int32_t root() const { return root_; }
  [[nodiscard]] int32_t num_nodes() const { return static_cast<int32_t>(nodes_.size()); }

  [[nodiscard]] Kind kind(int32_t n) const { return nodes_[n].kind; }
  /// The text of a scalar ("" for other kinds).
  [[nodiscard]] std::string_view scalar(int32_t n) const;
  /// 1-based line and column (in bytes) of the node's first character; 0 when the node has no
  /// position (it was created by an edit, or is the root of an empty document).
  [[nodiscard]] int line(int32_t n) const { return nodes_[n].line; }
  [[nodiscard]] int column(int32_t n) const { return nodes_[n].column; }
  /// Number of items of a sequence or entries of a map (0 for a scalar or null).
  [[nodiscard]] int32_t size(int32_t n) const;
  [[nodiscard]] int32_t item(int32_t seq, int32_t i) const;
  [[nodiscard]] int32_t key(int32_t map, int32_t i) const;
  [[nodiscard]] int32_t value(int32_t map, int32_t i) const;
  /// Index of the entry of `map` whose key is the scalar `key` (the first, if repeated), or -1.
  [[nodiscard]] int32_t FindEntry(int32_t map, std::string_view key) const;

  // --- Editing -------------------------------------------------------------------------------

  /// Copies every node of `other` into this document (positions kept, as positions in
  /// `other`'s text) and returns the index of its root here.
  int32_t Import(const Document& other);
  /// The value of `key` in map `node`. A null node first becomes an empty map (keeping its
  /// position); a missing key is appended with a null value, both without a position. Returns
  /// -1 (and changes nothing) if `node` is a scalar or a sequence.
  int32_t Entry(int32_t node, std::string_view key);
  /// Makes node `target` a copy of node `source` (kind, text, children and position), so every
  /// reference to `target`, aliases included, sees the new value.
  void Assign(int32_t target, int32_t source);

 private:
  friend class DocumentBuilder;
  struct NodeData {
    Kind kind = Kind::kNull;
    int32_t line = 0;
    int32_t column = 0;
    uint32_t begin = 0;  ///< scalar: offset into text_; collection: offset into children_
    uint32_t count = 0;  ///< scalar: bytes; sequence: items; map: entries (2 children each)
  };
  int32_t AddNode(NodeData data);

  std::string file_;
  std::string text_;  ///< scalar arena
  std::vector<NodeData> nodes_;
  std::vector<int32_t> children_;  ///< sequences: items; maps: key, value, key, value, ...
  int32_t root_ = 0;
};

}  // namespace emaphm::yaml

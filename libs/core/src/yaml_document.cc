// yaml::Document: reading and editing the flat tree (parsing is in yaml_parse.cc).
#include "emaphm/core/yaml_document.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "emaphm/core/file_kind.h"

namespace emaphm::yaml {

SyntaxError::SyntaxError(SourceMark mark, std::string problem)
    : InputError(std::move(mark), "", fmt::format("YAML syntax error: {}", problem)),
      problem_(std::move(problem)) {}

Document::Document() { nodes_.push_back(NodeData{}); }

Document Document::LoadFile(const std::string& path) {
  const FileKind kind = DetectFileKind(path);
  if (kind == FileKind::kDirectory || kind == FileKind::kHdf5) {
    throw InputError(SourceMark{path, 0, 0}, "",
                     fmt::format("is {}; expected a YAML file", DescribeFileKind(kind)));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceMark{path, 0, 0}, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return Parse(ss.str(), path);
}

std::string_view Document::scalar(int32_t n) const {
  const NodeData& d = nodes_[n];
  if (d.kind != Kind::kScalar) return {};
  return std::string_view(text_).substr(d.begin, d.count);
}

int32_t Document::size(int32_t n) const {
  const NodeData& d = nodes_[n];
  return d.kind == Kind::kSequence || d.kind == Kind::kMap ? static_cast<int32_t>(d.count) : 0;
}

int32_t Document::item(int32_t seq, int32_t i) const {
  EMAPHM_CHECK(kind(seq) == Kind::kSequence && i >= 0 && i < size(seq), "no such item");
  return children_[nodes_[seq].begin + static_cast<uint32_t>(i)];
}

int32_t Document::key(int32_t map, int32_t i) const {
  EMAPHM_CHECK(kind(map) == Kind::kMap && i >= 0 && i < size(map), "no such entry");
  return children_[nodes_[map].begin + 2 * static_cast<uint32_t>(i)];
}

int32_t Document::value(int32_t map, int32_t i) const {
  EMAPHM_CHECK(kind(map) == Kind::kMap && i >= 0 && i < size(map), "no such entry");
  return children_[nodes_[map].begin + 2 * static_cast<uint32_t>(i) + 1];
}

int32_t Document::FindEntry(int32_t map, std::string_view k) const {
  if (kind(map) != Kind::kMap) return kNone;
  const NodeData& d = nodes_[map];
  for (uint32_t e = 0; e < d.count; ++e) {
    const int32_t key_node = children_[d.begin + 2 * e];
    if (nodes_[key_node].kind == Kind::kScalar && scalar(key_node) == k)
      return static_cast<int32_t>(e);
  }
  return kNone;
}

int32_t Document::AddNode(NodeData data) {
  nodes_.push_back(data);
  return static_cast<int32_t>(nodes_.size()) - 1;
}

int32_t Document::Import(const Document& other) {
  const auto node_offset = static_cast<int32_t>(nodes_.size());
  const auto child_offset = static_cast<uint32_t>(children_.size());
  const auto text_offset = static_cast<uint32_t>(text_.size());
  text_ += other.text_;
  for (NodeData d : other.nodes_) {
    d.begin += d.kind == Kind::kScalar ? text_offset : child_offset;
    nodes_.push_back(d);
  }
  for (int32_t c : other.children_) children_.push_back(c + node_offset);
  return other.root_ + node_offset;
}

int32_t Document::Entry(int32_t node, std::string_view k) {
  if (kind(node) == Kind::kNull) {
    nodes_[node].kind = Kind::kMap;
    nodes_[node].begin = static_cast<uint32_t>(children_.size());
    nodes_[node].count = 0;
  }
  if (kind(node) != Kind::kMap) return kNone;
  const int32_t e = FindEntry(node, k);
  if (e != kNone) return value(node, e);
  NodeData key_data{Kind::kScalar, 0, 0, static_cast<uint32_t>(text_.size()),
                    static_cast<uint32_t>(k.size())};
  text_ += k;
  const int32_t key_node = AddNode(key_data);
  const int32_t value_node = AddNode(NodeData{});
  // Entries are contiguous: move this map's range to the end unless it is there already.
  NodeData& d = nodes_[node];
  if (d.begin + 2 * d.count != children_.size()) {
    const auto begin = static_cast<uint32_t>(children_.size());
    for (uint32_t c = 0; c < 2 * d.count; ++c) children_.push_back(children_[d.begin + c]);
    d.begin = begin;
  }
  children_.push_back(key_node);
  children_.push_back(value_node);
  ++d.count;
  return value_node;
}

void Document::Assign(int32_t target, int32_t source) { nodes_[target] = nodes_[source]; }

}  // namespace emaphm::yaml

// Document::Parse: libyaml's event parser feeding the flat tree of yaml_document.h.
//
// Positions follow the conventions the loaders' messages were written against (yaml-cpp's,
// which core used before): 1-based lines and byte columns; a node with an anchor or tag starts
// at the anchor or tag; an empty value (`key:` with nothing after it) is placed at the next
// token, or at the start of the last line at the end of the input, so "expected a number"
// points where the value should have been. libyaml counts columns in characters and puts an
// empty value just after its indicator, so both are translated here. An untagged plain `~`,
// `null`, `Null`, `NULL` or empty scalar is null; a tagged one (`!!str null`) is text.
#include <fmt/format.h>
#include <yaml.h>

#include <unordered_map>

#include "emaphm/core/yaml_document.h"

namespace emaphm::yaml {

namespace {

constexpr int32_t kPendingAnchor = -2;  // an alias to a collection still being read

bool IsNullWord(std::string_view s) {
  return s == "~" || s == "null" || s == "Null" || s == "NULL";
}

std::size_t Utf8Length(unsigned char lead) {
  return lead < 0x80 ? 1 : lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
}

}  // namespace

class DocumentBuilder {
 public:
  DocumentBuilder(std::string_view text, std::string file) : text_(text) {
    doc_.file_ = std::move(file);
    doc_.nodes_.clear();
    doc_.root_ = Document::kNone;
    // About one node per 9 bytes of YAML (the 3.5 MB synthetic model: 378,000 events).
    doc_.nodes_.reserve(text.size() / 8 + 1);
    doc_.children_.reserve(text.size() / 8);
    doc_.text_.reserve(text.size() / 2);
    ascii_ = true;
    for (unsigned char c : text_) {
      if (c >= 0x80) {
        ascii_ = false;
        break;
      }
    }
  }

  Document Build() {
    yaml_parser_t parser;
    EMAPHM_CHECK(yaml_parser_initialize(&parser) != 0, "libyaml: out of memory");
    yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text_.data()),
                                 text_.size());
    struct Guard {
      yaml_parser_t* p;
      ~Guard() { yaml_parser_delete(p); }
    } guard{&parser};
    bool done = false;
    while (!done) {
      yaml_event_t event;
      if (yaml_parser_parse(&parser, &event) == 0) ThrowError(parser);
      try {
        done = Handle(event);
      } catch (...) {
        yaml_event_delete(&event);
        throw;
      }
      yaml_event_delete(&event);
    }
    if (doc_.root_ == Document::kNone) doc_.root_ = doc_.AddNode(Document::NodeData{});
    return std::move(doc_);
  }

 private:
  struct Frame {
    int32_t node;
    std::size_t first_child;  // into scratch_
    std::string anchor;
  };

  /// Returns true when the first document is complete.
  bool Handle(const yaml_event_t& e) {
    switch (e.type) {
      case YAML_DOCUMENT_END_EVENT:
      case YAML_STREAM_END_EVENT:
        return true;
      case YAML_ALIAS_EVENT:
        Attach(Alias(e));
        return false;
      case YAML_SCALAR_EVENT:
        Attach(Scalar(e));
        return false;
      case YAML_SEQUENCE_START_EVENT:
      case YAML_MAPPING_START_EVENT:
        Start(e);
        return false;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        End();
        return false;
      default:
        return false;
    }
  }

  int32_t Scalar(const yaml_event_t& e) {
    const auto& s = e.data.scalar;
    const std::string_view value(reinterpret_cast<const char*>(s.value), s.length);
    const bool plain = s.style == YAML_PLAIN_SCALAR_STYLE;
    Document::NodeData d;
    if (plain && value.empty() && s.tag == nullptr && s.anchor == nullptr) {
      PlaceNextToken(e.start_mark, &d);  // an empty value
    } else {
      Place(e.start_mark, &d);
    }
    if (!(plain && s.tag == nullptr && (value.empty() || IsNullWord(value)))) {
      d.kind = Document::Kind::kScalar;
      d.begin = static_cast<uint32_t>(doc_.text_.size());
      d.count = static_cast<uint32_t>(value.size());
      doc_.text_ += value;
    }
    const int32_t n = doc_.AddNode(d);
    if (s.anchor != nullptr) anchors_[reinterpret_cast<const char*>(s.anchor)] = n;
    return n;
  }

  int32_t Alias(const yaml_event_t& e) {
    const std::string name(reinterpret_cast<const char*>(e.data.alias.anchor));
    const auto it = anchors_.find(name);
    if (it == anchors_.end() || it->second == kPendingAnchor) {
      Document::NodeData d;
      Place(e.start_mark, &d);
      throw SyntaxError(SourceMark{doc_.file_, d.line, d.column},
                        it == anchors_.end()
                            ? fmt::format("the referenced anchor '{}' is not defined", name)
                            : fmt::format("alias '*{}' refers to a node that contains it", name));
    }
    return it->second;
  }

  void Start(const yaml_event_t& e) {
    const bool map = e.type == YAML_MAPPING_START_EVENT;
    Document::NodeData d;
    d.kind = map ? Document::Kind::kMap : Document::Kind::kSequence;
    Place(e.start_mark, &d);
    const int32_t n = doc_.AddNode(d);
    Attach(n);
    const yaml_char_t* anchor = map ? e.data.mapping_start.anchor : e.data.sequence_start.anchor;
    Frame f{n, scratch_.size(), {}};
    if (anchor != nullptr) {
      f.anchor = reinterpret_cast<const char*>(anchor);
      anchors_[f.anchor] = kPendingAnchor;
    }
    stack_.push_back(std::move(f));
  }

  void End() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    Document::NodeData& d = doc_.nodes_[f.node];
    const std::size_t children = scratch_.size() - f.first_child;
    d.begin = static_cast<uint32_t>(doc_.children_.size());
    d.count = static_cast<uint32_t>(d.kind == Document::Kind::kMap ? children / 2 : children);
    doc_.children_.insert(doc_.children_.end(),
                          scratch_.begin() + static_cast<std::ptrdiff_t>(f.first_child),
                          scratch_.end());
    scratch_.resize(f.first_child);
    if (!f.anchor.empty()) anchors_[f.anchor] = f.node;
  }

  void Attach(int32_t n) {
    if (stack_.empty()) {
      doc_.root_ = n;
    } else {
      scratch_.push_back(n);
    }
  }

  // --- Positions -----------------------------------------------------------------------------

  /// Byte offsets where libyaml's lines begin (it also breaks lines at a lone CR, NEL, LS, PS).
  const std::vector<std::size_t>& LineStarts() {
    if (!line_starts_.empty()) return line_starts_;
    const std::size_t bom = text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    line_starts_.push_back(bom);
    for (std::size_t i = bom; i < text_.size(); ++i) {
      const auto c = static_cast<unsigned char>(text_[i]);
      std::size_t len = 0;
      if (c == '\n') {
        len = 1;
      } else if (c == '\r') {
        len = i + 1 < text_.size() && text_[i + 1] == '\n' ? 2 : 1;
      } else if (c == 0xC2 && i + 1 < text_.size() && text_[i + 1] == '\x85') {
        len = 2;
      } else if (c == 0xE2 && text_.substr(i + 1, 2) == "\x80\xA8") {
        len = 3;
      } else if (c == 0xE2 && text_.substr(i + 1, 2) == "\x80\xA9") {
        len = 3;
      }
      if (len > 0) {
        i += len - 1;
        line_starts_.push_back(i + 1);
      }
    }
    return line_starts_;
  }

  /// Byte offset of a libyaml mark.
  std::size_t Offset(const yaml_mark_t& m) {
    if (ascii_) return std::min(m.index, text_.size());
    const auto& starts = LineStarts();
    std::size_t p = starts[std::min(m.line, starts.size() - 1)];
    for (std::size_t c = 0; c < m.column && p < text_.size(); ++c) {
      p += Utf8Length(static_cast<unsigned char>(text_[p]));
    }
    return std::min(p, text_.size());
  }

  void Place(const yaml_mark_t& m, Document::NodeData* d) {
    d->line = static_cast<int32_t>(m.line) + 1;
    if (ascii_) {
      d->column = static_cast<int32_t>(m.column) + 1;
    } else {
      const auto& starts = LineStarts();
      const std::size_t line = std::min(m.line, starts.size() - 1);
      d->column = static_cast<int32_t>(Offset(m) - starts[line]) + 1;
    }
  }

  /// The position of the first token at or after `m`: skips blanks, line breaks and comments.
  void PlaceNextToken(const yaml_mark_t& m, Document::NodeData* d) {
    std::size_t p = Offset(m);
    std::size_t line_start = p - std::min(p, ColumnBytes(m, p));
    int32_t line = static_cast<int32_t>(m.line) + 1;
    bool comment = false;
    for (; p < text_.size(); ++p) {
      const char c = text_[p];
      if (c == '\n') {
        comment = false;
        ++line;
        line_start = p + 1;
      } else if (!comment && c == '#') {
        comment = true;
      } else if (!comment && c != ' ' && c != '\t' && c != '\r') {
        break;
      }
    }
    d->line = line;
    // At the end of the input the position is the start of the last line.
    d->column = p < text_.size() ? static_cast<int32_t>(p - line_start) + 1 : 1;
  }

  /// Bytes between the start of m's line and the byte offset p of m.
  std::size_t ColumnBytes(const yaml_mark_t& m, std::size_t p) {
    if (ascii_) return m.column;
    const auto& starts = LineStarts();
    return p - starts[std::min(m.line, starts.size() - 1)];
  }

  [[noreturn]] void ThrowError(const yaml_parser_t& p) {
    SourceMark mark{doc_.file_, 0, 0};
    std::string problem = p.problem != nullptr ? p.problem : "unknown error";
    if (p.error == YAML_READER_ERROR) {
      const std::size_t offset = std::min(p.problem_offset, text_.size());
      mark.line = 1;
      std::size_t line_start = 0;
      for (std::size_t i = 0; i < offset; ++i) {
        if (text_[i] == '\n') {
          ++mark.line;
          line_start = i + 1;
        }
      }
      mark.column = static_cast<int>(offset - line_start) + 1;
      if (p.problem_value >= 0) problem += fmt::format(" (byte 0x{:02X})", p.problem_value);
    } else {
      Document::NodeData d;
      Place(p.problem_mark, &d);
      mark.line = d.line;
      mark.column = d.column;
      if (p.context != nullptr) {
        Document::NodeData c;
        Place(p.context_mark, &c);
        problem +=
            fmt::format(", {} that starts at line {}, column {}", p.context, c.line, c.column);
      }
    }
    throw SyntaxError(std::move(mark), std::move(problem));
  }

  std::string_view text_;
  bool ascii_ = true;
  std::vector<std::size_t> line_starts_;
  Document doc_;
  std::vector<Frame> stack_;
  std::vector<int32_t> scratch_;
  std::unordered_map<std::string, int32_t> anchors_;
};

Document Document::Parse(std::string_view text, std::string file) {
  return DocumentBuilder(text, std::move(file)).Build();
}

}  // namespace emaphm::yaml

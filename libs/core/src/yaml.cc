#include "emaphm/core/yaml.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace emaphm::yaml {

namespace {

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

namespace {
const Document& EmptyDocument() {
  static const Document kEmpty;
  return kEmpty;
}
}  // namespace

Node::Node(Document doc)
    : doc_(std::make_shared<const Document>(std::move(doc))), index_(doc_->root()) {}

Node::Node(std::shared_ptr<const Document> doc, int32_t index, std::string path, int32_t key)
    : doc_(std::move(doc)), index_(index), key_(key), path_(std::move(path)) {}

Node Node::LoadFile(const std::string& path) { return Node(Document::LoadFile(path)); }

Node Node::LoadString(const std::string& text, const std::string& name) {
  return Node(Document::Parse(text, name));
}

const Document& Node::document() const { return doc_ ? *doc_ : EmptyDocument(); }

const std::string& Node::file() const { return document().file(); }

std::size_t Node::size() const { return doc_ ? static_cast<std::size_t>(doc_->size(index_)) : 0; }

SourceMark Node::MarkOf(int32_t node) const {
  return SourceMark{doc_->file(), doc_->line(node), doc_->column(node)};
}

SourceMark Node::mark() const {
  if (!doc_) return SourceMark{};
  if (doc_->line(index_) > 0) return MarkOf(index_);
  if (key_ != Document::kNone && doc_->line(key_) > 0) return MarkOf(key_);
  return SourceMark{doc_->file(), 0, 0};
}

std::string Node::ChildPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  std::string out;
  out.reserve(path_.size() + 1 + key.size());
  out += path_;
  out += '.';
  out += key;
  return out;
}

InputError Node::Error(const std::string& message) const {
  return InputError(mark(), path_, message);
}

std::string_view Node::EntryKey(int32_t entry) const {
  const int32_t k = doc_->key(index_, entry);
  return doc_->kind(k) == Document::Kind::kScalar ? doc_->scalar(k) : std::string_view("?");
}

Node Node::EntryValue(int32_t entry) const {
  return Node(doc_, doc_->value(index_, entry), ChildPath(EntryKey(entry)),
              doc_->key(index_, entry));
}

bool Node::Has(std::string_view key) const {
  return IsMap() && doc_->FindEntry(index_, key) != Document::kNone;
}

std::optional<Node> Node::Optional(std::string_view key) const {
  if (IsNull()) return std::nullopt;
  ExpectMap();
  const int32_t e = doc_->FindEntry(index_, key);
  if (e == Document::kNone) return std::nullopt;
  return Node(doc_, doc_->value(index_, e), ChildPath(key), doc_->key(index_, e));
}

Node Node::Child(std::string_view key) const {
  auto child = Optional(key);
  if (!child) {
    throw InputError(mark(), ChildPath(key), "missing required field");
  }
  return *child;
}

void Node::ExpectMap() const {
  if (!IsMap()) throw Error("expected a map (key: value entries)");
}

void Node::ExpectSequence() const {
  if (!IsSequence()) throw Error("expected a sequence (list)");
}

template <>
std::string Node::As<std::string>() const {
  if (!IsScalar()) throw Error("expected a string");
  return std::string(doc_->scalar(index_));
}

template <>
double Node::As<double>() const {
  if (!IsScalar()) throw Error("expected a number");
  const std::string s(doc_->scalar(index_));
  if (s.size() <= 5) {  // the YAML spellings of infinity and NaN
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
    if (lower == ".inf" || lower == "inf") return std::numeric_limits<double>::infinity();
    if (lower == "-.inf" || lower == "-inf") return -std::numeric_limits<double>::infinity();
    if (lower == ".nan" || lower == "nan") throw Error("expected a number, got NaN");
  }
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    throw Error(fmt::format("expected a number, got '{}'", s));
  }
  if (used != s.size()) throw Error(fmt::format("expected a number, got '{}'", s));
  if (std::isnan(v)) throw Error("expected a number, got NaN");  // -nan, nan(1), ...
  return v;
}

template <>
float Node::As<float>() const {
  return static_cast<float>(As<double>());
}

template <>
int64_t Node::As<int64_t>() const {
  if (!IsScalar()) throw Error("expected an integer");
  const std::string s(doc_->scalar(index_));
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(s, &used, 10);
  } catch (const std::exception&) {
    throw Error(fmt::format("expected an integer, got '{}'", s));
  }
  if (used != s.size()) throw Error(fmt::format("expected an integer, got '{}'", s));
  return static_cast<int64_t>(v);
}

template <>
int Node::As<int>() const {
  const int64_t v = As<int64_t>();
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw Error("integer out of range");
  }
  return static_cast<int>(v);
}

template <>
uint64_t Node::As<uint64_t>() const {
  const int64_t v = As<int64_t>();
  if (v < 0) throw Error("expected a non-negative integer");
  return static_cast<uint64_t>(v);
}

template <>
bool Node::As<bool>() const {
  if (!IsScalar()) throw Error("expected true or false");
  std::string s(doc_->scalar(index_));
  std::transform(s.begin(), s.end(), s.begin(), ::tolower);
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  throw Error(fmt::format("expected true or false, got '{}'", doc_->scalar(index_)));
}

double Node::RequirePositive(std::string_view key) const {
  const Node c = Child(key);
  const double v = c.As<double>();
  if (!(v > 0) || !std::isfinite(v)) throw c.Error(fmt::format("must be > 0, got {}", v));
  return v;
}

double Node::RequireInRange(std::string_view key, double lo, double hi) const {
  const Node c = Child(key);
  const double v = c.As<double>();
  if (!(v >= lo && v <= hi)) throw c.Error(fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

std::vector<double> Node::AsDoubleVector() const {
  ExpectSequence();
  std::vector<double> out;
  out.reserve(size());
  for (const Node& item : Items()) out.push_back(item.As<double>());
  return out;
}

void Node::CheckKeys(std::initializer_list<std::string_view> allowed) const {
  CheckKeysIn(allowed.begin(), allowed.size());
}

void Node::CheckKeys(const std::vector<std::string>& allowed) const {
  CheckKeys(std::vector<std::string_view>(allowed.begin(), allowed.end()));
}

void Node::CheckKeys(const std::vector<std::string_view>& allowed) const {
  CheckKeysIn(allowed.data(), allowed.size());
}

void Node::CheckKeysIn(const std::string_view* allowed, std::size_t count) const {
  ExpectMap();
  const auto n = static_cast<int32_t>(size());
  for (int32_t e = 0; e < n; ++e) {
    const int32_t key_node = doc_->key(index_, e);
    const std::string_view key = EntryKey(e);
    for (int32_t prev = 0; prev < e; ++prev) {
      if (EntryKey(prev) == key) {
        throw InputError(MarkOf(key_node), ChildPath(key), "duplicate key");
      }
    }
    if (std::find(allowed, allowed + count, key) != allowed + count) continue;
    std::string msg = "unknown key";
    const std::string near = ClosestMatch(key, std::vector<std::string>(allowed, allowed + count));
    if (!near.empty()) msg += fmt::format(" (did you mean '{}'?)", near);
    throw InputError(MarkOf(key_node), ChildPath(key), msg);
  }
}

InputError Node::UnknownValueError(const std::string& value,
                                   const std::vector<std::string>& names) const {
  std::string msg =
      fmt::format("unknown value '{}' (expected one of: {})", value, fmt::join(names, ", "));
  const std::string near = ClosestMatch(value, names);
  if (!near.empty()) msg += fmt::format("; did you mean '{}'?", near);
  return Error(msg);
}

std::vector<Node> Node::Items() const {
  ExpectSequence();
  const auto n = static_cast<int32_t>(size());
  std::vector<Node> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int32_t i = 0; i < n; ++i) {
    std::string path = path_;
    path += '[';
    path += std::to_string(i);
    path += ']';
    out.push_back(Node(doc_, doc_->item(index_, i), std::move(path), Document::kNone));
  }
  return out;
}

std::vector<std::pair<std::string, Node>> Node::Entries() const {
  ExpectMap();
  const auto n = static_cast<int32_t>(size());
  std::vector<std::pair<std::string, Node>> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int32_t e = 0; e < n; ++e) out.emplace_back(std::string(EntryKey(e)), EntryValue(e));
  return out;
}

}  // namespace emaphm::yaml

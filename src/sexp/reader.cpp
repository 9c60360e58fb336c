#include "sexp/reader.hpp"

#include <limits>

namespace kicklab::sexp {

std::string_view error_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::None:
      return "no error";
    case ErrorCode::UnexpectedClose:
      return "unexpected ')'";
    case ErrorCode::Unterminated:
      return "unterminated list (missing ')')";
    case ErrorCode::Garbage:
      return "byte outside printable ASCII";
    case ErrorCode::EmptyList:
      return "empty list '()'";
    case ErrorCode::TooDeep:
      return "nesting too deep";
  }
  return "unknown error";
}

namespace {

enum class ByteClass : std::uint8_t { Space, Open, Close, Atom, Bad };

constexpr ByteClass classify(unsigned char c) {
  if (c == ' ' || c == '\t' || c == '\n' || c == '\r') return ByteClass::Space;
  if (c == '(') return ByteClass::Open;
  if (c == ')') return ByteClass::Close;
  if (c >= 0x21 && c <= 0x7E) return ByteClass::Atom;
  return ByteClass::Bad;
}

struct ByteTable {
  ByteClass cls[256];
  constexpr ByteTable() : cls() {
    for (int i = 0; i < 256; ++i) cls[i] = classify(static_cast<unsigned char>(i));
  }
};
constexpr ByteTable kTable;

}  // namespace

Error Document::parse(std::string_view text, const Options& options) {
  // Trailing NULs: some clients send C strings; rcssserver3d reads up to the first NUL.
  while (!text.empty() && text.back() == '\0') text.remove_suffix(1);
  text_ = text;
  nodes_.clear();
  open_.clear();
  last_child_.clear();
  root_count_ = 0;
  error_ = Error{};

  if (text.size() >= std::numeric_limits<std::uint32_t>::max()) {
    error_ = Error{ErrorCode::Garbage, std::numeric_limits<std::uint32_t>::max()};
    return error_;
  }

  // SimSpark messages hold about one node per 3.5 bytes; reserving that up front avoids regrowing the
  // array while parsing (a reused Document keeps its capacity anyway).
  nodes_.reserve(text.size() / 3 + 16);

  std::uint32_t last_root = kNone;       // the top-level expression being read or last read
  std::size_t good_size = 0;             // node count after the last complete top-level expression
  std::uint32_t good_last_root = kNone;  // that expression

  // Links node `idx` into the current parent (or the roots).
  auto link = [&](std::uint32_t idx) {
    if (open_.empty()) {
      if (last_root != kNone) nodes_[last_root].next = idx;
      last_root = idx;
    } else {
      Node& parent = nodes_[open_.back()];
      ++parent.children;
      std::uint32_t& last = last_child_.back();
      if (last != kNone) nodes_[last].next = idx;
      last = idx;
    }
  };
  auto root_done = [&] {
    ++root_count_;
    good_size = nodes_.size();
    good_last_root = last_root;
  };
  auto fail = [&](ErrorCode code, std::size_t offset) {
    error_ = Error{code, offset};
    // Keep only the complete top-level expressions before the faulty one.
    nodes_.resize(good_size);
    if (good_last_root != kNone) nodes_[good_last_root].next = kNone;
    open_.clear();
    last_child_.clear();
    return error_;
  };

  const char* data = text.data();
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const auto c = static_cast<unsigned char>(data[i]);
    switch (kTable.cls[c]) {
      case ByteClass::Space:
        ++i;
        break;
      case ByteClass::Open: {
        if (open_.size() >= options.max_depth) return fail(ErrorCode::TooDeep, i);
        const auto idx = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back(Node{static_cast<std::uint32_t>(i), 0, kNone, 0, true});
        link(idx);
        open_.push_back(idx);
        last_child_.push_back(kNone);
        ++i;
        break;
      }
      case ByteClass::Close: {
        if (open_.empty()) return fail(ErrorCode::UnexpectedClose, i);
        Node& list = nodes_[open_.back()];
        if (list.children == 0) return fail(ErrorCode::EmptyList, list.begin);
        list.end = static_cast<std::uint32_t>(i + 1);
        open_.pop_back();
        last_child_.pop_back();
        if (open_.empty()) root_done();
        ++i;
        break;
      }
      case ByteClass::Atom: {
        const std::size_t start = i;
        while (i < n && kTable.cls[static_cast<unsigned char>(data[i])] == ByteClass::Atom) ++i;
        const auto idx = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back(
            Node{static_cast<std::uint32_t>(start), static_cast<std::uint32_t>(i), kNone, 0, false});
        link(idx);
        if (open_.empty()) root_done();
        break;
      }
      case ByteClass::Bad:
        return fail(ErrorCode::Garbage, i);
    }
  }
  if (!open_.empty()) return fail(ErrorCode::Unterminated, n);
  return error_;
}

// --- Value -------------------------------------------------------------------------------------------

bool Value::is_atom() const { return doc_ && !doc_->nodes_[index_].list; }
bool Value::is_list() const { return doc_ && doc_->nodes_[index_].list; }

std::string_view Value::atom() const {
  if (!is_atom()) return {};
  const auto& n = doc_->nodes_[index_];
  return doc_->text_.substr(n.begin, n.end - n.begin);
}

std::size_t Value::offset() const { return doc_ ? doc_->nodes_[index_].begin : 0; }
std::size_t Value::end_offset() const { return doc_ ? doc_->nodes_[index_].end : 0; }
std::size_t Value::size() const { return is_list() ? doc_->nodes_[index_].children : 0; }

Value Value::first() const {
  if (!is_list() || doc_->nodes_[index_].children == 0) return {};
  return Value(doc_, index_ + 1);  // pre-order: the first child follows its list
}

Value Value::next() const {
  if (!doc_) return {};
  const auto nx = doc_->nodes_[index_].next;
  return nx == Document::kNone ? Value() : Value(doc_, nx);
}

Value Value::operator[](std::size_t i) const {
  Value v = first();
  while (v.valid() && i > 0) {
    v = v.next();
    --i;
  }
  return v;
}

std::string_view Value::head() const { return first().atom(); }

Value Value::find(std::string_view name) const {
  for (Value v = first(); v.valid(); v = v.next()) {
    if (v.is_list() && v.head() == name) return v;
  }
  return {};
}

}  // namespace kicklab::sexp

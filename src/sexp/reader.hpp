#pragma once
// S-expression reader for SimSpark messages. The grammar is the one rcssserver3d speaks: a message is a
// sequence of expressions; an expression is an atom or a parenthesised list of expressions; atoms are runs
// of printable ASCII (0x21..0x7E) other than '(' and ')', separated by whitespace (space, \t, \n, \r).
// There are no quoted strings or escapes (a '"' is an ordinary atom byte).
//
// Parsing builds a flat array of nodes that point into the message text (atoms are string_views), so a
// Document reused from message to message allocates nothing once its array has grown to the message size.
// Hostile input cannot exhaust the stack: the reader is iterative and nesting is capped (max_depth).
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string_view>
#include <vector>

namespace kicklab::sexp {

enum class ErrorCode : std::uint8_t {
  None,
  UnexpectedClose,  // a ')' with no open list
  Unterminated,     // the message ended inside a list
  Garbage,          // a byte that is neither whitespace, a parenthesis nor printable ASCII
  EmptyList,        // "()": SimSpark messages never carry one, and it has no predicate to dispatch on
  TooDeep,          // nesting deeper than max_depth
};
std::string_view error_name(ErrorCode code);  // "unexpected ')'", ...

struct Error {
  ErrorCode code = ErrorCode::None;
  std::size_t offset = 0;  // byte in the message where the fault was found
  explicit operator bool() const { return code != ErrorCode::None; }
};

struct Options {
  std::size_t max_depth = 64;  // deepest rcssserver3d message (monitor scene graph) nests about 12
};

class Document;
class ValueIterator;

// A handle on one node of a Document: an atom or a list. Cheap to copy; valid while the Document and the
// message text are alive and the Document is not re-parsed.
class Value {
 public:
  Value() = default;

  bool valid() const { return doc_ != nullptr; }
  bool is_atom() const;
  bool is_list() const;
  std::string_view atom() const;          // the atom's text; "" for a list
  std::size_t offset() const;             // byte offset of the atom or of the list's '('
  std::size_t end_offset() const;         // one past the atom or the list's ')'
  std::size_t size() const;               // number of children (0 for an atom)
  Value operator[](std::size_t i) const;  // i-th child (linear); invalid Value if out of range
  Value next() const;                     // next sibling; invalid Value at the end
  Value first() const;                    // first child; invalid Value if none
  // The first child's atom for a list like (name ...), "" otherwise.
  std::string_view head() const;
  // For a list (name ...): the first direct child list whose head is `name`; invalid if none.
  Value find(std::string_view name) const;

  // Iterates the children of a list (nothing for an atom).
  ValueIterator begin() const;
  ValueIterator end() const;

 private:
  friend class Document;
  friend class ValueIterator;
  Value(const Document* doc, std::uint32_t index) : doc_(doc), index_(index) {}
  const Document* doc_ = nullptr;
  std::uint32_t index_ = 0;
};

class ValueIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = Value;
  using difference_type = std::ptrdiff_t;
  using pointer = const Value*;
  using reference = const Value&;
  ValueIterator() = default;
  explicit ValueIterator(Value v) : v_(v) {}
  const Value& operator*() const { return v_; }
  const Value* operator->() const { return &v_; }
  ValueIterator& operator++() {
    v_ = v_.next();
    return *this;
  }
  ValueIterator operator++(int) {
    ValueIterator t = *this;
    ++*this;
    return t;
  }
  bool operator==(const ValueIterator& o) const { return v_.doc_ == o.v_.doc_ && v_.index_ == o.v_.index_; }

 private:
  Value v_;
};

inline ValueIterator Value::begin() const { return ValueIterator(first()); }
inline ValueIterator Value::end() const { return ValueIterator(); }

// The parsed form of one message.
class Document {
 public:
  // Parses `text` (kept by reference: it must outlive the Document's use). Returns the error, if any. On an
  // error the Document still holds the complete top-level expressions that came before the faulty one, so a
  // decoder can act on the good part of a message. Trailing NUL bytes (C-string senders) are ignored; a NUL
  // elsewhere is Garbage. A message of only whitespace is valid and empty.
  Error parse(std::string_view text, const Options& options = {});

  std::string_view text() const { return text_; }
  const Error& error() const { return error_; }
  std::size_t root_count() const { return root_count_; }
  Value first_root() const { return root_count_ ? Value(this, 0) : Value(); }
  // Iterates the complete top-level expressions.
  struct Roots {
    Value first;
    ValueIterator begin() const { return ValueIterator(first); }
    ValueIterator end() const { return ValueIterator(); }
  };
  Roots roots() const { return Roots{first_root()}; }
  std::size_t node_count() const { return nodes_.size(); }

 private:
  friend class Value;
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  struct Node {
    std::uint32_t begin = 0;     // byte offset of the atom / the '('
    std::uint32_t end = 0;       // one past the atom / the ')'
    std::uint32_t next = kNone;  // next sibling
    std::uint32_t children = 0;  // lists: number of children
    bool list = false;
  };
  std::string_view text_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> open_;  // stack of open lists while parsing (also their last child)
  std::vector<std::uint32_t> last_child_;
  std::size_t root_count_ = 0;
  Error error_;
};

}  // namespace kicklab::sexp

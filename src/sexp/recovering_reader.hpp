#pragma once
// Reads a message's top-level expressions one by one and skips over a malformed one instead of giving up on
// the whole message, so a server can still act on the good effectors of a client's message (rcssserver3d
// acts on whatever it could parse). Work stays linear in the message size for any input: every byte is
// read at most twice, and the number of reported faults is capped.
#include <cstddef>
#include <string_view>

#include "sexp/reader.hpp"

namespace kicklab::sexp {

inline constexpr std::size_t kMaxFaultsPerMessage = 16;

// Calls on_expr(const Value& expression, std::size_t base) for every complete top-level expression, where
// base is the byte offset of the parsed slice in `text` (so the expression sits at base + offset()), and
// on_fault(std::size_t offset, std::string_view what) for every fault, offset into `text`.
// After a fault the reader resumes behind the faulty expression's matching ')' (found by counting
// parentheses); a fault that leaves no matching ')' ends the message.
template <class OnExpr, class OnFault>
void for_each_expression(std::string_view text, Document& doc, OnExpr&& on_expr, OnFault&& on_fault,
                         const Options& options = {}) {
  std::size_t pos = 0;
  std::size_t faults = 0;
  while (pos < text.size()) {
    const std::string_view slice = text.substr(pos);
    const Error e = doc.parse(slice, options);
    std::size_t good_end = 0;  // end of the last complete expression, in slice coordinates
    for (const Value& v : doc.roots()) {
      on_expr(v, pos);
      good_end = v.end_offset();
    }
    if (!e) return;
    if (++faults > kMaxFaultsPerMessage) {
      on_fault(pos + e.offset, "too many faults: rest of the message ignored");
      return;
    }
    on_fault(pos + e.offset, error_name(e.code));
    if (e.code == ErrorCode::Unterminated) return;
    std::size_t s = good_end;
    while (s < slice.size() && (slice[s] == ' ' || slice[s] == '\t' || slice[s] == '\n' || slice[s] == '\r'))
      ++s;
    std::size_t resume = 0;
    if (s < slice.size() && slice[s] == '(') {
      std::size_t depth = 0;
      std::size_t k = s;
      for (; k < slice.size(); ++k) {
        if (slice[k] == '(') {
          ++depth;
        } else if (slice[k] == ')') {
          if (--depth == 0) break;
        }
      }
      if (k >= slice.size()) return;  // never closed: nothing after it can be trusted
      resume = k + 1;
    } else {
      resume = e.offset + 1;  // a stray ')' or garbage between expressions
    }
    pos += resume;
  }
}

}  // namespace kicklab::sexp

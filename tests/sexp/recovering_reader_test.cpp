#include "sexp/recovering_reader.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ks = kicklab::sexp;

namespace {

struct Seen {
  std::vector<std::string> heads;
  std::vector<std::size_t> offsets;  // absolute offsets of the expressions
  std::vector<std::size_t> faults;
};

Seen read_all(const std::string& text) {
  Seen s;
  ks::Document doc;
  ks::for_each_expression(
      text, doc,
      [&](const ks::Value& v, std::size_t base) {
        s.heads.emplace_back(v.is_list() ? v.head() : v.atom());
        s.offsets.push_back(base + v.offset());
      },
      [&](std::size_t offset, std::string_view) { s.faults.push_back(offset); });
  return s;
}

}  // namespace

TEST(RecoveringReader, ResumesBehindTheFaultyExpressionWithAbsoluteOffsets) {
  const Seen s = read_all("(a 1)(b \x02 (c))(d 2) ) (e ())(f)");
  EXPECT_EQ(s.heads, (std::vector<std::string>{"a", "d", "f"}));
  EXPECT_EQ(s.offsets, (std::vector<std::size_t>{0, 14, 28}));
  // The garbage byte, the stray ')', the empty list.
  EXPECT_EQ(s.faults, (std::vector<std::size_t>{8, 20, 25}));
}

TEST(RecoveringReader, AnUnclosedExpressionEndsTheMessage) {
  const Seen s = read_all("(a)(b (c \x01)(d)");
  EXPECT_EQ(s.heads, (std::vector<std::string>{"a"}));
  EXPECT_EQ(s.faults, (std::vector<std::size_t>{9}));
}

TEST(RecoveringReader, CapsTheFaultsOfAHostileMessage) {
  const Seen s = read_all(std::string(5000, ')') + "(z)");
  EXPECT_EQ(s.faults.size(), ks::kMaxFaultsPerMessage + 1);  // the last one says the rest is ignored
  EXPECT_TRUE(s.heads.empty());
}

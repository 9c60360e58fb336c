#include "sexp/reader.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "shared_dir.hpp"

namespace ks = kicklab::sexp;

TEST(SexpReader, ParsesNestedListsIntoStringViewsOfTheMessage) {
  const std::string msg = "(GS (unum 1) (team left))(syn)";
  ks::Document doc;
  ASSERT_FALSE(doc.parse(msg));
  ASSERT_EQ(doc.root_count(), 2u);
  const ks::Value gs = doc.first_root();
  EXPECT_EQ(gs.head(), "GS");
  EXPECT_EQ(gs.size(), 3u);
  EXPECT_EQ(gs[1].head(), "unum");
  EXPECT_EQ(gs[1][1].atom(), "1");
  // The atom points into the message: no copy.
  EXPECT_EQ(gs[1][1].atom().data(), msg.data() + 10);
  EXPECT_EQ(gs.find("team")[1].atom(), "left");
  EXPECT_FALSE(gs.find("pm").valid());
  EXPECT_EQ(gs.offset(), 0u);
  EXPECT_EQ(gs.end_offset(), 25u);
  const ks::Value syn = gs.next();
  EXPECT_EQ(syn.head(), "syn");
  EXPECT_EQ(syn.offset(), 25u);
  EXPECT_FALSE(syn.next().valid());
  int count = 0;
  for (const ks::Value& v : doc.roots()) count += static_cast<int>(v.size());
  EXPECT_EQ(count, 4);
}

TEST(SexpReader, WhitespaceOfAllKindsSeparatesAtoms) {
  ks::Document doc;
  ASSERT_FALSE(doc.parse(" \t(a\nb\r\nc)  "));
  ASSERT_EQ(doc.first_root().size(), 3u);
  EXPECT_EQ(doc.first_root()[2].atom(), "c");
  EXPECT_FALSE(doc.parse("   "));
  EXPECT_EQ(doc.root_count(), 0u);
}

struct BadCase {
  const char* text;
  ks::ErrorCode code;
  std::size_t offset;
  std::size_t good_roots;  // complete expressions kept before the fault
};

TEST(SexpReader, ReportsEachFaultWithItsByteOffsetAndKeepsTheGoodPrefix) {
  const BadCase cases[] = {
      {"(a 1))", ks::ErrorCode::UnexpectedClose, 5, 1},      {")", ks::ErrorCode::UnexpectedClose, 0, 0},
      {"(a 1)(b (c 2)", ks::ErrorCode::Unterminated, 13, 1}, {"(a \x01)", ks::ErrorCode::Garbage, 3, 0},
      {"(a 1)(b \xC3\xA9)", ks::ErrorCode::Garbage, 8, 1},   {"(a 1)(b ())", ks::ErrorCode::EmptyList, 8, 1},
  };
  for (const BadCase& c : cases) {
    ks::Document doc;
    const ks::Error e = doc.parse(c.text);
    EXPECT_EQ(e.code, c.code) << c.text;
    EXPECT_EQ(e.offset, c.offset) << c.text;
    EXPECT_EQ(doc.root_count(), c.good_roots) << c.text;
    std::size_t listed = 0;
    for (const ks::Value& v : doc.roots()) {
      EXPECT_TRUE(v.valid());
      ++listed;
    }
    EXPECT_EQ(listed, c.good_roots) << c.text;
  }
}

TEST(SexpReader, NulInsideIsGarbageButTrailingNulsAreIgnored) {
  ks::Document doc;
  const std::string trailing("(syn)\0\0", 7);
  EXPECT_FALSE(doc.parse(trailing));
  EXPECT_EQ(doc.root_count(), 1u);
  const std::string inside("(sy\0n)", 6);
  const ks::Error e = doc.parse(inside);
  EXPECT_EQ(e.code, ks::ErrorCode::Garbage);
  EXPECT_EQ(e.offset, 3u);
}

TEST(SexpReader, CapsNestingDepthWithoutRecursion) {
  ks::Document doc;
  const std::string ok = std::string(64, '(') + "a" + std::string(64, ')');
  EXPECT_FALSE(doc.parse(ok));
  const std::string deep = std::string(65, '(') + "a" + std::string(65, ')');
  const ks::Error e = doc.parse(deep);
  EXPECT_EQ(e.code, ks::ErrorCode::TooDeep);
  EXPECT_EQ(e.offset, 64u);
  // A million open parentheses must fail fast with TooDeep, not overflow anything.
  const std::string hostile(1'000'000, '(');
  EXPECT_EQ(doc.parse(hostile).code, ks::ErrorCode::TooDeep);
  ks::Options wide;
  wide.max_depth = 200;
  const std::string deeper = std::string(150, '(') + "a" + std::string(150, ')');
  EXPECT_FALSE(doc.parse(deeper, wide));
}

TEST(SexpReader, ReusedDocumentGivesTheSameTreeAsAFreshOne) {
  ks::Document reused;
  ASSERT_FALSE(reused.parse("(a (b c d) (e (f g)))(h)"));
  const std::string second = "(x (y z))";
  ASSERT_FALSE(reused.parse(second));
  ks::Document fresh;
  ASSERT_FALSE(fresh.parse(second));
  EXPECT_EQ(reused.node_count(), fresh.node_count());
  EXPECT_EQ(reused.root_count(), 1u);
  EXPECT_EQ(reused.first_root()[1][1].atom(), "z");
}

// Every recorded rcssserver3d message (agent and monitor side) is well-formed for the reader.
TEST(SexpReader, ParsesEveryRecordedMessage) {
  const char* files[] = {"agent_msgs.txt",          "agent_msgs.txt.sent",   "monitor_msgs.txt",
                         "rules_agent_O1.txt",      "rules_agent_T1.txt",    "rules_agent_T2.txt",
                         "rules_agent_T1.txt.sent", "rules_monitor_msgs.txt"};
  for (const char* f : files) {
    KICKLAB_SHARED_FILE_OR_SKIP(path, std::string("fixtures/rcssserver3d/") + f);
    std::ifstream in(path);
    ASSERT_TRUE(in) << path;
    std::string line;
    int lines = 0;
    ks::Document doc;
    while (std::getline(in, line)) {
      const ks::Error e = doc.parse(line);
      ASSERT_FALSE(e) << f << ":" << lines + 1 << " " << ks::error_name(e.code) << " at " << e.offset;
      EXPECT_GE(doc.root_count(), 1u);
      ++lines;
    }
    EXPECT_GT(lines, 10) << f;
  }
}

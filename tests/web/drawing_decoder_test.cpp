// RoboViz's drawing protocol decoded from datagrams built as agents build them: every shape type with its
// numbers, several commands in one datagram, and malformed datagrams rejected whole with what is wrong.
#include "web/drawing_decoder.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "drawing_datagram.hpp"

namespace {

using kicklab::testing::DrawingDatagram;
using kicklab::web::decode_drawing_datagram;
using nlohmann::json;

// The single command a datagram holds, or a failed test.
json only_command(const DrawingDatagram& d) {
  const auto r = decode_drawing_datagram(d.bytes());
  EXPECT_EQ(r.error, "");
  EXPECT_EQ(r.commands.size(), 1u);
  return r.commands.empty() ? json() : r.commands.front();
}

void expect_vec(const json& v, std::initializer_list<double> want) {
  ASSERT_TRUE(v.is_array()) << v;
  ASSERT_EQ(v.size(), want.size()) << v;
  std::size_t k = 0;
  for (double w : want) EXPECT_NEAR(v[k++].get<double>(), w, 1e-4) << v;
}

TEST(DrawingDecoder, SwapCarriesTheSetPrefix) {
  const auto c = only_command(DrawingDatagram().command(0, 0).text("team.agent1."));
  EXPECT_EQ(c, json({{"op", "swap"}, {"set", "team.agent1."}}));
}

TEST(DrawingDecoder, Circle) {
  const auto c = only_command(
      DrawingDatagram().command(1, 0).numbers({-1.5, 2.25, 0.75, 3.0}).color({255, 0, 51}).text("c.set"));
  EXPECT_EQ(c["op"], "circle");
  EXPECT_EQ(c["set"], "c.set");
  EXPECT_NEAR(c["x"].get<double>(), -1.5, 1e-9);
  EXPECT_NEAR(c["y"].get<double>(), 2.25, 1e-9);
  EXPECT_NEAR(c["radius"].get<double>(), 0.75, 1e-9);
  EXPECT_NEAR(c["thickness"].get<double>(), 3.0, 1e-9);
  expect_vec(c["color"], {1.0, 0.0, 0.2, 1.0});
}

TEST(DrawingDecoder, Line) {
  const auto c = only_command(DrawingDatagram()
                                  .command(1, 1)
                                  .numbers({1, 2, 3, -4.5, -5.25, 0.125, 2})
                                  .color({0, 255, 0})
                                  .text("lines"));
  EXPECT_EQ(c["op"], "line");
  EXPECT_EQ(c["set"], "lines");
  expect_vec(c["a"], {1, 2, 3});
  expect_vec(c["b"], {-4.5, -5.25, 0.125});
  EXPECT_NEAR(c["thickness"].get<double>(), 2.0, 1e-9);
  expect_vec(c["color"], {0, 1, 0, 1});
}

TEST(DrawingDecoder, PointAndSphere) {
  const auto p = only_command(
      DrawingDatagram().command(1, 2).numbers({0.5, -0.5, 0.05, 6}).color({0, 0, 255}).text("pts"));
  EXPECT_EQ(p["op"], "point");
  expect_vec(p["p"], {0.5, -0.5, 0.05});
  EXPECT_NEAR(p["size"].get<double>(), 6.0, 1e-9);
  expect_vec(p["color"], {0, 0, 1, 1});
  EXPECT_EQ(p["set"], "pts");

  const auto s = only_command(
      DrawingDatagram().command(1, 3).numbers({-3, 2, 0.3, 0.25}).color({255, 255, 0}).text("balls"));
  EXPECT_EQ(s["op"], "sphere");
  expect_vec(s["p"], {-3, 2, 0.3});
  EXPECT_NEAR(s["radius"].get<double>(), 0.25, 1e-9);
  expect_vec(s["color"], {1, 1, 0, 1});
  EXPECT_EQ(s["set"], "balls");
}

TEST(DrawingDecoder, PolygonWithItsAlpha) {
  const auto c = only_command(DrawingDatagram()
                                  .command(1, 4)
                                  .byte(3)
                                  .color({255, 0, 0, 102})
                                  .numbers({0, 0, 0, 1, 0, 0, 0.5, 1.5, 0.01})
                                  .text("area"));
  EXPECT_EQ(c["op"], "polygon");
  ASSERT_EQ(c["points"].size(), 3u);
  expect_vec(c["points"][0], {0, 0, 0});
  expect_vec(c["points"][1], {1, 0, 0});
  expect_vec(c["points"][2], {0.5, 1.5, 0.01});
  expect_vec(c["color"], {1, 0, 0, 0.4});
  EXPECT_EQ(c["set"], "area");
}

TEST(DrawingDecoder, Annotation) {
  const auto c = only_command(DrawingDatagram()
                                  .command(2, 0)
                                  .numbers({1, -2, 0.6})
                                  .color({255, 255, 255})
                                  .text("kick 3.2")
                                  .text("notes"));
  EXPECT_EQ(c["op"], "annotation");
  expect_vec(c["p"], {1, -2, 0.6});
  EXPECT_EQ(c["text"], "kick 3.2");
  expect_vec(c["color"], {1, 1, 1, 1});
  EXPECT_EQ(c["set"], "notes");
}

TEST(DrawingDecoder, SeveralCommandsInOneDatagramAndAgentCommandsReadOver) {
  DrawingDatagram d;
  d.command(1, 3).numbers({1, 1, 1, 0.1}).color({1, 2, 3}).text("a.x");
  d.command(2, 1).byte(3).color({255, 0, 0}).text("agent text");  // agent annotation: not relayed
  d.command(3, 0).byte(130);                                      // select agent: not relayed
  d.command(1, 2).numbers({2, 2, 2, 3}).color({4, 5, 6}).text("a.y");
  d.command(0, 0).text("a.");
  const auto r = decode_drawing_datagram(d.bytes());
  EXPECT_EQ(r.error, "");
  ASSERT_EQ(r.commands.size(), 3u);
  EXPECT_EQ(r.commands[0]["op"], "sphere");
  EXPECT_EQ(r.commands[1]["op"], "point");
  expect_vec(r.commands[1]["p"], {2, 2, 2});
  EXPECT_EQ(r.commands[2], json({{"op", "swap"}, {"set", "a."}}));
  EXPECT_EQ(kicklab::web::drawing_frame(r.commands[2]), R"(draw {"op":"swap","set":"a."})");
}

TEST(DrawingDecoder, MalformedDatagramsYieldNothingAndSayWhy) {
  const auto fails = [](const std::string& bytes, const std::string& says) {
    const auto r = decode_drawing_datagram(bytes);
    EXPECT_TRUE(r.commands.empty());
    EXPECT_NE(r.error.find(says), std::string::npos) << "error '" << r.error << "' lacks '" << says << "'";
  };
  fails("", "empty");
  fails(DrawingDatagram().command(9, 9).bytes(), "unknown command 9 9 at byte 0");
  // A sphere cut after its second number.
  fails(DrawingDatagram().command(1, 3).numbers({1, 2}).bytes(), "cut short");
  // A set name without its NUL.
  fails(DrawingDatagram().command(1, 3).numbers({1, 2, 3, 4}).color({0, 0, 0}).bytes() + "name",
        "no terminating NUL");
  // Letters where a number should be.
  fails(DrawingDatagram().command(1, 0).bytes() + "abcdef" + std::string(18, '1') + "xyz" +
            std::string("s\0", 2),
        "circle centre at byte 2 is not a number");
  // A good command followed by a broken one: nothing of the datagram is drawn.
  fails(DrawingDatagram().command(0, 0).text("x").command(1, 1).numbers({1}).bytes(), "cut short");
}

}  // namespace

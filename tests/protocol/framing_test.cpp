#include "protocol/framing.hpp"

#include <gtest/gtest.h>

#include <string>

namespace kp = kicklab::protocol;

TEST(Framing, PrefixIsBigEndianPayloadLength) {
  std::string out;
  kp::append_frame(out, "(syn)");
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out.substr(0, 4), std::string("\0\0\0\5", 4));
  EXPECT_EQ(out.substr(4), "(syn)");
  const unsigned char big[4] = {0x01, 0x02, 0x03, 0x04};
  EXPECT_EQ(kp::read_length_prefix(big), 0x01020304u);
}

TEST(Framing, DecoderReassemblesFramesFedByteByByte) {
  std::string stream;
  kp::append_frame(stream, "(he1 1.0)(syn)");
  kp::append_frame(stream, "");
  kp::append_frame(stream, std::string(70000, 'x'));
  kp::FrameDecoder d;
  std::vector<std::string> frames;
  std::string payload;
  for (char c : stream) {
    d.feed(&c, 1);
    while (d.next(payload) == kp::FrameDecoder::Status::Frame) frames.push_back(payload);
  }
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0], "(he1 1.0)(syn)");
  EXPECT_EQ(frames[1], "");
  EXPECT_EQ(frames[2].size(), 70000u);
  EXPECT_EQ(d.buffered(), 0u);
  EXPECT_EQ(d.next(payload), kp::FrameDecoder::Status::NeedMore);
}

TEST(Framing, DecoderTakesSeveralFramesFromOneRead) {
  std::string stream;
  for (int i = 0; i < 5; ++i) kp::append_frame(stream, "(syn)");
  stream += std::string("\0\0", 2);  // half of the next prefix
  kp::FrameDecoder d;
  d.feed(stream.data(), stream.size());
  std::string payload;
  int n = 0;
  while (d.next(payload) == kp::FrameDecoder::Status::Frame) ++n;
  EXPECT_EQ(n, 5);
  EXPECT_EQ(d.buffered(), 2u);
}

TEST(Framing, PrefixOverOneMebibyteIsTooLongAndFinal) {
  std::string ok;
  kp::append_frame(ok, std::string(kp::kMaxFrameLength, 'a'));  // exactly 1 MiB is allowed
  kp::FrameDecoder d;
  d.feed(ok.data(), ok.size());
  std::string payload;
  EXPECT_EQ(d.next(payload), kp::FrameDecoder::Status::Frame);
  EXPECT_EQ(payload.size(), kp::kMaxFrameLength);

  const unsigned char too_long[4] = {0x00, 0x10, 0x00, 0x01};  // 1 MiB + 1
  d.feed(reinterpret_cast<const char*>(too_long), 4);
  EXPECT_EQ(d.next(payload), kp::FrameDecoder::Status::TooLong);
  ASSERT_TRUE(d.bad_length());
  EXPECT_EQ(*d.bad_length(), (1u << 20) + 1);
  std::string more;
  kp::append_frame(more, "(syn)");
  d.feed(more.data(), more.size());
  EXPECT_EQ(d.next(payload), kp::FrameDecoder::Status::TooLong);  // no resynchronisation
  EXPECT_EQ(d.buffered(), 0u);

  kp::FrameDecoder garbage;
  garbage.feed("GET / HTTP/1.1\r\n", 16);  // "GET " = 0x47455420, far over the limit
  EXPECT_EQ(garbage.next(payload), kp::FrameDecoder::Status::TooLong);
}

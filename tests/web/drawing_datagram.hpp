#pragma once
// RoboViz drawing datagrams built the way agents build them (RoboViz's drawing protocol, as in
// src/web/drawing_decoder.hpp): two command bytes, floats as 6 ASCII characters ("%6f" cut to 6), colour
// channels as bytes, names and texts NUL-terminated.
#include <cstdio>
#include <initializer_list>
#include <string>

namespace kicklab::testing {

class DrawingDatagram {
 public:
  DrawingDatagram& command(int type, int subtype) {
    bytes_ += static_cast<char>(type);
    bytes_ += static_cast<char>(subtype);
    return *this;
  }
  DrawingDatagram& number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%6f", v);
    bytes_.append(text, 6);
    return *this;
  }
  DrawingDatagram& numbers(std::initializer_list<double> vs) {
    for (double v : vs) number(v);
    return *this;
  }
  DrawingDatagram& byte(int b) {
    bytes_ += static_cast<char>(b);
    return *this;
  }
  DrawingDatagram& color(std::initializer_list<int> channels) {
    for (int c : channels) byte(c);
    return *this;
  }
  DrawingDatagram& text(const std::string& s) {
    bytes_ += s;
    bytes_ += '\0';
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

}  // namespace kicklab::testing

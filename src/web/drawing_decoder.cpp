#include "web/drawing_decoder.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace kicklab::web {

namespace {

struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A cursor over the datagram's bytes; every read checks that the bytes are there.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  bool done() const { return at_ >= bytes_.size(); }
  std::size_t at() const { return at_; }

  unsigned byte(const char* what) {
    need(1, what);
    return static_cast<unsigned char>(bytes_[at_++]);
  }

  double number(const char* what) {
    need(6, what);
    const std::string text(bytes_.substr(at_, 6));
    const std::size_t start = at_;
    at_ += 6;
    // Trailing and leading blanks (and the NULs some senders pad with) are not part of the number.
    std::size_t b = 0;
    std::size_t e = text.size();
    while (b < e && (text[b] == ' ' || text[b] == '\0')) ++b;
    while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\0')) --e;
    const std::string core = text.substr(b, e - b);
    char* end = nullptr;
    const double v = core.empty() ? 0.0 : std::strtod(core.c_str(), &end);
    if (core.empty() || end != core.c_str() + core.size() || !std::isfinite(v)) {
      throw Malformed(std::string(what) + " at byte " + std::to_string(start) + " is not a number");
    }
    return v;
  }

  std::string text(const char* what) {
    const auto nul = bytes_.find('\0', at_);
    if (nul == std::string_view::npos) {
      throw Malformed(std::string(what) + " at byte " + std::to_string(at_) + " has no terminating NUL");
    }
    std::string s(bytes_.substr(at_, nul - at_));
    at_ = nul + 1;
    return s;
  }

  nlohmann::json color(int channels) {
    nlohmann::json c = nlohmann::json::array();
    for (int k = 0; k < channels; ++k) c.push_back(byte("colour") / 255.0);
    if (channels == 3) c.push_back(1.0);
    return c;
  }

  nlohmann::json point3(const char* what) {
    const double x = number(what);
    const double y = number(what);
    const double z = number(what);
    return nlohmann::json::array({x, y, z});
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (bytes_.size() - at_ < n) {
      throw Malformed(std::string("cut short in ") + what + " at byte " + std::to_string(at_) + " of " +
                      std::to_string(bytes_.size()));
    }
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

// One command at the reader's position; nullopt-like (a null json) for the agent-bound commands skipped.
nlohmann::json read_command(Reader& in) {
  const std::size_t start = in.at();
  const unsigned type = in.byte("command type");
  const unsigned sub = in.byte("command subtype");
  nlohmann::json j;
  if (type == 0 && sub == 0) {
    j = {{"op", "swap"}, {"set", in.text("swap name")}};
  } else if (type == 1 && sub == 0) {
    const double x = in.number("circle centre");
    const double y = in.number("circle centre");
    const double radius = in.number("circle radius");
    const double thickness = in.number("circle thickness");
    auto color = in.color(3);
    j = {{"op", "circle"},
         {"x", x},
         {"y", y},
         {"radius", radius},
         {"thickness", thickness},
         {"color", std::move(color)},
         {"set", in.text("set name")}};
  } else if (type == 1 && sub == 1) {
    auto from = in.point3("line start");
    auto to = in.point3("line end");
    const double thickness = in.number("line thickness");
    auto color = in.color(3);
    j = {{"op", "line"},           {"a", std::move(from)},      {"b", std::move(to)},
         {"thickness", thickness}, {"color", std::move(color)}, {"set", in.text("set name")}};
  } else if (type == 1 && (sub == 2 || sub == 3)) {
    auto p = in.point3(sub == 2 ? "point position" : "sphere centre");
    const double size = in.number(sub == 2 ? "point size" : "sphere radius");
    auto color = in.color(3);
    if (sub == 2) {
      j = {{"op", "point"}, {"p", std::move(p)}, {"size", size}};
    } else {
      j = {{"op", "sphere"}, {"p", std::move(p)}, {"radius", size}};
    }
    j["color"] = std::move(color);
    j["set"] = in.text("set name");
  } else if (type == 1 && sub == 4) {
    const unsigned n = in.byte("polygon vertex count");
    auto color = in.color(4);
    nlohmann::json vertices = nlohmann::json::array();
    for (unsigned k = 0; k < n; ++k) vertices.push_back(in.point3("polygon vertex"));
    j = {{"op", "polygon"},
         {"points", std::move(vertices)},
         {"color", std::move(color)},
         {"set", in.text("set name")}};
  } else if (type == 2 && sub == 0) {
    auto p = in.point3("annotation position");
    auto color = in.color(3);
    auto text = in.text("annotation text");
    j = {{"op", "annotation"},
         {"p", std::move(p)},
         {"text", std::move(text)},
         {"color", std::move(color)},
         {"set", in.text("set name")}};
  } else if (type == 2 && sub == 1) {
    in.byte("agent");
    in.color(3);
    in.text("agent annotation text");
  } else if ((type == 2 && sub == 2) || (type == 3 && sub == 0)) {
    in.byte("agent");
  } else {
    throw Malformed("unknown command " + std::to_string(type) + " " + std::to_string(sub) + " at byte " +
                    std::to_string(start));
  }
  return j;
}

}  // namespace

DrawingDecode decode_drawing_datagram(std::string_view datagram) {
  DrawingDecode out;
  if (datagram.empty()) {
    out.error = "empty datagram";
    return out;
  }
  Reader in(datagram);
  try {
    while (!in.done()) {
      auto command = read_command(in);
      if (!command.is_null()) out.commands.push_back(std::move(command));
    }
  } catch (const Malformed& e) {
    out.commands.clear();
    out.error = e.what();
  }
  return out;
}

std::string drawing_frame(const nlohmann::json& command) {
  // Replacement of invalid UTF-8 (a set name is any bytes) rather than an exception in the relay.
  return "draw " + command.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace kicklab::web

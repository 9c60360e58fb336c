#pragma once
// RoboViz's drawing protocol (what agents send to UDP port 32769) decoded into the JSON the page draws.
// A datagram holds one or more commands back to back; each starts with two bytes, type and subtype:
//   0 0  buffer swap   name
//   1 0  circle        x y radius thickness (4 floats), r g b (3 bytes), set
//   1 1  line          x1 y1 z1 x2 y2 z2 thickness (7 floats), r g b, set
//   1 2  point         x y z size (4 floats), r g b, set
//   1 3  sphere        x y z radius (4 floats), r g b, set
//   1 4  polygon       n (1 byte), r g b a (4 bytes), n times x y z (floats), set
//   2 0  annotation    x y z (3 floats), r g b, text, set
//   2 1  agent annotation (team/agent byte, r g b, text), 2 2 remove agent annotation (team/agent byte),
//   3 0  select agent (team/agent byte): RoboViz's agent-bound commands; read over and not relayed (the
//        page's contract has no op for them).
// A float is 6 ASCII characters (printf "%6f" cut to 6, e.g. "1.5000", "-3.250"), a colour channel one
// byte (0..255), a name or text NUL-terminated. Sets: shapes accumulate in a set's back buffer; a swap of
// name prefix P shows the back buffers of every set whose name starts with P (the page does that).
//
// JSON (one object per command, colour channels 0..1, alpha 1 unless the polygon gives one; the field
// names are the page's, viewer/src/draw_sets.js):
//   {"op":"swap","set":S}
//   {"op":"circle","set":S,"x":X,"y":Y,"radius":R,"thickness":T,"color":[r,g,b,a]}
//   {"op":"line","set":S,"a":[x,y,z],"b":[x,y,z],"thickness":T,"color":[...]}
//   {"op":"point","set":S,"p":[x,y,z],"size":P,"color":[...]}
//   {"op":"sphere","set":S,"p":[x,y,z],"radius":R,"color":[...]}
//   {"op":"polygon","set":S,"points":[[x,y,z],...],"color":[...]}
//   {"op":"annotation","set":S,"p":[x,y,z],"text":TEXT,"color":[...]}
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace kicklab::web {

struct DrawingDecode {
  std::vector<nlohmann::json> commands;  // in datagram order; empty when error is set
  std::string error;                     // what is wrong and at which byte; empty when the datagram is good
};

// One datagram. A malformed one (unknown command, cut short, a float that is not a number, a name without
// its NUL) yields no command at all: half a drawing is not drawn.
DrawingDecode decode_drawing_datagram(std::string_view datagram);

// The WebSocket text frame of one command: "draw " followed by its JSON.
std::string drawing_frame(const nlohmann::json& command);

}  // namespace kicklab::web

#include "protocol/side.hpp"

namespace kicklab::protocol {

std::optional<Side> parse_side(std::string_view text) {
  if (text == "left" || text == "Left") return Side::Left;
  if (text == "right" || text == "Right") return Side::Right;
  if (text == "none" || text == "None") return Side::None;
  return std::nullopt;
}

std::string_view side_name_lower(Side s) {
  switch (s) {
    case Side::Left:
      return "left";
    case Side::Right:
      return "right";
    case Side::None:
      break;
  }
  return "none";
}

std::string_view side_name(Side s) {
  switch (s) {
    case Side::Left:
      return "Left";
    case Side::Right:
      return "Right";
    case Side::None:
      break;
  }
  return "None";
}

}  // namespace kicklab::protocol

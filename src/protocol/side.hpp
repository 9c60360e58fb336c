#pragma once
#include <optional>
#include <string_view>

namespace kicklab::protocol {

enum class Side { None, Left, Right };

// "left"/"right" in GS, "Left"/"Right"/"None" in trainer commands: both are accepted.
std::optional<Side> parse_side(std::string_view text);
std::string_view side_name_lower(Side s);  // "left", "right", "none"
std::string_view side_name(Side s);        // "Left", "Right", "None"

}  // namespace kicklab::protocol

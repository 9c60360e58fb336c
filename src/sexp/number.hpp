#pragma once
// Number atoms. rcssserver3d reads effector and trainer numbers with strtod/strtol-like parsing; we use
// std::from_chars (locale-free, no allocation) on the whole atom, with two deliberate choices:
// - a leading '+' is accepted (strtod accepts it, so an rcssserver3d client may send it);
// - "nan", "inf", "infinity" (any case) and values that overflow a double are rejected. rcssserver3d
//   would pass them to ODE as a motor velocity or a beam position, which poisons the whole world's
//   state; rejecting them turns a silent corruption into a reported fault.
// Hexadecimal floats and leading or trailing junk ("1.0x", " 1") are rejected too.
#include <optional>
#include <string_view>

namespace kicklab::sexp {

std::optional<double> to_double(std::string_view atom);  // finite values only
std::optional<int> to_int(std::string_view atom);        // decimal integer, no fraction, fits in int

}  // namespace kicklab::sexp

#pragma once
// Number atoms. rcssserver3d reads effector and trainer numbers with strtod/strtol-like parsing; we use
// std::from_chars (locale-free, no allocation) on the whole atom, with two deliberate choices:
// - a leading '+' is accepted (strtod accepts it, so an rcssserver3d client may send it);
// - "nan", "inf", "infinity" (any case) and values that overflow a double are rejected. rcssserver3d
//   would pass them to ODE as a motor velocity or a beam position, which poisons the whole world's
//   state; rejecting them turns a silent corruption into a reported fault.
// Hexadecimal floats and leading or trailing junk ("1.0x", " 1") are rejected too.
#include <optional>
#include <string>
#include <string_view>

namespace kicklab::sexp {

std::optional<double> to_double(std::string_view atom);  // finite values only
std::optional<int> to_int(std::string_view atom);        // decimal integer, no fraction, fits in int

// Appends `value` with exactly two decimals, digit for digit what printf("%.2f") (and so rcssserver3d's
// std::fixed << setprecision(2)) prints: the exact binary value rounded half to even, "-0.00" for negative
// values that round to zero, "nan"/"inf" as printf spells them. About 10x faster than a general formatter:
// the server prints a few hundred of these per agent and cycle.
void append_fixed2(std::string& out, double value);

}  // namespace kicklab::sexp

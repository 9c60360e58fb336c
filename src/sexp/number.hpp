#pragma once
// Number atoms. rcssserver3d 0.7.3 converts effector and trainer arguments with atof
// (zeitgeist ParameterList::ConvertStringValue): it accepts "nan" and "inf", and turns junk into 0 ("fast"
// -> 0, "1.0x" -> 1.0) without complaint. kicklab is deliberately stricter, on the whole atom, with
// std::from_chars (locale-free, no allocation):
// - a leading '+' is accepted (atof accepts it, so an rcssserver3d client may send it);
// - "nan", "inf", "infinity" (any case) and values that overflow a double are rejected: as a motor
//   velocity or a beam position they would poison the whole ODE world, and a reported fault beats a
//   silently corrupted game;
// - junk ("fast", "1.0x", " 1", hexadecimal floats) is rejected, so a client's bug is reported as a fault
//   instead of becoming a 0 command.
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

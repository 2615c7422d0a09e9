// Number parsing shared by the text readers (TUM, CSV, ASCII PCD): locale-free, strict, no throw.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace frlio::io::detail {

/// Parses a whole token as a double (accepts "nan"/"inf"); nullopt on any trailing garbage.
std::optional<double> parse_double(std::string_view token);

/// Parses a decimal seconds token ("1700000000.123456789", "-0.5", "12", "1.5e3") into integer
/// nanoseconds. Fixed-point text is converted exactly (digits past the 9th are rounded half away
/// from zero); exponent forms go through double. nullopt when malformed, non-finite or out of the
/// int64 ns range.
std::optional<int64_t> parse_seconds_to_ns(std::string_view token);

/// Formats integer ns as seconds with exactly 9 decimals ("-0.000000001").
std::string_view format_ns_as_seconds(int64_t t_ns, char (&buffer)[32]);

/// Splits on spaces, tabs, commas and CR; returns the total token count (only the first
/// max_tokens are stored, so a count > max_tokens means "too many fields").
int split_tokens(std::string_view line, std::string_view* tokens, int max_tokens);

}  // namespace frlio::io::detail

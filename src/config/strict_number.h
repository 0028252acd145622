// Numbers as users write them on the command line and in --set: base 10 only,
// nothing before or after. "010" is ten (never octal), "0x10", "1O", " 5",
// "5 " and "" are not numbers, and an unsigned integer has no sign.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace wingman::config {

/// [+-]digits, within int64.
std::optional<std::int64_t> ParseDecimalInteger(std::string_view text);
/// digits (an optional '+'), within uint64.
std::optional<std::uint64_t> ParseDecimalUnsigned(std::string_view text);
/// A finite decimal number: [+-]digits[.digits][e[+-]digits] (no hex, inf or nan).
std::optional<double> ParseDecimalNumber(std::string_view text);

}  // namespace wingman::config

#include "config/strict_number.h"

#include <cctype>
#include <charconv>
#include <cmath>

namespace wingman::config {

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// The text without one leading '+' (from_chars takes '-' but not '+').
std::string_view DropPlus(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  return text;
}

template <typename T>
std::optional<T> ParseWhole(std::string_view text) {
  if (text.empty()) return std::nullopt;
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, 10);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// Digits only, at least one, from `i`; returns the index after them.
std::size_t SkipDigits(std::string_view t, std::size_t i, bool& any) {
  any = false;
  while (i < t.size() && IsDigit(t[i])) {
    ++i;
    any = true;
  }
  return i;
}

}  // namespace

std::optional<std::int64_t> ParseDecimalInteger(std::string_view text) {
  const std::string_view t = DropPlus(text);
  if (t.size() != text.size() && !t.empty() && t.front() == '-') return std::nullopt;  // "+-5"
  return ParseWhole<std::int64_t>(t);
}

std::optional<std::uint64_t> ParseDecimalUnsigned(std::string_view text) {
  const std::string_view t = DropPlus(text);
  if (t.empty() || !IsDigit(t.front())) return std::nullopt;  // no '-' and no second sign
  return ParseWhole<std::uint64_t>(t);
}

std::optional<double> ParseDecimalNumber(std::string_view text) {
  // the grammar by hand, then from_chars for the value: from_chars alone would take inf and nan
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  bool int_digits = false, frac_digits = false, exp_digits = true;
  i = SkipDigits(text, i, int_digits);
  if (i < text.size() && text[i] == '.') i = SkipDigits(text, i + 1, frac_digits);
  if (!int_digits && !frac_digits) return std::nullopt;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    i = SkipDigits(text, i, exp_digits);
  }
  if (!exp_digits || i != text.size()) return std::nullopt;
  const std::string_view t = DropPlus(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace wingman::config

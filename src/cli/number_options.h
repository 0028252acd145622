// CLI11 checks that make every numeric option strict: base-10 integers, no
// sign on unsigned ones, decimal numbers without hex, inf or nan, and nothing
// after the number ("--seed 010" is ten, "--seed -1" and "--jobs 4x" are errors).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "config/strict_number.h"

namespace wingman::cli {

inline CLI::Validator DecimalUnsigned() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = config::ParseDecimalUnsigned(text);
        if (!value) return "'" + text + "' is not a non-negative base-10 integer";
        text = std::to_string(*value);  // CLI11 would read a leading 0 as octal
        return "";
      },
      "UINT");
}

inline CLI::Validator DecimalInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = config::ParseDecimalInteger(text);
        if (!value) return "'" + text + "' is not a base-10 integer";
        text = std::to_string(*value);  // CLI11 would read a leading 0 as octal
        return "";
      },
      "INT");
}

inline CLI::Validator DecimalNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return config::ParseDecimalNumber(text) ? "" : "'" + text + "' is not a finite decimal number";
      },
      "NUMBER");
}

}  // namespace wingman::cli

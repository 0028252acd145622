// CLI11 checks that make every numeric option strict: base-10 integers, no
// sign on unsigned ones, decimal numbers without hex, inf or nan, and nothing
// after the number ("--seed 010" is ten, "--seed -1" and "--jobs 4x" are errors).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "config/strict_number.h"

namespace wingman::cli {

// A check that also rewrites the text to its canonical base-10 form: CLI11
// would read a leading 0 as octal.
template <typename Parse>
CLI::Validator CanonicalInteger(Parse parse, const char* what, const char* name) {
  return CLI::Validator(
      [parse, what](std::string& text) -> std::string {
        const auto value = parse(text);
        if (!value) return "'" + text + "' is not " + what;
        text = std::to_string(*value);
        return "";
      },
      name);
}

inline CLI::Validator DecimalUnsigned() {
  return CanonicalInteger(config::ParseDecimalUnsigned, "a non-negative base-10 integer", "UINT");
}

inline CLI::Validator DecimalInteger() {
  return CanonicalInteger(config::ParseDecimalInteger, "a base-10 integer", "INT");
}

inline CLI::Validator DecimalNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return config::ParseDecimalNumber(text) ? "" : "'" + text + "' is not a finite decimal number";
      },
      "NUMBER");
}

}  // namespace wingman::cli

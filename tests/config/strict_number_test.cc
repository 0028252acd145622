#include "config/strict_number.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

namespace wingman::config {
namespace {

TEST(StrictNumber, IntegersAreBaseTenWithNothingAround) {
  EXPECT_EQ(ParseDecimalInteger("010"), 10);  // never octal
  EXPECT_EQ(ParseDecimalInteger("-7"), -7);
  EXPECT_EQ(ParseDecimalInteger("+7"), 7);
  EXPECT_EQ(ParseDecimalInteger("9223372036854775807"), std::numeric_limits<std::int64_t>::max());
  for (const char* bad : {"", "0x10", "1e3", "5 ", " 5", "4x", "+-5", "--5", "9223372036854775808", "1.0", "+"})
    EXPECT_FALSE(ParseDecimalInteger(bad).has_value()) << "'" << bad << "'";
}

TEST(StrictNumber, UnsignedIntegersHaveNoMinus) {
  EXPECT_EQ(ParseDecimalUnsigned("010"), 10u);
  EXPECT_EQ(ParseDecimalUnsigned("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"-1", "-0", "", "0x10", "18446744073709551616", "7a", "+-1", "1 "})
    EXPECT_FALSE(ParseDecimalUnsigned(bad).has_value()) << "'" << bad << "'";
}

TEST(StrictNumber, NumbersAreFiniteDecimals) {
  EXPECT_DOUBLE_EQ(*ParseDecimalNumber("0.05"), 0.05);
  EXPECT_DOUBLE_EQ(*ParseDecimalNumber("5e-2"), 0.05);
  EXPECT_DOUBLE_EQ(*ParseDecimalNumber("-.5"), -0.5);
  EXPECT_DOUBLE_EQ(*ParseDecimalNumber("+3."), 3.0);
  EXPECT_DOUBLE_EQ(*ParseDecimalNumber("300"), 300.0);
  for (const char* bad :
       {"", ".", "e5", "1e", "1e+", "0x1p3", "inf", "nan", "-inf", "1e999", "3 ", "3s", "1..2", "1e5.5"})
    EXPECT_FALSE(ParseDecimalNumber(bad).has_value()) << "'" << bad << "'";
}

}  // namespace
}  // namespace wingman::config

// The shared numeric option checks (cort/app/option_checks.hpp), value by value.

#include "cort/app/option_checks.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

namespace {

// "" when `app` takes `--x VALUE`, else CLI11's message.
template <typename T>
std::string parse(const CLI::Validator& check, const std::string& value, T& target) {
  CLI::App app{"test"};
  app.add_option("--x", target)->check(check);
  std::vector<std::string> args = {value, "--x"};  // CLI11 takes them in reverse
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionChecks, NumbersMustBeFiniteAndInRange) {
  double v = 0.0;
  EXPECT_EQ(parse(cort::app::numberIn(0, 1), "0.5", v), "");
  EXPECT_EQ(v, 0.5);
  EXPECT_EQ(parse(cort::app::numberIn(0, 1), "1", v), "");
  EXPECT_EQ(parse(cort::app::numberIn(0, 1), "nan", v), "--x: 'nan' is not a number in [0, 1]");
  EXPECT_EQ(parse(cort::app::numberIn(0, 1), "1.5", v), "--x: '1.5' is not a number in [0, 1]");
  EXPECT_EQ(parse(cort::app::positiveNumber(), "inf", v), "--x: 'inf' is not a positive number");
  EXPECT_EQ(parse(cort::app::positiveNumber(), "0", v), "--x: '0' is not a positive number");
  EXPECT_EQ(parse(cort::app::positiveNumber(10), "1e300", v), "--x: '1e300' is not a number in (0, 10]");
  EXPECT_EQ(parse(cort::app::nonNegativeNumber(), "-0.1", v), "--x: '-0.1' is not a number >= 0");
  EXPECT_EQ(parse(cort::app::nonNegativeNumber(), "0", v), "");
  EXPECT_EQ(parse(cort::app::seconds(), "1e300", v), "--x: '1e300' is not a number in [0, 1000000]");
  EXPECT_EQ(parse(cort::app::seconds(), "-inf", v), "--x: '-inf' is not a number in [0, 1000000]");
  EXPECT_EQ(parse(cort::app::seconds(), "2.5", v), "");
  EXPECT_EQ(v, 2.5);
}

TEST(OptionChecks, WholeNumbersAreDigitsWithinTheType) {
  std::uint64_t n = 0;
  EXPECT_EQ(parse(cort::app::wholeNumber(), "18446744073709551615", n), "");
  EXPECT_EQ(n, 18446744073709551615u);
  EXPECT_EQ(parse(cort::app::wholeNumber(), "-1", n), "--x: '-1' is not a whole number >= 0");
  EXPECT_EQ(parse(cort::app::wholeNumber(), "18446744073709551616", n),
            "--x: '18446744073709551616' is not a whole number >= 0");
  EXPECT_EQ(parse(cort::app::wholeNumber(), "1e3", n), "--x: '1e3' is not a whole number >= 0");
  EXPECT_EQ(parse(cort::app::wholeNumber(100), "101", n), "--x: '101' is not a whole number in [0, 100]");
}

TEST(OptionChecks, SecondsConvertWithoutOverflow) {
  EXPECT_EQ(cort::app::toMilliseconds(2.5).count(), 2500);
  EXPECT_EQ(cort::app::toMilliseconds(cort::app::kMaxSeconds).count(), 1000000000);
  // What seconds() refuses never reaches a duration.
  EXPECT_THROW(cort::app::toMilliseconds(1e300), std::invalid_argument);
  EXPECT_THROW(cort::app::toMilliseconds(-1), std::invalid_argument);
}

}  // namespace

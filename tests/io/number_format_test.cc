#include "io/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

using namespace musculus::io;

TEST(NumberFormat, FormatNumberIsTheStreamsPrecision)
{
  EXPECT_EQ(format_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_number(1.0 / 3.0, 10), "0.3333333333");
  EXPECT_EQ(format_number(2.5e-7, 4), "2.5e-07");
  EXPECT_EQ(format_number(1200.0), "1200");
}

TEST(NumberFormat, ShortestRoundTrips)
{
  EXPECT_EQ(format_shortest(0.25), "0.25");
  EXPECT_EQ(format_shortest(6.352e-10), "6.352e-10");
  EXPECT_EQ(format_shortest(1200.0), "1200");
  EXPECT_EQ(format_shortest(1.0), "1");
  EXPECT_EQ(format_shortest(0.1 + 0.2), "0.30000000000000004");
  // Every double of a spread of magnitudes reads back bitwise.
  double x = 1.0 / 7.0;
  for (int k = 0; k < 200; ++k, x *= -3.3)
    {
      const std::string text = format_shortest(x);
      EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
    }
  EXPECT_EQ(std::strtod(format_shortest(std::numeric_limits<double>::denorm_min()).c_str(),
                        nullptr),
            std::numeric_limits<double>::denorm_min());
}

TEST(NumberFormat, EntryTextAsTheParameterHandlerReadsIt)
{
  EXPECT_EQ(entry_text(3.627), "3.627");
  EXPECT_EQ(entry_text(25u), "25");
  EXPECT_EQ(entry_text(-3), "-3");
  EXPECT_EQ(entry_text(true), "true");
  EXPECT_EQ(entry_text(false), "false");
  EXPECT_EQ(entry_text(std::string("hill")), "hill");
  EXPECT_EQ(entry_text(std::vector<double>{-6.25, 12.5, -5.25}), "-6.25, 12.5, -5.25");
  EXPECT_EQ(entry_text(std::vector<unsigned int>{4, 1, 1}), "4, 1, 1");
  EXPECT_EQ(entry_text(std::vector<double>{}), "");
  EXPECT_EQ(entry_text(std::vector<std::string>{"a", "b"}), "a, b");
}

// The text toolkit (common/text.hpp): shortest round-trip numbers, strict parsing, trim/split,
// CSV fields and records (RFC 4180).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "swarmdrive/common/text.hpp"

namespace {

namespace text = swarmdrive::text;
using Fields = std::vector<std::string>;

// ------------------------------------------------------------------------------------- numbers

TEST(CommonTextNumber, ShortestFormOfTypicalValues) {
  EXPECT_EQ(text::format_number(600.0), "600");
  EXPECT_EQ(text::format_number(12.5), "12.5");
  EXPECT_EQ(text::format_number(0.05), "0.05");
  EXPECT_EQ(text::format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(text::format_number(1e-6), "1e-06");
  EXPECT_EQ(text::format_number(1e21), "1e+21");
  EXPECT_EQ(text::format_number(-3.0), "-3");
  EXPECT_EQ(text::format_number(0.0), "0");
}

TEST(CommonTextNumber, NegativeZeroNanAndInfinity) {
  EXPECT_EQ(text::format_number(-0.0), "-0");
  EXPECT_EQ(text::format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(text::format_number(-std::numeric_limits<double>::quiet_NaN()), "-nan");
  EXPECT_EQ(text::format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(text::format_number(-std::numeric_limits<double>::infinity()), "-inf");
  // Not finite: never a parsed number (a config value must be a real number).
  EXPECT_FALSE(text::parse_number<double>("nan"));
  EXPECT_FALSE(text::parse_number<double>("inf"));
  EXPECT_FALSE(text::parse_number<double>("-inf"));
  EXPECT_FALSE(text::parse_number<double>("1e999"));  // out of range
  // -0 reads back with its sign.
  const auto z = text::parse_number<double>("-0");
  ASSERT_TRUE(z);
  EXPECT_TRUE(std::signbit(*z));
}

TEST(CommonTextNumber, ExtremesRoundTrip) {
  for (const double v :
       {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
        std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::epsilon(), -2.2250738585072014e-308}) {
    const std::string s = text::format_number(v);
    const auto back = text::parse_number<double>(s);
    ASSERT_TRUE(back) << s;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(v)) << s;
  }
}

TEST(CommonTextNumber, RandomBitPatternsRoundTripExactly) {
  std::mt19937_64 rng(14);
  int finite = 0;
  for (int i = 0; i < 20000; ++i) {
    const double v = std::bit_cast<double>(rng());
    if (!std::isfinite(v)) continue;
    ++finite;
    const std::string s = text::format_number(v);
    const auto back = text::parse_number<double>(s);
    ASSERT_TRUE(back) << s;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(v)) << s;
    std::string appended = "x=";
    text::append_number(appended, v);
    ASSERT_EQ(appended, "x=" + s);
  }
  EXPECT_GT(finite, 19000);
}

TEST(CommonTextNumber, ParseIsStrict) {
  EXPECT_EQ(text::parse_number<double>("12.5"), 12.5);
  EXPECT_EQ(text::parse_number<double>("+12.5"), 12.5);
  EXPECT_EQ(text::parse_number<double>("-1e3"), -1000.0);
  EXPECT_EQ(text::parse_number<long>("42"), 42L);
  EXPECT_EQ(text::parse_number<int>("-7"), -7);
  for (const char* bad : {"", "+", " 1", "1 ", "1x", "x1", "1,5", "0x10", "--1", "++1"}) {
    EXPECT_FALSE(text::parse_number<double>(bad)) << "'" << bad << "'";
  }
  EXPECT_FALSE(text::parse_number<int>("1.5"));
  EXPECT_FALSE(text::parse_number<int>("99999999999"));              // out of int's range
  EXPECT_EQ(text::parse_number<double>(text::trim("  3 \t")), 3.0);  // trim first where allowed
}

// ------------------------------------------------------------------------------ trim and split

TEST(CommonTextTrim, BlanksAtBothEndsOnly) {
  EXPECT_EQ(text::trim("  a b\t"), "a b");
  EXPECT_EQ(text::trim("\r\n x \r\n"), "x");
  EXPECT_EQ(text::trim("x"), "x");
  EXPECT_EQ(text::trim(""), "");
  EXPECT_EQ(text::trim(" \t\r\n"), "");
  const std::string s = "  keep ";
  const std::string_view v = text::trim(s);
  EXPECT_EQ(v.data(), s.data() + 2);  // a view into the argument, not a copy
}

TEST(CommonTextSplit, EntriesTrimmedEmptyOnesKept) {
  EXPECT_EQ(text::split("a, b ,c", ','), (Fields{"a", "b", "c"}));
  EXPECT_EQ(text::split("a,,b,", ','), (Fields{"a", "", "b", ""}));
  EXPECT_EQ(text::split("", ','), (Fields{""}));
  EXPECT_EQ(text::split("/usr/bin:/bin", ':'), (Fields{"/usr/bin", "/bin"}));
}

// ------------------------------------------------------------------------------------------ CSV

TEST(CommonTextCsv, FieldsQuotedOnlyWhenNeeded) {
  EXPECT_EQ(text::csv_field("plain"), "plain");
  EXPECT_EQ(text::csv_field(""), "");
  EXPECT_EQ(text::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(text::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(text::csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(text::csv_field("cr\r"), "\"cr\r\"");
  std::string out = "x,";
  text::append_csv_field(out, "a,b");
  EXPECT_EQ(out, "x,\"a,b\"");
}

TEST(CommonTextCsv, RecordWithQuotedCommasQuotesAndEmptyFields) {
  EXPECT_EQ(text::parse_csv_record("a,\"b,c\",\"d\"\"e\",,"), (Fields{"a", "b,c", "d\"e", "", ""}));
  EXPECT_EQ(text::parse_csv_record(""), (Fields{""}));
  EXPECT_EQ(text::parse_csv_record("a,b\r"), (Fields{"a", "b"}));  // CRLF line ending
  EXPECT_EQ(text::parse_csv_record("\"\""), (Fields{""}));
}

TEST(CommonTextCsv, WrittenFieldsReadBackIncludingLineBreaks) {
  const std::vector<Fields> rows = {{"job", "message", "value"},
                                    {"a", "one, two", "1.5"},
                                    {"b", "he said \"stop\"", ""},
                                    {"c", "first line\nsecond line", "-0"},
                                    {"d", "\"", ",\n,"}};
  std::string csv;
  for (const Fields& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) csv += ',';
      text::append_csv_field(csv, row[i]);
    }
    csv += '\n';
  }
  EXPECT_EQ(text::parse_csv(csv), rows);
  // The same text with CRLF line endings and blank lines in between.
  std::string crlf;
  for (const char ch : csv) crlf += ch == '\n' ? std::string("\r\n\r\n") : std::string(1, ch);
  // CRLF inside a quoted field stays (it is data); only compare the records without one.
  const auto back = text::parse_csv(crlf);
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back[0], rows[0]);
  EXPECT_EQ(back[1], rows[1]);
  EXPECT_EQ(back[2], rows[2]);
  EXPECT_EQ(back[3][2], "-0");
}

TEST(CommonTextCsv, LastRecordWithoutLineFeedAndBlankLinesSkipped) {
  EXPECT_EQ(text::parse_csv("h1,h2\n\n  \n1,2"), (std::vector<Fields>{{"h1", "h2"}, {"1", "2"}}));
  EXPECT_TRUE(text::parse_csv("").empty());
  EXPECT_TRUE(text::parse_csv("\n\r\n").empty());
}

TEST(CommonTextLines, LineOfOffsetCountsLineFeedsBeforeIt) {
  const std::string t = "<a>\n<b>\n\n<c/>";
  EXPECT_EQ(text::line_of_offset(t, 0), 1U);
  EXPECT_EQ(text::line_of_offset(t, 3), 1U);  // the line feed itself ends line 1
  EXPECT_EQ(text::line_of_offset(t, 4), 2U);
  EXPECT_EQ(text::line_of_offset(t, 9), 4U);
  EXPECT_EQ(text::line_of_offset(t, 1000), 4U);  // past the end: the last line
  EXPECT_EQ(text::line_of_offset("", 5), 1U);
}

TEST(CommonTextGzip, MagicBytesOnly) {
  EXPECT_TRUE(text::is_gzip(std::string("\x1f\x8b\x08", 3)));
  EXPECT_FALSE(text::is_gzip(std::string("\x1f", 1)));
  EXPECT_FALSE(text::is_gzip(std::string("\x8b\x1f", 2)));
  EXPECT_FALSE(text::is_gzip("<net>"));
}

}  // namespace
